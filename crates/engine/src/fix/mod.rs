//! Fixes: everything that acts on particles at fixed points of the time step.
//!
//! A fix declares the [`Hooks`] it uses and implements those methods of the
//! [`Fix`] trait; the others default to nothing. The step
//! ([`crate::run`]) calls, in order of definition:
//!
//! | hook | when | used by |
//! |---|---|---|
//! | `initial_integrate` | start of the step | nve/sphere, nve, nve/limit (half kick, drift), nve/noforce, move, move/mesh |
//! | `post_force` | after the contact pass | gravity, wall/gran, freeze, heat fluxes |
//! | `final_integrate` | after all forces | nve/sphere, nve, nve/limit, move (second half kick), heat (temperature) |
//! | `end_of_step` | last | roasting bookkeeping, deletion |
//!
//! `setup` runs once when a run starts, after the first force computation
//! (LAMMPS calls `post_force` there; so do our defaults).
//!
//! Fixes see the [`World`], not the simulation's variables, computes and other
//! fixes. Two hooks let the simulation work for them:
//!
//! * at the end of a step (and in each run's set-up, after the fix's `setup`),
//!   right before the fix's `end_of_step`, the run loop asks
//!   [`Fix::wants_evaluation`]; when the fix names a [`Query`] (a text to
//!   substitute, global values `c_ID`, `f_ID[I]`, `v_name` to read), the
//!   simulation evaluates it and hands the [`Answer`] to [`Fix::evaluated`],
//!   where the fix prints, averages or writes; an error there stops the run
//!   (fix print, fix ave/time);
//! * right after the command that defined a fix, the simulation asks
//!   [`Fix::pending_checks`] once: the fix's output file is claimed
//!   ([`crate::output::files`]: no two outputs write one file) and the global
//!   values it will read are checked to exist, then [`Fix::checks_passed`]
//!   opens the file. While the fix exists its file is an output
//!   ([`Fix::output_file`]); `unfix` closes it.
//!
//! Adding a fix style: one file in this folder with a `create` function,
//! and one line in [`STYLES`].

/// The [`Fix`] methods every fix that only writes or averages outputs at the end of its
/// steps shares (fix print, ave/time, ave/atom, ave/histo, ave/spatial): its header (the
/// field `header`), the `end_of_step` hook alone, its time counted as output, and that it
/// leaves the motion alone (it reads the state only on its output steps, which the run
/// loop counts as output steps). Used inside `impl Fix for ...`.
macro_rules! end_of_step_output_fix {
    () => {
        fn header(&self) -> &$crate::fix::FixHeader {
            &self.header
        }
        fn hooks(&self) -> $crate::fix::Hooks {
            $crate::fix::Hooks::END_OF_STEP
        }
        fn part(&self) -> $crate::timing::Part {
            $crate::timing::Part::Output
        }
        fn leaves_motion_alone(&self) -> bool {
            true
        }
    };
}

pub mod adapt;
pub mod addforce;
pub mod ave_atom;
pub mod ave_correlate;
pub mod ave_euler;
mod ave_file;
pub mod ave_histo;
pub mod ave_schedule;
pub mod ave_spatial;
pub mod ave_time;
pub mod aveforce;
pub mod buoyancy;
pub mod check_timestep_gran;
pub mod drag;
pub mod dt_reset;
mod force_args;
pub mod freeze;
pub mod gravity;
pub mod heat_gran;
pub mod heat_gran_roasting;
pub mod insert_pack;
pub mod insert_rate_region;
pub mod insert_stream;
pub mod insertion;
pub mod lineforce;
pub mod massflow_mesh;
pub mod mesh_surface;
pub mod momentum;
pub mod move_mesh;
pub mod move_particles;
pub mod nve;
pub mod nve_sphere;
pub mod particledistribution_discrete;
pub mod particletemplate_sphere;
pub mod print;
pub mod property_atom;
pub mod property_global;
mod property_names;
pub(crate) mod range_forces;
pub mod regiontracer_time;
mod roast_sweep;
pub mod setforce;
pub mod spatial_bins;
pub mod spring;
pub mod spring_self;
pub mod store_force;
pub mod store_state;
pub mod tracer;
pub mod viscous;
pub mod wall_gran;
pub mod wall_reflect;

use crate::error::Result;
use crate::script::{Args, Word};
use crate::timing::Part;
use crate::world::World;

/// The hook points a fix uses (bit set).
#[derive(Clone, Copy, Debug, PartialEq, Eq, Default)]
pub struct Hooks(pub u8);

