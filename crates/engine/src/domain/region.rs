//! Geometric regions: the `region` command's shapes and point tests.
//!
//! `region ID STYLE args [side in|out] [units box|lattice]` with the styles
//!
//! * `block xlo xhi ylo yhi zlo zhi`: an axis-aligned box;
//! * `cylinder dim c1 c2 radius lo hi`: a finite cylinder along `dim`
//!   (`x`, `y` or `z`) whose axis sits at `c1 c2` in the two other dimensions
//!   in order (`y z` for `x`, `x z` for `y`, `x y` for `z`), from `lo` to `hi`;
//! * `sphere x y z radius`;
//! * `plane px py pz nx ny nz`: the half-space on the side the normal points
//!   to (the normal need not be of unit length; it is stored normalised);
//! * `cone`, `prism`, `wedge`, `mesh/tet`, `union` and `intersect`: see the
//!   submodules [`cone`], [`prism`], [`wedge`], [`tet_mesh`] and [`combine`]
//!   (held in [`Region::solid`]).
//!
//! `region ID delete` removes a region (the `region` command in commands/box_cmds.rs).
//!
//! Conventions, as in LIGGGHTS/LAMMPS:
//!
//! * Shapes are closed: a point on the surface is inside the shape. With
//!   `side out` the region is the strict complement, so a point on the surface
//!   is *not* in a `side out` region. (`mesh/tet` is the exception: LIGGGHTS
//!   tests its tetrahedra strictly, so its surface points are outside.)
//! * The lo/hi bounds of `block`, `cylinder`, `cone`, `prism` and `wedge` may be
//!   `EDGE` (the simulation box bound in that dimension, so the box must exist)
//!   or `INF` (unbounded: `-INF` is also accepted for a lower bound, `+INF` for an
//!   upper one; not for `cone`). They are stored as `f64::INFINITY` with the
//!   proper sign (as `1e20` in a prism, as LIGGGHTS does). `lo == hi` is allowed
//!   for block and cylinder (a flat region), `lo > hi` is an error. LIGGGHTS
//!   also wants the box for `INF`; granroast does not need it there.
//! * `units` defaults to `box`, as in LIGGGHTS 3.8.0 (measured: a region without
//!   `units` is not scaled by a lattice). `units lattice` is the same while the
//!   lattice spacings are 1 (no `lattice` command); LIGGGHTS scales by other
//!   spacings, which granroast refuses for now (an error at `lattice`).
//! * `side` or `units` given twice keeps the last value, with a warning.
//!   `seed S` seeds the region's random numbers (LIGGGHTS' default 3012211): the
//!   insertion fixes draw their points in it with them, as LIGGGHTS does
//!   ([`crate::fix::insertion`]). `volume_limit` (LIGGGHTS' floor for its Monte Carlo
//!   volumes) is read and has no effect, with a warning.
//! * `move`, `rotate`, `open` and variable radii (`v_name`) are rejected by name
//!   as not supported yet.
//!
//! Every region answers [`Region::contains`] (membership), [`Region::signed_distance`]
//! (for [`Region::contains_sphere`], the `all_in` test of the insertion fixes),
//! [`Region::bounding_box`] and [`Region::volume`].

use crate::error::{InputError, Result};
use crate::script::cursor::{parse_f64, Seen};
use crate::script::{Args, Word};

mod combine;
mod cone;
mod geom;
mod prism;
mod solid;
mod tet_mesh;
mod vtk;
mod wedge;

pub use solid::Solid;

/// Axis-aligned bounds: the simulation box or a region's bounding box.
#[derive(Clone, Debug, PartialEq)]
pub struct BoxBounds {
    /// Lower corner.
    pub lo: [f64; 3],
    /// Upper corner.
    pub hi: [f64; 3],
}

impl BoxBounds {
    /// Bounds from two corners.
    pub fn new(lo: [f64; 3], hi: [f64; 3]) -> Self {
        BoxBounds { lo, hi }
    }

