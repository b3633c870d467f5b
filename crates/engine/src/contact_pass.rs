//! The contact pass: one loop over the pair list computing, for every pair in
//! contact, the force, the torques and (when a heat model is active) the heat
//! flow, from the same geometry.
//!
//! With one thread the pairs are evaluated and added to the particles in list
//! order. With several, the pairs are evaluated in parallel into a per-pair
//! result buffer, and then every particle sums the results of its pairs, in
//! list order, from its incidence list (built with the neighbor list). Each
//! particle thus receives the same additions in the same order either way,
//! so the result is the same to the bit for any number of threads.

use crate::contact::{ContactForces, ContactModel, MaterialTable, PairContact};
use crate::heat::Conduction;
use crate::neighbor::SECOND;
use crate::particles::{Particles, PropId};
use crate::world::World;
use rayon::prelude::*;

/// Pairs (or particles) handed to one task.
const CHUNK: usize = 2048;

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

/// What evaluating a pair needs, borrowed from the world (read-only columns).
struct PairEval<'a> {
    x: &'a [[f64; 3]],
    v: &'a [[f64; 3]],
    omega: &'a [[f64; 3]],
    radius: &'a [f64],
    rmass: &'a [f64],
    mask: &'a [u32],
    kind: &'a [usize],
    model: &'a ContactModel,
    mat: &'a MaterialTable,
    cond: Option<&'a Conduction>,
    temp: Option<&'a [f64]>,
    frozen: u32,
    dt: f64,
    update_history: bool,
}

impl PairEval<'_> {
    #[inline]
    fn eval(&self, pr: [u32; 2], hist: &mut [f64]) -> PairResult {
        let p = self;
        let (i, j) = (pr[0] as usize, pr[1] as usize);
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
            frozen_i: p.mask[i] & self.frozen != 0,
            frozen_j: p.mask[j] & self.frozen != 0,
            vi: p.v[i],
            vj: p.v[j],
            omegai: p.omega[i],
            omegaj: p.omega[j],
            typei: p.kind[i] - 1,
            typej: p.kind[j] - 1,
            dt: self.dt,
            update_history: self.update_history,
        };
        let ContactForces {
            force_i,
            torque_i,
            torque_j,
            ..
        } = self.model.pair(self.mat, &c, hist);
        let mut res = PairResult {
            force: force_i,
            torque_i,
            torque_j,
            touching: true,
            ..PairResult::default()
        };
        if let (Some(cond), Some(temp)) = (self.cond, self.temp) {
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
    }
}

impl<'a> PairEval<'a> {
    #[allow(clippy::too_many_arguments)]
    fn new(
        p: &'a Particles,
        model: &'a ContactModel,
        mat: &'a MaterialTable,
        cond: Option<&'a Conduction>,
        temp: Option<&'a [f64]>,
        frozen: u32,
        dt: f64,
        update_history: bool,
    ) -> Self {
        PairEval {
            x: &p.x,
            v: &p.v,
            omega: &p.omega,
            radius: &p.radius,
            rmass: &p.rmass,
            mask: &p.mask,
            kind: &p.kind,
            model,
            mat,
            cond,
            temp,
            frozen,
            dt,
            update_history,
        }
    }
}

/// The per-particle heat columns the pass writes.
#[derive(Clone, Copy)]
struct HeatCols {
    flux: PropId,
    dirflux: PropId,
    conductance: PropId,
    data: Option<(PropId, PropId)>,
}

/// The heat columns, taken out of the particle store for the duration of the pass.
#[derive(Default)]
struct HeatData {
    flux: Vec<f64>,
    dir: Vec<f64>,
    g: Vec<f64>,
    count: Vec<f64>,
    area: Vec<f64>,
}

impl HeatData {
    fn take(p: &mut Particles, h: Option<HeatCols>) -> Option<HeatData> {
        let h = h?;
        let mut t = |c: PropId| std::mem::take(&mut p.extra[c.0].data);
        let mut d = HeatData {
            flux: t(h.flux),
            dir: t(h.dirflux),
            g: t(h.conductance),
            ..HeatData::default()
        };
        if let Some((c, a)) = h.data {
            d.count = t(c);
            d.area = t(a);
        }
        Some(d)
    }