impl Hooks {
    /// No hooks.
    pub const NONE: Hooks = Hooks(0);
    /// `initial_integrate`.
    pub const INITIAL_INTEGRATE: Hooks = Hooks(1);
    /// `post_force`.
    pub const POST_FORCE: Hooks = Hooks(2);
    /// `final_integrate`.
    pub const FINAL_INTEGRATE: Hooks = Hooks(4);
    /// `end_of_step`.
    pub const END_OF_STEP: Hooks = Hooks(8);
    /// `pre_exchange`: may add or delete particles (insertion, deletion).
    pub const PRE_EXCHANGE: Hooks = Hooks(16);

    /// True if all of `other` is set.
    pub fn has(self, other: Hooks) -> bool {
        self.0 & other.0 == other.0
    }
}

impl std::ops::BitOr for Hooks {
    type Output = Hooks;
    fn bitor(self, rhs: Hooks) -> Hooks {
        Hooks(self.0 | rhs.0)
    }
}

/// ID, group and style of a fix, as given on its line.
#[derive(Clone, Debug)]
pub struct FixHeader {
    /// Fix ID.
    pub id: String,
    /// Group name.
    pub group_name: String,
    /// Group bit.
    pub group: u32,
    /// Style name.
    pub style: String,
}

impl FixHeader {
    /// Whether a restart file read since holds state of a fix of this ID and style: the
    /// fix is being defined again after `read_restart` (its columns came back with the
    /// particles).
    pub fn restarted(&self, w: &World) -> bool {
        w.restart_states
            .contains_key(&(self.id.clone(), self.style.clone()))
    }

    /// The per-particle column `name` of width 3 in which the fix keeps a position per
    /// particle (fix move's original positions, fix spring/self's anchors), and whether
    /// the fix must fill it now: not when it is defined again after `read_restart` and
    /// the column came back with the particles.
    pub(crate) fn position_column(
        &self,
        w: &mut World,
        name: String,
    ) -> (crate::particles::PropId, bool) {
        let kept = self.restarted(w) && w.particles.find(&name).is_some();
        let col = w.particles.register(crate::particles::PropSpec {
            name,
            width: 3,
            default: f64::NAN,
            forward: false,
            reverse: false,
        });
        (col, !kept)
    }
}

/// What a fix offers to outputs (`f_ID`, `f_ID[N]`, per-particle `f_ID`).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum PerParticle {
    /// A registered column of `width` values per particle.
    Column(crate::particles::PropId, usize),
}

