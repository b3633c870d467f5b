//! `region ID prism xlo xhi ylo yhi zlo zhi xy xz yz`: a parallelepiped.
//!
//! Its origin is `(xlo, ylo, zlo)` and its edge vectors are `A = (xhi - xlo, 0, 0)`,
//! `B = (xy, yhi - ylo, 0)` and `C = (xz, yz, zhi - zlo)` (the LAMMPS triclinic
//! convention). A point is inside when its tilt coordinates
//! `(a, b, c) = H^-1 (x - lo)`, with `H = [A B C]` upper triangular, all lie in
//! `[0, 1]`; `H^-1` is formed entry by entry as LIGGGHTS 3.8.0's `RegPrism`
//! forms it, so points on the faces come out the same.
//!
//! `INF` bounds become `-1e20`/`+1e20` as in LIGGGHTS (the region then has no
//! bounding box); a non-zero tilt cannot involve a dimension that is `INF` at
//! both ends. Every `hi` must be above its `lo`.
//!
//! Inside, the depth is the least distance to the six face planes (the
//! prism is convex: exact); outside, the distance is the least distance to the
//! twelve triangles of its faces (exact). Volume `(xhi-xlo)(yhi-ylo)(zhi-zlo)`.

use super::geom::{cross, dot, norm, sub, triangle_distance, V3};
use super::{range, BoxBounds};
use crate::error::{InputError, Result};
use crate::script::Args;

/// LIGGGHTS's stand-in for an infinite bound.
const BIG: f64 = 1.0e20;

/// A parallelepiped.
#[derive(Clone, Debug, PartialEq)]
pub struct Prism {
    /// Lower corner of the untilted box (`INF` as `-1e20`).
    pub lo: V3,
    /// Upper corner of the untilted box (`INF` as `1e20`).
    pub hi: V3,
    /// Tilt factors `xy xz yz`.
    pub tilt: V3,
    /// Whether a bound was `INF`.
    pub unbounded: bool,
    /// The upper triangular `H^-1` (row-major; the lower part is zero).
    hinv: [[f64; 3]; 3],
    /// The eight corners, x varying fastest, then y, then z.
    corners: [V3; 8],
    /// Inward unit normals: bottom, top, front, back, left, right.
    faces: [V3; 6],
}

/// The corners of each face's two triangles (LIGGGHTS's order).
const TRIANGLES: [[usize; 3]; 12] = [
    [0, 1, 3],
    [0, 3, 2],
    [4, 7, 5],
    [4, 6, 7],
    [0, 4, 5],
    [0, 5, 1],
    [2, 7, 6],
    [2, 3, 7],
    [2, 6, 4],
    [2, 4, 0],
    [1, 5, 7],
    [1, 7, 3],
];

impl Prism {
    /// Parse the arguments after `prism`.
    pub fn parse(args: &mut Args, bounds: Option<&BoxBounds>) -> Result<Prism> {
        let (mut lo, mut hi) = ([0.0; 3], [0.0; 3]);
        let mut unbounded = false;
        let mut both_inf = [false; 3];
        for (k, d) in ["x", "y", "z"].iter().enumerate() {
            let [l, h] = range(args, d, k, bounds)?;
            if h == l {
                return Err(args.error_last(format!("prism needs {d}hi > {d}lo, found both {l}")));
            }
            unbounded |= !l.is_finite() || !h.is_finite();
            both_inf[k] = !l.is_finite() && !h.is_finite();
            lo[k] = l.max(-BIG);
            hi[k] = h.min(BIG);
        }
        let mut tilt = [0.0; 3];
        for (t, (name, dims)) in [("xy", [0, 1]), ("xz", [0, 2]), ("yz", [1, 2])]
            .iter()
            .enumerate()
        {
            tilt[t] = args.f64(&format!("prism tilt {name}"))?;
            if let Some(&k) = dims.iter().find(|&&k| both_inf[k] && tilt[t] != 0.0) {
                let d = ["x", "y", "z"][k];
                let msg =
                    format!("a non-zero {name} tilt needs a finite {d}lo or {d}hi, both are INF");
                return Err(InputError::at(args.last().span.clone(), msg));
            }
        }
        Ok(Prism::new(lo, hi, tilt, unbounded))
    }

