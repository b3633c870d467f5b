//! `region ID wedge axis dim center c1 c2 radius r bounds lo hi angle0 a0 angle a`:
//! a sector of a finite cylinder (LIGGGHTS 3.8.0's `RegWedge`).
//!
//! The keywords are obligatory, in this order. In the plane across the axis the
//! wedge uses the coordinates `(u, v)` = `(y - c1, z - c2)` for axis `x`,
//! `(z - c1, x - c2)` for `y` and `(x - c1, y - c2)` for `z` (so `c1` is the
//! y, z, x coordinate of the axis for `dim` = x, y, z). The sector starts at the
//! angle `a0` (degrees, measured from the `u` axis towards `v`) and spans `a`
//! degrees (5 to 360; LIGGGHTS refuses less than 5).
//!
//! Membership follows LIGGGHTS term by term: `lo <= t <= hi`, `u^2 + v^2 <= r^2`
//! and, with the face normals `n1 = (sin a1, -cos a1)`, `n2 = (-sin a2, cos a2)`
//! (`a1 = a0 pi/180`, `a2 = a1 + a pi/180`) and `s_k = n_k . (u, v)`: for
//! `a <= 180` both `s_k <= 0`, above 180 not both `s_k > 0`.
//!
//! Distances: inside, the least of `t - lo`, `hi - t`, `r - sqrt(u^2+v^2)` and the
//! distances to the two flat faces (`-s_k` for a convex wedge; for a wider one the
//! distance to the face's half-plane): exact. Outside, a lower bound (the largest
//! of the distances to the slab, the cylinder and the angular sector), which
//! makes `side out` insertion tests slightly strict near edges.
//!
//! The bounding box is exact (the centre, the two face ends and every multiple
//! of 90 degrees between them); LIGGGHTS's own loop can miss or add quadrants.
//! Volume `(a pi/360) r^2 (hi - lo)`.

use super::{range, BoxBounds};
use crate::error::{InputError, Result};
use crate::script::Args;
use std::f64::consts::PI;

/// A sector of a cylinder.
#[derive(Clone, Debug, PartialEq)]
pub struct Wedge {
    /// The dimension of the axis (0, 1, 2).
    pub axis: usize,
    /// Centre coordinate along the plane's `u` direction.
    pub c1: f64,
    /// Centre coordinate along the plane's `v` direction.
    pub c2: f64,
    /// Cylinder radius.
    pub radius: f64,
    /// Lower end along the axis (may be infinite).
    pub lo: f64,
    /// Upper end along the axis (may be infinite).
    pub hi: f64,
    /// Start angle (radians).
    pub angle1: f64,
    /// Opening angle (radians).
    pub dang: f64,
    normal1: [f64; 2],
    normal2: [f64; 2],
}

/// The dimensions of `(u, v)` for each axis.
fn plane_dims(axis: usize) -> (usize, usize) {
    [(1, 2), (2, 0), (0, 1)][axis]
}

/// Read the obligatory keyword `key`.
fn keyword(args: &mut Args, key: &str) -> Result<()> {
    let w = args.word(&format!("keyword '{key}' of region wedge"))?;
    if w.text != key {
        let msg = format!(
            "expected keyword '{key}' of region wedge, found '{}'",
            w.text
        );
        return Err(InputError::at(w.span.clone(), msg));
    }
    Ok(())
}

impl Wedge {
    /// Parse the arguments after `wedge`.
    pub fn parse(args: &mut Args, bounds: Option<&BoxBounds>) -> Result<Wedge> {
        keyword(args, "axis")?;
        let axis = super::axis_word(args, "wedge axis")?;
        keyword(args, "center")?;
        let c1 = args.f64("wedge center c1")?;
        let c2 = args.f64("wedge center c2")?;
        keyword(args, "radius")?;
        let radius = super::radius(args, "wedge radius")?;
        keyword(args, "bounds")?;
        let [lo, hi] = range(args, "wedge ", axis, bounds)?;
        keyword(args, "angle0")?;
        let a0 = args.f64("wedge angle0 (degrees)")?;
        keyword(args, "angle")?;
        let a = args.f64_where("wedge angle (degrees)", "from 5 to 360", |a| {
            (5.0..=360.0).contains(&a)
        })?;
        Ok(Wedge::new(axis, [c1, c2], radius, [lo, hi], a0, a))
    }

