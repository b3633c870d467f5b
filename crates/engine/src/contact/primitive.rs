//! Geometry of the primitive walls of `fix wall/gran ... primitive type T
//! xplane|yplane|zplane POS` and `xcylinder|ycylinder|zcylinder R C1 C2`, as
//! LIGGGHTS 3.8.0 computes it (`primitive_wall_definitions.h`, the wall
//! part of `fix_wall_gran.cpp`).
//!
//! For a particle at `x` with radius `R` the wall returns a signed gap
//! `g = distance - R` and the vector `delta` from the closest wall point to
//! the centre; the particle touches when `g <= 0` (inclusive, unlike the
//! strict `rsq < (R_i + R_j)^2` of pairs) and the contact model gets
//! `overlap = -g`. Planes:
//!
//! ```text
//! delta = (x_a - POS) e_a,   g = |x_a - POS| - R        (a the plane's axis)
//! ```
//!
//! Cylinders about axis `a` with centre `(C1, C2)` in the two other
//! coordinates, taken in cyclic order after `a` (xcylinder: y, z;
//! ycylinder: **z, x**; zcylinder: x, y), `d` the offset from the axis and
//! `rho = |d|`:
//!
//! ```text
//! inside  (rho <= R_c): g = R_c - rho - R,  delta = -d (R_c - rho)/rho
//! outside (rho >  R_c): g = rho - R_c - R,  delta =  d (rho - R_c)/rho
//! ```
//!
//! A particle within `1e-13` of a cylinder's axis gets `g = 0` and
//! `delta = 0` from LIGGGHTS, i.e. a "contact" with a zero normal, which
//! with model hooke gives a spurious tangential damping force. LIGGGHTS only
//! evaluates it if the particle is in the wall's neighbour list, which for a
//! particle on the axis needs a cylinder narrower than `R + skin`; in every
//! other geometry the particle is not listed and feels nothing (this happens
//! in the `walls` reference case at step 0). [`PrimitiveWall::resolve`]
//! returns LIGGGHTS' values; [`PrimitiveWall::contact`] reports no contact
//! on the axis, which is what LIGGGHTS does unless the cylinder is that
//! narrow. Each formula keeps LIGGGHTS' rounding, including the sign flip it
//! applies to `delta` (so a zero component is `-0.0`).
//!
//! `shear DIM V` gives the wall a velocity: `V` along DIM for planes and for
//! a cylinder sheared along its own axis; a cylinder sheared along another
//! axis rotates instead, with velocity `(V e_a) x rdist` where `rdist` is the
//! radial offset LIGGGHTS' `calcRadialDistance` returns (for ycylinder it
//! places the z offset in x and the x offset in z, which is reproduced).
//!
//! The caller must zero a particle's wall history whenever it is within the
//! wall's neighbour list but `g > 0`. LIGGGHTS builds that list at every
//! re-neighbouring ([`PrimitiveWall::near`], threshold = skin).

/// A primitive wall.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum PrimitiveWall {
    /// Plane normal to axis `axis` (0 = x) at `position`.
    Plane {
        /// 0, 1 or 2.
        axis: usize,
        /// Coordinate of the plane.
        position: f64,
    },
    /// Cylinder about axis `axis` through `(c1, c2)`.
    Cylinder {
        /// 0, 1 or 2.
        axis: usize,
        /// Cylinder radius.
        radius: f64,
        /// Centre coordinate along `(axis + 1) % 3`.
        c1: f64,
        /// Centre coordinate along `(axis + 2) % 3`.
        c2: f64,
    },
}

impl PrimitiveWall {
    /// The wall style as written in scripts (`zplane`, `xcylinder`, ...).
    pub fn style(&self) -> String {
        let (axis, kind) = match self {
            PrimitiveWall::Plane { axis, .. } => (*axis, "plane"),
            PrimitiveWall::Cylinder { axis, .. } => (*axis, "cylinder"),
        };
        format!("{}{kind}", ["x", "y", "z"][axis])
    }

