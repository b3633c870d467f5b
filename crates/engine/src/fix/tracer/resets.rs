//! The un-marking that `compute nparticles/tracer/region ... reset_marker yes` asks of a
//! tracer fix.
//!
//! A compute reads the simulation but never changes it (it is evaluated through
//! `&Simulation`), while LIGGGHTS's compute sets the marker of each tracer it counted back
//! to 0 on the spot. So the compute writes the IDs of the particles it un-marks into the
//! tracer's [`Resets`], and the tracer fix sets their markers to 0 at the start of its
//! next hook (the set-up of a run, the start of the next step, its own marking), before
//! anything else of the step reads the column. Until then every compute of the tracer
//! counts those particles as unmarked ([`Resets::is_reset`]), as LIGGGHTS's would.
//! Outputs written right after the thermo row that evaluated the compute still see the
//! old markers: LIGGGHTS writes its dumps before the thermo row, so its dumps of that
//! step show them too.
//!
//! The compute finds the tracer's `Resets` through the fix it names
//! ([`Fix::tracer_resets`](crate::fix::Fix::tracer_resets)).

use crate::world::World;
use std::collections::HashSet;
use std::sync::{Arc, Mutex};

/// Particle IDs un-marked by computes, not yet written to the marker column.
#[derive(Debug, Default)]
pub struct Resets {
    tags: HashSet<i64>,
}

impl Resets {
    /// Un-mark particle `tag` (at the tracer's next hook).
    pub fn reset(&mut self, tag: i64) {
        self.tags.insert(tag);
    }

    /// Whether particle `tag` was un-marked and the column does not show it yet.
    pub fn is_reset(&self, tag: i64) -> bool {
        self.tags.contains(&tag)
    }

    /// Write the pending resets to column `col` (width 1) of the owned particles.
    pub fn apply(&mut self, w: &mut World, col: crate::particles::PropId) {
        if self.tags.is_empty() {
            return;
        }
        let p = &mut w.particles;
        let n = p.nlocal;
        let tags = &self.tags;
        let hits: Vec<usize> = (0..n).filter(|&i| tags.contains(&p.tag[i])).collect();
        let marker = p.values_mut(col);
        for i in hits {
            marker[i] = 0.0;
        }
        self.tags.clear();
    }
}

/// A tracer's pending resets, shared with the computes that count it.
pub type SharedResets = Arc<Mutex<Resets>>;
