//! # granroast-engine
//!
//! A discrete element method (DEM) engine for granular flow and heat
//! transfer that runs LIGGGHTS 3.8.0 input scripts and reproduces its
//! mechanics (Hertz/Hooke contacts with tangential history, rolling
//! friction, cohesion, primitive walls) to round-off.
//!
//! The parts, and where they live:
//!
//! - [`script`]: lexer (comments, `&`, quotes, `${v}`), the argument cursor, formulas, variables
//! - [`commands`]: the table of script commands
//! - [`particles`]: structure-of-arrays particle store, registered columns, groups
//! - [`domain`]: box, boundaries, periodic images, regions
//! - [`neighbor`]: bins, the pair list, contact history
//! - [`contact`]: contact models; [`contact_pass`]: the one loop over contacts
//! - [`fix`], [`compute`]: styles plugged into the step; [`run`]: the step
//! - [`output`]: thermo, dumps, log
//! - [`simd`]: loops compiled for a vector instruction set chosen at run time (AVX2 by default)
//! - [`parallel`]: the worker threads, one task per thread
//!
//! ```no_run
//! use granroast_engine::{output::Log, Simulation};
//! let mut sim = Simulation::new(1, Log::screen_only());
//! sim.run_file("in.script").unwrap();
//! ```
#![warn(missing_docs)]
// Vector components are written `for d in 0..3 { a[d] += b[d] }` throughout, as in the equations.
#![allow(clippy::needless_range_loop)]
// The module docs are the developers' (their equations, sources and measurements), read with
// `cargo doc --document-private-items`, which CI builds with warnings as errors: they may
// link to private items.
#![allow(rustdoc::private_intra_doc_links)]

pub mod commands;
pub mod compute;
pub mod contact;
pub mod contact_pass;
pub mod domain;
pub mod error;
pub mod finite_check;
pub mod fix;
pub mod heat;
pub mod mesh;
pub mod neighbor;
pub mod output;
pub mod parallel;
pub mod particles;
pub mod properties;
pub mod random_park;
pub mod run;
pub mod script;
pub mod simd;
pub mod simulation;
pub mod timing;
pub mod world;

#[cfg(test)]
mod test_rng;

pub use error::{InputError, Result};
pub use simulation::Simulation;
