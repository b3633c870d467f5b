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
    /// between them, in LIGGGHTS' order), over the particles of the group.
    #[inline]
    fn step(&self, w: &mut World, drift: bool) {
        let dtv = w.dt;
        let dtf = 0.5 * w.dt;
        let dtfrotate = dtf / SPHERE_INERTIA;
        let g = self.header.group;
        let p = &mut w.particles;
        let n = p.nlocal;
        let rows = p.x[..n]
            .iter_mut()
            .zip(&mut p.v[..n])
            .zip(&mut p.omega[..n])
            .zip(p.f[..n].iter().zip(&p.torque[..n]))
            .zip(p.rmass[..n].iter().zip(&p.radius[..n]).zip(&p.mask[..n]));
        for ((((x, v), omega), (f, t)), ((&m, &r), &mask)) in rows {
            if mask & g == 0 {
                continue;
            }
            let dtfm = dtf / m;
            for d in 0..3 {
                v[d] += dtfm * f[d];
                if drift {
                    x[d] += dtv * v[d];
                }
            }
            let dtirotate = dtfrotate / (r * r * m);
            for d in 0..3 {
                omega[d] += dtirotate * t[d];
            }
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