    /// The signed gap `distance - R` and the wall-to-centre vector, with
    /// LIGGGHTS' rounding (see the module doc).
    #[inline]
    pub fn resolve(&self, x: [f64; 3], r: f64) -> (f64, [f64; 3]) {
        // `d` is the vector LIGGGHTS' primitive returns (centre to wall); it is negated
        // at the end, as fix wall/gran does. Its components are picked per axis rather
        // than stored at a computed index: read back whole, values stored one by one at
        // a run-time index could not be forwarded from the stores (a tenth of the walls'
        // time went into that stall)
        let pick = |at: [(usize, f64); 2]| -> [f64; 3] {
            std::array::from_fn(|k| {
                if k == at[0].0 {
                    at[0].1
                } else if k == at[1].0 {
                    at[1].1
                } else {
                    0.0
                }
            })
        };
        let (gap, d) = match *self {
            PrimitiveWall::Plane { axis, position } => {
                let p = x[axis];
                let gap = if p > position {
                    p - position - r
                } else {
                    position - p - r
                };
                (gap, pick([(axis, position - p), (3, 0.0)]))
            }
            PrimitiveWall::Cylinder {
                axis,
                radius,
                c1,
                c2,
            } => {
                let (ay, az) = ((axis + 1) % 3, (axis + 2) % 3);
                let dy = x[ay] - c1;
                let dz = x[az] - c2;
                let dist = (dy * dy + dz * dz).sqrt();
                if comp_zero(dist) {
                    return (0.0, [-0.0; 3]);
                }
                if dist > radius {
                    let fact = (dist - radius) / dist;
                    let d = pick([(ay, -dy * fact), (az, -dz * fact)]);
                    (dist - radius - r, d)
                } else {
                    let fact = (radius - dist) / dist;
                    (radius - dist - r, pick([(ay, dy * fact), (az, dz * fact)]))
                }
            }
        };
        (gap, [-d[0], -d[1], -d[2]])
    }

    /// `Some((delta, overlap))` if the particle touches the wall (gap <= 0),
    /// `None` otherwise and for a particle on a cylinder's axis (see the
    /// module doc).
    #[inline]
    pub fn contact(&self, x: [f64; 3], r: f64) -> Option<([f64; 3], f64)> {
        let (gap, delta) = self.resolve(x, r);
        let on_axis = matches!(self, PrimitiveWall::Cylinder { .. }) && delta == [0.0; 3];
        if gap <= 0.0 && !on_axis {
            Some((delta, -gap))
        } else {
            None
        }
    }

    /// The cylinder axis, `None` for planes.
    pub fn axis(&self) -> Option<usize> {
        match self {
            PrimitiveWall::Plane { .. } => None,
            PrimitiveWall::Cylinder { axis, .. } => Some(*axis),
        }
    }

    /// Wall velocity at a particle at `x` for `shear DIM V` (`dim` 0-based).
    #[inline]
    pub fn shear_velocity(&self, dim: usize, v: f64, x: [f64; 3]) -> [f64; 3] {
        match *self {
            PrimitiveWall::Cylinder { axis, c1, c2, .. } if axis != dim => {
                let mut w = [0.0; 3];
                w[axis] = v;
                let rd = match axis {
                    0 => [0.0, x[1] - c1, x[2] - c2],
                    1 => [x[2] - c1, 0.0, x[0] - c2],
                    _ => [x[0] - c1, x[1] - c2, 0.0],
                };
                [
                    w[1] * rd[2] - w[2] * rd[1],
                    w[2] * rd[0] - w[0] * rd[2],
                    w[0] * rd[1] - w[1] * rd[0],
                ]
            }
            _ => {
                let mut w = [0.0; 3];
                w[dim] = v;
                w
            }
        }
    }

