//! `lattice` and `create_atoms`: particles on the points of a cubic lattice, or one at a
//! given point.
//!
//! A lattice is a unit cube of edge `scale` (the lattice constant, in length units, as in
//! `units si` and `cgs`) with basis points `b` in it, repeated in all directions and
//! shifted by `origin` (fractions of the lattice spacing `d = spacing * scale`, `spacing`
//! 1 by default). Lattice point `(i, j, k)` of basis point `m` lies at
//!
//! ```text
//! x = (i + b_m,x) scale + d_x origin_x     (and so for y with j, z with k)
//! ```
//!
//! computed in that order, which gives the same bits as LIGGGHTS 3.8.0 (measured: its
//! dumps with `%.17g` agree with these numbers exactly). The basis points, in the order
//! that numbers the particles: `sc` (0,0,0); `bcc` (0,0,0), (½,½,½); `fcc` (0,0,0),
//! (½,½,0), (½,0,½), (0,½,½); `diamond` (0,0,0), (0,½,½), (½,0,½), (½,½,0) (the face
//! centres in the other order than `fcc`), then (¼,¼,¼), (¼,¾,¾), (¾,¼,¾), (¾,¾,¼). `lattice none SCALE` has no points, only the spacing `scale` (which
//! `create_atoms single ... units lattice` uses); it is the default, with scale 1.
//!
//! `create_atoms TYPE box|region ID` visits the points with `k` slowest, then `j`, then
//! `i`, then the basis point, and numbers the new particles in that order from one more
//! than the largest ID in use. A point is made when it is in the box, and for `region`
//! also in the region (a point on a region's surface counts as inside). In the box means,
//! as measured on LIGGGHTS 3.8.0, `lo <= x < hi` along a fixed axis (a point on the upper
//! face is not made) and `lo - e <= x < hi - 2e` along a periodic one, with
//! `e = 1e-6 (hi - lo)`, so that a periodic box of whole lattice spacings gets one layer on
//! its faces, not two; a point made just below a periodic `lo` is wrapped into the box when
//! the next run starts. `create_atoms TYPE single x y z` makes one particle there (times
//! the lattice spacings with `units lattice`), under the same rule.
//!
//! New particles are as LIGGGHTS 3.8.0 makes them for `atom_style granular`: diameter 1,
//! density 1 (so mass π/6), velocity and angular velocity zero, in group `all` only;
//! `set ... diameter` and `set ... density` give them their real size. LIGGGHTS prints
//! `Created N atoms`, and `lattice` prints its spacings; granroast prints the same.

use crate::error::{InputError, Result, Span};
use crate::particles::NewParticle;
use crate::script::cursor::Seen;
use crate::script::Args;
use crate::simulation::Simulation;

/// Relative shrink of a periodic box for lattice points, as LIGGGHTS (`e = 1e-6 L`).
const PERIODIC_EPS: f64 = 1e-6;

/// A lattice defined by the `lattice` command.
#[derive(Clone, Debug, PartialEq)]
pub struct Lattice {
    /// Style name (`none`, `sc`, `bcc`, `fcc`, `diamond`).
    pub style: &'static str,
    /// Edge of the unit cube (length units).
    pub scale: f64,
    /// Lattice spacings in x, y, z (length units).
    pub spacing: [f64; 3],
    /// Shift of the lattice, in fractions of the spacings.
    pub origin: [f64; 3],
    /// Basis points in the unit cube (none for `none`).
    pub basis: Vec<[f64; 3]>,
}

impl Default for Lattice {
    /// `lattice none 1.0`, LIGGGHTS' default.
    fn default() -> Self {
        Lattice {
            style: "none",
            scale: 1.0,
            spacing: [1.0; 3],
            origin: [0.0; 3],
            basis: Vec::new(),
        }
    }
}

impl Lattice {
    /// The style, when its spacings are not all 1: what `units lattice` would scale by
    /// (None for the default `lattice none 1`, where lattice units are box units).
    pub fn scaling(&self) -> Option<&'static str> {
        (self.spacing != [1.0; 3]).then_some(self.style)
    }

    /// Position of basis point `m` of cell `cell`, computed as LIGGGHTS does.
    pub fn point(&self, cell: [i64; 3], m: usize) -> [f64; 3] {
        std::array::from_fn(|d| {
            (cell[d] as f64 + self.basis[m][d]) * self.scale + self.spacing[d] * self.origin[d]
        })
    }
}

