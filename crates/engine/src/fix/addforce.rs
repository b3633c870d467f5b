//! `fix ID group addforce fx fy fz [region R]`: add a force to each particle of the group
//! (inside region `R`, if given), as LIGGGHTS 3.8.0 does in `post_force`, in definition
//! order with the other fixes. A component is a number or `v_name`, an equal-style
//! variable (one value for all) or an atom-style one (a value per particle), evaluated
//! right before each `post_force` (see [`super::force_args`]).
//!
//! Its global scalar `f_ID` is the potential energy of the added force field,
//! `E = -sum (fx x + fy y + fz z)` over those particles with their unwrapped positions
//! (`x + ix L` in a periodic dimension), when all three components are numbers; with a
//! variable among them it is 0, as LIGGGHTS 3.8.0 gives without the `energy` keyword
//! (measured). Its global vector `f_ID[1..3]` is the force they had before the addition,
//! summed (both of the last step).
//!
//! The `energy v_name` keyword is not supported yet: an error names it.

use super::force_args::{applies, components, find_region, region_keyword, Components};
use super::{Fix, FixHeader, Hooks};
use crate::error::Result;
use crate::particles::momentum::periodic_lengths;
use crate::script::Args;
use crate::world::World;

/// Adds a force.
pub struct AddForce {
    header: FixHeader,
    force: Components,
    region: Option<String>,
    /// The potential energy and the force before the addition (last step).
    energy: f64,
    before: [f64; 3],
}

/// Parse `fx fy fz [region R]`.
pub fn create(w: &mut World, header: FixHeader, args: &mut Args) -> Result<Box<dyn Fix>> {
    let force = components(args, "addforce", false)?;
    let region = region_keyword(w, args, "addforce")?;
    Ok(Box::new(AddForce {
        header,
        force,
        region,
        energy: 0.0,
        before: [0.0; 3],
    }))
}

impl Fix for AddForce {
    fn header(&self) -> &FixHeader {
        &self.header
    }
    fn hooks(&self) -> Hooks {
        Hooks::POST_FORCE
    }
    fn post_force(&mut self, w: &mut World) {
        let lengths = periodic_lengths(&w.domain);
        let (mut energy, mut before) = (0.0, [0.0; 3]);
        let constant = !self.force.has_variables();
        let region = find_region(&w.regions, self.region.as_deref());
        for i in 0..w.particles.nlocal {
            if !applies(&w.particles, self.header.group, region, i) {
                continue;
            }
            // addforce allows no NULL: every component has a value
            let add = [0, 1, 2].map(|d| self.force.get(d, i).unwrap_or(0.0));
            let p = &mut w.particles;
            if constant {
                let x = p.unwrapped(i, lengths);
                energy -= add[0] * x[0] + add[1] * x[1] + add[2] * x[2];
            }
            for d in 0..3 {
                before[d] += p.f[i][d];
                p.f[i][d] += add[d];
            }
        }
        self.energy = energy;
        self.before = before;
    }
    fn post_force_variables(&self) -> &[String] {
        &self.force.variables
    }
    fn post_force_values(&mut self, values: Vec<Vec<f64>>) {
        self.force.set_values(values);
    }
    fn scalar(&self, _w: &World) -> Option<f64> {
        Some(self.energy)
    }
    fn vector(&self, _w: &World, index: usize) -> Option<f64> {
        (1..=3).contains(&index).then(|| self.before[index - 1])
    }
}
