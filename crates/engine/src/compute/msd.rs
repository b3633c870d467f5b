//! `compute ID group msd [com yes|no]`: mean-squared displacement of the group since
//! the compute was defined, a global vector of 4.
//!
//! As LIGGGHTS 3.8.0 (`ComputeMSD`): with the positions stored at the definition
//! (unwrapped, minus the group's centre of mass there with `com yes`; shared with
//! `displace/atom`, see [`super::displace_atom::store`]) and, with `com yes`, the
//! current centre of mass `x_cm` (divided by the group mass taken at the run
//! start; 0 with `com no`):
//!
//! ```text
//! d_i = ((x_i + n_i L) - x_cm) - u0_i
//! msd = ( sum dx^2, sum dy^2, sum dz^2, sum (dx^2 + dy^2 + dz^2) ) / N
//! ```
//!
//! summed over the owned particles of the group in index order, `N` the number
//! of particles in the group when the run started (sums not divided when
//! `N = 0`). Particles inserted later count in the sums with stored position 0,
//! but not in `N`. Intensive: `thermo_modify norm yes` does not divide.

use super::com::{box_lengths, centre_of_mass, group_mass, unwrapped};
use super::displace_atom::store;
use super::{Compute, ComputeHeader};
use crate::error::Result;
use crate::particles::PropId;
use crate::script::cursor::Seen;
use crate::script::Args;
use crate::simulation::Simulation;
use crate::world::World;

/// Mean-squared displacement.
pub struct Msd {
    header: ComputeHeader,
    /// `com yes`: displacements relative to the centre of mass.
    com: bool,
    store: PropId,
    /// Group count at the last run start (at the definition before the first run).
    count: usize,
    /// Group mass at the last run start (at the definition before the first run).
    mass: f64,
}

/// `compute ID group msd [com yes|no]`.
pub fn create(
    sim: &mut Simulation,
    header: ComputeHeader,
    args: &mut Args,
) -> Result<Box<dyn Compute>> {
    let mut com = false;
    let mut seen = Seen::new();
    while !args.is_done() {
        let at = args.position();
        args.choice("compute msd keyword", &["com"])?;
        com = args.yes_no("com")?;
        seen.given(args, at);
    }
    for text in seen.take_warnings() {
        sim.log.warn(&text);
    }
    let w = &mut sim.world;
    let store = store(w, &header.id, header.group, com);
    let (count, mass) = (w.count(header.group), group_mass(w, header.group));
    Ok(Box::new(Msd {
        header,
        com,
        store,
        count,
        mass,
    }))
}

impl Msd {
    /// The four sums, not yet divided.
    fn sums(&self, w: &World) -> [f64; 4] {
        let group = self.header.group;
        let cm = if self.com {
            centre_of_mass(w, group, self.mass)
        } else {
            [0.0; 3]
        };
        let lens = box_lengths(w);
        let p = &w.particles;
        let stored = p.values(self.store);
        let mut msd = [0.0; 4];
        for i in 0..p.nlocal {
            if p.mask[i] & group != 0 {
                let u = unwrapped(w, &lens, i);
                let d: [f64; 3] = std::array::from_fn(|k| u[k] - cm[k] - stored[3 * i + k]);
                msd[0] += d[0] * d[0];
                msd[1] += d[1] * d[1];
                msd[2] += d[2] * d[2];
                msd[3] += d[0] * d[0] + d[1] * d[1] + d[2] * d[2];
            }
        }
        msd
    }
}

impl Compute for Msd {
    fn header(&self) -> &ComputeHeader {
        &self.header
    }
    /// Its stored positions go with it (LIGGGHTS deletes the compute's fix STORE).
    fn remove(&mut self, w: &mut World) {
        super::displace_atom::forget(w, &self.header.id);
    }
    fn run_starts(&mut self, w: &World) {
        self.count = w.count(self.header.group);
        self.mass = group_mass(w, self.header.group);
    }
    fn vector(
        &self,
        sim: &Simulation,
        index: usize,
        _depth: usize,
    ) -> Option<std::result::Result<f64, String>> {
        if !(1..=4).contains(&index) {
            return None;
        }
        let sum = self.sums(&sim.world)[index - 1];
        Some(Ok(if self.count > 0 {
            sum / self.count as f64
        } else {
            sum
        }))
    }
}
