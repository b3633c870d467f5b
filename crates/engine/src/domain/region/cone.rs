//! `region ID cone dim c1 c2 radlo radhi lo hi`: an axis-aligned truncated cone.
//!
//! The axis runs along `dim` through `c1 c2` (the two other dimensions in
//! increasing order, as for `cylinder`); the radius grows linearly from `radlo`
//! at `lo` to `radhi` at `hi`. Either radius (not both) may be 0.
//!
//! Membership is LIGGGHTS 3.8.0's `RegCone::inside`, term by term so that points
//! on the surface come out the same: with `d = sqrt(d1^2 + d2^2)` the distance
//! from the axis and `r(t) = radlo + (t - lo)(radhi - radlo)/(hi - lo)`, the point
//! is inside when `d <= r(t)` and `lo <= t <= hi`.
//!
//! Distances work in the meridian half-plane `(d, t)`, where the cone is the
//! trapezoid `(0,lo) (radlo,lo) (radhi,hi) (0,hi)` (the closest surface point of
//! a solid of revolution lies in the point's own meridian plane). Inside, the
//! frustum is convex, so the depth is the least distance to its three face
//! lines: `t - lo`, `hi - t` and `(r(t) - d) cos(a)` with
//! `cos(a) = (hi - lo)/sqrt((hi - lo)^2 + (radhi - radlo)^2)`. Outside, it is the
//! distance to the trapezoid's edges. Both are exact.
//!
//! Volume `pi (hi - lo)(radlo^2 + radlo radhi + radhi^2)/3`.

use super::geom::segment_distance_2d;
use super::{others, range, BoxBounds};
use crate::error::Result;
use crate::script::Args;

/// A truncated cone along a box axis.
#[derive(Clone, Debug, PartialEq)]
pub struct Cone {
    /// The dimension of the axis (0, 1, 2).
    pub axis: usize,
    /// Axis position in the lower of the two other dimensions.
    pub c1: f64,
    /// Axis position in the higher of the two other dimensions.
    pub c2: f64,
    /// Radius at `lo`.
    pub radius_lo: f64,
    /// Radius at `hi`.
    pub radius_hi: f64,
    /// Lower end along the axis.
    pub lo: f64,
    /// Upper end along the axis.
    pub hi: f64,
}

impl Cone {
    /// Parse the arguments after `cone`.
    pub fn parse(args: &mut Args, bounds: Option<&BoxBounds>) -> Result<Cone> {
        let axis = super::axis_word(args, "cone axis")?;
        let c1 = args.f64("cone c1")?;
        let c2 = args.f64("cone c2")?;
        let radius_lo = cone_radius(args, "cone radlo")?;
        let radius_hi = cone_radius(args, "cone radhi")?;
        if radius_lo == 0.0 && radius_hi == 0.0 {
            return Err(args.error_last("cone radlo and radhi cannot both be 0"));
        }
        let at_lo = args.peek().cloned();
        let [lo, hi] = range(args, "cone ", axis, bounds)?;
        if !lo.is_finite() || !hi.is_finite() {
            let at = if lo.is_finite() {
                args.last().clone()
            } else {
                at_lo.unwrap_or_else(|| args.last().clone())
            };
            let msg = "INF bounds are not supported for a cone by granroast (LIGGGHTS puts such an end 1e20 away): give a number or EDGE";
            return Err(crate::error::InputError::at(at.span, msg));
        }
        if hi == lo {
            return Err(args.error_last(format!("cone hi ({hi}) must be above cone lo ({lo})")));
        }
        Ok(Cone {
            axis,
            c1,
            c2,
            radius_lo,
            radius_hi,
            lo,
            hi,
        })
    }

    /// `(d, t)`: distance from the axis and position along it (as LIGGGHTS computes them).
    fn meridian(&self, p: [f64; 3]) -> (f64, f64) {
        let (i, j) = others(self.axis);
        let (del1, del2) = (p[i] - self.c1, p[j] - self.c2);
        ((del1 * del1 + del2 * del2).sqrt(), p[self.axis])
    }

    /// The radius at axial position `t`.
    fn radius_at(&self, t: f64) -> f64 {
        self.radius_lo + (t - self.lo) * (self.radius_hi - self.radius_lo) / (self.hi - self.lo)
    }

    /// Whether `p` is in the closed cone.
    pub fn contains(&self, p: [f64; 3]) -> bool {
        let (d, t) = self.meridian(p);
        d <= self.radius_at(t) && t >= self.lo && t <= self.hi
    }

    /// Distance to the surface, negative inside (see the module doc).
    pub fn signed_distance(&self, p: [f64; 3]) -> f64 {
        let (d, t) = self.meridian(p);
        let (h, dr) = (self.hi - self.lo, self.radius_hi - self.radius_lo);
        if self.contains(p) {
            let lateral = (self.radius_at(t) - d) * h / h.hypot(dr);
            let depth = (t - self.lo).min(self.hi - t).min(lateral);
            return -depth.max(0.0);
        }
        let q = [d, t];
        let corners = [
            [0.0, self.lo],
            [self.radius_lo, self.lo],
            [self.radius_hi, self.hi],
            [0.0, self.hi],
        ];
        (0..3)
            .map(|k| segment_distance_2d(q, corners[k], corners[k + 1]))
            .fold(f64::INFINITY, f64::min)
    }

    /// Bounding box: the larger radius around the axis.
    pub fn bounds(&self) -> BoxBounds {
        let (i, j) = others(self.axis);
        let r = self.radius_lo.max(self.radius_hi);
        let mut b = BoxBounds::new([self.lo; 3], [self.hi; 3]);
        (b.lo[i], b.hi[i]) = (self.c1 - r, self.c1 + r);
        (b.lo[j], b.hi[j]) = (self.c2 - r, self.c2 + r);
        b
    }

    /// Volume of the frustum.
    pub fn volume(&self) -> f64 {
        let (a, b) = (self.radius_lo, self.radius_hi);
        std::f64::consts::PI * (self.hi - self.lo) * (a * a + a * b + b * b) / 3.0
    }
}

/// A cone radius: zero or positive (variables are not supported).
fn cone_radius(args: &mut Args, what: &str) -> Result<f64> {
    if let Some(v) = args.peek_str().filter(|s| s.starts_with("v_")) {
        let msg = format!("a variable {what} ({v}) is not supported: LIGGGHTS takes a number here");
        return Err(args.error_next(msg));
    }
    args.f64_where(what, "zero or positive", |r| r >= 0.0)
}
