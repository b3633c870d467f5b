//! The state a time step works on: particles, box, neighbor list, contact
//! model, materials, time. Fixes, computes and outputs live beside it in
//! [`crate::Simulation`] and get `&mut World` at their hook points, so the
//! borrows are explicit and no global state exists.

use crate::contact::{ContactModel, MaterialTable};
use crate::domain::{Domain, Region};
use crate::neighbor::Neighbor;
use crate::particles::{Groups, Particles};
use crate::properties::GlobalProperties;
use crate::timing::Timers;

/// Unit system. Only SI and CGS make sense for granular flow.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Units {
    /// kg, m, s, N, J, K.
    Si,
    /// g, cm, s, dyne, erg, K.
    Cgs,
}

/// What nve/sphere's put-off sweep at the start of step `step` did for that step's
/// contact pass: it set the owned particles' forces and torques to zero after its kicks
/// (the last reader of the old ones), so the pass need not clear them; and it looked
/// whether every owned particle has the radius and mass of the first (it reads both
/// columns for its kicks): `equal_spheres` is `Some([radius, mass])` when all do, which
/// the pass takes instead of comparing the columns itself (`contact_pass::same_size`).
#[derive(Clone, Copy, Debug)]
pub struct Swept {
    /// The step the sweep began.
    pub step: i64,
    /// The radius and mass of every particle, when all are the same.
    pub equal_spheres: Option<[f64; 2]>,
}

/// `pair_style gran`: the contact model between particles and its material table.
#[derive(Clone, Debug)]
pub struct PairStyle {
    /// The model as parsed.
    pub model: ContactModel,
    /// Set by `pair_coeff * *`.
    pub coeff_set: bool,
    /// Built at the start of each run from the material database.
    pub material: Option<MaterialTable>,
}

/// The step and time the simulated time is counted from, as LIGGGHTS 3.8.0 counts it:
/// the time at step `n` is `time + (n - step) dt` ([`World::time`]). The origin moves to
/// the current step when a run starts and ends and when the `timestep` command changes
/// `dt` (so earlier steps keep their length); `reset_timestep N` leaves it, so the time jumps
/// with the step, unless the time at `N` would be negative: then the origin is step `N`
/// at time 0 (measured on LIGGGHTS 3.8.0).
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct TimeOrigin {
    /// The simulated time at [`TimeOrigin::step`].
    pub time: f64,
    /// The step it was taken at.
    pub step: i64,
}

/// Everything the time step needs that is not a fix, compute or output.
pub struct World {
    /// Unit system (set by `units`).
    pub units: Units,
    /// `soft_particles yes` / `hard_particles yes`: Young's moduli outside LIGGGHTS' bounds
    /// allowed ([`crate::contact::youngs_limits`]).
    pub youngs_allowed: crate::contact::youngs_limits::Allowed,
    /// `atom_style` was given.
    pub atom_style: Option<String>,
    /// The particles.
    pub particles: Particles,
    /// The box.
    pub domain: Domain,
    /// Group names.
    pub groups: Groups,
    /// Regions by definition order.
    pub regions: Vec<Region>,
    /// Material database.
    pub props: GlobalProperties,
    /// Time step size.
    pub dt: f64,
    /// Current step number.
    pub step: i64,
    /// Where the simulated time is counted from: see [`World::time`].
    pub time_origin: TimeOrigin,
    /// Neighbor settings and list.
    pub neighbor: Neighbor,
    /// Particle-particle contact model.
    pub pair: Option<PairStyle>,
    /// Group bits of `fix freeze` groups (their particles have infinite mass in contacts).
    pub frozen_bits: u32,
    /// Threads of the step (the calling thread and the pool workers).
    pub workers: crate::parallel::Workers,
    /// Particle index bounds of the threads' ranges (`threads + 1` values from 0), as the
    /// contact pass last cut them; per-particle loops use the same ranges, so that each
    /// thread finds its particles in its own cache.
    pub ranges: Vec<usize>,
    /// What nve/sphere's put-off sweep left for the contact pass of its step (see
    /// [`Swept`]); taken by that pass, forgotten when a fix may add or change particles
    /// before it.
    pub swept: Option<Swept>,
    /// Time spent per part of the step.
    pub timers: Timers,
    /// `thermo_modify lost`: what to do when particles leave through a fixed face.
    pub lost_policy: LostPolicy,
    /// Total particles lost so far.
    pub lost_total: usize,
    /// Heat conduction set-up of the active heat fix (set at run start).
    pub conduction: Option<crate::heat::Conduction>,
    /// ID of the fix that owns the particle temperature (only one heat fix may).
    pub heat_owner: Option<String>,
    /// The per-particle properties `fix property/atom` defines: name to fix ID.
    pub atom_properties: crate::fix::property_atom::Owners,
    /// Warnings raised inside the step, printed by the run loop.
    pub warnings: Vec<String>,
    /// Informational messages raised inside the step, printed by the run loop.
    pub notes: Vec<String>,
    /// Particle templates and distributions of the insertion fixes, by fix ID.
    pub insertion: crate::fix::insertion::Registry,
    /// The meshes of `fix mesh/surface`, for the mesh walls.
    pub meshes: crate::mesh::Meshes,
    /// Sort particles along the bins at each neighbor rebuild (memory locality).
    pub spatial_sort: bool,
    /// Fix states read from a restart file, by (fix ID, style), until the fix is defined again.
    pub restart_states: crate::output::restart::FixStates,
    /// The lattice of the last `lattice` command (`lattice none 1.0` before any).
    pub lattice: crate::commands::Lattice,
    /// The accelerations of the `fix gravity` fixes, in definition order, as a run's
    /// set-up found them (before the fixes' `init`; fix buoyancy reads them).
    pub gravities: Vec<[f64; 3]>,
}

