//! The rows of `compute pair/gran/local`: the particle-particle contacts of the pair list,
//! evaluated again at the current state (read-only: the pair list and its history are not
//! changed), as LIGGGHTS 3.8.0's `PairGran::compute_pgl` evaluates them for the compute
//! (`shearupdate = 0`).
//!
//! A pair is listed when both particles are in the group and they overlap,
//! `r^2 < (r_i + r_j)^2` (the test of the force computation). Its orientation is that of
//! LIGGGHTS 3.8.0 with `newton off` on one process (measured):
//!
//! * two owned particles: the lower ID first (LIGGGHTS: the lower atom index, which is
//!   the lower ID until its first atom sort, `atom_modify sort`, every 1000 steps by
//!   default; the values of the other orientation are those of this row with i and j
//!   exchanged and the force, the normal and tangential parts and the history negated);
//! * a contact across a periodic face: the *higher* ID first, paired with the periodic
//!   image of the lower one near it (LIGGGHTS keeps that one of the two entries its
//!   `newton off` list holds), periodicity flag 1. granroast's list holds the pair once,
//!   lower ID first, with the image of the higher one: the row is evaluated in
//!   LIGGGHTS's orientation, on the image `x_lo - shift`, with the history negated (the
//!   history of the other orientation).
//!
//! Rows come sorted by the first particle's ID, then the second's: the order of
//! LIGGGHTS's loop over its neighbor list before its first atom sort (by atom index, which
//! is the ID order of a data file), up to the order of the partners of one particle,
//! which follows LIGGGHTS's bins (often ascending too). The order does not depend on the
//! number of threads. The contact force, torque and history are the
//! contact models' ([`crate::contact::ContactModel::pair`], the scalar path, on a copy of
//! the history); the other columns are computed as `ComputePairGranLocal::add_pair` does
//! (see [`super::pair_gran_local`]); the heat flow is the heat fix's
//! (`FixHeatGranCond::cpl_evaluate`): `hc (T_j - T_i)` with the contact area and
//! conductance of the pair conduction ([`crate::heat::Conduction::pair_area`]).

use super::pair_gran_local::{split_force, Keywords, Row};
use super::LocalData;
use crate::contact::PairContact;
use crate::simulation::Simulation;
use std::f64::consts::PI;

/// One listed contact: the particle indices in LIGGGHTS's orientation, the second one's
/// position (an image for a periodic contact) and the particle whose velocities and
/// temperature it has (for an image, a ghost of it: as in LIGGGHTS, the values of the
/// last forward communication, before the force computation), and where its history is
/// in the list.
struct Listed {
    i: usize,
    j: usize,
    xj: [f64; 3],
    j_state: usize,
    periodic: bool,
    pair: usize,
}

/// The contacts of the pair list with both particles in `group`, in output order.
fn listed(sim: &Simulation, group: u32) -> Vec<Listed> {
    let w = &sim.world;
    let p = &w.particles;
    let mut out = Vec::new();
    // a ghost of each owned particle that has one (filled when first needed)
    let mut ghost_of: Vec<usize> = Vec::new();
    for (k, pr) in w.neighbor.list.pairs.iter().enumerate() {
        let (a, b) = (pr[0] as usize, pr[1] as usize);
        if p.mask[a] & group == 0 || p.mask[b] & group == 0 {
            continue;
        }
        let (i, j, xj, j_state, periodic) = if b < p.nlocal {
            (a, b, p.x[b], b, false)
        } else {
            // LIGGGHTS's entry: the owner of the image, with the image of `a` near it
            let g = b - p.nlocal;
            let s = p.ghost_shift[g];
            let xa = p.x[a];
            let image = [xa[0] + -s[0], xa[1] + -s[1], xa[2] + -s[2]];
            if ghost_of.is_empty() {
                ghost_of = vec![usize::MAX; p.nlocal];
                for (g, &o) in p.ghost_owner.iter().enumerate().rev() {
                    ghost_of[o] = p.nlocal + g;
                }
            }
            let state = if ghost_of[a] == usize::MAX {
                a
            } else {
                ghost_of[a]
            };
            (p.ghost_owner[g], a, image, state, true)
        };
        let xi = p.x[i];
        let d = [xi[0] - xj[0], xi[1] - xj[1], xi[2] - xj[2]];
        let rsq = d[0] * d[0] + d[1] * d[1] + d[2] * d[2];
        let radsum = p.radius[i] + p.radius[j];
        if rsq >= radsum * radsum {
            continue;
        }
        out.push(Listed {
            i,
            j,
            xj,
            j_state,
            periodic,
            pair: k,
        });
    }
    out.sort_by_key(|l| (p.tag[l.i], p.tag[l.j]));
    out
}