    /// Edge lengths `hi - lo`.
    pub fn size(&self) -> [f64; 3] {
        [0, 1, 2].map(|k| self.hi[k] - self.lo[k])
    }

    /// Volume (infinite or NaN if unbounded).
    pub fn volume(&self) -> f64 {
        self.size().iter().product()
    }

    /// Whether `p` lies in the closed box.
    pub fn contains(&self, p: [f64; 3]) -> bool {
        (0..3).all(|k| self.lo[k] <= p[k] && p[k] <= self.hi[k])
    }

    /// Whether every bound is finite.
    pub fn is_finite(&self) -> bool {
        self.lo.iter().chain(&self.hi).all(|v| v.is_finite())
    }
}

/// The geometry of a region, before `side` is applied.
#[derive(Clone, Debug, PartialEq)]
pub enum Shape {
    /// Axis-aligned box; bounds may be infinite.
    Block {
        /// Lower corner.
        lo: [f64; 3],
        /// Upper corner.
        hi: [f64; 3],
    },
    /// Cylinder along dimension `axis`.
    Cylinder {
        /// The dimension of the axis (0, 1, 2).
        axis: usize,
        /// Axis position in the lower of the two other dimensions.
        c1: f64,
        /// Axis position in the higher of the two other dimensions.
        c2: f64,
        /// Radius.
        radius: f64,
        /// Lower bound along `axis` (may be infinite).
        lo: f64,
        /// Upper bound along `axis` (may be infinite).
        hi: f64,
    },
    /// Ball.
    Sphere {
        /// Centre.
        center: [f64; 3],
        /// Radius.
        radius: f64,
    },
    /// Half-space `(p - point) . normal >= 0`.
    Plane {
        /// A point on the plane.
        point: [f64; 3],
        /// The normal, of unit length, pointing into the region.
        normal: [f64; 3],
    },
}

/// A named region: a shape and which side of it counts.
#[derive(Clone, Debug, PartialEq)]
pub struct Region {
    /// The user's ID.
    pub id: String,
    /// The geometry.
    pub shape: Shape,
    /// `true` for `side in` (the default), `false` for `side out`.
    pub inside: bool,
    /// The geometry of the styles beyond the basic four. When it is set, `shape`
    /// is only its bounding block (for callers that match on [`Shape`]); the
    /// methods of [`Region`] use the solid.
    pub solid: Option<Box<Solid>>,
    /// The seed of its random numbers (`seed S`; [`DEFAULT_SEED`] otherwise).
    pub seed: i32,
}

/// The seed of a region's random numbers without `seed` (LIGGGHTS 3.8.0's).
pub const DEFAULT_SEED: i32 = 3012211;

const STYLES: &str =
    "block, cylinder, sphere, plane, cone, prism, wedge, mesh/tet, union, intersect";
const NEEDS_BOX: &str = "needs the simulation box: create_box or read_data must come first";
const INF: f64 = f64::INFINITY;

/// The two dimensions other than `axis`, in increasing order.
fn others(axis: usize) -> (usize, usize) {
    [(1, 2), (0, 2), (0, 1)][axis]
}

/// `(depth, excess)` of `x` in `[lo, hi]`: distance to the nearer end when
/// inside (negative outside), distance to the interval when outside (else 0).
fn slab(x: f64, lo: f64, hi: f64) -> (f64, f64) {
    ((x - lo).min(hi - x), (lo - x).max(x - hi).max(0.0))
}

/// Signed distance to an intersection of orthogonal slabs.
fn slabs(s: &[(f64, f64)]) -> f64 {
    let depth = s.iter().fold(INF, |m, v| m.min(v.0));
    if depth >= 0.0 {
        -depth
    } else {
        s.iter().fold(0.0, |a: f64, v| a.hypot(v.1))
    }
}

