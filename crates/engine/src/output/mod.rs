//! Output: the screen/log writer, thermo lines, dump files (and which output writes
//! which file: [`files`]).

pub mod cformat;
pub mod dump;
pub mod dump_atom;
pub mod dump_atom_vtk;
pub mod dump_euler_vtk;
pub mod dump_local;
pub mod dump_local_gran_vtk;
pub mod dump_mesh_stl;
pub mod dump_mesh_vtk;
pub mod dump_vtk;
pub mod dump_xyz;
pub mod files;
pub mod log;
pub mod restart;
pub mod thermo;
pub mod thermo_log;
pub mod values;

pub use log::Log;
