//! `compute ID all pe [pair] [bond] [angle] [dihedral] [improper] [kspace]` (the potential
//! energy, a global scalar) and `compute ID group pe/atom [same keywords]` (per particle).
//!
//! As LIGGGHTS 3.8.0 (`ComputePE`, `ComputePEAtom`) with a granular pair style: the
//! granular pair styles tally no energy (`eng_vdwl = 0`, no per-atom energy), there are no
//! bonds, angles, dihedrals, impropers or long-range solvers in a granular simulation, and
//! no fix adds a thermo energy, so
//!
//! ```text
//! pe = 0            pe/atom = 0 for every particle
//! ```
//!
//! (measured with the 3.8.0 binary on a bed with contacts: `c_pe` prints 0 on every
//! thermo step, `c_pe/atom` 0 for every particle in dumps). The keywords are accepted as
//! LIGGGHTS accepts them and change nothing. `pe` must use group all, as in LIGGGHTS; its
//! scalar is extensive (`thermo_modify norm yes` divides it, 0 all the same). LIGGGHTS
//! evaluates the energies only on the steps an output asked for them in advance ("Energy
//! was not tallied on needed timestep" otherwise); granroast gives 0 on every step.

use super::{Compute, ComputeHeader};
use crate::error::{InputError, Result};
use crate::particles::groups::ALL_BIT;
use crate::script::Args;
use crate::simulation::Simulation;

/// The potential energy (`pe`) or the per-particle potential energies (`pe/atom`).
pub struct PotentialEnergy {
    header: ComputeHeader,
    /// `pe/atom`: per-particle values instead of a global scalar.
    per_atom: bool,
}

/// `compute ID all pe [keywords]` and `compute ID group pe/atom [keywords]`.
pub fn create(
    _sim: &mut Simulation,
    header: ComputeHeader,
    args: &mut Args,
) -> Result<Box<dyn Compute>> {
    let per_atom = header.style == "pe/atom";
    if !per_atom && header.group != ALL_BIT {
        return Err(InputError::at(
            args.line().words[2].span.clone(),
            "compute pe must use group all, as in LIGGGHTS",
        ));
    }
    while !args.is_done() {
        let w = args.word("energy term")?;
        if !["pair", "bond", "angle", "dihedral", "improper", "kspace"].contains(&w.text.as_str()) {
            return Err(InputError::at(
                w.span.clone(),
                format!(
                    "unknown compute {} keyword '{}': expected pair, bond, angle, dihedral, improper or kspace",
                    header.style, w.text
                ),
            ));
        }
    }
    Ok(Box::new(PotentialEnergy { header, per_atom }))
}

impl Compute for PotentialEnergy {
    fn header(&self) -> &ComputeHeader {
        &self.header
    }
    fn scalar(&self, _sim: &Simulation, _depth: usize) -> Option<std::result::Result<f64, String>> {
        (!self.per_atom).then_some(Ok(0.0))
    }
    fn per_particle(
        &self,
        sim: &Simulation,
        col: usize,
    ) -> Option<std::result::Result<Vec<f64>, String>> {
        (self.per_atom && col == 0).then(|| Ok(vec![0.0; sim.world.particles.nlocal]))
    }
    /// The scalar is a sum over particles (LIGGGHTS's `extscalar = 1`).
    fn extensive(&self, index: Option<usize>) -> bool {
        !self.per_atom && index.is_none()
    }
}
