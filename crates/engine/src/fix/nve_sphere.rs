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
//! `fix nve` is the same integrator without the `omega` line
//! ([`NveSphere::translation_only`], created by [`super::nve`]): LIGGGHTS' `fix nve`
//! does exactly the `v` and `x` operations above and leaves the angular velocity alone.
//!
//! The final half kick of a step and the initial one of the next read the same forces,
//! torques, masses and radii (nothing computes forces between them). When the step has
//! nothing between them that looks at the motion (no output due, only fixes that
//! [leave the motion alone](super::Fix::leaves_motion_alone)), the run loop puts the
//! final one off and [`NveSphere::both_kicks`] does the two in one sweep over the
//! particles: each particle's operations are the same, in the same order, so the bits
//! are too, and the sweep loads the particles' columns once instead of twice. That
//! sweep also does the step's neighbor displacement check on the way, chunk by chunk
//! while the new positions are in the cache ([`Neighbor::check_due`](crate::neighbor::Neighbor::check_due)):
//! the check is the same, and [`Neighbor::decide`](crate::neighbor::Neighbor::decide)
//! takes its answer instead of reading the positions again (about 1.5 % of a one-thread
//! step of the 10k bed, perf samples). And as the kicks are the last to read the
//! step's forces and torques, the sweep sets them to zero for the contact pass, which
//! then does not clear them in a pass of its own; it reads
//! every radius and mass too, and tells the pass whether all are the same (the pass's
//! equal-spheres path; both in `World::swept`), which the pass then does
//! not look at in a loop of its own on the calling thread (0.9 % of a one-thread step of
//! the 96k bed, perf samples).
//!
//! Each sweep takes the particles in chunks and first computes the chunk's `dtf / m`
//! and `dtf / I * m` factors in one loop that divides in vector registers. Measured on
//! one thread (perf samples, 2026-12-21, Ice Lake Xeon): the kicks' share of the step
//! went from 7.4 % to 5.3 % on the 10k benchmark bed and from 11.8 % to 6.9 % on the
//! 96k one, where the two kicks streamed the columns from memory.

use super::{Fix, FixHeader, Hooks};
use crate::error::Result;
use crate::parallel::{range_bounds, range_tasks, split_at_bounds, PerThread};
use crate::particles::SPHERE_INERTIA;
use crate::script::Args;
use crate::world::{Swept, World};
use std::sync::atomic::{AtomicBool, Ordering};

/// The integrator.
pub struct NveSphere {
    header: FixHeader,
    /// Whether the angular velocity is integrated too: true for nve/sphere, false for
    /// `fix nve` ([`NveSphere::translation_only`]), which leaves omega as it is.
    rotate: bool,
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
    Ok(Box::new(NveSphere {
        header,
        rotate: true,
    }))
}

impl NveSphere {
    /// `fix nve`: the same kicks and drift of velocity and position (LIGGGHTS' `fix nve`
    /// does the same operations on `v` and `x`, with `dtf / rmass`), and no update of the
    /// angular velocity; it takes part in the put-off kicks as nve/sphere does.
    pub fn translation_only(header: FixHeader) -> NveSphere {
        NveSphere {
            header,
            rotate: false,
        }
    }

    /// The half kick `v += dtf f / m`, `omega += dtf T / I` (and with `drift`, `x += dt v`
    /// between them, in LIGGGHTS' order), over the particles of the group; each thread
    /// takes its range of particles (every particle is updated on its own, so the result
    /// does not depend on the split).
    fn step(&self, w: &mut World, drift: bool) {
        self.sweep(w, drift, false);
    }

    /// The final half kick of the last step, put off by the run loop, and the initial
    /// half kick (with the drift) of this one, one after the other for each particle.
    pub fn both_kicks(&self, w: &mut World) {
        self.sweep(w, true, true);
    }