/// What a fix asks the simulation to evaluate for it ([`Fix::wants_evaluation`]).
#[derive(Clone, Copy, Debug)]
pub enum Query<'a> {
    /// The text with its `$x`, `${name}` and `$(formula)` substituted, as the `print`
    /// command does; the word as written on the fix's line, for errors.
    Text(&'a Word),
    /// The current values of global references: `c_ID`, `c_ID[I]`, `f_ID`, `f_ID[I]`,
    /// `v_name` (as thermo reads them), each as written on the fix's line.
    Values(&'a [Word]),
    /// The per-particle values of owned particles, one vector per word: attributes
    /// (`vx`, `fz`), `c_ID`, `c_ID[I]`, `f_ID`, `f_ID[I]`, `v_name` of an atom-style
    /// variable (as dumps read them), each as written on the fix's line.
    PerParticle(&'a [Word]),
}

/// The simulation's answer to a [`Query`] of the same kind.
#[derive(Clone, Debug, PartialEq)]
pub enum Answer {
    /// The substituted text.
    Text(String),
    /// The values, in the order asked.
    Values(Vec<f64>),
    /// Per word asked, the values of the owned particles in index order.
    PerParticle(Vec<Vec<f64>>),
}

/// What the simulation checks once for a new fix ([`Fix::pending_checks`]).
#[derive(Clone, Copy, Debug)]
pub struct Checks<'a> {
    /// The file the fix is to write, as written on its line: no other output may write it.
    pub file: Option<&'a Word>,
    /// Global references the fix will read ([`Query::Values`]): each must exist and give a
    /// global scalar (`c_ID`, `f_ID`, an equal-style `v_name`) or that vector element
    /// (`c_ID[I]`, `f_ID[I]`).
    pub values: &'a [Word],
    /// Per-particle values the fix will read ([`Query::PerParticle`]): each must exist
    /// and give one value per particle.
    pub per_particle: &'a [Word],
    /// The fix reads them every this many steps: a fix read must give its values on
    /// those steps ([`Fix::global_freq`] divides it).
    pub every: i64,
}

/// A fix: a set of hooks into the time step.
pub trait Fix: Send {
    /// The header it was created with.
    fn header(&self) -> &FixHeader;
    /// Which hooks it uses: the step calls only these (a hook overridden but not named
    /// here is never called).
    fn hooks(&self) -> Hooks;
    /// Where its time is counted in the run breakdown.
    fn part(&self) -> Part {
        Part::Other
    }
    /// Check settings and look up properties before a run.
    fn init(&mut self, _w: &mut World) -> Result<()> {
        Ok(())
    }
    /// The primitive wall this fix is, if it is one (the step computes walls that follow
    /// each other in one call, see `wall_gran::apply_walls`).
    fn as_wall_gran(&mut self) -> Option<&mut wall_gran::WallGran> {
        None
    }
    /// The mesh wall this fix is, if it is one (`compute wall/gran/local` reads its
    /// contacts).
    fn as_mesh_wall(&self) -> Option<&wall_gran::WallGranMesh> {
        None
    }
    /// The gravity this fix is, if it is one (the step may add it in the contact pass's
    /// tasks, see `fix::range_forces`).
    fn as_gravity(&self) -> Option<&gravity::Gravity> {
        None
    }
    /// The ID under which this fix keeps a mesh in the world's meshes, if it made one
    /// (`fix mesh/surface`): `dump mesh/stl` writes the meshes in the order of their fixes.
    fn mesh_id(&self) -> Option<&str> {
        None
    }
    /// The nve/sphere integrator this fix is, if it is one (the step may put its second
    /// half kick off to the start of the next step, see `run::plan_kicks`).
    fn as_nve_sphere(&mut self) -> Option<&mut nve_sphere::NveSphere> {
        None
    }
    /// Whether its `final_integrate` and `end_of_step` hooks leave the motion alone: they
    /// read no velocity or angular velocity (positions are final by then: only the
    /// velocities wait for a put-off kick), and change no position, velocity or angular
    /// velocity, nor a force, torque, mass or radius. Only then may nve/sphere's second half kick be put
    /// off past them (see `run::plan_kicks`). The default is no.
    fn leaves_motion_alone(&self) -> bool {
        false
    }
    /// For a fix that leaves the motion alone but reads velocities in some steps'
    /// `end_of_step` (fix check/timestep/gran at its checks): whether this step is one.
    /// It then counts as an output step: nve/sphere's second half kick is done in its
    /// place first (see `run::plan_kicks`). The default is no.
    fn reads_motion_at_end_of_step(&self, _w: &World) -> bool {
        false
    }
    /// Once at the start of a run, after the first force computation.
    fn setup(&mut self, w: &mut World) {
        if self.hooks().has(Hooks::POST_FORCE) {
            self.post_force(w);
        }
    }
    /// Start of the step.
    fn initial_integrate(&mut self, _w: &mut World) {}
    /// Before the neighbor decision; particles may be added or deleted here.
    /// Also called once during setup, before the first neighbor build.
    fn pre_exchange(&mut self, _w: &mut World) -> Result<()> {
        Ok(())
    }
    /// Whether this step's `pre_exchange` (asked right before it) will leave every
    /// particle as it is: add none, delete none, change no position, radius or mass. Then
    /// the step keeps what nve/sphere's sweep found for the contact pass and the
    /// neighbor check (`World::swept`); otherwise both are done again. The default is no.
    fn pre_exchange_keeps_particles(&self, _w: &World) -> bool {
        false
    }
    /// A variable (atom- or equal-style) to evaluate for the owned particles
    /// right before this call of `pre_exchange` (fix adapt). Variables live in
    /// the simulation, which fixes do not see: the run loop evaluates it and
    /// hands the values over with [`Fix::variable_values`].
    fn wants_variable(&self, _w: &World) -> Option<&str> {
        None
    }
    /// The values of the variable named by [`Fix::wants_variable`], one per owned particle.
    fn variable_values(&mut self, _values: Vec<f64>) {}
    /// The variables (atom- or equal-style, names without `v_`) to evaluate for the owned
    /// particles right before each call of this fix's `post_force` (also the one of its
    /// `setup`): fix setforce's and addforce's variable components. The run loop evaluates
    /// them ([`crate::simulation::Simulation::post_force_variables_for_fix`]), an error
    /// stops the run, and hands the values over with [`Fix::post_force_values`].
    fn post_force_variables(&self) -> &[String] {
        &[]
    }
    /// The values of the variables of [`Fix::post_force_variables`], in that order, one
    /// per owned particle each.
    fn post_force_values(&mut self, _values: Vec<Vec<f64>>) {}
    /// The equal-style variables (names without `v_`) the fix reads right before each
    /// call of its `initial_integrate` (fix move/mesh's `linear/variable`,
    /// `rotate/variable`): the run loop evaluates them at that step
    /// (`run::initial_integrate_fixes`), an error stops the run, and hands the values over
    /// with [`Fix::initial_integrate_values`].
    fn initial_integrate_variables(&self) -> &[String] {
        &[]
    }
    /// The values of the variables of [`Fix::initial_integrate_variables`], in that order.
    fn initial_integrate_values(&mut self, _values: Vec<f64>) {}
    /// What the fix needs evaluated now, right before its `end_of_step` (`setup`: in
    /// the set-up of a run, after the fix's `setup`, the step not advanced): the run
    /// loop evaluates it and hands the [`Answer`] to [`Fix::evaluated`]. Steps where a
    /// fix asks count as output steps (nve/sphere's last half kick is done first, see
    /// `run::plan_kicks`), so the answer sees the finished step.
    fn wants_evaluation(&self, _w: &World, _setup: bool) -> Option<Query<'_>> {
        None
    }
    /// The answer to this step's [`Fix::wants_evaluation`]: the fix does its work with
    /// it (prints, averages, writes its file); an error stops the run.
    fn evaluated(&mut self, _w: &mut World, _answer: Answer) -> Result<()> {
        Ok(())
    }
    /// What the simulation is to check before the fix is used, until it has been
    /// checked ([`Fix::checks_passed`]): asked right after the command that defined it.
    fn pending_checks(&self) -> Option<Checks<'_>> {
        None
    }
    /// The checks of [`Fix::pending_checks`] passed: open the output file, write its
    /// header. After this, `pending_checks` gives None.
    fn checks_passed(&mut self) -> Result<()> {
        Ok(())
    }
    /// The file the fix writes while it exists, as written on its line (the output
    /// checks of [`crate::output::files`] count it).
    fn output_file(&self) -> Option<&Word> {
        None
    }
    /// Its global values (`f_ID`, `f_ID[I]`) are up to date on the steps that are
    /// multiples of this (fix ave/time: its `Nfreq`); 1 for most fixes.
    fn global_freq(&self) -> i64 {
        1
    }
    /// After the contact pass.
    fn post_force(&mut self, _w: &mut World) {}
    /// After all forces.
    fn final_integrate(&mut self, _w: &mut World) {}
    /// End of the step.
    fn end_of_step(&mut self, _w: &mut World) {}
    /// Global scalar (`f_ID`), if it has one.
    fn scalar(&self, _w: &World) -> Option<f64> {
        None
    }
    /// Element `index` (1-based) of its global vector (`f_ID[N]`), if it has one.
    fn vector(&self, _w: &World, _index: usize) -> Option<f64> {
        None
    }
    /// Whether `thermo_modify norm yes` divides its global scalar (`index` None) or vector
    /// element `index` by the number of particles (a count or sum over particles, such as
    /// fix nve/limit's count of capped particles). Not unless the style says so.
    fn extensive(&self, _index: Option<usize>) -> bool {
        false
    }
    /// Row `row`, column `col` (both 1-based) of its global array (`f_ID[I][J]`); None
    /// when it has no array or no such column.
    fn array(&self, _w: &World, _row: usize, _col: usize) -> Option<f64> {
        None
    }
    /// Per-particle data (`f_ID` in dumps).
    fn per_particle(&self) -> Option<PerParticle> {
        None
    }
    /// Particles were added, removed or re-ordered (history kept in columns moves by itself).
    fn particles_changed(&mut self, _w: &mut World) {}
    /// `reset_timestep` moved the step from `old` to `new` (insertion fixes shift their
    /// schedule, as LIGGGHTS' `reset_timestep` hook does).
    fn timestep_reset(&mut self, _w: &mut World, _old: i64, _new: i64) {}
    /// State to keep in restart files (beyond the particle columns), if any.
    fn restart_state(&self, _w: &World) -> Option<Vec<f64>> {
        None
    }
    /// Take back the state saved by `restart_state` (the fix was defined again after `read_restart`).
    fn restore_state(&mut self, _w: &mut World, _state: &[f64]) {}
    /// The un-markings a tracer fix (property/atom/tracer, .../stream) shares with the
    /// computes that count its tracers (`compute nparticles/tracer/region ...
    /// reset_marker yes`); None for other fixes.
    fn tracer_resets(&self) -> Option<tracer::SharedResets> {
        None
    }
    /// Called on `unfix`: undo what the fix set up in the world.
    fn remove(&mut self, _w: &mut World) {}
}