impl Shape {
    /// The style name as written in scripts.
    pub fn style(&self) -> &'static str {
        match self {
            Shape::Block { .. } => "block",
            Shape::Cylinder { .. } => "cylinder",
            Shape::Sphere { .. } => "sphere",
            Shape::Plane { .. } => "plane",
        }
    }

    /// Whether `p` lies in the closed shape.
    pub fn contains(&self, p: [f64; 3]) -> bool {
        self.signed_distance(p) <= 0.0
    }

    /// Euclidean distance from `p` to the surface, negative (or -0) inside the
    /// shape. Its sign is exact: `<= 0.0` is the membership test.
    pub fn signed_distance(&self, p: [f64; 3]) -> f64 {
        let rel = |c: [f64; 3]| [0, 1, 2].map(|k| p[k] - c[k]);
        match *self {
            Shape::Block { lo, hi } => slabs(&[0, 1, 2].map(|k| slab(p[k], lo[k], hi[k]))),
            Shape::Cylinder {
                axis,
                c1,
                c2,
                radius,
                lo,
                hi,
            } => {
                let (i, j) = others(axis);
                let d = (p[i] - c1).hypot(p[j] - c2);
                slabs(&[slab(d, -INF, radius), slab(p[axis], lo, hi)])
            }
            Shape::Sphere { center, radius } => {
                let d = rel(center);
                d[0].hypot(d[1]).hypot(d[2]) - radius
            }
            Shape::Plane { point, normal } => {
                let d = rel(point);
                -(d[0] * normal[0] + d[1] * normal[1] + d[2] * normal[2])
            }
        }
    }

    /// Bounding box of the shape (possibly with infinite bounds).
    pub fn bounds(&self) -> BoxBounds {
        match *self {
            Shape::Block { lo, hi } => BoxBounds { lo, hi },
            Shape::Cylinder {
                axis,
                c1,
                c2,
                radius,
                lo,
                hi,
            } => {
                let (i, j) = others(axis);
                let mut b = BoxBounds::new([lo; 3], [hi; 3]);
                (b.lo[i], b.hi[i]) = (c1 - radius, c1 + radius);
                (b.lo[j], b.hi[j]) = (c2 - radius, c2 + radius);
                b
            }
            Shape::Sphere { center, radius } => {
                BoxBounds::new(center.map(|c| c - radius), center.map(|c| c + radius))
            }
            Shape::Plane { .. } => BoxBounds::new([-INF; 3], [INF; 3]),
        }
    }

    /// Volume of the shape (infinite or NaN if unbounded).
    pub fn volume(&self) -> f64 {
        use std::f64::consts::PI;
        match *self {
            Shape::Cylinder { radius, lo, hi, .. } => PI * radius * radius * (hi - lo),
            Shape::Sphere { radius, .. } => 4.0 / 3.0 * PI * radius.powi(3),
            _ => self.bounds().volume(),
        }
    }
}

