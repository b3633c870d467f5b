//! `compute ID group property/atom attr1 attr2 ...`: per-particle attributes
//! as a per-particle vector (one attribute) or array (`c_ID[N]`, 1-based),
//! for dumps and `compute reduce`. Particles outside the group give 0.

use super::{Compute, ComputeHeader};
use crate::error::{InputError, Result};
use crate::output::values;
use crate::script::Args;
use crate::simulation::Simulation;

/// Per-particle attributes.
pub struct PropertyAtom {
    header: ComputeHeader,
    attrs: Vec<String>,
}

/// `compute ID group property/atom attrs...`.
pub fn create(
    sim: &mut Simulation,
    header: ComputeHeader,
    args: &mut Args,
) -> Result<Box<dyn Compute>> {
    let mut attrs = Vec::new();
    while let Some(w) = args.peek() {
        args.word("attribute")?;
        if !values::ATTRIBUTES.contains(&w.text.as_str()) {
            return Err(InputError::at(
                w.span.clone(),
                format!(
                    "unknown attribute '{}' for compute property/atom: expected one of {}",
                    w.text,
                    values::ATTRIBUTES.join(" ")
                ),
            ));
        }
        let _ = &sim;
        attrs.push(w.text.clone());
    }
    if attrs.is_empty() {
        return Err(
            args.error_next("missing argument: expected at least one attribute (id, x, vx, ...)")
        );
    }
    Ok(Box::new(PropertyAtom { header, attrs }))
}

impl Compute for PropertyAtom {
    fn header(&self) -> &ComputeHeader {
        &self.header
    }
    fn per_particle(
        &self,
        sim: &Simulation,
        col: usize,
    ) -> Option<std::result::Result<Vec<f64>, String>> {
        let attr = if self.attrs.len() == 1 && col == 0 {
            &self.attrs[0]
        } else {
            self.attrs.get(col.checked_sub(1)?)?
        };
        Some(values::per_particle(sim, attr).map(|mut v| {
            let p = &sim.world.particles;
            for (i, x) in v.iter_mut().enumerate() {
                if p.mask[i] & self.header.group == 0 {
                    *x = 0.0;
                }
            }
            v
        }))
    }
}
