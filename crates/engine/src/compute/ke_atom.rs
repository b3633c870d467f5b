//! `compute ID group ke/atom`: the translational kinetic energy of each particle,
//! a per-particle vector (`c_ID` in dumps, `compute reduce`).
//!
//! As LIGGGHTS 3.8.0 (`ComputeKEAtom`): `e_i = (1/2 m_i) (vx^2 + vy^2 + vz^2)`,
//! evaluated in that order (`0.5 * mvv2e * m * v^2`, `mvv2e = 1` in si and cgs);
//! 0 for particles outside the group.

use super::per_particle::PerParticleFormula;
use super::{Compute, ComputeHeader};
use crate::error::Result;
use crate::particles::Particles;
use crate::script::Args;
use crate::simulation::Simulation;

/// `compute ID group ke/atom` (no further arguments).
pub fn create(
    _sim: &mut Simulation,
    header: ComputeHeader,
    args: &mut Args,
) -> Result<Box<dyn Compute>> {
    args.finish()?;
    Ok(Box::new(PerParticleFormula::new(header, kinetic_energy)))
}

/// `1/2 m v^2` of particle `i`, in LIGGGHTS' order.
fn kinetic_energy(p: &Particles, i: usize) -> f64 {
    let v = p.v[i];
    0.5 * p.rmass[i] * (v[0] * v[0] + v[1] * v[1] + v[2] * v[2])
}