impl Region {
    /// Parse after the word `region` (args positioned at ID). `bounds` is the
    /// simulation box if it exists yet (needed only for `EDGE`). Reads every
    /// word of the line. `side` or `units` given twice keeps its last value, as
    /// in LIGGGHTS; the warning goes to `seen`.
    /// `scaled_lattice` is the lattice style when its spacings are not 1 (`units lattice`
    /// is then refused: see [`crate::commands::Lattice::scaling`]). `regions` are the
    /// regions defined so far (the members a union or intersection may name).
    pub fn parse(
        args: &mut Args,
        bounds: Option<&BoxBounds>,
        scaled_lattice: Option<&str>,
        regions: &[Region],
        seen: &mut Seen,
    ) -> Result<Region> {
        let id = args.str("region ID")?.to_string();
        let (shape, solid) = shape(args, &id, bounds, regions, seen)?;
        let mut inside = true;
        let mut seed = DEFAULT_SEED;
        while let Some(w) = args.peek() {
            let kw_at = args.position();
            args.word("region keyword")?;
            match w.text.as_str() {
                "side" => inside = args.choice("region side", &["in", "out"])? == "in",
                // lattice: the spacing is 1 without a lattice command, as in LIGGGHTS.
                "units" => {
                    let u = args.choice("region units", &["box", "lattice"])?;
                    let tet = matches!(solid.as_deref(), Some(Solid::TetMesh(_)));
                    if tet && u == "lattice" {
                        return Err(args.error_last(
                            "region mesh/tet takes units box only (LIGGGHTS: Lattice scaling not implemented for region mesh/tet, please use 'units box')",
                        ));
                    }
                    if let (Some(style), "lattice") = (scaled_lattice, u) {
                        let msg = crate::commands::particle_cmds::unscaled_lattice(style);
                        return Err(args.error_last(msg));
                    }
                }
                "seed" => seed = crate::fix::insertion::park_seed(args, "region seed")?,
                "volume_limit" => {
                    args.f64_where("region volume_limit", "positive", |v| v > 0.0)?;
                    let msg = "region keyword 'volume_limit' has no effect in granroast: LIGGGHTS uses it as the floor of its Monte Carlo region volumes";
                    seen.warn(&w.span, msg);
                }
                kw @ ("move" | "rotate" | "open") => {
                    let msg = format!("region keyword '{kw}' is not supported yet by granroast");
                    return Err(at(w, msg));
                }
                other => {
                    let mut msg =
                        format!("unknown region keyword '{other}': expected side or units");
                    let combined = solid
                        .as_deref()
                        .is_some_and(|s| matches!(s, Solid::Combination(_)));
                    if combined && regions.iter().any(|r| r.id == other) {
                        msg += " (a region ID after the N IDs: is N too small?)";
                    }
                    return Err(at(w, msg));
                }
            }
            seen.given(args, kw_at);
        }
        Ok(Region {
            id,
            shape,
            inside,
            solid,
            seed,
        })
    }

    /// Whether `p` is in the geometry, before `side`.
    fn shape_contains(&self, p: [f64; 3]) -> bool {
        match &self.solid {
            Some(s) => s.contains(p),
            None => self.shape.contains(p),
        }
    }

    /// Whether this is a union or intersection with a member of ID `id`.
    pub fn made_of(&self, id: &str) -> bool {
        match self.solid.as_deref() {
            Some(Solid::Combination(c)) => c.members.iter().any(|m| m.id == id),
            _ => false,
        }
    }

    /// The style name as written in scripts.
    pub fn style(&self) -> &'static str {
        self.solid
            .as_ref()
            .map_or(self.shape.style(), |s| s.style())
    }

    /// Distance from `p` to the region's surface, negative inside the region
    /// (honouring `side`). Exact for most styles; where it is a bound, its
    /// magnitude is at most the true distance (see each style). Its sign at the
    /// surface is not the membership test: use [`Region::contains`].
    pub fn signed_distance(&self, p: [f64; 3]) -> f64 {
        let d = match &self.solid {
            Some(s) => s.signed_distance(p),
            None => self.shape.signed_distance(p),
        };
        if self.inside {
            d
        } else {
            -d
        }
    }

    /// Point membership, honouring `side`: on the surface counts as inside the
    /// shape, hence in a `side in` region and not in a `side out` one.
    pub fn contains(&self, p: [f64; 3]) -> bool {
        self.shape_contains(p) == self.inside
    }

    /// Axis-aligned bounding box of the region, `None` if it is unbounded
    /// (`side out`, `plane`, `INF` bounds).
    pub fn bounding_box(&self) -> Option<BoxBounds> {
        let b = self
            .solid
            .as_ref()
            .map_or_else(|| self.shape.bounds(), |s| s.bounds());
        Some(b).filter(|b| self.inside && b.is_finite())
    }

    /// Volume of the region, `None` if it is unbounded.
    pub fn volume(&self) -> Option<f64> {
        let v = self
            .solid
            .as_ref()
            .map_or_else(|| self.shape.volume(), |s| s.volume());
        Some(v).filter(|v| self.inside && v.is_finite())
    }

    /// Whether a sphere of radius `r` centred at `p` lies entirely in the
    /// region (touching the surface allowed). `r <= 0` is a point test.
    pub fn contains_sphere(&self, p: [f64; 3], r: f64) -> bool {
        if r <= 0.0 || !self.contains(p) {
            return r <= 0.0 && self.contains(p);
        }
        -self.signed_distance(p) >= r
    }
}

