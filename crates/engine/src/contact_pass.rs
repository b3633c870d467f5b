//! The contact pass: one loop over the pair list computing, for every pair in
//! contact, the force, the torques and (when a heat model is active) the heat
//! flow, from the same geometry.
//!
//! With one thread the pairs are evaluated and added to the particles in list
//! order. With several, the pairs (the expensive part) are evaluated in
//! parallel into a per-pair result buffer, which is then added to the
//! particles in list order. Each particle thus receives the same additions
//! in the same order either way, so the result is the same to the bit for
//! any number of threads.

use crate::contact::{ContactForces, ContactModel, MaterialTable, PairContact};
use crate::heat::Conduction;
use crate::particles::{Particles, PropId};
use crate::world::World;
use std::sync::atomic::{AtomicBool, AtomicUsize, Ordering};
use std::sync::Mutex;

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
    #[inline(always)]
    /// The pair's contribution, None when the two do not touch.
    fn eval(&self, pr: [u32; 2], hist: &mut [f64]) -> Option<PairResult> {
        let p = self;
        let (i, j) = (pr[0] as usize, pr[1] as usize);
        let (xi, xj) = (p.x[i], p.x[j]);
        let delta = [xi[0] - xj[0], xi[1] - xj[1], xi[2] - xj[2]];
        let rsq = delta[0] * delta[0] + delta[1] * delta[1] + delta[2] * delta[2];
        let radsum = p.radius[i] + p.radius[j];
        if rsq >= radsum * radsum {
            // LIGGGHTS 3.8.0 keeps the history of a pair that separated until the
            // next neighbor rebuild (see neighbor::Neighbor::build)
            return None;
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
        Some(res)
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
    if parallel && scratch.results.len() != npairs {
        scratch.results.resize(npairs, PairResult::default());
    }
    let p = &mut w.particles;
    let mut heat = HeatData::take(p, heat_cols);
    let data = heat_cols.is_some_and(|h| h.data.is_some());
    let mut f = std::mem::take(&mut p.f);
    let mut torque = std::mem::take(&mut p.torque);
    {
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
        let mut out = Accumulator {
            f: &mut f,
            torque: &mut torque,
            heat: heat.as_mut(),
            data,
            x: ev.x,
        };
        if parallel {
            pipelined(
                &ev,
                &mut out,
                &list.pairs,
                &mut list.history,
                hl,
                &mut scratch.results,
                pool,
            );
        } else {
            // one thread: evaluate and add in list order
            for (k, &pr) in list.pairs.iter().enumerate() {
                if let Some(r) = ev.eval(pr, &mut list.history[k * hl..(k + 1) * hl]) {
                    out.add(pr, &r);
                }
            }
        }
    }
    p.f = f;
    p.torque = torque;
    if let (Some(h), Some(cols)) = (heat, heat_cols) {
        h.put(p, cols);
    }
}

/// Several threads: chunks of pairs are evaluated by whichever thread takes them
/// next, into the result buffer; this thread adds the chunks to the particles
/// strictly in list order (evaluating chunks itself while it waits), so the
/// additions are those of the one-thread path, in the same order.
fn pipelined(
    ev: &PairEval<'_>,
    out: &mut Accumulator<'_>,
    pairs: &[[u32; 2]],
    history: &mut [f64],
    hl: usize,
    results: &mut [PairResult],
    pool: &rayon::ThreadPool,
) {
    let mut hist_chunks: Vec<&mut [f64]> = if hl > 0 {
        history.chunks_mut(CHUNK * hl).collect()
    } else {
        Vec::new()
    };
    let slots: Vec<Mutex<Slot<'_>>> = results
        .chunks_mut(CHUNK)
        .enumerate()
        .map(|(c, res)| {
            let hist = if hl > 0 {
                std::mem::take(&mut hist_chunks[c])
            } else {
                &mut [][..]
            };
            Mutex::new(Slot { res, hist })
        })
        .collect();
    let done: Vec<AtomicBool> = (0..slots.len()).map(|_| AtomicBool::new(false)).collect();
    let next = AtomicUsize::new(0);
    let work = |c: usize| {
        let mut slot = slots[c].lock().unwrap_or_else(|e| e.into_inner());
        let Slot { res, hist } = &mut *slot;
        for (o, r) in res.iter_mut().enumerate() {
            match ev.eval(pairs[c * CHUNK + o], &mut hist[o * hl..(o + 1) * hl]) {
                Some(res) => *r = res,
                None => r.touching = false,
            }
        }
        done[c].store(true, Ordering::Release);
    };
    let take_one = || {
        let c = next.fetch_add(1, Ordering::Relaxed);
        let any = c < slots.len();
        if any {
            work(c);
        }
        any
    };
    // the pool has threads - 1 workers: with this thread, `threads` in all
    let helpers = pool.current_num_threads();
    pool.in_place_scope(|scope| {
        for _ in 0..helpers {
            scope.spawn(|_| while take_one() {});
        }
        for c in 0..slots.len() {
            while !done[c].load(Ordering::Acquire) {
                if !take_one() {
                    std::hint::spin_loop();
                }
            }
            let slot = slots[c].lock().unwrap_or_else(|e| e.into_inner());
            for (o, r) in slot.res.iter().enumerate() {
                out.add(pairs[c * CHUNK + o], r);
            }
        }
    });
}

/// One chunk of the result buffer and of the contact history.
struct Slot<'a> {
    res: &'a mut [PairResult],
    hist: &'a mut [f64],
}

/// Adds pair results to the particles, in the order it is given them.
struct Accumulator<'a> {
    f: &'a mut [[f64; 3]],
    torque: &'a mut [[f64; 3]],
    heat: Option<&'a mut HeatData>,
    data: bool,
    x: &'a [[f64; 3]],
}

impl Accumulator<'_> {
    #[inline(always)]
    fn add(&mut self, pr: [u32; 2], r: &PairResult) {
        if !r.touching {
            return;
        }
        let (i, j) = (pr[0] as usize, pr[1] as usize);
        add_force(r, false, &mut self.f[i], &mut self.torque[i]);
        add_force(r, true, &mut self.f[j], &mut self.torque[j]);
        if let (true, Some(h)) = (r.conducting, self.heat.as_deref_mut()) {
            let x = self.x;
            let q = r.heat;
            h.flux[i] += q;
            h.flux[j] -= q;
            let half = 0.5 * q;
            for d in 0..3 {
                let v = half * (x[i][d] - x[j][d]);
                h.dir[3 * i + d] += v;
                h.dir[3 * j + d] += v;
            }
            h.g[i] += r.conductance;
            h.g[j] += r.conductance;
            if self.data {
                h.count[i] += 1.0;
                h.count[j] += 1.0;
                h.area[i] += r.area;
                h.area[j] += r.area;
            }
        }
    }
}
