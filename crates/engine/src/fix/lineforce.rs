//! `fix ID group lineforce x y z` and `fix ID group planeforce x y z`: keep only the part of
//! each group particle's force along a line, or in a plane, of direction (normal) `n`, the
//! given vector normalised, as LIGGGHTS 3.8.0 (from LAMMPS) does in `post_force`, in
//! definition order with the other fixes (and in the set-up of each run):
//!
//! ```text
//! lineforce:   f = (f·n) n
//! planeforce:  f = f - (f·n) n
//! ```
//!
//! with `f·n = fx nx + fy ny + fz nz` summed in that order. Torques are not touched. With
//! the velocities also along the line (in the plane), the particles move only along it
//! (in it). No global values.

use super::{Fix, FixHeader, Hooks};
use crate::error::Result;
use crate::script::Args;
use crate::world::World;

/// What the fix keeps of the force.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
enum Keep {
    /// The part along `n` (lineforce).
    Along,
    /// The part normal to `n` (planeforce).
    Across,
}

/// Projects forces onto a line or a plane.
pub struct ProjectForce {
    header: FixHeader,
    keep: Keep,
    /// The unit direction (line) or normal (plane).
    n: [f64; 3],
}

/// Parse `x y z` (not all zero).
pub fn create(_w: &mut World, header: FixHeader, args: &mut Args) -> Result<Box<dyn Fix>> {
    let (keep, what) = if header.style == "lineforce" {
        (Keep::Along, "line direction")
    } else {
        (Keep::Across, "plane normal")
    };
    let x = args.f64(&format!("{what} x"))?;
    let y = args.f64(&format!("{what} y"))?;
    let z = args.f64(&format!("{what} z"))?;
    let len = (x * x + y * y + z * z).sqrt();
    if len == 0.0 {
        return Err(args.error_last(format!(
            "fix {}: the {what} must not be the zero vector",
            header.style
        )));
    }
    args.finish()?;
    Ok(Box::new(ProjectForce {
        header,
        keep,
        n: [x / len, y / len, z / len],
    }))
}

impl Fix for ProjectForce {
    fn header(&self) -> &FixHeader {
        &self.header
    }
    fn hooks(&self) -> Hooks {
        Hooks::POST_FORCE
    }
    fn post_force(&mut self, w: &mut World) {
        let p = &mut w.particles;
        let (group, n) = (self.header.group, self.n);
        for (f, &mask) in p.f[..p.nlocal].iter_mut().zip(&p.mask) {
            if mask & group == 0 {
                continue;
            }
            let dot = f[0] * n[0] + f[1] * n[1] + f[2] * n[2];
            match self.keep {
                Keep::Along => *f = [dot * n[0], dot * n[1], dot * n[2]],
                Keep::Across => (0..3).for_each(|d| f[d] -= dot * n[d]),
            }
        }
    }
}
