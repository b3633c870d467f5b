//! The simulation box and its boundaries.
//!
//! `boundary` gives each dimension one of: `p` periodic, `f` fixed (a particle
//! that leaves is lost), `s` shrink-wrapped (the box follows the particles) or
//! `m` shrink-wrapped with the initial size as a minimum. Periodic dimensions
//! wrap positions at neighbor rebuilds (counting images for unwrapped
//! coordinates) and get ghost images of the particles within the neighbor
//! cutoff of each face, so contacts across the boundary are ordinary pairs.

pub mod region;

pub use region::{BoxBounds, Region};

use crate::particles::Particles;

/// Boundary kind of one face.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Face {
    /// `p`
    Periodic,
    /// `f`
    Fixed,
    /// `s`
    Shrink,
    /// `m`
    ShrinkMin,
}

impl Face {
    /// The letter used in scripts and dump headers.
    pub fn letter(self) -> char {
        match self {
            Face::Periodic => 'p',
            Face::Fixed => 'f',
            Face::Shrink => 's',
            Face::ShrinkMin => 'm',
        }
    }
}

/// The margin of a shrink-wrapped face beyond the outermost particle, as a fraction of the
/// initial box length (LAMMPS' `SMALL`).
pub const SHRINK_MARGIN: f64 = 1e-4;

/// The box: bounds (once created) and boundary kinds per face.
#[derive(Clone, Debug)]
pub struct Domain {
    /// Current bounds; `None` before `create_box` / `read_data`.
    pub bounds: Option<BoxBounds>,
    /// Bounds as created (the minimum for `m` faces).
    pub initial: Option<BoxBounds>,
    /// Boundary kinds `[dim][lo, hi]`.
    pub faces: [[Face; 2]; 3],
    /// Number of atom types declared by the box.
    pub ntypes: usize,
}

impl Default for Domain {
    fn default() -> Self {
        Domain {
            bounds: None,
            initial: None,
            faces: [[Face::Periodic; 2]; 3],
            ntypes: 0,
        }
    }
}

/// Result of applying the boundaries at a neighbor rebuild.
#[derive(Clone, Copy, Debug, Default)]
pub struct LostParticles {
    /// How many particles left through a fixed face and were removed.
    pub count: usize,
}

impl Domain {
    /// True if dimension `d` is periodic.
    pub fn periodic(&self, d: usize) -> bool {
        self.faces[d][0] == Face::Periodic
    }

    /// The `ITEM: BOX BOUNDS` flags, e.g. `pp pp ff`.
    pub fn flags(&self) -> String {
        (0..3)
            .map(|d| format!("{}{}", self.faces[d][0].letter(), self.faces[d][1].letter()))
            .collect::<Vec<_>>()
            .join(" ")
    }

    /// Box volume (0 before the box exists).
    pub fn volume(&self) -> f64 {
        self.bounds
            .as_ref()
            .map(|b| (0..3).map(|d| b.hi[d] - b.lo[d]).product())
            .unwrap_or(0.0)
    }

    /// The bounds `b` with their shrink-wrapped faces (`s`, and `m` beyond the initial
    /// box) moved to the extent of the positions `xs` plus a margin of `1e-4` of the
    /// initial box length (LAMMPS' and LIGGGHTS' `small`); `b` itself when there are none.
    pub fn shrink_wrapped(
        &self,
        b: &BoxBounds,
        xs: impl Iterator<Item = [f64; 3]> + Clone,
    ) -> BoxBounds {
        let mut out = b.clone();
        if xs.clone().next().is_none() {
            return out;
        }
        let init = self.initial.as_ref().unwrap_or(b);
        for d in 0..3 {
            for side in 0..2 {
                let face = self.faces[d][side];
                if !matches!(face, Face::Shrink | Face::ShrinkMin) {
                    continue;
                }
                let min = face == Face::ShrinkMin;
                let small = SHRINK_MARGIN * (init.hi[d] - init.lo[d]);
                let coords = xs.clone().map(|x| x[d]);
                if side == 0 {
                    let ext = coords.fold(f64::INFINITY, f64::min) - small;
                    out.lo[d] = if min { ext.min(init.lo[d]) } else { ext };
                } else {
                    let ext = coords.fold(f64::NEG_INFINITY, f64::max) + small;
                    out.hi[d] = if min { ext.max(init.hi[d]) } else { ext };
                }
            }
        }
        out
    }

