//! Output: the screen/log writer, thermo lines, dump files.

pub mod cformat;
pub mod dump;
pub mod log;
pub mod thermo;
pub mod values;

pub use log::Log;
