//! `fix ID group gravity G vector x y z`: force `m * G * n` on each particle of
//! the group, `n` the normalised direction (LAMMPS/LIGGGHTS `fix gravity`).

use super::{Fix, FixHeader, Hooks};
use crate::error::Result;
use crate::parallel::{range_bounds, range_tasks};
use crate::script::Args;
use crate::world::World;

/// Constant gravitational acceleration.
pub struct Gravity {
    header: FixHeader,
    acc: [f64; 3],
}

/// `fix ID group gravity G vector x y z` (other LAMMPS styles: error).
pub fn create(_w: &mut World, header: FixHeader, args: &mut Args) -> Result<Box<dyn Fix>> {
    let g = args.f64("gravity magnitude")?;
    let style = args.word("gravity direction style (vector)")?;
    if style.text != "vector" {
        let msg = if matches!(style.text.as_str(), "chute" | "spherical" | "gradient") {
            format!(
                "fix gravity style '{}' is not supported yet by granroast: use 'vector x y z'",
                style.text
            )
        } else {
            format!(
                "unknown fix gravity style '{}': expected vector",
                style.text
            )
        };
        return Err(crate::error::InputError::at(style.span.clone(), msg));
    }
    let x = args.f64("gravity direction x")?;
    let y = args.f64("gravity direction y")?;
    let z = args.f64("gravity direction z")?;
    let len = (x * x + y * y + z * z).sqrt();
    if len == 0.0 {
        return Err(args.error_last("gravity direction must not be the zero vector"));
    }
    args.finish()?;
    Ok(Box::new(Gravity {
        header,
        acc: [g * (x / len), g * (y / len), g * (z / len)],
    }))
}

impl Fix for Gravity {
    fn header(&self) -> &FixHeader {
        &self.header
    }
    fn hooks(&self) -> Hooks {
        Hooks::POST_FORCE
    }
    /// `f += m a` for the particles of the group, each thread on its range.
    fn post_force(&mut self, w: &mut World) {
        let p = &mut w.particles;
        let (g, acc) = (self.header.group, self.acc);
        let bounds = range_bounds(&w.ranges, p.nlocal);
        let tasks = range_tasks(&mut p.f, &bounds);
        let (mask, rmass) = (&p.mask, &p.rmass);
        w.workers.run_ranges(tasks, |(f, r)| {
            add_weight(g, acc, f, &mask[r.clone()], &rmass[r]);
        });
    }
    fn as_gravity(&self) -> Option<&Gravity> {
        Some(self)
    }
    fn scalar(&self, w: &World) -> Option<f64> {
        let p = &w.particles;
        let g = self.header.group;
        let mut e = 0.0;
        for i in 0..p.nlocal {
            if p.mask[i] & g != 0 {
                let x = p.x[i];
                e -= p.rmass[i] * (self.acc[0] * x[0] + self.acc[1] * x[1] + self.acc[2] * x[2]);
            }
        }
        Some(e)
    }
}

impl Gravity {
    /// The group bit and the acceleration (for the contact pass's tasks, see
    /// `fix::range_forces`).
    pub(crate) fn group_and_acceleration(&self) -> (u32, [f64; 3]) {
        (self.header.group, self.acc)
    }
}

/// `f += m a` for the particles of group `group` among those of `f` (their masks and
/// masses alongside).
pub(crate) fn add_weight(
    group: u32,
    acc: [f64; 3],
    f: &mut [[f64; 3]],
    mask: &[u32],
    rmass: &[f64],
) {
    crate::simd::vectorised(
        #[inline(always)]
        || {
            for ((f, &mask), &m) in f.iter_mut().zip(mask).zip(rmass) {
                if mask & group != 0 {
                    for d in 0..3 {
                        f[d] += m * acc[d];
                    }
                }
            }
        },
    );
}