    fn put(self, p: &mut Particles, h: HeatCols) {
        p.extra[h.flux.0].data = self.flux;
        p.extra[h.dirflux.0].data = self.dir;
        p.extra[h.conductance.0].data = self.g;
        if let Some((c, a)) = h.data {
            p.extra[c.0].data = self.count;
            p.extra[a.0].data = self.area;
        }
    }
}

/// Running sums of one particle's heat terms.
#[derive(Clone, Copy, Default)]
struct HeatSums {
    flux: f64,
    dir: [f64; 3],
    g: f64,
    count: f64,
    area: f64,
}

impl HeatSums {
    #[inline]
    fn add(&mut self, r: &PairResult, second: bool, dx: &[f64; 3]) {
        if second {
            self.flux -= r.heat;
        } else {
            self.flux += r.heat;
        }
        for d in 0..3 {
            self.dir[d] += 0.5 * r.heat * dx[d];
        }
        self.g += r.conductance;
        self.count += 1.0;
        self.area += r.area;
    }

    #[inline]
    fn load(h: &HeatData, a: usize, data: bool) -> HeatSums {
        HeatSums {
            flux: h.flux[a],
            dir: [h.dir[3 * a], h.dir[3 * a + 1], h.dir[3 * a + 2]],
            g: h.g[a],
            count: if data { h.count[a] } else { 0.0 },
            area: if data { h.area[a] } else { 0.0 },
        }
    }

    #[inline]
    fn store(&self, h: &mut HeatData, a: usize, data: bool) {
        h.flux[a] = self.flux;
        h.dir[3 * a..3 * a + 3].copy_from_slice(&self.dir);
        h.g[a] = self.g;
        if data {
            h.count[a] = self.count;
            h.area[a] = self.area;
        }
    }
}

/// Add one pair's force and torque to particle `a` (`second`: it is the pair's second particle).
#[inline]
fn add_force(r: &PairResult, second: bool, f: &mut [f64; 3], t: &mut [f64; 3]) {
    if second {
        for d in 0..3 {
            f[d] -= r.force[d];
            t[d] += r.torque_j[d];
        }
    } else {
        for d in 0..3 {
            f[d] += r.force[d];
            t[d] += r.torque_i[d];
        }
    }
}

/// Compute all particle-particle contacts and add their forces, torques and heat flows.
///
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
    let cond = w
        .conduction
        .as_ref()
        .filter(|c| c.enabled && update_history);
    let heat_cols = cond.map(|c| HeatCols {
        flux: c.flux,
        dirflux: c.dirflux,
        conductance: c.conductance,
        data: c.contact_data,
    });
    let list = &mut w.neighbor.list;
    let hl = list.hist_len;
    let npairs = list.pairs.len();
    let parallel = w.threads > 1 && npairs > 2 * CHUNK;
    if !parallel {
        // one thread: evaluate and add in list order
        let p = &mut w.particles;
        let mut heat = HeatData::take(p, heat_cols);
        let data = heat_cols.is_some_and(|h| h.data.is_some());
        let mut f = std::mem::take(&mut p.f);
        let mut torque = std::mem::take(&mut p.torque);
        let temp = cond.map(|c| p.values(c.temp));
        let ev = PairEval::new(
            p,
            &pair.model,
            mat,
            cond,
            temp,
            w.frozen_bits,
            w.dt,
            update_history,
        );
        for k in 0..npairs {
            let pr = list.pairs[k];
            let r = ev.eval(pr, &mut list.history[k * hl..(k + 1) * hl]);
            if !r.touching {
                continue;
            }
            let (i, j) = (pr[0] as usize, pr[1] as usize);
            add_force(&r, false, &mut f[i], &mut torque[i]);
            add_force(&r, true, &mut f[j], &mut torque[j]);
            if let (true, Some(h)) = (r.conducting, heat.as_mut()) {
                let x = ev.x;
                let dx = [x[i][0] - x[j][0], x[i][1] - x[j][1], x[i][2] - x[j][2]];
                for (a, second) in [(i, false), (j, true)] {
                    let mut sums = HeatSums::load(h, a, data);
                    sums.add(&r, second, &dx);
                    sums.store(h, a, data);
                }
            }
        }
        p.f = f;
        p.torque = torque;
        if let (Some(h), Some(cols)) = (heat, heat_cols) {
            h.put(p, cols);
        }
        return;
    }
    // several threads: evaluate in parallel ...
    scratch.results.clear();
    scratch.results.resize(npairs, PairResult::default());
    {
        let p = &w.particles;
        let temp = cond.map(|c| p.values(c.temp));
        let ev = PairEval::new(
            p,
            &pair.model,
            mat,
            cond,
            temp,
            w.frozen_bits,
            w.dt,
            update_history,
        );
        let pairs = &list.pairs;
        let results = &mut scratch.results;
        let history = &mut list.history;
        pool.install(|| {
            if hl > 0 {
                results
                    .par_chunks_mut(CHUNK)
                    .zip(history.par_chunks_mut(CHUNK * hl))
                    .enumerate()
                    .for_each(|(c, (res, hist))| {
                        for (o, r) in res.iter_mut().enumerate() {
                            *r = ev.eval(pairs[c * CHUNK + o], &mut hist[o * hl..(o + 1) * hl]);
                        }
                    });
            } else {
                results
                    .par_chunks_mut(CHUNK)
                    .enumerate()
                    .for_each(|(c, res)| {
                        for (o, r) in res.iter_mut().enumerate() {
                            *r = ev.eval(pairs[c * CHUNK + o], &mut []);
                        }
                    });
            }
        });
    }
    // ... then every particle sums its pairs in list order
    gather(w, &scratch.results, heat_cols, pool);
}

