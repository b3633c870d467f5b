//! `compute ID group gyration`: radius of gyration of the group (global scalar) and
//! its gyration tensor (global vector of 6).
//!
//! As LIGGGHTS 3.8.0 (`ComputeGyration`, `Group::gyration`), with the unwrapped
//! positions `u_i` (image flags), the centre of mass `x_cm` of [`super::com`] and
//! the group mass `M` taken when a run starts:
//!
//! ```text
//! Rg   = sqrt( sum_i |u_i - x_cm|^2 m_i / M )          (0 when M = 0)
//! R_ab = sum_i d_a d_b m_i / M,  d = u_i - x_cm        (xx yy zz xy xz yz)
//! ```
//!
//! summed over the owned particles of the group in index order (`|d|^2` as
//! `dx dx + dy dy + dz dz`, each tensor term as `(d_a d_b) m_i`). With `M = 0` the
//! tensor is left undivided. Intensive: `thermo_modify norm yes` does not divide.

use super::com::{box_lengths, centre_of_mass, group_mass, unwrapped};
use super::{Compute, ComputeHeader};
use crate::error::Result;
use crate::script::Args;
use crate::simulation::Simulation;
use crate::world::World;

/// Radius of gyration and gyration tensor.
pub struct Gyration {
    header: ComputeHeader,
    /// Group mass at the last run start (at the definition before the first run).
    mass: f64,
}

/// `compute ID group gyration` (no further arguments).
pub fn create(
    sim: &mut Simulation,
    header: ComputeHeader,
    args: &mut Args,
) -> Result<Box<dyn Compute>> {
    args.finish()?;
    let mass = group_mass(&sim.world, header.group);
    Ok(Box::new(Gyration { header, mass }))
}

impl Gyration {
    /// The offsets `u_i - x_cm` and masses of the group's particles, in index order, to `f`.
    fn each_offset(&self, w: &World, mut f: impl FnMut([f64; 3], f64)) {
        let cm = centre_of_mass(w, self.header.group, self.mass);
        let lens = box_lengths(w);
        let p = &w.particles;
        for i in 0..p.nlocal {
            if p.mask[i] & self.header.group != 0 {
                let u = unwrapped(w, &lens, i);
                f([u[0] - cm[0], u[1] - cm[1], u[2] - cm[2]], p.rmass[i]);
            }
        }
    }
}

impl Compute for Gyration {
    fn header(&self) -> &ComputeHeader {
        &self.header
    }
    fn run_starts(&mut self, w: &World) {
        self.mass = group_mass(w, self.header.group);
    }
    fn scalar(&self, sim: &Simulation, _depth: usize) -> Option<std::result::Result<f64, String>> {
        let mut rg = 0.0;
        self.each_offset(&sim.world, |d, m| {
            rg += (d[0] * d[0] + d[1] * d[1] + d[2] * d[2]) * m;
        });
        Some(Ok(if self.mass > 0.0 {
            (rg / self.mass).sqrt()
        } else {
            0.0
        }))
    }
    fn vector(
        &self,
        sim: &Simulation,
        index: usize,
        _depth: usize,
    ) -> Option<std::result::Result<f64, String>> {
        // xx yy zz xy xz yz
        const PAIRS: [(usize, usize); 6] = [(0, 0), (1, 1), (2, 2), (0, 1), (0, 2), (1, 2)];
        let &(a, b) = PAIRS.get(index.checked_sub(1)?)?;
        let mut sum = 0.0;
        self.each_offset(&sim.world, |d, m| sum += d[a] * d[b] * m);
        Some(Ok(if self.mass == 0.0 {
            sum
        } else {
            sum / self.mass
        }))
    }
}