    /// The wedge from its axis, centre, radius, bounds and angles in degrees.
    pub fn new(axis: usize, c: [f64; 2], radius: f64, lohi: [f64; 2], a0: f64, a: f64) -> Wedge {
        let angle1 = a0 * PI / 180.0;
        let dang = a * PI / 180.0;
        let angle2 = angle1 + dang;
        Wedge {
            axis,
            c1: c[0],
            c2: c[1],
            radius,
            lo: lohi[0],
            hi: lohi[1],
            angle1,
            dang,
            normal1: [angle1.sin(), -angle1.cos()],
            normal2: [-angle2.sin(), angle2.cos()],
        }
    }

    /// `(t, u, v)` of `p`.
    fn coords(&self, p: [f64; 3]) -> (f64, [f64; 2]) {
        let (i, j) = plane_dims(self.axis);
        (p[self.axis], [p[i] - self.c1, p[j] - self.c2])
    }

    /// `(s1, s2)`: the projections on the face normals.
    fn sides(&self, d: [f64; 2]) -> (f64, f64) {
        let dot = |n: [f64; 2]| n[0] * d[0] + n[1] * d[1];
        (dot(self.normal1), dot(self.normal2))
    }

    /// Whether `p` is in the closed wedge.
    pub fn contains(&self, p: [f64; 3]) -> bool {
        let (t, d) = self.coords(p);
        if t < self.lo || t > self.hi {
            return false;
        }
        if d[0] * d[0] + d[1] * d[1] > self.radius * self.radius {
            return false;
        }
        let (s1, s2) = self.sides(d);
        if self.dang <= PI {
            !(s1 > 0.0 || s2 > 0.0)
        } else {
            !(s1 > 0.0 && s2 > 0.0)
        }
    }

    /// Distance to the surface, negative inside (see the module doc).
    pub fn signed_distance(&self, p: [f64; 3]) -> f64 {
        let (t, d) = self.coords(p);
        let rr = d[0].hypot(d[1]);
        let (s1, s2) = self.sides(d);
        let convex = self.dang <= PI;
        if self.contains(p) {
            let face = |s: f64, angle: f64| {
                let along = d[0] * angle.cos() + d[1] * angle.sin();
                if convex || along >= 0.0 {
                    s.abs()
                } else {
                    rr
                }
            };
            let f1 = face(s1, self.angle1);
            let f2 = face(s2, self.angle1 + self.dang);
            let depth = (t - self.lo).min(self.hi - t).min(self.radius - rr);
            return -depth.min(f1).min(f2).max(0.0);
        }
        let angular = if convex {
            s1.max(s2).max(0.0)
        } else {
            s1.max(0.0).min(s2.max(0.0))
        };
        (self.lo - t)
            .max(t - self.hi)
            .max(rr - self.radius)
            .max(angular)
            .max(0.0)
    }

    /// Exact bounding box (infinite along the axis when a bound is `INF`).
    pub fn bounds(&self) -> BoxBounds {
        let angle2 = self.angle1 + self.dang;
        let (mut umin, mut umax, mut vmin, mut vmax) = (0.0f64, 0.0f64, 0.0f64, 0.0f64);
        let mut take = |phi: f64| {
            umin = umin.min(phi.cos());
            umax = umax.max(phi.cos());
            vmin = vmin.min(phi.sin());
            vmax = vmax.max(phi.sin());
        };
        take(self.angle1);
        take(angle2);
        let quarter = PI / 2.0;
        let mut k = (self.angle1 / quarter).ceil();
        // at most five multiples of 90 degrees lie in the wedge's 360 or fewer; a start
        // angle so large that `k + 1 == k` (about 1e18 degrees) takes the whole circle
        let mut passes = 0;
        while k * quarter <= angle2 {
            // exact extremes at the multiples of 90 degrees
            let n = (k as i64).rem_euclid(4);
            take([0.0, quarter, PI, 3.0 * quarter][n as usize]);
            k += 1.0;
            passes += 1;
            if passes > 5 {
                [0.0, quarter, PI, 3.0 * quarter]
                    .into_iter()
                    .for_each(&mut take);
                break;
            }
        }
        let r = self.radius;
        let (i, j) = plane_dims(self.axis);
        let mut b = BoxBounds::new([self.lo; 3], [self.hi; 3]);
        (b.lo[i], b.hi[i]) = (self.c1 + r * umin, self.c1 + r * umax);
        (b.lo[j], b.hi[j]) = (self.c2 + r * vmin, self.c2 + r * vmax);
        b
    }

    /// Volume of the sector.
    pub fn volume(&self) -> f64 {
        0.5 * self.dang * self.radius * self.radius * (self.hi - self.lo)
    }
}
