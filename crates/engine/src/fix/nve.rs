//! `fix ID group nve`, `fix ID group nve/limit style xmax` and `fix ID group nve/noforce`:
//! the translation-only integrators of LIGGGHTS 3.8.0 (`fix_nve.cpp`,
//! `fix_nve_limit.cpp`, `fix_nve_noforce.cpp`, from LAMMPS). None of them touches the
//! angular velocity: a spinning particle keeps its `omega` (the contacts still see it,
//! and torques are computed but never applied).
//!
//! With `dtf = dt/2` and the particle's mass `m` (`rmass`: granular particles have
//! per-particle masses, LIGGGHTS' `rmass` path), for each particle of the group:
//!
//! ```text
//! nve          initial:  v += (dtf / m) f;   x += dt v
//!              final:    v += (dtf / m) f
//! nve/limit    each half kick as nve, then, when |v|^2 > vmax^2, v *= sqrt(vmax^2 / |v|^2)
//!              (and a count of such caps), then in the initial half the drift x += dt v
//! nve/noforce  initial:  x += dt v           (forces ignored, velocities kept)
//! ```
//!
//! `fix nve` is nve/sphere without the angular update, so it is that integrator
//! ([`NveSphere::translation_only`](super::nve_sphere::NveSphere::translation_only)):
//! the run loop may put its final half kick off into the next step's sweep, as for
//! nve/sphere. nve/limit ([`nve_limit`](self::limit)) and nve/noforce run in the plain
//! order (the run loop puts off only an nve/sphere-like integrator's kick, see
//! `run::plan_kicks`).
//!
//! LIGGGHTS warns ("One or more atoms are time integrated more than once") when a
//! particle is in the groups of two integrators; so does granroast at each run's start
//! (`run::warn_integrated_twice`, which counts every `nve*` style). None of these fixes
//! writes anything to restart files, and `fix_modify` does not apply to them.

#[path = "nve_limit.rs"]
pub mod limit;

use super::nve_sphere::NveSphere;
use super::{Fix, FixHeader, Hooks};
use crate::error::Result;
use crate::parallel::{range_bounds, range_tasks, split_at_bounds};
use crate::script::Args;
use crate::world::World;

/// `fix ID group nve`, `nve/limit` or `nve/noforce`, by `header.style`.
pub fn create(w: &mut World, header: FixHeader, args: &mut Args) -> Result<Box<dyn Fix>> {
    match header.style.as_str() {
        "nve/limit" => limit::create(w, header, args),
        "nve/noforce" => {
            args.finish()?;
            Ok(Box::new(NveNoforce { header }))
        }
        _ => {
            args.finish()?;
            Ok(Box::new(NveSphere::translation_only(header)))
        }
    }
}

/// `fix nve/noforce`: the drift `x += dt v` of the group's particles, once a step at the
/// start; velocities (set by the script) and forces are left as they are.
pub struct NveNoforce {
    header: FixHeader,
}

impl Fix for NveNoforce {
    fn header(&self) -> &FixHeader {
        &self.header
    }
    fn hooks(&self) -> Hooks {
        Hooks::INITIAL_INTEGRATE
    }
    fn setup(&mut self, _w: &mut World) {}
    fn initial_integrate(&mut self, w: &mut World) {
        let (dtv, group) = (w.dt, self.header.group);
        let p = &mut w.particles;
        let bounds = range_bounds(&w.ranges, p.nlocal);
        let v = split_at_bounds(&mut p.v, 1, &bounds);
        let tasks = range_tasks(&mut p.x, &bounds).into_iter().zip(v);
        let mask = &p.mask;
        w.workers.run_ranges(tasks, |((x, r), v)| {
            for ((x, v), &m) in x.iter_mut().zip(v.iter()).zip(&mask[r]) {
                if m & group != 0 {
                    for d in 0..3 {
                        x[d] += dtv * v[d];
                    }
                }
            }
        });
    }
}
