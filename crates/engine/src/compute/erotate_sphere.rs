//! `compute ID group erotate/sphere`: rotational kinetic energy
//! `sum 1/2 I w^2` with `I = 2/5 m r^2` (solid spheres), as LIGGGHTS.
//!
//! `compute ID group erotate` is the same: LIGGGHTS 3.8.0's generic rotational energy adds
//! the energies of erotate/sphere, erotate/multisphere and erotate/superquadric for the
//! particle kinds present, and granroast has spheres only (its value is erotate/sphere's
//! to the bit, measured).

use super::{Compute, ComputeHeader};
use crate::error::Result;
use crate::particles::SPHERE_INERTIA;
use crate::script::Args;
use crate::simulation::Simulation;

/// Rotational kinetic energy.
pub struct ErotateSphere {
    header: ComputeHeader,
}

/// `compute ID group erotate/sphere`.
pub fn create(
    _sim: &mut Simulation,
    header: ComputeHeader,
    args: &mut Args,
) -> Result<Box<dyn Compute>> {
    args.finish()?;
    Ok(Box::new(ErotateSphere { header }))
}

impl Compute for ErotateSphere {
    fn header(&self) -> &ComputeHeader {
        &self.header
    }
    /// A sum over particles: `thermo_modify norm yes` divides it, as in LIGGGHTS.
    fn extensive(&self, _index: Option<usize>) -> bool {
        true
    }
    fn scalar(&self, sim: &Simulation, _depth: usize) -> Option<std::result::Result<f64, String>> {
        let p = &sim.world.particles;
        let mut sum = 0.0;
        for i in 0..p.nlocal {
            if p.mask[i] & self.header.group != 0 {
                let w = p.omega[i];
                let r = p.radius[i];
                sum += (w[0] * w[0] + w[1] * w[1] + w[2] * w[2]) * r * r * p.rmass[i];
            }
        }
        Some(Ok(0.5 * SPHERE_INERTIA * sum))
    }
}