    /// Wrap owned particles into periodic dimensions, remove those lost through fixed
    /// faces and shrink-wrap `s`/`m` faces. Ghosts must be cleared.
    /// The shrink-wrapped faces' new places are [`Domain::shrink_wrapped`]'s.
    pub fn apply_boundaries(&mut self, p: &mut Particles) -> LostParticles {
        let Some(mut b) = self.bounds.clone() else {
            return LostParticles::default();
        };
        let n = p.nlocal;
        for d in 0..3 {
            if self.periodic(d) {
                for i in 0..n {
                    wrap_periodic(&mut p.x[i][d], &mut p.image[i][d], b.lo[d], b.hi[d]);
                }
            }
        }
        b = self.shrink_wrapped(&b, p.x[..n].iter().copied());
        self.bounds = Some(b.clone());
        // lost through fixed faces
        let mut keep = vec![true; n];
        let mut lost = 0;
        for i in 0..n {
            if self.fixed_face_crossed(&b, &p.x[i]).is_some() {
                keep[i] = false;
                lost += 1;
            }
        }
        if lost > 0 {
            p.retain_local(&keep);
        }
        LostParticles { count: lost }
    }

    /// The first fixed face of the box `b` that the point `x` lies beyond, as (axis, side: 0
    /// low, 1 high); None when it lies inside or beyond only periodic or shrink-wrapped faces.
    pub fn fixed_face_crossed(&self, b: &BoxBounds, x: &[f64; 3]) -> Option<(usize, usize)> {
        (0..3).find_map(|d| {
            if x[d] < b.lo[d] && self.faces[d][0] == Face::Fixed {
                Some((d, 0))
            } else if x[d] > b.hi[d] && self.faces[d][1] == Face::Fixed {
                Some((d, 1))
            } else {
                None
            }
        })
    }

    /// Create ghost images within `cutoff` of each periodic face (corners included).
    pub fn make_ghosts(&self, p: &mut Particles, cutoff: f64) {
        p.clear_ghosts();
        let Some(b) = self.bounds.as_ref() else {
            return;
        };
        for d in 0..3 {
            if !self.periodic(d) {
                continue;
            }
            let len = b.hi[d] - b.lo[d];
            let n = p.len();
            for i in 0..n {
                let x = p.x[i][d];
                // the owner of a ghost, with the accumulated shift
                let (owner, base) = if i < p.nlocal {
                    (i, [0.0; 3])
                } else {
                    (p.ghost_owner[i - p.nlocal], p.ghost_shift[i - p.nlocal])
                };
                if x < b.lo[d] + cutoff {
                    let mut s = base;
                    s[d] += len;
                    p.push_ghost(owner, s);
                }
                if x >= b.hi[d] - cutoff {
                    let mut s = base;
                    s[d] -= len;
                    p.push_ghost(owner, s);
                }
            }
        }
    }
}

/// How many single periods [`wrap_periodic`] adds or takes before it jumps by the
/// whole number of periods at once.
const SINGLE_WRAPS: u32 = 64;

/// Bring coordinate `x` into `[lo, hi)` of a periodic axis, counting the periods in
/// `image`. One period at a time, as LAMMPS' `pbc` and `remap` do (the same bits for the
/// usual case, a particle that crossed a face since the last rebuild, with the same guard
/// against round-off: a position that rounds onto `hi` goes to `lo`); a particle more
/// than [`SINGLE_WRAPS`] periods out (read that way, or faster than a box a step) jumps
/// by the whole number at once. A coordinate that is not a number is left as it is (the
/// run's check of the state reports it).
pub fn wrap_periodic(x: &mut f64, image: &mut i32, lo: f64, hi: f64) {
    let len = hi - lo;
    let mut wraps = 0;
    while *x < lo && wraps < SINGLE_WRAPS {
        *x += len;
        if *x >= hi {
            *x = lo;
        }
        *image = image.saturating_sub(1);
        wraps += 1;
    }
    while *x >= hi && wraps < SINGLE_WRAPS {
        *x -= len;
        *x = x.max(lo);
        *image = image.saturating_add(1);
        wraps += 1;
    }
    if (*x < lo || *x >= hi) && x.is_finite() {
        let periods = ((*x - lo) / len).floor();
        *x = (*x - periods * len).clamp(lo, hi);
        if *x >= hi {
            *x = lo;
        }
        // `as` saturates: an image count beyond i32 is as far as it can say
        *image = image.saturating_add(periods as i32);
    }
}

