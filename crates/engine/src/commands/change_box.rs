//! `change_box group-ID parameter args ... [units box|lattice]`: change the size of the
//! box or its boundaries between runs, optionally moving the particles with it.
//!
//! As LIGGGHTS 3.8.0 (`src/change_box.cpp`), for an orthogonal box: the parameters are
//! applied one after the other, in the order given ([`ops`] reads them):
//!
//! * before them the owned particles are wrapped into periodic dimensions (LIGGGHTS'
//!   `pbc`, [`crate::domain::wrap_periodic`]), shrink-wrapped faces moved to the
//!   particles, and the box saved (`lo`, `1/L` per dimension) for `remap`;
//! * `x final lo hi`: `lo' = u lo`, `hi' = u hi`; `x delta dlo dhi`: `lo' = lo + u dlo`,
//!   `hi' = hi + u dhi` (`u` the lattice spacing with `units lattice`, else 1); `x scale
//!   f`: about the middle `m = (lo + hi)/2`, `lo' = m + f (lo - m)`, `hi' = m + f (hi -
//!   m)`;
//! * `y volume` (and `z volume`) after such a change: the volume `V = Lx Ly Lz` before it
//!   is kept, scaling the named dimension about its middle by `V / V'` (two named: each by
//!   `sqrt(V / V')`);
//! * `boundary x y z`: the faces, as the `boundary` command; a dimension that stops being
//!   periodic has its image flags set to 0;
//! * `set`: save the current box for the next `remap`;
//! * `remap`: each particle of the group, `lambda = (x - lo_saved) (1/L_saved)`, goes to
//!   `x = L lambda + lo` in the current box; the box is saved;
//! * `ortho`: the box stays orthogonal (LIGGGHTS refuses it while a dump or a fix
//!   ave/spatial is defined); `force`: no effect (LIGGGHTS' escape from a check on
//!   restart data that granroast has no need of).
//!
//! After them every owned particle is brought into the periodic dimensions however far
//! it lies (LAMMPS' `remap`, [`crate::domain::remap_periodic`]), and the shrink-wrapped
//! faces go to the particles. Particles beyond a fixed face stay until the next run's
//! set-up loses them. The `m` faces' minimum is the box after each parameter. Contact
//! history stays with the pairs of IDs; the next run rebuilds the neighbor list.

mod ops;

use crate::domain::{box_line, remap_periodic, wrap_periodic, BoxBounds, Face};
use crate::error::Span;
use crate::error::{InputError, Result};
use crate::script::Args;
use crate::simulation::Simulation;
use ops::{Op, Resize};

/// `change_box group-ID parameter args ... [units box|lattice]`.
pub fn change_box(sim: &mut Simulation, args: &mut Args) -> Result<()> {
    super::require_box(sim, args, "change_box")?;
    let gw = args.word("group ID")?;
    let bit = sim.world.groups.require(&gw.text, &gw.span)?;
    let (ops, lattice_units) = ops::parse(sim, args)?;
    let unit = if lattice_units && ops.iter().any(|(op, _)| matches!(op, Op::Resize(_))) {
        sim.world.lattice.spacing
    } else {
        [1.0; 3]
    };
    let b = sim.world.domain.bounds.clone().expect("box checked");
    let w = &mut sim.world;
    w.particles.clear_ghosts();
    // the particles into the box, the shrink-wrapped faces to them
    let n = w.particles.nlocal;
    for d in (0..3).filter(|&d| w.domain.periodic(d)) {
        let p = &mut w.particles;
        for i in 0..n {
            wrap_periodic(&mut p.x[i][d], &mut p.image[i][d], b.lo[d], b.hi[d]);
        }
    }
    let mut bx = w
        .domain
        .shrink_wrapped(&b, w.particles.x[..n].iter().copied());
    let mut saved = Saved::of(&bx);
    let mut log = Vec::new();
    for (op, span) in &ops {
        match op {
            Op::Resize(r) => {
                resize(&mut bx, r, unit, span)?;
                log.push(format!("  {}", box_line(&bx)));
            }
            Op::Boundary(faces) => {
                set_boundary(sim, faces);
            }
            Op::Ortho | Op::Force => {}
            Op::Set => saved = Saved::of(&bx),
            Op::Remap => {
                let p = &mut sim.world.particles;
                for i in (0..n).filter(|&i| p.mask[i] & bit != 0) {
                    for d in 0..3 {
                        let lambda = saved.inv_len[d] * (p.x[i][d] - saved.lo[d]);
                        p.x[i][d] = (bx.hi[d] - bx.lo[d]) * lambda + bx.lo[d];
                    }
                }
                saved = Saved::of(&bx);
            }
        }
        let dom = &mut sim.world.domain;
        dom.bounds = Some(bx.clone());
        // as LIGGGHTS: the box a shrink-wrapped `m` face keeps as its minimum is taken
        // again after a size, boundary or ortho change, not after set or remap
        if matches!(op, Op::Resize(_) | Op::Boundary(_) | Op::Ortho) {
            dom.initial = Some(bx.clone());
        }
    }
    // every particle into the periodic dimensions, the shrink-wrapped faces to them
    let w = &mut sim.world;
    for d in (0..3).filter(|&d| w.domain.periodic(d)) {
        let p = &mut w.particles;
        for i in 0..n {
            remap_periodic(&mut p.x[i][d], &mut p.image[i][d], bx.lo[d], bx.hi[d]);
        }
    }
    let bx = w
        .domain
        .shrink_wrapped(&bx, w.particles.x[..n].iter().copied());
    w.domain.bounds = Some(bx);
    w.neighbor.force_rebuild = true;
    w.swept = None;
    sim.log.line("Changing box ...");
    for l in &log {
        sim.log.line(l);
    }
    Ok(())
}

