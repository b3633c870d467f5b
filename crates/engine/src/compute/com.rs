//! `compute ID group com`: the centre of mass of the group, a global vector of 3.
//!
//! As LIGGGHTS 3.8.0 (`ComputeCOM`, `Group::xcm`): with the unwrapped position
//! `u_i = x_i + n_i L` (image count `n_i`, box length `L` per axis),
//!
//! ```text
//! x_cm = (sum_i u_i m_i) / M
//! ```
//!
//! summed over the owned particles of the group in index order, and `M` the
//! group's mass taken when a run starts (`init`), not at each evaluation: a
//! particle inserted during the run adds to the sum but not to `M`. `M = 0`
//! leaves the sum undivided (0 for an empty group). The values are intensive:
//! `thermo_modify norm yes` does not divide them.
//!
//! The helpers here ([`unwrapped`], [`group_mass`], [`centre_of_mass`]) are
//! shared with `gyration` and `msd`.

use super::{Compute, ComputeHeader};
use crate::error::Result;
use crate::script::Args;
use crate::simulation::Simulation;
use crate::world::World;

/// The box lengths `hi - lo` (zero before the box exists), LIGGGHTS's `xprd`, `yprd`, `zprd`.
pub(crate) fn box_lengths(w: &World) -> [f64; 3] {
    w.domain
        .bounds
        .as_ref()
        .map(|b| [b.hi[0] - b.lo[0], b.hi[1] - b.lo[1], b.hi[2] - b.lo[2]])
        .unwrap_or([0.0; 3])
}

/// Unwrapped position of owned particle `i`: `x + image * L` per axis (LIGGGHTS
/// `Domain::unmap`, orthogonal box).
#[inline]
pub(crate) fn unwrapped(w: &World, lens: &[f64; 3], i: usize) -> [f64; 3] {
    let p = &w.particles;
    let (x, n) = (p.x[i], p.image[i]);
    [
        x[0] + n[0] as f64 * lens[0],
        x[1] + n[1] as f64 * lens[1],
        x[2] + n[2] as f64 * lens[2],
    ]
}

/// Total mass of the owned particles in `group`, in index order (`Group::mass`).
pub(crate) fn group_mass(w: &World, group: u32) -> f64 {
    let p = &w.particles;
    let mut m = 0.0;
    for i in 0..p.nlocal {
        if p.mask[i] & group != 0 {
            m += p.rmass[i];
        }
    }
    m
}

/// Centre of mass of `group` divided by `mass` (`Group::xcm`): not divided when `mass` is
/// not positive.
pub(crate) fn centre_of_mass(w: &World, group: u32, mass: f64) -> [f64; 3] {
    let p = &w.particles;
    let lens = box_lengths(w);
    let mut cm = [0.0; 3];
    for i in 0..p.nlocal {
        if p.mask[i] & group != 0 {
            let u = unwrapped(w, &lens, i);
            let m = p.rmass[i];
            for d in 0..3 {
                cm[d] += u[d] * m;
            }
        }
    }
    if mass > 0.0 {
        for c in &mut cm {
            *c /= mass;
        }
    }
    cm
}

/// Centre of mass.
pub struct Com {
    header: ComputeHeader,
    /// Group mass at the last run start (at the definition before the first run).
    mass: f64,
}

/// `compute ID group com` (no further arguments).
pub fn create(
    sim: &mut Simulation,
    header: ComputeHeader,
    args: &mut Args,
) -> Result<Box<dyn Compute>> {
    args.finish()?;
    let mass = group_mass(&sim.world, header.group);
    Ok(Box::new(Com { header, mass }))
}

impl Compute for Com {
    fn header(&self) -> &ComputeHeader {
        &self.header
    }
    fn run_starts(&mut self, w: &World) {
        self.mass = group_mass(w, self.header.group);
    }
    fn vector(
        &self,
        sim: &Simulation,
        index: usize,
        _depth: usize,
    ) -> Option<std::result::Result<f64, String>> {
        if !(1..=3).contains(&index) {
            return None;
        }
        let cm = centre_of_mass(&sim.world, self.header.group, self.mass);
        Some(Ok(cm[index - 1]))
    }
}
