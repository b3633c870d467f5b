//! Computes that give one value per particle from a formula of the particle's own state
//! (`ke/atom`, `erotate/sphere/atom`): the formula for the group's particles, 0 for the
//! others, as LIGGGHTS' per-atom computes of this kind do.

use super::{Compute, ComputeHeader};
use crate::particles::Particles;
use crate::simulation::Simulation;

/// A per-particle vector `value(particles, i)` over the owned particles of the group.
pub struct PerParticleFormula {
    header: ComputeHeader,
    value: fn(&Particles, usize) -> f64,
}

impl PerParticleFormula {
    /// The compute of `header` giving `value` for each particle of its group.
    pub fn new(header: ComputeHeader, value: fn(&Particles, usize) -> f64) -> Self {
        PerParticleFormula { header, value }
    }
}

impl Compute for PerParticleFormula {
    fn header(&self) -> &ComputeHeader {
        &self.header
    }
    fn per_particle(
        &self,
        sim: &Simulation,
        col: usize,
    ) -> Option<std::result::Result<Vec<f64>, String>> {
        if col != 0 {
            return None;
        }
        let p = &sim.world.particles;
        let group = self.header.group;
        let values = (0..p.nlocal)
            .map(|i| {
                if p.mask[i] & group == 0 {
                    0.0
                } else {
                    (self.value)(p, i)
                }
            })
            .collect();
        Some(Ok(values))
    }
}
