//! `fix ID group drag x y z fmag delta`: a force of constant magnitude `fmag` pulling each
//! particle of the group towards the point `(x, y, z)`, as LIGGGHTS 3.8.0 (from LAMMPS)
//! does in `post_force`, in definition order with the other fixes (and in the set-up of
//! each run).
//!
//! With `d = x_i − (x, y, z)`, its components of `NULL` coordinates set to 0, and taken
//! to the nearest periodic image (per periodic dimension of length `L`: `d ∓ L` once when
//! `|d| > L/2`, LAMMPS' `minimum_image`),
//!
//! ```text
//! r = |d|        if r > delta:   f_i −= (fmag / r) d
//! ```
//!
//! so a particle within `delta` of the point feels nothing. The global vector
//! `f_ID[1..3]` is the total drag force on the group in the last `post_force` (0 before
//! the first run), extensive; summed in the order of the atom IDs
//! ([`in_id_order`]), so the same bits on any number of threads (LIGGGHTS sums in its
//! storage order, the IDs' with `atom_modify sort 0 0.0`).

use super::spring::in_id_order;
use super::{Fix, FixHeader, Hooks};
use crate::error::Result;
use crate::particles::momentum::periodic_lengths;
use crate::script::Args;
use crate::world::World;

/// Pulls the group towards a point.
pub struct Drag {
    header: FixHeader,
    /// The point; None: that dimension is left out.
    at: [Option<f64>; 3],
    fmag: f64,
    delta: f64,
    /// The total drag force of the last `post_force`.
    total: [f64; 3],
    /// This step's group in ID order (kept to reuse its allocation).
    order: Vec<usize>,
}

/// Parse `x y z fmag delta` (a coordinate may be `NULL`).
pub fn create(_w: &mut World, header: FixHeader, args: &mut Args) -> Result<Box<dyn Fix>> {
    let mut at = [None; 3];
    for (d, what) in ["x", "y", "z"].iter().enumerate() {
        if !args.eat("NULL") {
            at[d] = Some(args.f64(&format!("{what} of the point to drag towards (or NULL)"))?);
        }
    }
    let fmag = args.f64("fmag (force on each particle)")?;
    let delta = args.f64("delta (no force within this distance of the point)")?;
    args.finish()?;
    Ok(Box::new(Drag {
        header,
        at,
        fmag,
        delta,
        total: [0.0; 3],
        order: Vec::new(),
    }))
}

/// `d` taken to the nearest image in each periodic dimension (`lengths[d] > 0`), as
/// LAMMPS' `Domain::minimum_image` (one shift).
fn minimum_image(mut d: [f64; 3], lengths: [f64; 3]) -> [f64; 3] {
    for k in 0..3 {
        let l = lengths[k];
        if l > 0.0 && d[k].abs() > 0.5 * l {
            if d[k] < 0.0 {
                d[k] += l;
            } else {
                d[k] -= l;
            }
        }
    }
    d
}

impl Drag {
    /// The drag on a particle at `x`, `(fmag / r) d`, or None within `delta`.
    fn pull(&self, x: [f64; 3], lengths: [f64; 3]) -> Option<[f64; 3]> {
        let d = [0, 1, 2].map(|k| self.at[k].map_or(0.0, |a| x[k] - a));
        let d = minimum_image(d, lengths);
        let r = (d[0] * d[0] + d[1] * d[1] + d[2] * d[2]).sqrt();
        (r > self.delta).then(|| {
            let prefactor = self.fmag / r;
            d.map(|c| prefactor * c)
        })
    }
}

impl Fix for Drag {
    fn header(&self) -> &FixHeader {
        &self.header
    }
    fn hooks(&self) -> Hooks {
        Hooks::POST_FORCE
    }
    fn post_force(&mut self, w: &mut World) {
        let lengths = periodic_lengths(&w.domain);
        let group = self.header.group;
        let p = &mut w.particles;
        for i in 0..p.nlocal {
            if p.mask[i] & group != 0 {
                if let Some(pull) = self.pull(p.x[i], lengths) {
                    for k in 0..3 {
                        p.f[i][k] -= pull[k];
                    }
                }
            }
        }
        // the total, in ID order (the same pulls again, to the bit)
        let p = &w.particles;
        in_id_order(p, &mut self.order, |i| p.mask[i] & group != 0);
        self.total = [0.0; 3];
        for &i in &self.order {
            if let Some(pull) = self.pull(p.x[i], lengths) {
                for k in 0..3 {
                    self.total[k] -= pull[k];
                }
            }
        }
    }
    fn vector(&self, _w: &World, index: usize) -> Option<f64> {
        (1..=3).contains(&index).then(|| self.total[index - 1])
    }
    fn extensive(&self, _index: Option<usize>) -> bool {
        true
    }
}