    /// One sweep over the group's particles: the final half kick when `put_off`, then the
    /// half kick (with the drift when `drift`).
    fn sweep(&self, w: &mut World, drift: bool, put_off: bool) {
        match (drift, put_off, self.rotate) {
            (false, _, true) => self.sweep_as::<false, false, true>(w),
            (true, false, true) => self.sweep_as::<true, false, true>(w),
            (true, true, true) => self.sweep_as::<true, true, true>(w),
            (false, _, false) => self.sweep_as::<false, false, false>(w),
            (true, false, false) => self.sweep_as::<true, false, false>(w),
            (true, true, false) => self.sweep_as::<true, true, false>(w),
        }
    }

    /// [`NveSphere::sweep`] compiled for its case (`DRIFT`, `PUT_OFF`, `ROTATE`: omega
    /// integrated too).
    fn sweep_as<const DRIFT: bool, const PUT_OFF: bool, const ROTATE: bool>(&self, w: &mut World) {
        let s = Kick {
            dtv: w.dt,
            dtf: 0.5 * w.dt,
            dtfrotate: 0.5 * w.dt / SPHERE_INERTIA,
            group: self.header.group,
        };
        // the sweep at the start of a step the run loop planned (this fix the only one that
        // moves particles) does the step's displacement check on the way
        let step = w.step;
        let check = if PUT_OFF {
            w.neighbor.check_due(step, w.particles.nlocal)
        } else {
            None
        };
        let p = &mut w.particles;
        let bounds = range_bounds(&w.ranges, p.nlocal);
        let moved: PerThread<AtomicBool> =
            (1..bounds.len()).map(|_| AtomicBool::new(false)).collect();
        // with the kicks put off, whether a particle's radius or mass differs from the
        // first particle's (for the contact pass, `World::swept`)
        let first = p.radius.first().copied().zip(p.rmass.first().copied());
        let [r0, m0] = first.map_or([0, 0], |(r, m)| [r.to_bits(), m.to_bits()]);
        let unequal: PerThread<AtomicBool> =
            (1..bounds.len()).map(|_| AtomicBool::new(false)).collect();
        let v = split_at_bounds(&mut p.v, 1, &bounds);
        let omega = split_at_bounds(&mut p.omega, 1, &bounds);
        let f = split_at_bounds(&mut p.f, 1, &bounds);
        let torque = split_at_bounds(&mut p.torque, 1, &bounds);
        let tasks = range_tasks(&mut p.x, &bounds)
            .into_iter()
            .zip(v)
            .zip(omega)
            .zip(f.into_iter().zip(torque))
            .zip(moved.iter().zip(&unequal))
            .map(|(((((x, r), v), omega), (f, t)), flags)| (x, v, omega, f, t, r, flags));
        let (rmass, radius, mask) = (&p.rmass, &p.radius, &p.mask);
        w.workers
            .run_ranges(tasks, |(x, v, omega, f, torque, r, (moved, unequal))| {
                let start = r.start;
                let chunks = x
                    .chunks_mut(CHUNK)
                    .zip(v.chunks_mut(CHUNK))
                    .zip(omega.chunks_mut(CHUNK))
                    .zip(f.chunks_mut(CHUNK).zip(torque.chunks_mut(CHUNK)))
                    .zip(
                        rmass[r.clone()]
                            .chunks(CHUNK)
                            .zip(radius[r.clone()].chunks(CHUNK))
                            .zip(mask[r].chunks(CHUNK)),
                    );
                crate::simd::vectorised(
                    #[inline(always)]
                    || {
                        let mut factors = [[0.0; 2]; CHUNK];
                        let mut far = false;
                        let mut differ = 0;
                        for (c, ((((x, v), omega), (f, t)), ((m, r), mask))) in chunks.enumerate() {
                            let first = start + c * CHUNK;
                            s.factors::<ROTATE>(m, r, &mut factors);
                            if PUT_OFF {
                                differ |= bits_differ(m, m0) | bits_differ(r, r0);
                            }
                            let rows = x
                                .iter_mut()
                                .zip(v.iter_mut())
                                .zip(omega.iter_mut())
                                .zip(f.iter_mut().zip(t.iter_mut()))
                                .zip(factors.iter().zip(mask));
                            for ((((x, v), omega), (f, t)), (&factors, &mask)) in rows {
                                if mask & s.group != 0 {
                                    if PUT_OFF {
                                        s.particle::<false, ROTATE>(x, v, omega, f, t, factors);
                                    }
                                    s.particle::<DRIFT, ROTATE>(x, v, omega, f, t, factors);
                                }
                                if PUT_OFF {
                                    // the last use of this step's forces: zero for the pass
                                    *f = [0.0; 3];
                                    *t = [0.0; 3];
                                }
                            }
                            if let Some(check) = &check {
                                far |= check.moved(first, x);
                            }
                        }
                        moved.store(far, Ordering::Relaxed);
                        unequal.store(differ != 0, Ordering::Relaxed);
                    },
                );
            });
        if check.is_some() {
            let far = moved.iter().any(|m| m.load(Ordering::Relaxed));
            w.neighbor.checked_at(step, far);
        }
        if PUT_OFF {
            let equal = !unequal.iter().any(|u| u.load(Ordering::Relaxed));
            w.swept = Some(Swept {
                step,
                equal_spheres: first.filter(|_| equal).map(|(r, m)| [r, m]),
            });
        }
    }
}

