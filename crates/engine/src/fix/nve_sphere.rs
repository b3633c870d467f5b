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
    fn kick(&self, w: &mut World) {
        let dtf = 0.5 * w.dt;
        let dtfrotate = dtf / SPHERE_INERTIA;
        let p = &mut w.particles;
        let g = self.header.group;
        for i in 0..p.nlocal {
            if p.mask[i] & g == 0 {
                continue;
            }
            let dtfm = dtf / p.rmass[i];
            let r = p.radius[i];
            let dtirotate = dtfrotate / (r * r * p.rmass[i]);
            for d in 0..3 {
                p.v[i][d] += dtfm * p.f[i][d];
                p.omega[i][d] += dtirotate * p.torque[i][d];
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
        let dtv = w.dt;
        let dtf = 0.5 * w.dt;
        let dtfrotate = dtf / SPHERE_INERTIA;
        let p = &mut w.particles;
        let g = self.header.group;
        for i in 0..p.nlocal {
            if p.mask[i] & g == 0 {
                continue;
            }
            let dtfm = dtf / p.rmass[i];
            for d in 0..3 {
                p.v[i][d] += dtfm * p.f[i][d];
                p.x[i][d] += dtv * p.v[i][d];
            }
            let r = p.radius[i];
            let dtirotate = dtfrotate / (r * r * p.rmass[i]);
            for d in 0..3 {
                p.omega[i][d] += dtirotate * p.torque[i][d];
            }
        }
    }
    fn final_integrate(&mut self, w: &mut World) {
        self.kick(w);
    }
}
