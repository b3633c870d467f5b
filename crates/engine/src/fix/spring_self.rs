//! `fix ID group spring/self K [xyz|xy|xz|yz|x|y|z]`: tie each particle of the group to
//! the place it had when the fix was defined with a spring of stiffness `K`, as LIGGGHTS
//! 3.8.0 (from LAMMPS) does in `post_force`, in definition order with the other fixes
//! (and in the set-up of each run).
//!
//! With `x0` the anchor (the unwrapped position `x + ix L` at the fix's line) and `u` the
//! unwrapped position now, the displacement `d = u - x0` has its components outside the
//! chosen dimensions set to 0, and
//!
//! ```text
//! f -= K d        E = K/2 · sum over the group of (dx² + dy² + dz²)
//! ```
//!
//! The global scalar `f_ID` is `E` of the last `post_force` (0 before the first run),
//! extensive (`thermo_modify norm yes` divides it by the particle count). The anchors live
//! in a particle column (`_spring_self_ID`), so they follow the particles through sorting
//! and are written to restart files; defined again with the same ID after `read_restart`,
//! the fix takes them back instead of anchoring the particles where they are now.
//! Particles not in the group at the fix's line are anchored at the origin (as LIGGGHTS);
//! particles created later are anchored where they are the first time the fix acts.

use super::{Fix, FixHeader, Hooks};
use crate::error::{InputError, Result};
use crate::particles::momentum::periodic_lengths;
use crate::particles::PropId;
use crate::script::Args;
use crate::world::World;

/// Ties particles to their original positions.
pub struct SpringSelf {
    header: FixHeader,
    /// The spring constant (force/length).
    k: f64,
    /// Which displacement components count (x, y, z).
    dims: [bool; 3],
    /// The anchors, three values per particle (NaN: not anchored yet).
    anchors: PropId,
    /// `E` of the last `post_force`.
    energy: f64,
}

/// The dimension words and the components they keep.
const DIMS: [(&str, [bool; 3]); 7] = [
    ("xyz", [true, true, true]),
    ("xy", [true, true, false]),
    ("xz", [true, false, true]),
    ("yz", [false, true, true]),
    ("x", [true, false, false]),
    ("y", [false, true, false]),
    ("z", [false, false, true]),
];

/// Parse `K [dims]`; anchor the group's particles (or take the anchors of a restart file).
pub fn create(w: &mut World, header: FixHeader, args: &mut Args) -> Result<Box<dyn Fix>> {
    let k = args.f64_where("spring constant K (force/distance)", "positive", |k| {
        k > 0.0
    })?;
    let mut dims = [true; 3];
    if let Some(word) = args.peek() {
        let names: Vec<&str> = DIMS.iter().map(|(n, _)| *n).collect();
        dims = match DIMS.iter().find(|(n, _)| *n == word.text) {
            Some((_, d)) => *d,
            None => {
                return Err(InputError::at(
                    word.span.clone(),
                    format!(
                        "unknown fix spring/self dimensions '{}': expected one of {}",
                        word.text,
                        names.join(", ")
                    ),
                ))
            }
        };
        args.word("dimensions")?;
    }
    args.finish()?;
    let (anchors, fill) = header.position_column(w, format!("_spring_self_{}", header.id));
    if fill {
        let lengths = periodic_lengths(&w.domain);
        let p = &mut w.particles;
        for i in 0..p.nlocal {
            let x0 = if p.mask[i] & header.group != 0 {
                p.unwrapped(i, lengths)
            } else {
                [0.0; 3]
            };
            p.values_mut(anchors)[3 * i..3 * i + 3].copy_from_slice(&x0);
        }
    }
    Ok(Box::new(SpringSelf {
        header,
        k,
        dims,
        anchors,
        energy: 0.0,
    }))
}

impl Fix for SpringSelf {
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
        let mut sum = 0.0;
        for i in 0..p.nlocal {
            if p.mask[i] & group == 0 {
                continue;
            }
            let u = p.unwrapped(i, lengths);
            let anchor = &mut p.extra[self.anchors.0].data[3 * i..3 * i + 3];
            if anchor[0].is_nan() {
                // created after the fix: anchored where it is first seen
                anchor.copy_from_slice(&u);
            }
            let mut d = [0.0; 3];
            for c in 0..3 {
                if self.dims[c] {
                    d[c] = u[c] - anchor[c];
                }
            }
            let f = &mut p.f[i];
            for c in 0..3 {
                f[c] -= self.k * d[c];
            }
            sum += self.k * (d[0] * d[0] + d[1] * d[1] + d[2] * d[2]);
        }
        self.energy = 0.5 * sum;
    }
    fn scalar(&self, _w: &World) -> Option<f64> {
        Some(self.energy)
    }
    fn extensive(&self, index: Option<usize>) -> bool {
        index.is_none()
    }
    fn restart_state(&self, _w: &World) -> Option<Vec<f64>> {
        // the anchors are in the particle column; the state marks that the fix existed
        Some(Vec::new())
    }
    fn remove(&mut self, w: &mut World) {
        w.particles.retire(
            self.anchors,
            format!("_unfixed_spring_self_{}", self.header.id),
        );
    }
}
