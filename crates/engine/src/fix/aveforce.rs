//! `fix ID group aveforce fx fy fz [region R]`: give every particle of the group (inside
//! region `R`, if given) the same force, the average of their forces plus an extra force,
//! as LIGGGHTS 3.8.0 (from LAMMPS) does in `post_force`, in definition order with the other
//! fixes (and in the set-up of each run).
//!
//! With `n` the number of those particles and `F = sum f_i` their total force (summed in
//! the order of the atom IDs, see [`super::spring::in_id_order`]), each component
//! `d` that is not `NULL` is set to
//!
//! ```text
//! f_i,d = F_d / n + extra_d
//! ```
//!
//! so the particles move as a rigid group along `d`. A `NULL` component is left as it is.
//! An extra force is a number or `v_name`, an equal-style variable evaluated right before
//! each `post_force` (see [`super::force_args`]); the run's set-up checks that it is
//! equal-style. With no particle to act on, nothing changes.
//!
//! The global vector `f_ID[1..3]` is `F` before the change (the last `post_force`'s, 0
//! before the first run), extensive.

use super::force_args::{applies, components, find_region, region_keyword, Components};
use super::spring::in_id_order;
use super::{Answer, Fix, FixHeader, Hooks, Query};
use crate::error::Result;
use crate::script::{Args, Word};
use crate::world::World;

/// Averages a group's force.
pub struct AveForce {
    header: FixHeader,
    extra: Components,
    region: Option<String>,
    /// The `v_name` words among the components, checked to be equal-style at set-up.
    variable_words: Vec<Word>,
    /// `F` before the change (last `post_force`).
    total: [f64; 3],
    /// The particles it acts on in ID order, this step's.
    order: Vec<usize>,
}

/// Parse `fx fy fz [region R]`.
pub fn create(w: &mut World, header: FixHeader, args: &mut Args) -> Result<Box<dyn Fix>> {
    let start = args.position();
    let extra = components(args, "aveforce", true)?;
    let variable_words = args.line().words[start..start + 3]
        .iter()
        .filter(|w| w.text.starts_with("v_"))
        .cloned()
        .collect();
    let region = region_keyword(w, args, "aveforce")?;
    Ok(Box::new(AveForce {
        header,
        extra,
        region,
        variable_words,
        total: [0.0; 3],
        order: Vec::new(),
    }))
}

impl Fix for AveForce {
    fn header(&self) -> &FixHeader {
        &self.header
    }
    fn hooks(&self) -> Hooks {
        Hooks::POST_FORCE
    }
    fn post_force(&mut self, w: &mut World) {
        let region = find_region(&w.regions, self.region.as_deref());
        let group = self.header.group;
        let p = &mut w.particles;
        in_id_order(p, &mut self.order, |i| applies(p, group, region, i));
        let mut total = [0.0; 3];
        for &i in &self.order {
            for d in 0..3 {
                total[d] += p.f[i][d];
            }
        }
        self.total = total;
        let (Some(&first), count) = (self.order.first(), self.order.len()) else {
            return;
        };
        // the extra force is one value for all (equal-style variables)
        let set: [Option<f64>; 3] = [0, 1, 2].map(|d| {
            self.extra
                .get(d, first)
                .map(|extra| total[d] / count as f64 + extra)
        });
        for &i in &self.order {
            for d in 0..3 {
                if let Some(v) = set[d] {
                    p.f[i][d] = v;
                }
            }
        }
    }
    fn post_force_variables(&self) -> &[String] {
        &self.extra.variables
    }
    fn post_force_values(&mut self, values: Vec<Vec<f64>>) {
        self.extra.set_values(values);
    }
    fn wants_evaluation(&self, _w: &World, setup: bool) -> Option<Query<'_>> {
        // in the set-up: each variable must give one number (equal-style)
        (setup && !self.variable_words.is_empty()).then_some(Query::Values(&self.variable_words))
    }
    fn evaluated(&mut self, _w: &mut World, _answer: Answer) -> Result<()> {
        Ok(())
    }
    fn vector(&self, _w: &World, index: usize) -> Option<f64> {
        (1..=3).contains(&index).then(|| self.total[index - 1])
    }
    fn extensive(&self, index: Option<usize>) -> bool {
        index.is_some()
    }
}