/// Bring coordinate `x` into `[lo, hi)` of a periodic axis however far out it lies,
/// counting the periods in `image`: LAMMPS' `Domain::remap` (used by `change_box` after
/// its operations): whole periods added while `x < lo`, taken while `x >= hi`, then
/// `x = max(x, lo)` (a position that rounds below `lo` on the way down). Unlike
/// [`wrap_periodic`] (LAMMPS' `pbc`), a position that rounds onto `hi` after an
/// addition is taken down again. A particle more than [`SINGLE_WRAPS`] periods out
/// jumps by the whole number at once; a coordinate that is not finite is left alone.
pub fn remap_periodic(x: &mut f64, image: &mut i32, lo: f64, hi: f64) {
    if !x.is_finite() {
        return;
    }
    let period = hi - lo;
    let far = SINGLE_WRAPS as f64 * period;
    if *x < lo - far || *x >= hi + far {
        let periods = ((*x - lo) / period).floor();
        *x -= periods * period;
        // `as` saturates: an image count beyond i32 is as far as it can say
        *image = image.saturating_add(periods as i32);
    }
    while *x < lo {
        *x += period;
        *image = image.saturating_sub(1);
    }
    while *x >= hi {
        *x -= period;
        *image = image.saturating_add(1);
    }
    *x = x.max(lo);
}

/// The box `b` as LIGGGHTS prints it: `orthogonal box = (xlo ylo zlo) to (xhi yhi zhi)`,
/// with `%g` numbers.
pub fn box_line(b: &BoxBounds) -> String {
    let g = |v: &[f64; 3]| v.map(crate::simulation::fmt_g6).join(" ");
    format!("orthogonal box = ({}) to ({})", g(&b.lo), g(&b.hi))
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::particles::NewParticle;

    #[test]
    fn a_periodic_coordinate_is_wrapped_by_as_many_periods_as_it_lies_out() {
        let wrapped = |x: f64| {
            let (mut x, mut image) = (x, 0);
            wrap_periodic(&mut x, &mut image, -0.05, 0.05);
            (x, image)
        };
        // one period: the bits of one addition, as LAMMPS' pbc
        assert_eq!(wrapped(0.06), (0.06 - 0.1, 1));
        assert_eq!(wrapped(-0.0625), (-0.0625 + 0.1, -1));
        assert_eq!(wrapped(0.01), (0.01, 0));
        // several periods, one at a time
        let (x, image) = wrapped(0.5);
        assert!((-0.05..0.05).contains(&x) && (x - 0.0).abs() < 1e-12, "{x}");
        assert_eq!(image, 5);
        let (x, image) = wrapped(-0.74);
        assert!((x - 0.06 + 0.1).abs() < 1e-12, "{x}");
        assert_eq!(image, -7);
        // far out: at once
        let (x, image) = wrapped(1.0e6 + 0.02);
        assert!((-0.05..0.05).contains(&x), "{x}");
        assert_eq!(image, 10_000_000);
        // not a number, or infinite: left for the state check
        assert!(wrapped(f64::NAN).0.is_nan());
        assert_eq!(wrapped(f64::INFINITY).0, f64::INFINITY);
    }

    #[test]
    fn periodic_wrap_and_ghosts() {
        let mut dom = Domain {
            bounds: Some(BoxBounds {
                lo: [0.0; 3],
                hi: [1.0; 3],
            }),
            ..Default::default()
        };
        dom.faces[2] = [Face::Fixed; 2];
        dom.initial = dom.bounds.clone();
        let mut p = Particles::default();
        for (t, x) in [
            (1, [1.05, 0.5, 0.5]),
            (2, [0.02, 0.02, 0.5]),
            (3, [0.5, 0.5, 1.5]),
        ] {
            p.push_local(
                NewParticle {
                    tag: t,
                    kind: 1,
                    radius: 0.01,
                    density: 1.0,
                    x,
                    v: [0.0; 3],
                    omega: [0.0; 3],
                },
                1,
            );
        }
        let lost = dom.apply_boundaries(&mut p);
        assert_eq!(lost.count, 1);
        assert!((p.x[0][0] - 0.05).abs() < 1e-12);
        assert_eq!(p.image[0][0], 1);
        dom.make_ghosts(&mut p, 0.1);
        // particle 1 (x=0.05): one x ghost; particle 2 (0.02,0.02): x, y and corner ghosts
        assert_eq!(p.nghost(), 1 + 3);
    }

    #[test]
    fn remap_takes_a_coordinate_back_however_far_and_counts_the_periods() {
        let remapped = |x: f64| {
            let (mut x, mut image) = (x, 0);
            remap_periodic(&mut x, &mut image, 0.0, 0.1);
            (x, image)
        };
        assert_eq!(remapped(0.05), (0.05, 0));
        assert_eq!(remapped(0.13), (0.13 - 0.1, 1));
        assert_eq!(remapped(-0.02), (-0.02 + 0.1, -1));
        let (x, image) = remapped(0.35);
        assert!((x - 0.05).abs() < 1e-12 && image == 3, "{x} {image}");
        let (x, image) = remapped(-1.0e5 + 0.01);
        assert!(
            (0.0..0.1).contains(&x) && image == -1_000_000,
            "{x} {image}"
        );
        assert!(remapped(f64::NAN).0.is_nan());
        assert_eq!(remapped(f64::INFINITY), (f64::INFINITY, 0));
    }
}
