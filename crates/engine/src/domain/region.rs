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
//!   to (the normal need not be of unit length; it is stored normalised).
//!
//! Conventions, as in LIGGGHTS/LAMMPS:
//!
//! * Shapes are closed: a point on the surface is inside the shape. With
//!   `side out` the region is the strict complement, so a point on the surface
//!   is *not* in a `side out` region.
//! * The lo/hi bounds of `block` and `cylinder` may be `EDGE` (the simulation
//!   box bound in that dimension, so the box must exist) or `INF` (unbounded:
//!   `-INF` is also accepted for a lower bound, `+INF` for an upper one). They
//!   are stored as `f64::INFINITY` with the proper sign. `lo == hi` is allowed
//!   (a flat region), `lo > hi` is an error. LIGGGHTS also wants the box for
//!   `INF`; granroast does not need it there.
//! * `units` defaults to `box`, as in LIGGGHTS 3.8.0 (measured: a region without
//!   `units` is not scaled by a lattice). `units lattice` is the same while the
//!   lattice spacings are 1 (no `lattice` command); LIGGGHTS scales by other
//!   spacings, which granroast refuses for now (an error at `lattice`).
//! * `side` or `units` given twice keeps the last value, with a warning.
//! * `move`, `rotate`, `open`, variable radii (`v_name`) and the styles
//!   `delete`, `cone`, `prism`, `mesh/tet`, `union`, `intersect` and `wedge`
//!   are rejected by name as not supported yet.

use crate::error::{InputError, Result};
use crate::script::cursor::{parse_f64, Seen};
use crate::script::{Args, Word};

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
}

const STYLES: &str = "block, cylinder, sphere, plane";
/// LIGGGHTS styles granroast does not have yet.
const LATER: &str = "delete cone prism mesh/tet union intersect wedge";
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
    /// is then refused: see [`crate::commands::Lattice::scaling`]).
    pub fn parse(
        args: &mut Args,
        bounds: Option<&BoxBounds>,
        scaled_lattice: Option<&str>,
        seen: &mut Seen,
    ) -> Result<Region> {
        let id = args.str("region ID")?.to_string();
        let shape = shape(args, &id, bounds)?;
        let mut inside = true;
        while let Some(w) = args.peek() {
            let kw_at = args.position();
            args.word("region keyword")?;
            match w.text.as_str() {
                "side" => inside = args.choice("region side", &["in", "out"])? == "in",
                // lattice: the spacing is 1 without a lattice command, as in LIGGGHTS.
                "units" => {
                    let u = args.choice("region units", &["box", "lattice"])?;
                    if let (Some(style), "lattice") = (scaled_lattice, u) {
                        let msg = crate::commands::particle_cmds::unscaled_lattice(style);
                        return Err(args.error_last(msg));
                    }
                }
                kw @ ("move" | "rotate" | "open") => {
                    let msg = format!("region keyword '{kw}' is not supported yet by granroast");
                    return Err(at(w, msg));
                }
                other => {
                    let msg = format!("unknown region keyword '{other}': expected side or units");
                    return Err(at(w, msg));
                }
            }
            seen.given(args, kw_at);
        }
        Ok(Region { id, shape, inside })
    }

    /// Point membership, honouring `side`: on the surface counts as inside the
    /// shape, hence in a `side in` region and not in a `side out` one.
    pub fn contains(&self, p: [f64; 3]) -> bool {
        self.shape.contains(p) == self.inside
    }

    /// Axis-aligned bounding box of the region, `None` if it is unbounded
    /// (`side out`, `plane`, `INF` bounds).
    pub fn bounding_box(&self) -> Option<BoxBounds> {
        Some(self.shape.bounds()).filter(|b| self.inside && b.is_finite())
    }

    /// Volume of the region, `None` if it is unbounded.
    pub fn volume(&self) -> Option<f64> {
        Some(self.shape.volume()).filter(|v| self.inside && v.is_finite())
    }

    /// Whether a sphere of radius `r` centred at `p` lies entirely in the
    /// region (touching the surface allowed). `r <= 0` is a point test.
    pub fn contains_sphere(&self, p: [f64; 3], r: f64) -> bool {
        let d = self.shape.signed_distance(p);
        match (r > 0.0, self.inside) {
            (false, _) => self.contains(p),
            (true, true) => -d >= r,
            (true, false) => d >= r,
        }
    }
}

fn at(w: &Word, msg: impl Into<String>) -> InputError {
    InputError::at(w.span.clone(), msg)
}

