//! `fix ID group setforce fx fy fz [region R]`: set the force components of the group's
//! particles (inside region `R`, if given) to the values; `NULL` leaves a component as it
//! is. As LIGGGHTS 3.8.0: in `post_force`, in definition order with the other fixes (so a
//! later fix adds to the set force); torques are not touched. The global vector
//! `f_ID[1..3]` is the force those particles had before it was set, summed.
//!
//! A component may be `v_name`, an equal-style variable (one value for all) or an
//! atom-style one (a value per particle), evaluated right before each `post_force` (see
//! [`super::force_args`]).

use super::force_args::{applies, components, find_region, region_keyword, Components};
use super::{Fix, FixHeader, Hooks};
use crate::error::Result;
use crate::script::Args;
use crate::world::World;

/// Sets forces.
pub struct SetForce {
    header: FixHeader,
    values: Components,
    region: Option<String>,
    /// The force before it was set, summed over the particles set (last step).
    before: [f64; 3],
}

/// Parse `fx fy fz [region R]`.
pub fn create(w: &mut World, header: FixHeader, args: &mut Args) -> Result<Box<dyn Fix>> {
    let values = components(args, "setforce", true)?;
    let region = region_keyword(w, args, "setforce")?;
    Ok(Box::new(SetForce {
        header,
        values,
        region,
        before: [0.0; 3],
    }))
}

impl Fix for SetForce {
    fn header(&self) -> &FixHeader {
        &self.header
    }
    fn hooks(&self) -> Hooks {
        Hooks::POST_FORCE
    }
    fn post_force(&mut self, w: &mut World) {
        self.before = [0.0; 3];
        let region = find_region(&w.regions, self.region.as_deref());
        for i in 0..w.particles.nlocal {
            if !applies(&w.particles, self.header.group, region, i) {
                continue;
            }
            let f = &mut w.particles.f[i];
            for d in 0..3 {
                self.before[d] += f[d];
                if let Some(v) = self.values.get(d, i) {
                    f[d] = v;
                }
            }
        }
    }
    fn post_force_variables(&self) -> &[String] {
        &self.values.variables
    }
    fn post_force_values(&mut self, values: Vec<Vec<f64>>) {
        self.values.set_values(values);
    }
    fn vector(&self, _w: &World, index: usize) -> Option<f64> {
        (1..=3).contains(&index).then(|| self.before[index - 1])
    }
}
