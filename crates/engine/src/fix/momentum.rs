//! `fix ID group momentum N [linear xflag yflag zflag] [angular]`: every `N` steps, at the
//! end of the step (before that step's output), the group's linear momentum (in the
//! dimensions whose flag is 1) and/or its angular momentum about its centre of mass are
//! removed by changing the particles' velocities, as LIGGGHTS' `fix momentum` does. The
//! equations are in [`crate::particles::momentum`].
//!
//! Unlike LIGGGHTS 3.8.0, which takes the group's mass once at the start of each run (so
//! that particles inserted during the run make it subtract the wrong velocity: with the
//! mass doubled by an insertion it reverses the momentum instead of removing it) and stops
//! when the group is empty then, the mass here is the group's at each application, and an
//! empty group is left alone.

use super::{Fix, FixHeader, Hooks};
use crate::error::Result;
use crate::particles::momentum::{members, periodic_lengths, zero_angular, zero_linear};
use crate::script::cursor::Seen;
use crate::script::Args;
use crate::world::World;

/// Removes a group's linear and/or angular momentum every `every` steps.
pub struct Momentum {
    header: FixHeader,
    every: i64,
    /// Dimensions of the linear momentum to remove; None without `linear`.
    linear: Option<[bool; 3]>,
    angular: bool,
}

/// `fix ID group momentum N keyword values ...`.
pub fn create(w: &mut World, header: FixHeader, args: &mut Args) -> Result<Box<dyn Fix>> {
    let every = args.positive("N (steps between adjustments)")?;
    let mut linear = None;
    let mut angular = false;
    let mut seen = Seen::new();
    while !args.is_done() {
        let at = args.position();
        match args.choice("fix momentum keyword", &["linear", "angular"])? {
            "linear" => {
                let mut flags = [false; 3];
                for (d, flag) in flags.iter_mut().enumerate() {
                    let what = ["xflag", "yflag", "zflag"][d];
                    let v = args.i64(&format!("linear {what} (0 or 1)"))?;
                    if !(0..=1).contains(&v) {
                        return Err(args.error_last(format!(
                            "linear {what} must be 0 (leave that dimension) or 1 (remove its momentum), found {v}"
                        )));
                    }
                    *flag = v == 1;
                }
                linear = Some(flags);
            }
            _ => angular = true,
        }
        seen.given(args, at);
    }
    if linear.is_none() && !angular {
        return Err(
            args.error_next("fix momentum needs 'linear xflag yflag zflag', 'angular' or both")
        );
    }
    w.warnings.extend(seen.take_warnings());
    Ok(Box::new(Momentum {
        header,
        every: i64::try_from(every).unwrap_or(i64::MAX),
        linear,
        angular,
    }))
}

impl Fix for Momentum {
    fn header(&self) -> &FixHeader {
        &self.header
    }
    fn hooks(&self) -> Hooks {
        Hooks::END_OF_STEP
    }
    /// On steps that are multiples of N: the linear momentum first, then the angular
    /// (about the centre of mass, which removing the linear momentum does not move).
    fn end_of_step(&mut self, w: &mut World) {
        if w.step % self.every != 0 {
            return;
        }
        let lengths = periodic_lengths(&w.domain);
        let p = &mut w.particles;
        let sel = members(p, self.header.group);
        if let Some(dims) = self.linear {
            zero_linear(p, &sel, dims);
        }
        if self.angular {
            zero_angular(p, &sel, lengths);
        }
    }
}
