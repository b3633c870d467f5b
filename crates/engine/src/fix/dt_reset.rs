//! `fix ID group dt/reset N Tmin Tmax Xmax [units box|lattice]`: the time step chosen
//! again every `N` steps during a run, so that no particle of the group moves farther
//! than `Xmax` in one step, as LIGGGHTS 3.8.0 (from LAMMPS) does at the end of the steps
//! that are multiples of `N` and in the set-up of each run.
//!
//! For each particle of the group, with speed `|v|`, force `|f|` and mass `m`
//! (force-to-mass factor 1 in `si` and `cgs` units):
//!
//! ```text
//! dt_v = Xmax / |v|                 (1e20 when v = 0)
//! dt_f = sqrt(2 Xmax / (|f| / m))   (1e20 when f = 0)
//! dt   = min(dt_v, dt_f)
//! d    = dt v + ½ dt² f / m;   if |d| > Xmax:  dt *= Xmax / |d|
//! ```
//!
//! The smallest `dt` over the group (1e20 for an empty group), raised to `Tmin` and
//! lowered to `Tmax` where they are not `NULL`, becomes the time step if it differs
//! from the current one: the simulated time is counted on from the step with the old
//! length ([`World::move_time_origin`], as the `timestep` command), and the following
//! steps use the new one (the integrators, contact models and walls read `dt` each
//! step). `units lattice` multiplies `Xmax` by the lattice's x spacing when the fix is
//! defined.
//!
//! The global scalar `f_ID` is the last step at which the time step changed (the step
//! the fix was defined at, before any change), intensive.
//!
//! The fix reads velocities at the end of its steps, so it does not let nve/sphere put
//! its last half kick off to the next step ([`Fix::leaves_motion_alone`] is no): the
//! kick must use the step's own `dt`.

use super::{Fix, FixHeader, Hooks};
use crate::error::Result;
use crate::script::cursor::Seen;
use crate::script::Args;
use crate::world::World;

/// LAMMPS' `BIG`: the time step a particle at rest (or an empty group) allows.
const BIG: f64 = 1.0e20;

/// Resets the time step.
pub struct DtReset {
    header: FixHeader,
    nevery: i64,
    tmin: Option<f64>,
    tmax: Option<f64>,
    /// The largest displacement per step (box units).
    xmax: f64,
    /// The last step the time step changed at.
    last_step: i64,
}

/// Parse `N Tmin Tmax Xmax [units box|lattice]`.
pub fn create(w: &mut World, header: FixHeader, args: &mut Args) -> Result<Box<dyn Fix>> {
    let nevery = args.positive("N (choose the time step every this many steps)")? as i64;
    let tmin = bound(args, "Tmin (smallest time step)")?;
    let tmax = bound(args, "Tmax (largest time step)")?;
    if let (Some(lo), Some(hi)) = (tmin, tmax) {
        if lo >= hi {
            return Err(args.error_last(format!(
                "Tmax {hi} must be larger than Tmin {lo} (LIGGGHTS: Illegal fix dt/reset command)"
            )));
        }
    }
    let mut xmax = args.f64_where(
        "Xmax (largest distance a particle may move in one step)",
        "positive",
        |v| v > 0.0,
    )?;
    let mut lattice = false;
    let mut seen = Seen::new();
    while !args.is_done() {
        let at = args.position();
        args.choice("fix dt/reset keyword", &["units"])?;
        lattice = args.choice("units", &["box", "lattice"])? == "lattice";
        seen.given(args, at);
    }
    w.warnings.extend(seen.take_warnings());
    if lattice {
        xmax *= w.lattice.spacing[0];
    }
    Ok(Box::new(DtReset {
        header,
        nevery,
        tmin,
        tmax,
        xmax,
        last_step: w.step,
    }))
}

/// A bound on the time step: a number, 0 or more, or `NULL` (none).
fn bound(args: &mut Args, what: &str) -> Result<Option<f64>> {
    if args.eat("NULL") {
        return Ok(None);
    }
    args.f64_where(what, "0 or more (or NULL)", |v| v >= 0.0)
        .map(Some)
}

impl DtReset {
    /// The time step the group allows now, within the bounds.
    fn allowed(&self, w: &World) -> f64 {
        let p = &w.particles;
        let xmax = self.xmax;
        let mut dtmin = BIG;
        for i in 0..p.nlocal {
            if p.mask[i] & self.header.group == 0 {
                continue;
            }
            let (v, f) = (p.v[i], p.f[i]);
            let massinv = 1.0 / p.rmass[i];
            let vsq = v[0] * v[0] + v[1] * v[1] + v[2] * v[2];
            let fsq = f[0] * f[0] + f[1] * f[1] + f[2] * f[2];
            let dtv = if vsq > 0.0 { xmax / vsq.sqrt() } else { BIG };
            let dtf = if fsq > 0.0 {
                (2.0 * xmax / (fsq.sqrt() * massinv)).sqrt()
            } else {
                BIG
            };
            let mut dt = if dtv < dtf { dtv } else { dtf };
            let dtsq = dt * dt;
            let del = [0, 1, 2].map(|d| dt * v[d] + 0.5 * dtsq * massinv * f[d]);
            let delr = (del[0] * del[0] + del[1] * del[1] + del[2] * del[2]).sqrt();
            if delr > xmax {
                dt *= xmax / delr;
            }
            if dt < dtmin {
                dtmin = dt;
            }
        }
        let mut dt = dtmin;
        if let Some(lo) = self.tmin {
            if lo > dt {
                dt = lo;
            }
        }
        if let Some(hi) = self.tmax {
            if hi < dt {
                dt = hi;
            }
        }
        dt
    }

    /// Choose the time step again (LIGGGHTS' `end_of_step`).
    fn reset(&mut self, w: &mut World) {
        let dt = self.allowed(w);
        if dt == w.dt {
            return;
        }
        self.last_step = w.step;
        w.move_time_origin();
        w.dt = dt;
    }
}

impl Fix for DtReset {
    fn header(&self) -> &FixHeader {
        &self.header
    }
    fn hooks(&self) -> Hooks {
        Hooks::END_OF_STEP
    }
    fn setup(&mut self, w: &mut World) {
        self.reset(w);
    }
    fn end_of_step(&mut self, w: &mut World) {
        if w.step % self.nevery == 0 {
            self.reset(w);
        }
    }
    fn scalar(&self, _w: &World) -> Option<f64> {
        Some(self.last_step as f64)
    }
}