    /// LIGGGHTS' neighbour-list test for the wall (threshold = skin).
    pub fn near(&self, x: [f64; 3], r: f64, threshold: f64) -> bool {
        match *self {
            PrimitiveWall::Plane { axis, position } => (x[axis] - position).abs() <= r + threshold,
            // LIGGGHTS tests `dMax < d || -dMax < d` with `d = rho - R_c`,
            // which lists every particle outside the cylinder and those
            // inside within `R + threshold` of the wall.
            PrimitiveWall::Cylinder {
                axis,
                radius,
                c1,
                c2,
            } => {
                let dy = x[(axis + 1) % 3] - c1;
                let dz = x[(axis + 2) % 3] - c2;
                let d = (dy * dy + dz * dz).sqrt() - radius;
                let dmax = r + threshold;
                dmax < d || -dmax < d
            }
        }
    }
}

/// `MathExtraLiggghts::compDouble(x, 0.0)` with its default precision.
#[inline(always)]
fn comp_zero(x: f64) -> bool {
    x == 0.0 || (x < 1e-13 && x > -1e-13)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn plane_above_and_below() {
        let w = PrimitiveWall::Plane {
            axis: 2,
            position: 0.0,
        };
        let (g, d) = w.resolve([0.1, 0.2, 0.0049], 0.005);
        assert!((g + 0.0001).abs() < 1e-15);
        assert_eq!(d[2], 0.0049);
        assert!(d[0] == 0.0 && d[0].is_sign_negative());
        let (delta, overlap) = w.contact([0.0, 0.0, -0.0049], 0.005).unwrap();
        assert_eq!(delta[2], -0.0049);
        assert!(overlap > 0.0);
        assert!(w.contact([0.0, 0.0, 0.0051], 0.005).is_none());
        assert_eq!(w.style(), "zplane");
    }

    #[test]
    fn cylinder_inside_and_outside() {
        let w = PrimitiveWall::Cylinder {
            axis: 2,
            radius: 0.04,
            c1: 0.0,
            c2: 0.0,
        };
        // inside, near the wall at +x: delta points inward (-x)
        let (g, d) = w.resolve([0.0351, 0.0, 0.05], 0.005);
        assert!(g < 0.0);
        assert!((d[0] + (0.04 - 0.0351)).abs() < 1e-15 && d[2] == 0.0);
        // outside: delta points outward
        let (g, d) = w.resolve([0.0, -0.0449, 0.0], 0.005);
        assert!(g < 0.0 && d[1] < 0.0);
        // ycylinder centre is (z, x)
        let y = PrimitiveWall::Cylinder {
            axis: 1,
            radius: 0.04,
            c1: 0.01,
            c2: 0.0,
        };
        let (g, d) = y.resolve([0.0, 0.0, 0.01], 0.005);
        assert_eq!(
            (g, d),
            (0.0, [0.0; 3]),
            "on the axis: touching with a zero normal"
        );
        let (g, d) = y.resolve([0.02, 0.0, 0.01], 0.005);
        assert_eq!(g, 0.04 - 0.02 - 0.005);
        assert!(d[0] < 0.0 && d[2] == 0.0);
    }

    #[test]
    fn shear_velocities() {
        let p = PrimitiveWall::Plane {
            axis: 2,
            position: 0.0,
        };
        assert_eq!(p.shear_velocity(0, 0.1, [1.0, 2.0, 3.0]), [0.1, 0.0, 0.0]);
        let c = PrimitiveWall::Cylinder {
            axis: 2,
            radius: 0.04,
            c1: 0.0,
            c2: 0.0,
        };
        assert_eq!(c.shear_velocity(2, 0.1, [0.03, 0.0, 0.0]), [0.0, 0.0, 0.1]);
        // rotation about z with rate 2: at +x the wall moves +y
        let v = c.shear_velocity(0, 2.0, [0.03, 0.0, 0.0]);
        assert_eq!(v, [0.0, 0.06, 0.0]);
    }
}