/// Sum each particle's pair results, in pair order, in parallel over particles.
fn gather(
    w: &mut World,
    results: &[PairResult],
    heat_cols: Option<HeatCols>,
    pool: &rayon::ThreadPool,
) {
    let list = &w.neighbor.list;
    let p = &mut w.particles;
    let data = heat_cols.is_some_and(|h| h.data.is_some());
    let mut heat = HeatData::take(p, heat_cols);
    let x = &p.x;
    let pairs = &list.pairs;
    let start = &list.incidence_start;
    let inc = &list.incidence;
    // the sums of particle a: its force, torque and (with heat) heat terms
    let sum = |a: usize, f: &mut [f64; 3], t: &mut [f64; 3], mut h: Option<&mut HeatSums>| {
        for &e in &inc[start[a] as usize..start[a + 1] as usize] {
            let k = (e & !SECOND) as usize;
            let r = &results[k];
            if !r.touching {
                continue;
            }
            let second = e & SECOND != 0;
            add_force(r, second, f, t);
            if let (true, Some(h)) = (r.conducting, h.as_deref_mut()) {
                let [i, j] = pairs[k];
                let (i, j) = (i as usize, j as usize);
                let dx = [x[i][0] - x[j][0], x[i][1] - x[j][1], x[i][2] - x[j][2]];
                h.add(r, second, &dx);
            }
        }
    };
    let f = &mut p.f;
    let t = &mut p.torque;
    pool.install(|| match heat.as_mut() {
        None => f
            .par_chunks_mut(CHUNK)
            .zip(t.par_chunks_mut(CHUNK))
            .enumerate()
            .for_each(|(c, (fc, tc))| {
                for (o, (fa, ta)) in fc.iter_mut().zip(tc.iter_mut()).enumerate() {
                    sum(c * CHUNK + o, fa, ta, None);
                }
            }),
        Some(h) => {
            // heat sums are computed into a per-particle buffer, then stored
            let n = f.len();
            let mut sums: Vec<HeatSums> = (0..n).map(|a| HeatSums::load(h, a, data)).collect();
            f.par_chunks_mut(CHUNK)
                .zip(t.par_chunks_mut(CHUNK))
                .zip(sums.par_chunks_mut(CHUNK))
                .enumerate()
                .for_each(|(c, ((fc, tc), sc))| {
                    for o in 0..fc.len() {
                        sum(c * CHUNK + o, &mut fc[o], &mut tc[o], Some(&mut sc[o]));
                    }
                });
            for (a, s) in sums.iter().enumerate() {
                s.store(h, a, data);
            }
        }
    });
    if let (Some(h), Some(cols)) = (heat, heat_cols) {
        h.put(p, cols);
    }
}