    /// The prism from its untilted box and tilt factors.
    pub fn new(lo: V3, hi: V3, tilt: V3, unbounded: bool) -> Prism {
        let [xy, xz, yz] = tilt;
        let h = [hi[0] - lo[0], hi[1] - lo[1], hi[2] - lo[2]];
        let mut hinv = [[0.0; 3]; 3];
        hinv[0][0] = 1.0 / h[0];
        hinv[0][1] = -xy / (h[0] * h[1]);
        hinv[0][2] = (xy * yz - xz * h[1]) / (h[0] * h[1] * h[2]);
        hinv[1][1] = 1.0 / h[1];
        hinv[1][2] = -yz / (h[1] * h[2]);
        hinv[2][2] = 1.0 / h[2];
        let (a, b, c) = ([h[0], 0.0, 0.0], [xy, h[1], 0.0], [xz, yz, h[2]]);
        let mut corners = [[0.0; 3]; 8];
        for (n, corner) in corners.iter_mut().enumerate() {
            for k in 0..3 {
                let mut v = lo[k];
                if n & 1 != 0 {
                    v += a[k];
                }
                if n & 2 != 0 {
                    v += b[k];
                }
                if n & 4 != 0 {
                    v += c[k];
                }
                corner[k] = v;
            }
        }
        let unit = |v: V3| {
            let inv = 1.0 / norm(v);
            v.map(|x| x * inv)
        };
        let faces = [
            unit(cross(a, b)),
            unit(cross(b, a)),
            unit(cross(c, a)),
            unit(cross(a, c)),
            unit(cross(b, c)),
            unit(cross(c, b)),
        ];
        Prism {
            lo,
            hi,
            tilt,
            unbounded,
            hinv,
            corners,
            faces,
        }
    }

    /// Whether `p` is in the closed prism.
    pub fn contains(&self, p: V3) -> bool {
        let (m, lo) = (&self.hinv, self.lo);
        let a = m[0][0] * (p[0] - lo[0]) + m[0][1] * (p[1] - lo[1]) + m[0][2] * (p[2] - lo[2]);
        let b = m[1][1] * (p[1] - lo[1]) + m[1][2] * (p[2] - lo[2]);
        let c = m[2][2] * (p[2] - lo[2]);
        (0.0..=1.0).contains(&a) && (0.0..=1.0).contains(&b) && (0.0..=1.0).contains(&c)
    }

    /// Distance to the surface, negative inside (see the module doc).
    pub fn signed_distance(&self, p: V3) -> f64 {
        if self.contains(p) {
            let depth = (0..6)
                .map(|f| {
                    let corner = self.corners[if f % 2 == 1 { 7 } else { 0 }];
                    dot(sub(p, corner), self.faces[f])
                })
                .fold(f64::INFINITY, f64::min);
            return -depth.max(0.0);
        }
        TRIANGLES
            .iter()
            .map(|t| {
                triangle_distance(
                    p,
                    self.corners[t[0]],
                    self.corners[t[1]],
                    self.corners[t[2]],
                )
            })
            .fold(f64::INFINITY, f64::min)
    }

    /// Bounding box (LIGGGHTS's extent), infinite when a bound was `INF`.
    pub fn bounds(&self) -> BoxBounds {
        if self.unbounded {
            return BoxBounds::new([-f64::INFINITY; 3], [f64::INFINITY; 3]);
        }
        let [xy, xz, yz] = self.tilt;
        let (lo, hi) = (self.lo, self.hi);
        let xlo = lo[0].min(lo[0] + xy);
        let xhi = hi[0].max(hi[0] + xy);
        BoxBounds::new(
            [xlo.min(xlo + xz), lo[1].min(lo[1] + yz), lo[2]],
            [xhi.max(xhi + xz), hi[1].max(hi[1] + yz), hi[2]],
        )
    }

    /// Volume (infinite when a bound was `INF`).
    pub fn volume(&self) -> f64 {
        if self.unbounded {
            return f64::INFINITY;
        }
        (0..3).map(|k| self.hi[k] - self.lo[k]).product()
    }
}
