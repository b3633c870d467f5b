//! Wall-clock time per part of the step, for the breakdown after each run.

use std::time::{Duration, Instant};

/// Parts of the step reported after a run.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Part {
    /// The contact pass between particles (forces and heat).
    Pair,
    /// Neighbor list builds, boundaries and ghosts.
    Neighbor,
    /// Walls.
    Walls,
    /// Thermo and dump output.
    Output,
    /// Integration and other fixes.
    Other,
}

/// Accumulated time per part.
#[derive(Clone, Debug, Default)]
pub struct Timers {
    spent: [Duration; 5],
}

impl Timers {
    /// Reset all parts to zero (at the start of a run).
    pub fn reset(&mut self) {
        self.spent = Default::default();
    }

    /// Add the time since `start` to `part`.
    pub fn add(&mut self, part: Part, start: Instant) {
        self.spent[part as usize] += start.elapsed();
    }

    /// Count `d` of the time added to `from` under `to` instead.
    pub fn shift(&mut self, from: Part, to: Part, d: Duration) {
        let d = d.min(self.spent[from as usize]);
        self.spent[from as usize] -= d;
        self.spent[to as usize] += d;
    }

    /// Seconds spent in `part`.
    pub fn seconds(&self, part: Part) -> f64 {
        self.spent[part as usize].as_secs_f64()
    }
}