/// The style word and its arguments.
fn shape(args: &mut Args, id: &str, bounds: Option<&BoxBounds>) -> Result<Shape> {
    let w = args.word(&format!("region style ({STYLES})"))?;
    Ok(match w.text.as_str() {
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
        s if LATER.split(' ').any(|l| l == s) => {
            let msg = format!("region style {s} is not supported yet by granroast");
            return Err(at(w, format!("{msg} (supported: {STYLES})")));
        }
        s => {
            let mut msg = format!("unknown region style '{s}': expected one of {STYLES}");
            if STYLES.split(", ").any(|st| st == id) {
                msg += &format!(" (is the region ID missing? '{id}' was read as the ID)");
            }
            return Err(at(w, msg));
        }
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
mod tests {
    use super::*;
    use crate::script::lexer::{logical_lines, parse_line, Substitution};

    const BOX: BoxBounds = BoxBounds {
        lo: [-1.0, -2.0, -3.0],
        hi: [1.0, 2.0, 3.0],
    };

    fn parse(src: &str, b: Option<&BoxBounds>) -> Result<Region> {
        let raw = logical_lines("in.t", src);
        let mut s = |_r: Substitution<'_>| -> Result<String> { Ok(String::new()) };
        let line = parse_line(&raw[0], &mut s).unwrap();
        Region::parse(&mut Args::new(&line, 1), b, None, &mut Seen::new())
    }

    fn ok(src: &str) -> Region {
        parse(src, Some(&BOX)).unwrap()
    }

    /// The `;`-separated fields of each line of a table.
    fn rows(table: &str) -> impl Iterator<Item = Vec<&str>> {
        table
            .trim()
            .lines()
            .map(|l| l.split(';').map(str::trim).collect())
    }

    /// Numbers separated by blanks, in threes separated by commas.
    fn points(s: &str) -> Vec<[f64; 3]> {
        let num = |t: &str| t.parse::<f64>().unwrap();
        let v: Vec<f64> = s
            .split([' ', ','])
            .filter(|t| !t.is_empty())
            .map(num)
            .collect();
        v.chunks(3).map(|c| [c[0], c[1], c[2]]).collect()
    }

    /// The numbers in a text, in order (`inf` included).
    fn numbers(s: &str) -> Vec<f64> {
        s.split([' ', ',', '[', ']'])
            .filter_map(|t| t.parse().ok())
            .collect()
    }

    /// Region (the box exists) ; side ; the shape's fields in order.
    const PARSES: &str = "
        region r1 block 0 1 2 3 4 5 ; in ; 0 2 4, 1 3 5
        region b block 0 1 0 1 0 1 units lattice ; in ; 0 0 0, 1 1 1
        region b block -3 5 INF 10 INF INF ; in ; -3 -inf -inf, 5 10 inf
        region b block -INF +INF 0 0 EDGE EDGE ; in ; -inf 0 -3, inf 0 3
        region c cylinder y 2 3 5 -5.0 EDGE units box ; in ; 1, 2 3, 5, -5 2
        region c cylinder x 0 1 2 EDGE INF side out ; out ; 0, 0 1, 2, -1 inf
        region c cylinder z 0 1 2 -INF +INF ; in ; 2, 0 1, 2, -inf inf
        region s sphere 0 0 1e-3 5 side out ; out ; 0 0 0.001, 5
        region s sphere 0 0 0 1 side out units lattice side in ; in ; 0 0 0, 1
        region p plane 0 0 1 0 0 -3 ; in ; 0 0 1, 0 0 -1
        region p plane 0 0 1 3e300 4e300 0 ; in ; 0 0 1, 0.6 0.8 0";

    #[test]
    fn parses_each_style() {
        for f in rows(PARSES) {
            let r = ok(f[0]);
            let got = (r.inside, numbers(&format!("{:?}", r.shape)));
            assert_eq!(got, (f[1] == "in", numbers(f[2])), "{f:?}");
            let w: Vec<&str> = f[0].split(' ').collect();
            assert_eq!((r.id.as_str(), r.shape.style()), (w[1], w[2]));
        }
        assert!(parse("region b block INF 1 1 1 0 1", None).is_ok());
    }

    /// Region ; points in it ; points not in it.
    const MEMBERS: &str = "
        region b block 0 1 0 1 0 1 ; .5 .5 .5, 1 0 .5 ; 1.0001 .5 .5, .5 -.1 .5
        region b block 0 1 0 1 0 1 side out ; 2 .5 .5 ; .5 .5 .5, 1 0 .5
        region b block -3 5 INF 10 INF INF ; 0 -1e30 1e30 ; 0 10.1 0
        region c cylinder x 1 2 1 0 10 ; 5 1 3, 0 2 2 ; 5 2 3, -.1 1 2
        region c cylinder x 1 2 1 0 10 side out ; 5 2 3, -.1 1 2 ; 5 1 3, 0 2 2
        region c cylinder y 1 2 1 0 10 ; 1 5 3, 1 0 2 ; 2 5 3
        region c cylinder z 1 2 1 0 10 ; 1 2.5 5, 1 2 10 ; 2.5 2 5
        region s sphere 1 1 1 1 ; 2 1 1, 1 1 0 ; 2 2 1
        region s sphere 1 1 1 1 side out ; 2 2 1 ; 2 1 1, 1 1 1
        region p plane 0 0 1 0 0 2 ; 5 -5 1, 0 0 7 ; 0 0 .9
        region p plane 0 0 1 0 0 2 side out ; 0 0 .9 ; 5 -5 1, 0 0 7
        region p plane 0 0 0 1 1 0 ; 1 -1 5 ; 0 -.1 0";

    #[test]
    fn membership_surface_and_side() {
        for f in rows(MEMBERS) {
            let r = ok(f[0]);
            points(f[1])
                .iter()
                .for_each(|&p| assert!(r.contains(p), "{f:?}: {p:?}"));
            points(f[2])
                .iter()
                .for_each(|&p| assert!(!r.contains(p), "{f:?}: {p:?}"));
        }
    }

    /// Region ; sphere centre ; a radius that fits, one that does not.
    const FITS: &str = "
        region b block 0 2 0 2 0 2 ; 1 1 1 ; 1 1.01
        region b block 0 2 0 2 0 2 ; 1 1 .5 ; .5 .6
        region b block 0 2 0 2 0 2 ; 2 1 1 ; 0 .01
        region b block 0 2 0 2 0 2 side out ; 3 3 1 ; 1.41 1.42
        region b block 0 2 0 2 0 2 side out ; 2.5 1 1 ; .5 .51
        region b block INF INF INF INF 0 INF ; 1e9 -1e9 1 ; 1 1.01
        region c cylinder z 0 0 2 0 10 ; 1 0 5 ; 1 1.01
        region c cylinder z 0 0 2 0 10 ; 0 0 .5 ; .5 .6
        region c cylinder z 0 0 2 0 10 side out ; 3 0 5 ; 1 1.01
        region c cylinder z 0 0 2 0 10 side out ; 0 0 11 ; 1 1.01
        region c cylinder z 0 0 2 0 10 side out ; 3 0 11 ; 1.41 1.42
        region c cylinder x 0 0 1 EDGE INF side out ; 9 3 4 ; 4 4.01
        region s sphere 0 0 0 2 ; 1 0 0 ; 1 1.01
        region s sphere 0 0 0 2 side out ; 3 0 0 ; 1 1.01
        region p plane 0 0 1 0 0 5 ; 9 9 2 ; 1 1.01
        region p plane 0 0 1 0 0 5 side out ; 9 9 -2 ; 3 3.01";

    #[test]
    fn spheres_inside_and_outside() {
        for f in rows(FITS) {
            let (r, p) = (ok(f[0]), points(f[1])[0]);
            let rad: Vec<f64> = f[2].split(' ').map(|t| t.parse().unwrap()).collect();
            assert!(r.contains_sphere(p, rad[0]), "{f:?}");
            assert!(!r.contains_sphere(p, rad[1]), "{f:?}");
        }
        // r = 0 on the surface: in a side in region, not in a side out one.
        let out = ok("region b block 0 2 0 2 0 2 side out");
        assert!(!out.contains_sphere([2.0, 1.0, 1.0], 0.0));
    }

    /// Region ; bounding box corners ; volume (`-`: none).
    const EXTENTS: &str = "
        region b block 0 1 0 2 0 3 ; 0 0 0, 1 2 3 ; 6
        region b block EDGE EDGE EDGE 0 0 EDGE ; -1 -2 0, 1 0 3 ; 12
        region c cylinder y 2 3 1 0 4 ; 1 0 2, 3 4 4 ; 12.566370614359172
        region c cylinder z 2 3 1 0 4 ; 1 2 0, 3 4 4 ; 12.566370614359172
        region s sphere 1 2 3 2 ; -1 0 1, 3 4 5 ; 33.510321638291124
        region b block 0 1 0 2 0 3 side out ; - ; -
        region p plane 0 0 0 1 1 1 ; - ; -
        region c cylinder x 0 0 1 INF 2 ; - ; -
        region b block 0 0 0 1 INF 1 ; - ; -";

    #[test]
    fn bounding_box_and_volume() {
        for f in rows(EXTENTS) {
            let r = ok(f[0]);
            let b = (f[1] != "-")
                .then(|| points(f[1]))
                .map(|c| BoxBounds::new(c[0], c[1]));
            assert_eq!(r.bounding_box(), b, "{f:?}");
            let v = r.volume().map(|v| v.to_string());
            assert_eq!(v.as_deref().unwrap_or("-"), f[2], "{f:?}");
        }
        assert!(BOX.contains([1.0, -2.0, 0.0]) && !BOX.contains([1.1, 0.0, 0.0]));
        assert_eq!(
            (BOX.size(), BOX.volume(), BOX.is_finite()),
            ([2.0, 4.0, 6.0], 48.0, true)
        );
    }

    /// Column of the error ; what it says ; the line (`!` first: without a box).
    const ERRORS: &str = "
        20 ; create_box or read_data must come first ; !region b block 0 1 EDGE 1 0 1
        29 ; EDGE for cylinder hi needs ; !region c cylinder z 0 0 1 0 EDGE
        29 ; cylinder hi cannot be -INF ; region c cylinder z 0 0 1 0 -INF
        16 ; xlo cannot be +INF ; region b block +INF 1 0 1 0 1
        17 ; expected a number for sphere center x, found 'INF' ; region s sphere INF 0 0 1
        21 ; found 'EDGE' ; region c cylinder z EDGE 0 1 0 1
        22 ; expected a number, INF or EDGE for yhi, found 'abc' ; region b block 0 1 0 abc 0 1
        26 ; zhi (2) is below zlo (5) ; region b block 0 1 0 1 5 2
        32 ; cylinder hi (-10) is below cylinder lo (-3) ; region c cylinder z 0 0 1 EDGE -10
        23 ; sphere radius must be positive, found 0 ; region s sphere 0 0 0 0
        25 ; cylinder radius must be positive ; region c cylinder z 0 0 -1 0 1
        19 ; unknown cylinder axis 'w': expected one of x, y, z ; region c cylinder w 0 0 1 0 1
        23 ; a variable sphere radius (v_r) is not supported yet ; region s sphere 0 0 0 v_r
        21 ; missing argument: expected sphere center z ; region s sphere 0 0
        22 ; missing argument: expected plane normal x ; region p plane 0 0 0
        26 ; missing argument: expected plane normal z ; region p plane 0 0 0 1 1
        22 ; plane normal must not be the zero vector ; region p plane 0 0 0 0 0.0 0
        10 ; 'blob': expected one of block, cylinder, sphere, plane ; region r blob
        14 ; (is the region ID missing? 'block' was read as the ID) ; region block 0 1 0 1 0 1
        8 ; missing argument: expected region ID ; region
        10 ; region style cone is not supported yet by granroast ; region r cone z 0 0 1 2 0 1
        10 ; region style mesh/tet is not supported yet ; region r mesh/tet file a.vtk
        10 ; region style union is not supported yet ; region r union 2 a b
        10 ; region style delete is not supported yet ; region r delete
        34 ; region keyword 'move' is not supported yet ; region s sphere 0 0 0 1 side out move v_a
        25 ; region keyword 'rotate' is not supported yet ; region s sphere 0 0 0 1 rotate v_a 0 0 0
        25 ; region keyword 'open' is not supported yet ; region s sphere 0 0 0 1 open 1
        30 ; unknown region side 'up': expected one of in, out ; region s sphere 0 0 0 1 side up
        30 ; missing argument: expected region side ; region s sphere 0 0 0 1 side
        25 ; unknown region keyword 'extra': expected side or units ; region s sphere 0 0 0 1 extra
        31 ; expected one of box, lattice ; region s sphere 0 0 0 1 units metal";

    #[test]
    fn errors_point_at_the_word() {
        for f in rows(ERRORS) {
            let (src, with_box) = f[2].strip_prefix('!').map_or((f[2], true), |s| (s, false));
            let e = parse(src, Some(&BOX).filter(|_| with_box)).unwrap_err();
            assert_eq!(e.span.as_ref().unwrap().col.to_string(), f[0], "{e}");
            assert!(e.message.contains(f[1]), "{f:?}: {}", e.message);
        }
        let e = parse("region p plane 0 0 0 0 0.0 0", None).unwrap_err();
        assert_eq!(e.span.unwrap().len, 7);
    }
}