fn at(w: &Word, msg: impl Into<String>) -> InputError {
    InputError::at(w.span.clone(), msg)
}

/// The style word and its arguments: the shape, and the solid for the styles beyond
/// the basic four (the shape is then its bounding block).
fn shape(
    args: &mut Args,
    id: &str,
    bounds: Option<&BoxBounds>,
    regions: &[Region],
    seen: &mut Seen,
) -> Result<(Shape, Option<Box<Solid>>)> {
    let w = args.word(&format!("region style ({STYLES})"))?;
    let solid = match w.text.as_str() {
        "cone" => Some(Solid::Cone(cone::Cone::parse(args, bounds)?)),
        "prism" => Some(Solid::Prism(Box::new(prism::Prism::parse(args, bounds)?))),
        "wedge" => Some(Solid::Wedge(wedge::Wedge::parse(args, bounds)?)),
        "mesh/tet" => {
            let mesh = tet_mesh::TetMesh::parse(args, bounds, seen)?;
            Some(Solid::TetMesh(std::sync::Arc::new(mesh)))
        }
        kind @ ("union" | "intersect") => {
            let kind = if kind == "union" {
                combine::Kind::Union
            } else {
                combine::Kind::Intersect
            };
            Some(Solid::Combination(combine::Combination::parse(
                args, kind, regions,
            )?))
        }
        _ => None,
    };
    if let Some(solid) = solid {
        let BoxBounds { lo, hi } = solid.bounds();
        return Ok((Shape::Block { lo, hi }, Some(Box::new(solid))));
    }
    let shape = match w.text.as_str() {
        "block" => {
            let (mut lo, mut hi) = ([0.0; 3], [0.0; 3]);
            for (k, d) in ["x", "y", "z"].iter().enumerate() {
                [lo[k], hi[k]] = range(args, d, k, bounds)?;
            }
            Shape::Block { lo, hi }
        }
        "cylinder" => {
            let axis = match args.choice("cylinder axis", &["x", "y", "z"])? {
                "x" => 0,
                "y" => 1,
                _ => 2,
            };
            let c1 = args.f64("cylinder c1")?;
            let c2 = args.f64("cylinder c2")?;
            let radius = radius(args, "cylinder radius")?;
            let [lo, hi] = range(args, "cylinder ", axis, bounds)?;
            Shape::Cylinder {
                axis,
                c1,
                c2,
                radius,
                lo,
                hi,
            }
        }
        "sphere" => {
            let center = xyz(args, "sphere center")?;
            let radius = radius(args, "sphere radius")?;
            Shape::Sphere { center, radius }
        }
        "plane" => {
            let point = xyz(args, "plane point")?;
            let from = args.peek().map(|w| w.span.clone());
            let n = xyz(args, "plane normal")?;
            let m = n.iter().fold(0.0, |m: f64, v| m.max(v.abs()));
            if m == 0.0 {
                // Underline the three components.
                let to = &args.last().span;
                let mut span = from.unwrap_or_else(|| to.clone());
                if to.line == span.line && to.col >= span.col {
                    span.len = to.col + to.len - span.col;
                }
                let msg = "plane normal must not be the zero vector";
                return Err(InputError::at(span, msg));
            }
            let n = n.map(|v| v / m);
            let len = n[0].hypot(n[1]).hypot(n[2]);
            let normal = n.map(|v| v / len);
            Shape::Plane { point, normal }
        }
        s => {
            let mut msg = format!("unknown region style '{s}': expected one of {STYLES}");
            if STYLES.split(", ").any(|st| st == id) {
                msg += &format!(" (is the region ID missing? '{id}' was read as the ID)");
            }
            return Err(at(w, msg));
        }
    };
    Ok((shape, None))
}

