//! `compute ID group ke`: translational kinetic energy `sum 1/2 m v^2` of the group.

use super::{Compute, ComputeHeader};
use crate::error::Result;
use crate::script::Args;
use crate::simulation::Simulation;

/// Kinetic energy.
pub struct Ke {
    header: ComputeHeader,
}

/// `compute ID group ke`.
pub fn create(
    _sim: &mut Simulation,
    header: ComputeHeader,
    args: &mut Args,
) -> Result<Box<dyn Compute>> {
    args.finish()?;
    Ok(Box::new(Ke { header }))
}

impl Compute for Ke {
    fn header(&self) -> &ComputeHeader {
        &self.header
    }
    /// A sum over particles: `thermo_modify norm yes` divides it, as in LIGGGHTS.
    fn extensive(&self, _index: Option<usize>) -> bool {
        true
    }
    fn scalar(&self, sim: &Simulation, _depth: usize) -> Option<std::result::Result<f64, String>> {
        Some(Ok(sim.world.kinetic_energy(self.header.group)))
    }
}