/// The basis points of a cubic style, in LIGGGHTS' order; `None` for a style granroast
/// does not know.
fn cubic_basis(style: &str) -> Option<Vec<[f64; 3]>> {
    let (o, h, q, t) = (0.0, 0.5, 0.25, 0.75);
    match style {
        "sc" => Some(vec![[o, o, o]]),
        "bcc" => Some(vec![[o, o, o], [h, h, h]]),
        "fcc" => Some(vec![[o, o, o], [h, h, o], [h, o, h], [o, h, h]]),
        "diamond" => Some(vec![
            [o, o, o],
            [o, h, h],
            [h, o, h],
            [h, h, o],
            [q, q, q],
            [q, t, t],
            [t, q, t],
            [t, t, q],
        ]),
        _ => None,
    }
}

/// `lattice STYLE SCALE [origin x y z] [spacing dx dy dz]`.
pub fn lattice(sim: &mut Simulation, args: &mut Args) -> Result<()> {
    let w = args.word("lattice style (none, sc, bcc, fcc or diamond)")?;
    let style: &'static str = match w.text.as_str() {
        "none" => "none",
        "sc" => "sc",
        "bcc" => "bcc",
        "fcc" => "fcc",
        "diamond" => "diamond",
        "sq" | "sq2" | "hex" => {
            return Err(InputError::at(
                w.span.clone(),
                format!(
                    "lattice style {} is for 2d simulations, and granroast is 3d only: use sc, bcc, fcc or diamond",
                    w.text
                ),
            ))
        }
        "hcp" | "custom" => {
            return Err(InputError::at(
                w.span.clone(),
                format!(
                    "lattice style {} is not supported yet by granroast: use none, sc, bcc, fcc or diamond",
                    w.text
                ),
            ))
        }
        other => {
            return Err(InputError::at(
                w.span.clone(),
                format!("unknown lattice style '{other}': expected none, sc, bcc, fcc or diamond"),
            ))
        }
    };
    let scale = args.f64_where("lattice scale (the lattice constant)", "positive", |v| {
        v > 0.0 && v.is_finite()
    })?;
    let mut lat = Lattice {
        style,
        scale,
        spacing: [scale; 3],
        origin: [0.0; 3],
        basis: cubic_basis(style).unwrap_or_default(),
    };
    let mut seen = Seen::new();
    while !args.is_done() {
        let at = args.position();
        let kw = args.word("lattice keyword (origin or spacing)")?;
        if style == "none" {
            return Err(InputError::at(
                kw.span.clone(),
                format!(
                    "lattice none takes no keywords, found '{}': it only sets the spacing",
                    kw.text
                ),
            ));
        }
        match kw.text.as_str() {
            "origin" => {
                for d in 0..3 {
                    lat.origin[d] =
                        args.f64_where("origin fraction", "in [0, 1)", |v| (0.0..1.0).contains(&v))?;
                }
            }
            "spacing" => {
                for d in 0..3 {
                    let s = args.f64_where("lattice spacing", "positive", |v| {
                        v > 0.0 && v.is_finite()
                    })?;
                    lat.spacing[d] = s * scale;
                }
            }
            "orient" => {
                return Err(InputError::at(
                    kw.span.clone(),
                    "lattice keyword 'orient' is not supported yet by granroast: the lattice axes are the box axes",
                ))
            }
            "a1" | "a2" | "a3" | "basis" => {
                return Err(InputError::at(
                    kw.span.clone(),
                    format!(
                        "lattice keyword '{}' belongs to style custom, which granroast does not support yet",
                        kw.text
                    ),
                ))
            }
            other => {
                return Err(InputError::at(
                    kw.span.clone(),
                    format!("unknown lattice keyword '{other}': expected origin or spacing"),
                ))
            }
        }
        seen.given(args, at);
    }
    for text in seen.take_warnings() {
        sim.log.warn(&text);
    }
    if style != "none" {
        let g = crate::simulation::fmt_g6;
        let s = lat.spacing;
        sim.log.line(&format!(
            "Lattice spacing in x,y,z = {} {} {}",
            g(s[0]),
            g(s[1]),
            g(s[2])
        ));
    }
    sim.world.lattice = lat;
    Ok(())
}

