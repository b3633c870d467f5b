//! Computes: named quantities derived from the particles, used by thermo,
//! variables and dumps as `c_ID`, `c_ID[N]` and per-particle `c_ID`/`c_ID[N]`.
//!
//! A compute is evaluated when an output asks for it; it never changes the
//! simulation. Adding a style: one file here and one line in [`STYLES`].
//!
//! As in LIGGGHTS 3.8.0, one compute exists from the start: `thermo_temp`, a
//! `compute thermo_temp all temp` ([`builtins`]). It can be changed with
//! `compute_modify` and removed with `uncompute`; `clear` defines it again.
//! When a run starts, before its set-up, each compute hears of it
//! ([`runs_start`]: a temperature counts its group then).

pub mod com;
pub mod contact_atom;
pub mod coord_atom;
pub mod displace_atom;
pub mod erotate_sphere;
pub mod erotate_sphere_atom;
pub mod gran_local_pairs;
pub mod gran_local_walls;
pub mod gyration;
pub mod ke;
pub mod ke_atom;
pub mod msd;
pub mod nparticles_tracer_region;
pub mod pair_gran_local;
pub mod pe;
pub mod per_particle;
pub mod pressure;
pub mod property_atom;
pub mod property_local;
pub mod reduce;
pub mod slice;
pub mod stress_atom;
pub mod temp;

use crate::error::Result;
use crate::particles::groups::ALL_BIT;
use crate::script::Args;
use crate::simulation::Simulation;
use crate::world::World;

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
    /// Local values (`dump local`'s `c_ID[N]`, `compute reduce`'s `c_ID[N]`): one row per
    /// item (a contact, ...), [`Compute::local_columns`] values each; None for a style that
    /// has none.
    fn local(&self, _sim: &Simulation) -> Option<std::result::Result<LocalData, String>> {
        None
    }
    /// The number of columns of [`Compute::local`], None for a style without local values.
    /// Every local compute of granroast gives an array (`c_ID[N]`, N from 1), as LIGGGHTS's
    /// `pair/gran/local` does even for one column.
    fn local_columns(&self) -> Option<usize> {
        None
    }
    /// The keywords a `pair/gran/local` or `wall/gran/local` compute was given (which
    /// columns its rows hold, as parsed from its definition, the default set filled in);
    /// None for every other style.
    fn gran_local_keywords(&self) -> Option<pair_gran_local::Keywords> {
        None
    }
    /// Whether `thermo_modify norm yes` divides the global scalar (`index` None) or
    /// vector element `index` by the number of particles (an extensive value, a sum over
    /// particles). Not unless the style says so.
    fn extensive(&self, _index: Option<usize>) -> bool {
        false
    }
    /// Called on `uncompute`: undo what the compute set up in the world (displace/atom
    /// and msd give up their stored positions). Nothing unless the style says so.
    fn remove(&mut self, _w: &mut World) {}
    /// A run starts (before its set-up inserts anything): what a compute takes once per
    /// run is taken now. Nothing unless the style says so.
    fn run_starts(&mut self, _w: &World) {}
    /// The degrees-of-freedom settings `compute_modify` changes; None for a style that
    /// has none (only temperatures have them).
    fn dof_settings_mut(&mut self) -> Option<&mut temp::DofSettings> {
        None
    }
}

/// The local values of a compute ([`Compute::local`]): `rows` rows of `cols` values,
/// row after row.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct LocalData {
    /// Values per row.
    pub cols: usize,
    /// The values, `rows() * cols` of them.
    pub values: Vec<f64>,
}

impl LocalData {
    /// No rows of `cols` values.
    pub fn new(cols: usize) -> Self {
        LocalData {
            cols,
            values: Vec::new(),
        }
    }
    /// Number of rows.
    pub fn rows(&self) -> usize {
        self.values.len().checked_div(self.cols).unwrap_or(0)
    }
    /// Value of column `col` (1-based) of row `row` (0-based).
    pub fn get(&self, row: usize, col: usize) -> f64 {
        self.values[row * self.cols + col - 1]
    }
}

/// The ID of the compute that exists from the start ([`builtins`]).
pub const THERMO_TEMP: &str = "thermo_temp";

/// The computes that exist from the start, as in LIGGGHTS 3.8.0: `thermo_temp`, a
/// temperature of group all. A new simulation and `clear` start with them.
pub fn builtins() -> Vec<Box<dyn Compute>> {
    let header = ComputeHeader {
        id: THERMO_TEMP.to_string(),
        group: ALL_BIT,
        style: "temp".to_string(),
    };
    vec![Box::new(temp::Temp::new(header))]
}

/// Tell every compute that a run starts ([`Compute::run_starts`]); the run calls this
/// right after checking its settings, before the set-up, as LIGGGHTS initialises its
/// computes (not for `run N pre no` after the first run, where LIGGGHTS does not).
pub fn runs_start(sim: &mut Simulation) {
    let w = &sim.world;
    for c in sim.computes.iter_mut() {
        c.run_starts(w);
    }
}

/// Creates a compute (args positioned after the style name).
pub type Create = fn(&mut Simulation, ComputeHeader, &mut Args) -> Result<Box<dyn Compute>>;

/// Every compute style. Each has a page in docs/commands/.
pub const STYLES: &[(&str, Create)] = &[
    ("com", com::create),
    ("contact/atom", contact_atom::create),
    ("contact/atom/gran", contact_atom::create),
    ("coord/atom", coord_atom::create),
    ("displace/atom", displace_atom::create),
    ("erotate", erotate_sphere::create),
    ("erotate/sphere", erotate_sphere::create),
    ("erotate/sphere/atom", erotate_sphere_atom::create),
    ("gyration", gyration::create),
    ("ke", ke::create),
    ("ke/atom", ke_atom::create),
    ("msd", msd::create),
    ("nparticles/tracer/region", nparticles_tracer_region::create),
    ("pair/gran/local", pair_gran_local::create),
    ("pe", pe::create),
    ("pe/atom", pe::create),
    ("pressure", pressure::create),
    ("property/atom", property_atom::create),
    ("property/local", property_local::create),
    ("reduce", reduce::create),
    ("reduce/region", reduce::create),
    ("slice", slice::create),
    ("stress/atom", stress_atom::create),
    ("temp", temp::create),
    ("wall/gran/local", pair_gran_local::create),
];

/// LIGGGHTS compute styles not available yet.
pub const NOT_YET: &[&str] = &[
    "atom/molecule",
    "bond/local",
    "centro/atom",
    "cluster/atom",
    "cna/atom",
    "com/molecule",
    "coord/gran",
    "erotate/asphere",
    "erotate/multisphere",
    "erotate/superquadric",
    "group/group",
    "gyration/molecule",
    "inertia/molecule",
    "ke/multisphere",
    "msd/molecule",
    "multisphere",
    "multisphere/single",
    "property/molecule",
    "rdf",
    "reduce/sph",
    "rigid",
    "voronoi/atom",
];

/// Look a style up.
pub fn find(style: &str) -> Option<Create> {
    STYLES.iter().find(|(n, _)| *n == style).map(|(_, c)| *c)
}
