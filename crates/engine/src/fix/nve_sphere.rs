//! `fix ID group nve/sphere`: velocity-Verlet integration of position,
//! velocity and angular velocity of spheres.
//!
//! With `dtf = dt/2`, for each particle of the group (I = 2/5 m r^2):
//!
//! ```text
//! initial_integrate:  v += dtf * f / m;   x += dt * v;   omega += dtf * torque / I
//! final_integrate:    v += dtf * f / m;                  omega += dtf * torque / I
//! ```
//!
//! This is the scheme of LAMMPS/LIGGGHTS `fix nve/sphere` (Allen & Tildesley,
//! velocity Verlet), written so the floating-point operations are the same.

use super::{Fix, FixHeader, Hooks};
use crate::error::Result;
use crate::parallel::{range_bounds, range_tasks, split_at_bounds};
use crate::particles::SPHERE_INERTIA;
use crate::script::Args;
use crate::world::World;

/// The integrator.
pub struct NveSphere {
    header: FixHeader,
}

/// `fix ID group nve/sphere` (the LAMMPS `update dipole` and `disc` keywords are not supported).
pub fn create(_w: &mut World, header: FixHeader, args: &mut Args) -> Result<Box<dyn Fix>> {
    if let Some(k) = args.peek_str() {
        if k == "update" || k == "disc" {
            return Err(args.error_next(format!(
                "fix nve/sphere keyword '{k}' is not supported yet by granroast"
            )));
        }
    }
    args.finish()?;
    Ok(Box::new(NveSphere { header }))
}

impl NveSphere {
    /// The half kick `v += dtf f / m`, `omega += dtf T / I` (and with `drift`, `x += dt v`
    /// between them, in LIGGGHTS' order), over the particles of the group; each thread
    /// takes its range of particles (every particle is updated on its own, so the result
    /// does not depend on the split).
    fn step(&self, w: &mut World, drift: bool) {
        let s = Kick {
            dtv: w.dt,
            dtf: 0.5 * w.dt,
            dtfrotate: 0.5 * w.dt / SPHERE_INERTIA,
            group: self.header.group,
            drift,
        };
        let p = &mut w.particles;
        let bounds = range_bounds(&w.ranges, p.nlocal);
        let v = split_at_bounds(&mut p.v, 1, &bounds);
        let omega = split_at_bounds(&mut p.omega, 1, &bounds);
        let tasks = range_tasks(&mut p.x, &bounds)
            .into_iter()
            .zip(v)
            .zip(omega)
            .map(|(((x, r), v), omega)| (x, v, omega, r));
        let (f, torque, rmass, radius, mask) = (&p.f, &p.torque, &p.rmass, &p.radius, &p.mask);
        w.workers.run_ranges(tasks, |(x, v, omega, r)| {
            let rows = x
                .iter_mut()
                .zip(v.iter_mut())
                .zip(omega.iter_mut())
                .zip(f[r.clone()].iter().zip(&torque[r.clone()]))
                .zip(
                    rmass[r.clone()]
                        .iter()
                        .zip(&radius[r.clone()])
                        .zip(&mask[r]),
                );
            crate::simd::vectorised(
                #[inline(always)]
                || {
                    for ((((x, v), omega), (f, t)), ((&m, &r), &mask)) in rows {
                        if mask & s.group != 0 {
                            s.particle(x, v, omega, f, t, m, r);
                        }
                    }
                },
            );
        });
    }
}

/// The constants of one half kick.
#[derive(Clone, Copy)]
struct Kick {
    dtv: f64,
    dtf: f64,
    dtfrotate: f64,
    group: u32,
    drift: bool,
}

impl Kick {
    /// One particle of mass `m` and radius `r`.
    #[allow(clippy::too_many_arguments)]
    #[inline(always)]
    fn particle(
        &self,
        x: &mut [f64; 3],
        v: &mut [f64; 3],
        omega: &mut [f64; 3],
        f: &[f64; 3],
        t: &[f64; 3],
        m: f64,
        r: f64,
    ) {
        let dtfm = self.dtf / m;
        for d in 0..3 {
            v[d] += dtfm * f[d];
            if self.drift {
                x[d] += self.dtv * v[d];
            }
        }
        let dtirotate = self.dtfrotate / (r * r * m);
        for d in 0..3 {
            omega[d] += dtirotate * t[d];
        }
    }
}

impl Fix for NveSphere {
    fn header(&self) -> &FixHeader {
        &self.header
    }
    fn hooks(&self) -> Hooks {
        Hooks::INITIAL_INTEGRATE | Hooks::FINAL_INTEGRATE
    }
    fn setup(&mut self, _w: &mut World) {}
    fn initial_integrate(&mut self, w: &mut World) {
        self.step(w, true);
    }
    fn final_integrate(&mut self, w: &mut World) {
        self.step(w, false);
    }
}
