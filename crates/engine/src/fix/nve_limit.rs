//! `fix ID group nve/limit absolute|radius_ratio xmax`: fix nve with a cap on the
//! velocity after each half kick, so no particle moves more than `xmax` (`absolute`) or
//! `xmax R` (`radius_ratio`, R its radius) in one step; LIGGGHTS 3.8.0 `fix_nve_limit.cpp`.
//!
//! At each run's start (LIGGGHTS' `init`): `vlimitsq = (xmax / dt) (xmax / dt)` and the
//! count is set to zero. Then for each particle of the group, with `dtf = dt/2`:
//!
//! ```text
//! v += (dtf / m) f
//! vsq = v0 v0 + v1 v1 + v2 v2
//! absolute:      if vsq > vlimitsq:          v *= sqrt(vlimitsq / vsq),           count += 1
//! radius_ratio:  if vsq > vlimitsq (R R):    v *= sqrt(vlimitsq (R R) / vsq),     count += 1
//! (initial half only) x += dt v
//! ```
//!
//! in LIGGGHTS' operations and order (`vlimitsq * rsq` with `rsq = R * R`), so the bits
//! agree. The angular velocity is not integrated. The global scalar `f_ID` is the count
//! of capped half kicks since the run started (an extensive value in LIGGGHTS: see the
//! command page for `thermo_modify norm`).
//!
//! The particles are updated on the threads, each range counting its own caps; the sum of
//! the counts does not depend on the split.

use super::{Fix, FixHeader, Hooks};
use crate::error::Result;
use crate::parallel::{range_bounds, range_tasks, split_at_bounds, PerThread};
use crate::script::Args;
use crate::world::World;
use std::sync::atomic::{AtomicU64, Ordering};

/// How the distance limit is given.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
enum Limit {
    /// `absolute`: `xmax` in distance units.
    Absolute,
    /// `radius_ratio`: `xmax` times the particle's radius.
    RadiusRatio,
}

/// The integrator with its cap.
pub struct NveLimit {
    header: FixHeader,
    limit: Limit,
    xmax: f64,
    /// `(xmax / dt)^2`, set at the run's start.
    vlimitsq: f64,
    /// Capped half kicks since the run started.
    count: u64,
}

/// `fix ID group nve/limit absolute|radius_ratio xmax`.
pub fn create(_w: &mut World, header: FixHeader, args: &mut Args) -> Result<Box<dyn Fix>> {
    if args.peek_str().is_some_and(|w| w.parse::<f64>().is_ok()) {
        return Err(args.error_next(
            "fix nve/limit takes the limit style before xmax: 'absolute' or 'radius_ratio' (LIGGGHTS 3.8.0 syntax: nve/limit absolute XMAX)",
        ));
    }
    let limit = match args.choice("limit style", &["absolute", "radius_ratio"])? {
        "absolute" => Limit::Absolute,
        _ => Limit::RadiusRatio,
    };
    let xmax = args.f64_where("xmax", "0 or positive", |x| x >= 0.0)?;
    args.finish()?;
    Ok(Box::new(NveLimit {
        header,
        limit,
        xmax,
        vlimitsq: 0.0,
        count: 0,
    }))
}

impl NveLimit {
    /// One half kick with the cap over the group (with the drift when `DRIFT`), counting
    /// the caps.
    fn sweep<const DRIFT: bool>(&mut self, w: &mut World) {
        let (dtv, dtf, group) = (w.dt, 0.5 * w.dt, self.header.group);
        let (vlimitsq, limit) = (self.vlimitsq, self.limit);
        let p = &mut w.particles;
        let bounds = range_bounds(&w.ranges, p.nlocal);
        let counts: PerThread<AtomicU64> = (1..bounds.len()).map(|_| AtomicU64::new(0)).collect();
        let v = split_at_bounds(&mut p.v, 1, &bounds);
        let f = &p.f;
        let tasks = range_tasks(&mut p.x, &bounds)
            .into_iter()
            .zip(v)
            .zip(&counts);
        let (rmass, radius, mask) = (&p.rmass, &p.radius, &p.mask);
        w.workers.run_ranges(tasks, |(((x, r), v), count)| {
            let mut n = 0;
            let rows = x.iter_mut().zip(v.iter_mut()).zip(f[r.clone()].iter()).zip(
                rmass[r.clone()]
                    .iter()
                    .zip(&radius[r.clone()])
                    .zip(&mask[r]),
            );
            for (((x, v), f), ((&m, &rad), &mask)) in rows {
                if mask & group == 0 {
                    continue;
                }
                let dtfm = dtf / m;
                for d in 0..3 {
                    v[d] += dtfm * f[d];
                }
                let vsq = v[0] * v[0] + v[1] * v[1] + v[2] * v[2];
                let cap = match limit {
                    Limit::Absolute => vlimitsq,
                    Limit::RadiusRatio => vlimitsq * (rad * rad),
                };
                if vsq > cap {
                    n += 1;
                    let scale = (cap / vsq).sqrt();
                    for vd in v.iter_mut() {
                        *vd *= scale;
                    }
                }
                if DRIFT {
                    for d in 0..3 {
                        x[d] += dtv * v[d];
                    }
                }
            }
            count.store(n, Ordering::Relaxed);
        });
        self.count += counts
            .iter()
            .map(|c| c.load(Ordering::Relaxed))
            .sum::<u64>();
    }
}

impl Fix for NveLimit {
    fn header(&self) -> &FixHeader {
        &self.header
    }
    fn hooks(&self) -> Hooks {
        Hooks::INITIAL_INTEGRATE | Hooks::FINAL_INTEGRATE
    }
    fn init(&mut self, w: &mut World) -> Result<()> {
        let dtv = w.dt;
        self.vlimitsq = (self.xmax / dtv) * (self.xmax / dtv);
        self.count = 0;
        Ok(())
    }
    fn setup(&mut self, _w: &mut World) {}
    fn initial_integrate(&mut self, w: &mut World) {
        self.sweep::<true>(w);
    }
    fn final_integrate(&mut self, w: &mut World) {
        self.sweep::<false>(w);
    }
    fn scalar(&self, _w: &World) -> Option<f64> {
        Some(self.count as f64)
    }
    /// A count over particles: `thermo_modify norm yes` divides it, as in LIGGGHTS.
    fn extensive(&self, index: Option<usize>) -> bool {
        index.is_none()
    }
}