/// The bits in which the values `col` differ from the bits `v`, all or-ed together (zero
/// when every value has them; no early exit, so the compares vectorise).
#[inline(always)]
fn bits_differ(col: &[f64], v: u64) -> u64 {
    col.iter().fold(0, |diff, &x| diff | (x.to_bits() ^ v))
}

/// Particles a sweep takes at a time: their factors `dtf / m` and `dtfrotate / (r r m)`
/// are computed first, in a loop over the chunk that divides in vector registers (in the
/// loop over the particles' three-vectors the two divisions are scalar).
const CHUNK: usize = 64;

/// The constants of one half kick.
#[derive(Clone, Copy)]
struct Kick {
    dtv: f64,
    dtf: f64,
    dtfrotate: f64,
    group: u32,
}

impl Kick {
    /// The factors `[dtf / m, dtfrotate / (r r m)]` of the particles of masses `m` and
    /// radii `r`, into the first `m.len()` of `factors` (LIGGGHTS' operations, in its order;
    /// without `ROTATE` only the first, the second left as it was).
    #[inline(always)]
    fn factors<const ROTATE: bool>(&self, m: &[f64], r: &[f64], factors: &mut [[f64; 2]]) {
        for ((&m, &r), out) in m.iter().zip(r).zip(factors) {
            if ROTATE {
                *out = [self.dtf / m, self.dtfrotate / (r * r * m)];
            } else {
                out[0] = self.dtf / m;
            }
        }
    }

    /// One particle's half kick (and drift with `DRIFT`; of omega too with `ROTATE`), with
    /// its [`Kick::factors`] `[dtfm, dtirotate]`.
    #[inline(always)]
    fn particle<const DRIFT: bool, const ROTATE: bool>(
        &self,
        x: &mut [f64; 3],
        v: &mut [f64; 3],
        omega: &mut [f64; 3],
        f: &[f64; 3],
        t: &[f64; 3],
        [dtfm, dtirotate]: [f64; 2],
    ) {
        for d in 0..3 {
            v[d] += dtfm * f[d];
            if DRIFT {
                x[d] += self.dtv * v[d];
            }
        }
        if ROTATE {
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
    fn as_nve_sphere(&mut self) -> Option<&mut NveSphere> {
        Some(self)
    }
    fn initial_integrate(&mut self, w: &mut World) {
        self.step(w, true);
    }
    fn final_integrate(&mut self, w: &mut World) {
        self.step(w, false);
    }
}
