//! The script language: lines, words, the argument cursor, variables and formulas.

pub mod cursor;
pub mod expr;
pub mod lexer;
pub mod var_file;
pub mod variables;

pub use cursor::Args;
pub use lexer::{Line, RawLine, Word};
