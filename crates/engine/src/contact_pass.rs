//! The contact pass: one loop over the pair list computing, for every pair in
//! contact, the force, the torques and (when a heat model is active) the heat
//! flow, from the same geometry.
//!
//! Pairs are evaluated in parallel into a per-pair result buffer, then added
//! to the particles in list order by one thread. Each pair's result does not
//! depend on how the pairs were split between threads, and the order of the
//! additions is fixed, so the result is the same to the bit for any number of
//! threads.

use crate::contact::{ContactForces, PairContact};
use crate::world::World;
use rayon::prelude::*;

/// Pairs handed to one task.
const CHUNK: usize = 1024;

/// One pair's contribution (zero when not in contact).
#[derive(Clone, Copy, Debug, Default)]
pub struct PairResult {
    /// Force on the first particle (the second gets the negative).
    pub force: [f64; 3],
    /// Torque on the first particle.
    pub torque_i: [f64; 3],
    /// Torque on the second particle.
    pub torque_j: [f64; 3],
    /// Heat flow into the first particle (W); the second gets the negative.
    pub heat: f64,
    /// Contact area used for conduction (store_contact_data).
    pub area: f64,
    /// Conductance of the contact (W/K).
    pub conductance: f64,
    /// Whether the pair touches.
    pub touching: bool,
    /// Whether the pair conducted heat.
    pub conducting: bool,
}

/// Scratch space of the contact pass, kept between steps (no allocation in the step).
#[derive(Default)]
pub struct ContactScratch {
    results: Vec<PairResult>,
}

/// Compute all particle-particle contacts and add their forces and torques.
/// `update_history` is false for the setup force computation before the first step (as LIGGGHTS).
pub fn compute(
    w: &mut World,
    scratch: &mut ContactScratch,
    pool: &rayon::ThreadPool,
    update_history: bool,
) {
    let Some(pair) = w.pair.as_ref() else {
        return;
    };
    let Some(mat) = pair.material.as_ref() else {
        return;
    };
    let model = &pair.model;
    let list = &mut w.neighbor.list;
    let npairs = list.pairs.len();
    scratch.results.clear();
    scratch.results.resize(npairs, PairResult::default());
    let p = &w.particles;
    let frozen = w.frozen_bits;
    let dt = w.dt;
    let hl = list.hist_len;
    let pairs = &list.pairs;
    let cond = w
        .conduction
        .as_ref()
        .filter(|c| c.enabled && update_history);
    let temp = cond.map(|c| p.values(c.temp));
    let eval = |k: usize, hist: &mut [f64]| -> PairResult {
        let [i, j] = pairs[k];
        let (i, j) = (i as usize, j as usize);
        let (xi, xj) = (p.x[i], p.x[j]);
        let delta = [xi[0] - xj[0], xi[1] - xj[1], xi[2] - xj[2]];
        let rsq = delta[0] * delta[0] + delta[1] * delta[1] + delta[2] * delta[2];
        let radsum = p.radius[i] + p.radius[j];
        if rsq >= radsum * radsum {
            // LIGGGHTS 3.8.0 keeps the history of a pair that separated until the
            // next neighbor rebuild (see neighbor::Neighbor::build)
            return PairResult::default();
        }
        let c = PairContact {
            delta,
            rsq,
            radi: p.radius[i],
            radj: p.radius[j],
            massi: p.rmass[i],
            massj: p.rmass[j],
            frozen_i: p.mask[i] & frozen != 0,
            frozen_j: p.mask[j] & frozen != 0,
            vi: p.v[i],
            vj: p.v[j],
            omegai: p.omega[i],
            omegaj: p.omega[j],
            typei: p.kind[i] - 1,
            typej: p.kind[j] - 1,
            dt,
            update_history,
        };
        let ContactForces {
            force_i,
            torque_i,
            torque_j,
            ..
        } = model.pair(mat, &c, hist);
        let mut res = PairResult {
            force: force_i,
            torque_i,
            torque_j,
            touching: true,
            ..PairResult::default()
        };
        if let (Some(cond), Some(temp)) = (cond, temp) {
            if (p.mask[i] | p.mask[j]) & cond.group != 0 {
                let r = rsq.sqrt();
                let area = cond.pair_area(r, p.radius[i], p.radius[j], c.typei, c.typej);
                let hc = cond.pair_conductance(area, c.typei, c.typej);
                res.heat = hc * (temp[j] - temp[i]);
                res.area = area;
                res.conductance = hc;
                res.conducting = true;
            }
        }
        res
    };
    let results = &mut scratch.results;
    if w.threads > 1 && npairs > 4 * CHUNK {
        pool.install(|| {
            if hl > 0 {
                results
                    .par_chunks_mut(CHUNK)
                    .zip(list.history.par_chunks_mut(CHUNK * hl))
                    .enumerate()
                    .for_each(|(c, (res, hist))| {
                        for (o, r) in res.iter_mut().enumerate() {
                            *r = eval(c * CHUNK + o, &mut hist[o * hl..(o + 1) * hl]);
                        }
                    });
            } else {
                results
                    .par_chunks_mut(CHUNK)
                    .enumerate()
                    .for_each(|(c, res)| {
                        for (o, r) in res.iter_mut().enumerate() {
                            *r = eval(c * CHUNK + o, &mut []);
                        }
                    });
            }
        });
    } else {
        for (k, r) in results.iter_mut().enumerate() {
            *r = eval(k, &mut list.history[k * hl..(k + 1) * hl]);
        }
    }
    let p = &mut w.particles;
    let heat_cols = w
        .conduction
        .as_ref()
        .filter(|c| c.enabled && update_history)
        .map(|c| (c.flux, c.dirflux, c.conductance, c.contact_data));
    for (k, r) in scratch.results.iter().enumerate() {
        if !r.touching {
            continue;
        }
        let [i, j] = w.neighbor.list.pairs[k];
        let (i, j) = (i as usize, j as usize);
        for d in 0..3 {
            p.f[i][d] += r.force[d];
            p.f[j][d] -= r.force[d];
            p.torque[i][d] += r.torque_i[d];
            p.torque[j][d] += r.torque_j[d];
        }
        if let (true, Some((flux, dirflux, conductance, data))) = (r.conducting, heat_cols) {
            let q = r.heat;
            p.extra[flux.0].data[i] += q;
            p.extra[flux.0].data[j] -= q;
            let (xi, xj) = (p.x[i], p.x[j]);
            let dir = &mut p.extra[dirflux.0].data;
            for d in 0..3 {
                let v = 0.5 * q * (xi[d] - xj[d]);
                dir[3 * i + d] += v;
                dir[3 * j + d] += v;
            }
            let g = &mut p.extra[conductance.0].data;
            g[i] += r.conductance;
            g[j] += r.conductance;
            if let Some((count, area)) = data {
                p.extra[count.0].data[i] += 1.0;
                p.extra[count.0].data[j] += 1.0;
                p.extra[area.0].data[i] += r.area;
                p.extra[area.0].data[j] += r.area;
            }
        }
    }
}