/// The contact area of pair conduction as LIGGGHTS's `FixHeatGranCond` computes it:
/// [`crate::heat::Conduction::pair_area`], but for the overlap area the product of the
/// four factors taken first, `-pi/4 (a b c d) / r^2`, as LIGGGHTS writes it (the same
/// value to round-off).
fn conduction_area(
    cd: &crate::heat::Conduction,
    r: f64,
    ri: f64,
    rj: f64,
    ti: usize,
    tj: usize,
) -> f64 {
    if cd.area != crate::heat::AreaMode::Overlap {
        return cd.pair_area(r, ri, rj, ti, tj);
    }
    let d = match &cd.area_factor {
        Some(f) => crate::heat::scaled_distance(r, ri, rj, f[ti * cd.ntypes + tj]),
        None => r,
    };
    if d < ri.max(rj) {
        return crate::heat::projection_area(ri, rj);
    }
    -PI / 4.0 * ((d - ri - rj) * (d + ri - rj) * (d - ri + rj) * (d + ri + rj)) / (d * d)
}

/// Position `x` mapped into the box along its periodic axes (LAMMPS's `Domain::remap`).
fn remap(sim: &Simulation, mut x: [f64; 3]) -> [f64; 3] {
    let dom = &sim.world.domain;
    if let Some(b) = dom.bounds.as_ref() {
        for (d, c) in x.iter_mut().enumerate() {
            if dom.periodic(d) {
                let mut image = 0;
                crate::domain::wrap_periodic(c, &mut image, b.lo[d], b.hi[d]);
            }
        }
    }
    x
}

/// The rows (`cols` values each) for the keywords `kw`.
pub fn rows(
    sim: &Simulation,
    group: u32,
    kw: &Keywords,
    cols: usize,
) -> std::result::Result<LocalData, String> {
    let w = &sim.world;
    let Some(pair) = w.pair.as_ref() else {
        return Err("compute pair/gran/local: the pair style was removed".to_string());
    };
    let mut data = LocalData::new(cols);
    if !w.neighbor.list.matches(&w.particles) {
        return Err(
            "compute pair/gran/local: the neighbor list does not match the particles (evaluate it during a run)"
                .to_string(),
        );
    }
    let contacts = listed(sim, group);
    if contacts.is_empty() {
        return Ok(data);
    }
    let Some(mat) = pair.material.as_ref() else {
        return Err(
            "compute pair/gran/local: the pair style's materials are not set up yet (run first)"
                .to_string(),
        );
    };
    let p = &w.particles;
    let list = &w.neighbor.list;
    let hl = list.hist_len;
    let model_hl = pair.model.history_len();
    if cols != kw.columns(model_hl) {
        return Err(format!(
            "compute pair/gran/local: the pair style changed since the compute was defined (its contacts keep {model_hl} history values now): define the compute again"
        ));
    }
    let cond = w.conduction.as_ref().filter(|_| kw.heat_flux);
    let temp = cond.map(|c| p.values(c.temp));
    // the model's history (zero if the list holds none for it yet)
    let mut hist = vec![0.0; model_hl];
    data.values.reserve(contacts.len() * cols);
    for l in &contacts {
        let (i, j, js) = (l.i, l.j, l.j_state);
        let (xi, xj) = (p.x[i], l.xj);
        let stored = list
            .history
            .get(l.pair * hl..(l.pair + 1) * hl)
            .filter(|_| hl == model_hl)
            .unwrap_or_default();
        hist.iter_mut().for_each(|h| *h = 0.0);
        for (h, s) in hist.iter_mut().zip(stored) {
            *h = if l.periodic { -*s } else { *s };
        }
        let delta = [xi[0] - xj[0], xi[1] - xj[1], xi[2] - xj[2]];
        let (ri, rj) = (p.radius[i], p.radius[j]);
        // the partner's motion is its image's (`js`) for a pair across a periodic face
        let c = PairContact {
            vj: p.v[js],
            omegaj: p.omega[js],
            ..PairContact::between(p, i, j, delta, w.frozen_bits, w.dt, false)
        };
        let rsq = c.rsq;
        let out = pair.model.pair(mat, &c, &mut hist);
        let r = rsq.sqrt();
        let (fnorm, ftan) = split_force(out.force_i, [xj[0] - xi[0], xj[1] - xi[1], xj[2] - xi[2]]);
        let heat_flux = match (cond, temp) {
            (Some(cd), Some(t)) if cd.enabled => {
                let area = conduction_area(cd, r, ri, rj, c.typei, c.typej);
                cd.pair_conductance(area, c.typei, c.typej) * (t[js] - t[i])
            }
            _ => 0.0,
        };
        let row = Row {
            pos: [remap(sim, xi), remap(sim, xj)],
            vel: [p.v[i], p.v[js]],
            id: [
                p.tag[i] as f64,
                p.tag[j] as f64,
                if l.periodic { 1.0 } else { 0.0 },
            ],
            force: out.force_i,
            force_normal: fnorm,
            force_tangential: ftan,
            torque: out.torque_i,
            // after the evaluation, as LIGGGHTS reads it (unchanged: no history update)
            history: &hist,
            contact_area: -PI / 4.0
                * ((r - ri - rj) * (r + ri - rj) * (r - ri + rj) * (r + ri + rj))
                / rsq,
            delta: ri + rj - r,
            contact_point: std::array::from_fn(|d| (xi[d] * rj + xj[d] * ri) / (ri + rj)),
            heat_flux,
        };
        row.push(kw, &mut data.values);
    }
    Ok(data)
}
