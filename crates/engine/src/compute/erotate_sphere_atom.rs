//! `compute ID group erotate/sphere/atom`: the rotational kinetic energy of each
//! sphere, a per-particle vector.
//!
//! As LIGGGHTS 3.8.0 (`ComputeErotateSphereAtom`): with the solid-sphere inertia
//! `I = 2/5 m r^2`,
//!
//! ```text
//! e_i = (wx^2 + wy^2 + wz^2) r^2 m * (1/2 * 2/5)
//! ```
//!
//! evaluated in that order (`|w|^2 * r * r * m`, then times the factor 0.2);
//! 0 for particles outside the group.

use super::per_particle::PerParticleFormula;
use super::{Compute, ComputeHeader};
use crate::error::Result;
use crate::particles::{Particles, SPHERE_INERTIA};
use crate::script::Args;
use crate::simulation::Simulation;

/// `compute ID group erotate/sphere/atom` (no further arguments).
pub fn create(
    _sim: &mut Simulation,
    header: ComputeHeader,
    args: &mut Args,
) -> Result<Box<dyn Compute>> {
    args.finish()?;
    Ok(Box::new(PerParticleFormula::new(header, rotational_energy)))
}

/// `|w|^2 r^2 m (1/2 2/5)` of sphere `i`, in LIGGGHTS' order.
fn rotational_energy(p: &Particles, i: usize) -> f64 {
    let factor = 0.5 * SPHERE_INERTIA;
    let w = p.omega[i];
    let r = p.radius[i];
    (w[0] * w[0] + w[1] * w[1] + w[2] * w[2]) * r * r * p.rmass[i] * factor
}
