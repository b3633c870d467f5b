//! The sampling schedule that fix ave/atom, ave/histo and ave/spatial share with
//! [`ave/time`](super::ave_time) (LIGGGHTS 3.8.0): `Nevery Nrepeat Nfreq` on the line,
//! samples at the end of the steps `k·Nfreq − (Nrepeat−1)·Nevery, …, k·Nfreq − Nevery,
//! k·Nfreq`, the first fixed when the fix is defined ([`next_sample`]), and the run that
//! starts past a planned sample refused ("missed timestep").
//!
//! These three fixes require the samples of one output to come after the previous output,
//! `(Nrepeat − 1)·Nevery < Nfreq` (ave/time allows `Nrepeat·Nevery = Nfreq`).

use super::ave_time::next_sample;
use super::FixHeader;
use crate::error::{InputError, Result};
use crate::script::Args;
use crate::world::World;

/// Where a fix stands in its schedule.
#[derive(Clone, Debug)]
pub struct Schedule {
    /// Sample every this many steps.
    pub nevery: i64,
    /// Samples per output.
    pub nrepeat: i64,
    /// Output at the multiples of this.
    pub nfreq: i64,
    /// The next step to sample.
    pub next: i64,
    /// Samples taken towards the next output.
    pub taken: i64,
}

impl Schedule {
    /// Read `Nevery Nrepeat Nfreq` of fix `style` (errors at the word to blame) and plan
    /// the first sample for a fix defined at `w.step`, not before `start`.
    pub fn parse(w: &World, style: &str, args: &mut Args, start: i64) -> Result<Schedule> {
        let nevery = args.positive("Nevery (use the values every this many steps)")? as i64;
        let nrepeat = args.positive("Nrepeat (samples in one average)")? as i64;
        let nfreq = args.positive("Nfreq (an output every this many steps)")? as i64;
        if nfreq % nevery != 0 {
            return Err(args.error_last(format!(
                "Nfreq {nfreq} must be a multiple of Nevery {nevery} (LIGGGHTS: Illegal fix {style} command)"
            )));
        }
        if (nrepeat - 1).saturating_mul(nevery) >= nfreq {
            let at = args.position() - 2;
            return Err(InputError::at(
                args.line().words[at].span.clone(),
                format!(
                    "Nrepeat {nrepeat} samples every {nevery} steps reach back {} steps, not less than Nfreq {nfreq}: the samples of one output must come after the last output ((Nrepeat-1)*Nevery < Nfreq; LIGGGHTS: Illegal fix {style} command)",
                    (nrepeat - 1).saturating_mul(nevery)
                ),
            ));
        }
        Ok(Schedule {
            nevery,
            nrepeat,
            nfreq,
            next: next_sample(w.step, nevery, nrepeat, nfreq, start),
            taken: 0,
        })
    }

    /// Plan the first sample again (after the `start` keyword was read).
    pub fn start_at(&mut self, w: &World, start: i64) {
        self.next = next_sample(w.step, self.nevery, self.nrepeat, self.nfreq, start);
    }

    /// A run starting at `w.step` must not have passed the next sample (`reset_timestep`
    /// forward), as LIGGGHTS checks.
    pub fn check_not_missed(&self, header: &FixHeader, w: &World) -> Result<()> {
        if w.step > self.next {
            return Err(InputError::new(format!(
                "fix {id} ({style}) was to sample step {}, but the run starts at step {}: the step was reset past it (LIGGGHTS: Fix {style} missed timestep); define the fix again after reset_timestep",
                self.next,
                w.step,
                id = header.id,
                style = header.style,
            )));
        }
        Ok(())
    }

    /// Whether `step` is a sampling step.
    pub fn due(&self, step: i64) -> bool {
        step == self.next
    }

    /// Whether the sample about to be taken is the first of its output.
    pub fn first_of_output(&self) -> bool {
        self.taken == 0
    }

    /// A sample was taken at `step`: true when it completed an output (the next sample is
    /// then the first of the next output).
    pub fn sampled(&mut self, step: i64) -> bool {
        self.taken += 1;
        if self.taken < self.nrepeat {
            self.next += self.nevery;
            return false;
        }
        self.taken = 0;
        self.next = step + self.nfreq - (self.nrepeat - 1) * self.nevery;
        true
    }
}