/// What `create_atoms` makes.
enum Style {
    /// Every lattice point in the box (and in the region, if one is given).
    Lattice(Option<usize>),
    /// One particle at a point.
    Single([f64; 3], Span),
}

/// `create_atoms TYPE box | region ID | single x y z [basis M T] [units box|lattice]`.
pub fn create_atoms(sim: &mut Simulation, args: &mut Args) -> Result<()> {
    super::require_box(sim, args, "create_atoms")?;
    let ntypes = sim.world.domain.ntypes;
    let kind = args.i64("atom type")?;
    if kind < 1 || kind as usize > ntypes {
        return Err(args.error_last(format!(
            "atom type {kind} is out of range: the box has {ntypes} atom type(s)"
        )));
    }
    let kind = kind as usize;
    let style_word = args.word("create_atoms style (box, region or single)")?;
    let mut style = match style_word.text.as_str() {
        "box" => Style::Lattice(None),
        "region" => {
            let w = args.word("region ID")?;
            let r = sim.world.regions.iter().position(|r| r.id == w.text);
            let r = r.ok_or_else(|| {
                InputError::at(w.span.clone(), format!("unknown region '{}'", w.text))
            })?;
            Style::Lattice(Some(r))
        }
        "single" => {
            let at = args.position();
            let x = [args.f64("x")?, args.f64("y")?, args.f64("z")?];
            let words = &args.line().words[at..at + 3];
            let mut span = words[0].span.clone();
            if words[2].span.line == span.line {
                span.len = words[2].span.col + words[2].span.len - span.col;
            }
            Style::Single(x, span)
        }
        "random" => {
            return Err(InputError::at(
                style_word.span.clone(),
                "create_atoms random is not supported yet by granroast: use box, region or single, or fix insert/pack",
            ))
        }
        other => {
            return Err(InputError::at(
                style_word.span.clone(),
                format!("unknown create_atoms style '{other}': expected box, region or single"),
            ))
        }
    };
    let nbasis = sim.world.lattice.basis.len();
    let mut basis_kind = vec![kind; nbasis];
    let mut in_lattice_units = false;
    let mut seen = Seen::new();
    while !args.is_done() {
        let at = args.position();
        let kw = args.word("create_atoms keyword (basis or units)")?;
        match kw.text.as_str() {
            "basis" => {
                let m = args.i64("basis point number")?;
                if m < 1 || m as usize > nbasis {
                    return Err(args.error_last(format!(
                        "basis point {m} does not exist: the {} lattice has {nbasis}",
                        sim.world.lattice.style
                    )));
                }
                let t = args.i64("atom type")?;
                if t < 1 || t as usize > ntypes {
                    return Err(args.error_last(format!(
                        "atom type {t} is out of range: the box has {ntypes} atom type(s)"
                    )));
                }
                basis_kind[m as usize - 1] = t as usize;
                seen.given_words_as(args, at, 1, Some(&format!("basis {m}")));
                continue;
            }
            "units" => {
                in_lattice_units = args.choice("units", &["box", "lattice"])? == "lattice";
            }
            "remap" | "all_in" => {
                return Err(InputError::at(
                    kw.span.clone(),
                    format!(
                        "create_atoms keyword '{}' is not supported yet by granroast",
                        kw.text
                    ),
                ))
            }
            other => {
                return Err(InputError::at(
                    kw.span.clone(),
                    format!("unknown create_atoms keyword '{other}': expected basis or units"),
                ))
            }
        }
        seen.given(args, at);
    }
    for text in seen.take_warnings() {
        sim.log.warn(&text);
    }
    let points: Vec<([f64; 3], usize)> = match &mut style {
        Style::Single(x, span) => {
            if in_lattice_units {
                for (xd, s) in x.iter_mut().zip(sim.world.lattice.spacing) {
                    *xd *= s;
                }
            }
            if !in_box(sim, *x) {
                let g = crate::simulation::fmt_g6;
                return Err(InputError::at(
                    span.clone(),
                    format!(
                        "the point ({} {} {}) is not in the box: create_atoms single makes no particle there (LIGGGHTS makes none, silently); the upper faces are outside",
                        g(x[0]),
                        g(x[1]),
                        g(x[2])
                    ),
                ));
            }
            vec![(*x, kind)]
        }
        Style::Lattice(region) => {
            if nbasis == 0 {
                return Err(InputError::at(
                    style_word.span.clone(),
                    "create_atoms box and region need a lattice with points: give a lattice sc, bcc, fcc or diamond command first",
                ));
            }
            lattice_points(sim, *region, &basis_kind, &style_word.span)?
        }
    };
    let p = &mut sim.world.particles;
    if let Some(msg) = crate::particles::capacity_error(p.nlocal + points.len()) {
        return Err(InputError::at(style_word.span.clone(), msg));
    }
    p.clear_ghosts();
    let first = p.max_tag() + 1;
    for (n, (x, kind)) in points.iter().enumerate() {
        p.push_local(
            NewParticle {
                tag: first + n as i64,
                kind: *kind,
                radius: 0.5,
                density: 1.0,
                x: *x,
                v: [0.0; 3],
                omega: [0.0; 3],
            },
            1,
        );
    }
    sim.world.neighbor.force_rebuild = true;
    sim.log.line(&format!("Created {} atoms", points.len()));
    Ok(())
}