/// Creates a fix from its line (args positioned after the style name).
pub type Create = fn(&mut World, FixHeader, &mut Args) -> Result<Box<dyn Fix>>;

/// Every fix style granroast has. Keep sorted by name; each has a page in docs/commands/.
pub const STYLES: &[(&str, Create)] = &[
    ("adapt", adapt::create),
    ("addforce", addforce::create),
    ("ave/atom", ave_atom::create),
    ("ave/correlate", ave_correlate::create),
    ("ave/euler", ave_euler::create),
    ("ave/euler/stress", ave_euler::create),
    ("ave/histo", ave_histo::create),
    ("ave/spatial", ave_spatial::create),
    ("ave/time", ave_time::create),
    ("buoyancy", buoyancy::create),
    ("aveforce", aveforce::create),
    ("check/timestep/gran", check_timestep_gran::create),
    ("drag", drag::create),
    ("dt/reset", dt_reset::create),
    ("freeze", freeze::create),
    ("gravity", gravity::create),
    ("heat/gran", heat_gran::create),
    ("heat/gran/conduction", heat_gran::create),
    ("heat/gran/roasting", heat_gran_roasting::create),
    ("insert/pack", insert_pack::create),
    ("insert/rate/region", insert_rate_region::create),
    ("insert/stream", insert_stream::create),
    ("lineforce", lineforce::create),
    ("massflow/mesh", massflow_mesh::create),
    ("mesh/surface", mesh_surface::create),
    ("mesh/surface/planar", mesh_surface::create),
    ("mesh/surface/stress", mesh_surface::create),
    ("momentum", momentum::create),
    ("move", move_particles::create),
    ("move/mesh", move_mesh::create),
    ("nve", nve::create),
    ("nve/limit", nve::create),
    ("nve/noforce", nve::create),
    ("nve/sphere", nve_sphere::create),
    (
        "particledistribution/discrete",
        particledistribution_discrete::create,
    ),
    (
        "particledistribution/discrete/massbased",
        particledistribution_discrete::create,
    ),
    (
        "particledistribution/discrete/numberbased",
        particledistribution_discrete::create,
    ),
    ("particletemplate/sphere", particletemplate_sphere::create),
    ("planeforce", lineforce::create),
    ("print", print::create),
    ("property/atom", property_atom::create),
    ("property/atom/regiontracer/time", regiontracer_time::create),
    ("property/atom/tracer", tracer::create),
    ("property/atom/tracer/stream", tracer::create),
    ("property/global", property_global::create),
    ("setforce", setforce::create),
    ("spring", spring::create),
    ("spring/self", spring_self::create),
    ("store/force", store_force::create),
    ("store/state", store_state::create),
    ("viscous", viscous::create),
    ("wall/gran", wall_gran::create),
    ("wall/reflect", wall_reflect::create),
];