/// What to do when particles leave the box through a fixed boundary.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum LostPolicy {
    /// Stop with an error (default).
    Error,
    /// Warn and go on.
    Warn,
    /// Go on silently.
    Ignore,
}

impl World {
    /// A fresh world, as after `clear`.
    pub fn new(threads: usize) -> Self {
        World::with_workers(crate::parallel::Workers::new(threads))
    }

    /// A fresh world on existing worker threads.
    pub fn with_workers(workers: crate::parallel::Workers) -> Self {
        World {
            units: Units::Si,
            youngs_allowed: Default::default(),
            atom_style: None,
            particles: Particles::default(),
            domain: Domain::default(),
            groups: Groups::default(),
            regions: Vec::new(),
            props: GlobalProperties::default(),
            dt: 1e-8,
            step: 0,
            time_origin: TimeOrigin::default(),
            neighbor: Neighbor::default(),
            pair: None,
            frozen_bits: 0,
            workers,
            ranges: Vec::new(),
            swept: None,
            timers: Timers::default(),
            lost_policy: LostPolicy::Warn,
            lost_total: 0,
            conduction: None,
            heat_owner: None,
            atom_properties: Default::default(),
            warnings: Vec::new(),
            notes: Vec::new(),
            insertion: Default::default(),
            meshes: Default::default(),
            spatial_sort: true,
            restart_states: Default::default(),
            lattice: Default::default(),
            gravities: Vec::new(),
        }
    }

    /// The simulated time at the current step, `time + (step - origin step) dt` from the
    /// [`TimeOrigin`], computed as LIGGGHTS computes it (so thermo's `time` is the same to
    /// the bit, not a sum of steps).
    pub fn time(&self) -> f64 {
        let o = self.time_origin;
        o.time + (self.step - o.step) as f64 * self.dt
    }

    /// Count the time on from the current step ([`TimeOrigin`]).
    pub fn move_time_origin(&mut self) {
        self.time_origin = TimeOrigin {
            time: self.time(),
            step: self.step,
        };
    }

    /// A region by ID.
    pub fn region(&self, id: &str) -> Option<&Region> {
        self.regions.iter().find(|r| r.id == id)
    }

    /// Total translational kinetic energy of owned particles in `group`.
    pub fn kinetic_energy(&self, group: u32) -> f64 {
        let p = &self.particles;
        (0..p.nlocal)
            .filter(|&i| p.mask[i] & group != 0)
            .map(|i| {
                let v = p.v[i];
                0.5 * p.rmass[i] * (v[0] * v[0] + v[1] * v[1] + v[2] * v[2])
            })
            // fold from +0.0: an empty f64 sum is -0.0, which thermo would print as "-0"
            .fold(0.0, |a, b| a + b)
    }

    /// Number of owned particles in `group`.
    pub fn count(&self, group: u32) -> usize {
        let p = &self.particles;
        p.mask[..p.nlocal]
            .iter()
            .filter(|&&m| m & group != 0)
            .count()
    }

    /// Add an owned particle (in group `all` plus `extra_groups`); ghosts are dropped and the
    /// neighbor list is rebuilt before the next contact pass. Returns its index.
    pub fn add_particle(&mut self, p: crate::particles::NewParticle, extra_groups: u32) -> usize {
        self.particles.clear_ghosts();
        self.particles.push_local(p, 1 | extra_groups);
        self.neighbor.force_rebuild = true;
        self.particles.nlocal - 1
    }

    /// Delete owned particles for which `keep[i]` is false (ghosts are dropped first).
    pub fn delete_particles(&mut self, keep: &[bool]) {
        self.particles.clear_ghosts();
        self.particles.retain_local(keep);
        self.neighbor.force_rebuild = true;
    }

    /// Whether particle `i` is frozen (`fix freeze`).
    pub fn is_frozen(&self, i: usize) -> bool {
        self.particles.mask[i] & self.frozen_bits != 0
    }
}