/// The axis word `x`, `y` or `z` as a dimension.
fn axis_word(args: &mut Args, what: &str) -> Result<usize> {
    Ok(match args.choice(what, &["x", "y", "z"])? {
        "x" => 0,
        "y" => 1,
        _ => 2,
    })
}

/// Three numbers named `what x`, `what y`, `what z`.
fn xyz(args: &mut Args, what: &str) -> Result<[f64; 3]> {
    let mut v = [0.0; 3];
    for (k, d) in ["x", "y", "z"].iter().enumerate() {
        v[k] = args.f64(&format!("{what} {d}"))?;
    }
    Ok(v)
}

/// The bounds `{name}lo {name}hi` along dimension `k`: each a number, `INF`
/// (also `-INF` low, `+INF` high) or `EDGE`; `hi < lo` is an error at `hi`.
fn range(args: &mut Args, name: &str, k: usize, b: Option<&BoxBounds>) -> Result<[f64; 2]> {
    let mut v = [0.0; 2];
    for end in 0..2 {
        let what = format!("{name}{}", ["lo", "hi"][end]);
        let w = args.word(&format!("{what} (a number, INF or EDGE)"))?;
        v[end] = match (w.text.as_str(), end) {
            ("INF", _) | ("-INF", 0) | ("+INF", 1) => [-INF, INF][end],
            ("-INF" | "+INF", _) => {
                let msg = format!("{what} cannot be {}: that leaves the region empty", w.text);
                return Err(at(w, format!("{msg} (use INF)")));
            }
            ("EDGE", _) => {
                let b = b.ok_or_else(|| at(w, format!("EDGE for {what} {NEEDS_BOX}")))?;
                [b.lo[k], b.hi[k]][end]
            }
            (t, _) => {
                let msg = || format!("expected a number, INF or EDGE for {what}, found '{t}'");
                parse_f64(w, &what).map_err(|_| at(w, msg()))?
            }
        };
    }
    if v[1] < v[0] {
        let msg = format!("{name}hi ({}) is below {name}lo ({})", v[1], v[0]);
        return Err(args.error_last(msg));
    }
    Ok(v)
}

/// A radius: a positive number (variables are not supported yet).
fn radius(args: &mut Args, what: &str) -> Result<f64> {
    if let Some(v) = args.peek_str().filter(|s| s.starts_with("v_")) {
        let msg = format!("a variable {what} ({v}) is not supported yet by granroast");
        return Err(args.error_next(msg));
    }
    args.f64_where(what, "positive", |r| r > 0.0)
}

/// The next word as the ID of a region of `regions` (read as "region ID", or "region ID
/// after KEYWORD" when `keyword` is given): `unknown region ID 'R'` (and `after KEYWORD`)
/// at the word when there is none by that ID.
pub fn region_word<'a>(
    args: &mut Args<'a>,
    regions: &[Region],
    keyword: Option<&str>,
) -> Result<&'a Word> {
    let after = keyword.map(|k| format!(" after {k}")).unwrap_or_default();
    let r = args.word(&format!("region ID{after}"))?;
    if !regions.iter().any(|region| region.id == r.text) {
        return Err(InputError::at(
            r.span.clone(),
            format!("unknown region ID '{}'{after}", r.text),
        ));
    }
    Ok(r)
}

#[cfg(test)]
mod style_tests;
#[cfg(test)]
mod tests;