/// The box a `remap` maps from: its lower corner and `1/L` per dimension (LIGGGHTS'
/// `h_inv`).
struct Saved {
    lo: [f64; 3],
    inv_len: [f64; 3],
}

impl Saved {
    fn of(b: &BoxBounds) -> Self {
        Saved {
            lo: b.lo,
            inv_len: std::array::from_fn(|d| 1.0 / (b.hi[d] - b.lo[d])),
        }
    }
}

/// One `x`, `y` or `z` parameter on the box `b`, with its `volume` dimensions.
fn resize(b: &mut BoxBounds, r: &Resize, unit: [f64; 3], span: &Span) -> Result<()> {
    let len = |b: &BoxBounds, d: usize| b.hi[d] - b.lo[d];
    let volume = len(b, 0) * len(b, 1) * len(b, 2);
    let d = r.dim;
    match r.style {
        ops::Style::Final(lo, hi) => {
            b.lo[d] = unit[d] * lo;
            b.hi[d] = unit[d] * hi;
        }
        ops::Style::Delta(dlo, dhi) => {
            b.lo[d] += unit[d] * dlo;
            b.hi[d] += unit[d] * dhi;
        }
        ops::Style::Scale(f) => scale_about_middle(b, d, f),
    }
    check_bounds(b, span)?;
    if let Some(first) = r.volume[0] {
        let new_volume = len(b, 0) * len(b, 1) * len(b, 2);
        let ratio = volume / new_volume;
        match r.volume[1] {
            None => scale_about_middle(b, first, ratio),
            Some(second) => {
                scale_about_middle(b, first, ratio.sqrt());
                scale_about_middle(b, second, ratio.sqrt());
            }
        }
        check_bounds(b, span)?;
    }
    Ok(())
}

/// Scale dimension `d` of `b` by `f` about its middle, in LIGGGHTS' order of operations.
fn scale_about_middle(b: &mut BoxBounds, d: usize, f: f64) {
    let mid = 0.5 * (b.lo[d] + b.hi[d]);
    let delta = b.lo[d] - mid;
    b.lo[d] = mid + f * delta;
    let delta = b.hi[d] - mid;
    b.hi[d] = mid + f * delta;
}

/// LIGGGHTS' "Box bounds are invalid": every dimension must keep `lo < hi`.
fn check_bounds(b: &BoxBounds, span: &Span) -> Result<()> {
    for (d, name) in ["x", "y", "z"].iter().enumerate() {
        let ordered = b.lo[d] < b.hi[d];
        if !ordered || !(b.hi[d] - b.lo[d]).is_finite() {
            return Err(InputError::at(
                span.clone(),
                format!(
                    "this change leaves the box with {name}lo = {} and {name}hi = {}: the box must have {name}lo < {name}hi",
                    b.lo[d], b.hi[d]
                ),
            ));
        }
    }
    Ok(())
}

/// New faces; a dimension whose upper face stops being periodic has its image flags set
/// to 0 (as LIGGGHTS' `Domain::set_boundary` from change_box).
fn set_boundary(sim: &mut Simulation, faces: &[[Face; 2]; 3]) {
    let w = &mut sim.world;
    for d in 0..3 {
        let was_periodic = w.domain.faces[d][1] == Face::Periodic;
        if was_periodic && faces[d][1] != Face::Periodic {
            let n = w.particles.nlocal;
            for im in &mut w.particles.image[..n] {
                im[d] = 0;
            }
        }
    }
    w.domain.faces = *faces;
}