/// LIGGGHTS 3.8.0 fix styles that granroast does not have yet (named in the error).
pub const NOT_YET: &[&str] = &[
    "bond/break",
    "bond/create",
    "box/relax",
    "check/timestep/sph",
    "concave",
    "contacthistory",
    "contacthistory/mesh",
    "contactproperty/atom",
    "contactproperty/atom/wall",
    "continuum/weighted",
    "couple/cfd",
    "couple/cfd/convection",
    "couple/cfd/convectiveImpl",
    "couple/cfd/dragforce",
    "couple/cfd/force",
    "couple/cfd/force/implicit",
    "couple/cfd/radiation",
    "couple/cfd/speciesConvection",
    "couple/lb/onetoone",
    "custom_property/global",
    "deform",
    "deform/check",
    "diam/max",
    "efield",
    "enforce2d",
    "external",
    "fiber/spring/simple",
    "heat/gran/radiation",
    "massflow/mesh/sieve",
    "move/mesh/file",
    "move/mesh/gran",
    "multicontact/halfspace",
    "multisphere",
    "multisphere/break",
    "multisphere/nointegration",
    "neighlist/mesh",
    "nve/asphere",
    "nve/asphere/noforce",
    "nve/line",
    "nve/sph",
    "nve/sph/stationary",
    "nve/superquadric",
    "particletemplate/multiplespheres",
    "particletemplate/multisphere",
    "particletemplate/superquadric",
    "poems",
    "property/atom/timetracer",
    "property/atomtype",
    "property/atomtypepair",
    "region/variable",
    "rigid",
    "sph/density/continuity",
    "sph/density/corr",
    "sph/density/summation",
    "sph/pressure",
    "spring/rg",
    "transportequation/scalar",
    "wall/region",
    "wall/region/sph",
    "wall/sph",
];

/// Look a style up.
pub fn find(style: &str) -> Option<Create> {
    STYLES.iter().find(|(n, _)| *n == style).map(|(_, c)| *c)
}
