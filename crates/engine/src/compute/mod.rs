//! Computes: named quantities derived from the particles, used by thermo,
//! variables and dumps as `c_ID`, `c_ID[N]` and per-particle `c_ID`/`c_ID[N]`.
//!
//! A compute is evaluated when an output asks for it; it never changes the
//! simulation. Adding a style: one file here and one line in [`STYLES`].

pub mod erotate_sphere;
pub mod ke;
pub mod property_atom;
pub mod reduce;

use crate::error::Result;
use crate::script::Args;
use crate::simulation::Simulation;

/// ID, group and style of a compute.
#[derive(Clone, Debug)]
pub struct ComputeHeader {
    /// Compute ID.
    pub id: String,
    /// Group bit.
    pub group: u32,
    /// Style name.
    pub style: String,
}

/// A compute.
pub trait Compute: Send {
    /// Its header.
    fn header(&self) -> &ComputeHeader;
    /// Global scalar (`c_ID`).
    fn scalar(&self, _sim: &Simulation, _depth: usize) -> Option<std::result::Result<f64, String>> {
        None
    }
    /// Element `index` (1-based) of its global vector (`c_ID[N]`).
    fn vector(
        &self,
        _sim: &Simulation,
        _index: usize,
        _depth: usize,
    ) -> Option<std::result::Result<f64, String>> {
        None
    }
    /// Per-particle values for owned particles: column `col` (0 for a per-particle
    /// scalar, 1-based for a per-particle array). Particles outside the group get 0.
    fn per_particle(
        &self,
        _sim: &Simulation,
        _col: usize,
    ) -> Option<std::result::Result<Vec<f64>, String>> {
        None
    }
}

/// Creates a compute (args positioned after the style name).
pub type Create = fn(&mut Simulation, ComputeHeader, &mut Args) -> Result<Box<dyn Compute>>;

/// Every compute style. Each has a page in docs/commands/.
pub const STYLES: &[(&str, Create)] = &[
    ("erotate/sphere", erotate_sphere::create),
    ("ke", ke::create),
    ("property/atom", property_atom::create),
    ("reduce", reduce::create),
];

/// LIGGGHTS compute styles not available yet.
pub const NOT_YET: &[&str] = &[
    "atom/molecule",
    "bond/local",
    "centro/atom",
    "cluster/atom",
    "cna/atom",
    "com",
    "com/molecule",
    "contact/atom",
    "contact/atom/gran",
    "coord/atom",
    "coord/gran",
    "displace/atom",
    "erotate",
    "erotate/asphere",
    "erotate/multisphere",
    "erotate/sphere/atom",
    "erotate/superquadric",
    "group/group",
    "gyration",
    "gyration/molecule",
    "inertia/molecule",
    "ke/atom",
    "ke/multisphere",
    "msd",
    "msd/molecule",
    "msd/nongauss",
    "multisphere",
    "multisphere/single",
    "nparticles/tracer/region",
    "pair/gran/local",
    "pe",
    "pe/atom",
    "pressure",
    "property/local",
    "property/molecule",
    "rdf",
    "reduce/region",
    "reduce/sph",
    "rigid",
    "slice",
    "stress/atom",
    "temp",
    "voronoi/atom",
    "wall/gran/local",
];

/// Look a style up.
pub fn find(style: &str) -> Option<Create> {
    STYLES.iter().find(|(n, _)| *n == style).map(|(_, c)| *c)
}