/// Whether a new particle at `x` is in the box: `lo <= x < hi` along fixed axes,
/// `lo - e <= x < hi - 2e` along periodic ones (LIGGGHTS' rule, `e = 1e-6 L`).
fn in_box(sim: &Simulation, x: [f64; 3]) -> bool {
    let dom = &sim.world.domain;
    let Some(b) = dom.bounds.as_ref() else {
        return false;
    };
    (0..3).all(|d| {
        let (mut lo, mut hi) = (b.lo[d], b.hi[d]);
        if dom.periodic(d) {
            let e = (b.hi[d] - b.lo[d]) * PERIODIC_EPS;
            lo -= e;
            hi -= 2.0 * e;
        }
        x[d] >= lo && x[d] < hi
    })
}

/// Most lattice cells `create_atoms` looks at (a box of 1e9 cells is a mistake of scale).
const MAX_CELLS: f64 = 1e9;

/// The lattice points in the box (and in region `region`), with their atom types, in the
/// order LIGGGHTS numbers them: z cells slowest, then y, then x, then the basis point.
fn lattice_points(
    sim: &Simulation,
    region: Option<usize>,
    basis_kind: &[usize],
    span: &Span,
) -> Result<Vec<([f64; 3], usize)>> {
    let lat = &sim.world.lattice;
    let b = sim.world.domain.bounds.as_ref().expect("box checked");
    // cells whose points may fall in the box, with a cell to spare on each side
    let mut range = [(0i64, 0i64); 3];
    let mut cells = 1.0;
    for d in 0..3 {
        let off = lat.spacing[d] * lat.origin[d];
        let lo = ((b.lo[d] - off) / lat.scale).floor() - 1.0;
        let hi = ((b.hi[d] - off) / lat.scale).ceil() + 1.0;
        cells *= hi - lo + 1.0;
        if cells.is_nan() || cells > MAX_CELLS {
            return Err(InputError::at(
                span.clone(),
                format!(
                    "the box holds more than {MAX_CELLS:e} lattice cells of edge {}: is the lattice scale in length units?",
                    crate::simulation::fmt_g6(lat.scale)
                ),
            ));
        }
        range[d] = (lo as i64, hi as i64);
    }
    let mut points = Vec::new();
    for k in range[2].0..=range[2].1 {
        for j in range[1].0..=range[1].1 {
            for i in range[0].0..=range[0].1 {
                for (m, &kind) in basis_kind.iter().enumerate() {
                    let x = lat.point([i, j, k], m);
                    let in_region = region.is_none_or(|r| sim.world.regions[r].contains(x));
                    if in_region && in_box(sim, x) {
                        points.push((x, kind));
                    }
                }
            }
        }
    }
    Ok(points)
}
