//! Evaluating a run of pairs, in list order, with the scalar or the batched
//! kernel, and handing each touching pair's result to a sink in that order.

use super::batch::{self, BatchModel, BlockParams, HeatMode, Inputs, Outputs, Uniform, LANES};
use super::{PairEval, PairResult};
use crate::heat::conductivity_factor;

/// Which kernel evaluates the pairs.
#[derive(Clone, Copy, Debug)]
pub(super) enum Kernel {
    /// The scalar contact models (every model).
    Scalar,
    /// The batched kernel (see [`BatchModel::new`] for the models it covers).
    Batch(BatchModel),
}

impl Kernel {
    /// The fastest kernel for the pass `ev` (the batched one when it covers the model).
    pub fn choose(ev: &PairEval<'_>, hl: usize) -> Kernel {
        match BatchModel::new(ev.model) {
            Some(m) if m.has_history() == (hl == 3) => Kernel::Batch(m),
            _ => Kernel::Scalar,
        }
    }
}

/// The lane buffers of the batched kernel, and which pair each filled lane holds.
pub(super) struct Block {
    inputs: Box<Inputs>,
    outputs: Box<Outputs>,
    /// Index (in the run of pairs) of the pair in each lane.
    pos: [u32; LANES],
    /// Whether the pair in each lane conducts heat.
    conducting: [bool; LANES],
    /// Lanes filled.
    n: usize,
    /// Conductivity factor `4 ki kj / (ki + kj)` of every type pair (row-major).
    factors: Vec<f64>,
}

impl Default for Block {
    fn default() -> Self {
        Block {
            inputs: Inputs::boxed(),
            outputs: Outputs::boxed(),
            pos: [0; LANES],
            conducting: [false; LANES],
            n: 0,
            factors: Vec::new(),
        }
    }
}

/// Evaluate `pairs` (history `hist`, `hl` values per pair) in order and give every touching
/// pair's result to `sink` (with its index in `pairs`). With `keep_history` false the history is read but not changed
/// (the evaluation works on a copy).
#[allow(clippy::too_many_arguments)]
pub(super) fn run(
    ev: &PairEval<'_>,
    kernel: Kernel,
    block: &mut Block,
    pairs: &[[u32; 2]],
    hist: &mut [f64],
    hl: usize,
    keep_history: bool,
    sink: &mut impl FnMut(usize, [u32; 2], &PairResult),
) {
    match kernel {
        Kernel::Scalar => {
            let mut copy = [0.0; 8];
            for (k, &pr) in pairs.iter().enumerate() {
                let h = &mut hist[k * hl..(k + 1) * hl];
                let r = if keep_history {
                    ev.eval(pr, h)
                } else {
                    copy[..hl].copy_from_slice(h);
                    ev.eval(pr, &mut copy[..hl])
                };
                if let Some(r) = r {
                    sink(k, pr, &r);
                }
            }
        }
        Kernel::Batch(model) => {
            let uniform = Uniform::of(ev.mat, ev.cond);
            let params = BlockParams {
                model,
                heat: HeatMode::of(ev.cond),
                dt: ev.dt,
                update_history: ev.update_history,
                uniform,
            };
            block.factors.clear();
            if let Some(c) = ev.cond {
                for ti in 0..c.ntypes {
                    for tj in 0..c.ntypes {
                        let (ki, kj) = (c.conductivity[ti], c.conductivity[tj]);
                        block.factors.push(conductivity_factor(ki, kj));
                    }
                }
            }
            let uniform = uniform.is_some();
            let write = keep_history && model.has_history();
            block.n = 0;
            for (k, &pr) in pairs.iter().enumerate() {
                if gather(ev, block, k, pr, hist, hl, uniform) && block.n == LANES {
                    scatter(params, block, pairs, hist, hl, write, sink);
                }
            }
            if block.n > 0 {
                scatter(params, block, pairs, hist, hl, write, sink);
            }
        }
    }
}

/// Put pair `k` into the next lane if it touches; false if it does not.
#[inline(always)]
fn gather(
    ev: &PairEval<'_>,
    b: &mut Block,
    k: usize,
    pr: [u32; 2],
    hist: &[f64],
    hl: usize,
    uniform: bool,
) -> bool {
    let (i, j) = (pr[0] as usize, pr[1] as usize);
    let (xi, xj) = (ev.x[i], ev.x[j]);
    let d = [xi[0] - xj[0], xi[1] - xj[1], xi[2] - xj[2]];
    let rsq = d[0] * d[0] + d[1] * d[1] + d[2] * d[2];
    let (ri, rj) = (ev.radius[i], ev.radius[j]);
    let radsum = ri + rj;
    if rsq >= radsum * radsum {
        return false;
    }
    let l = b.n;
    let a = &mut *b.inputs;
    a.dx[l] = d[0];
    a.dy[l] = d[1];
    a.dz[l] = d[2];
    a.rsq[l] = rsq;
    a.radi[l] = ri;
    a.radj[l] = rj;
    let (mi, mj) = (ev.rmass[i], ev.rmass[j]);
    a.massi[l] = mi;
    a.massj[l] = mj;
    let (fi, fj) = (ev.mask[i] & ev.frozen != 0, ev.mask[j] & ev.frozen != 0);
    a.frozen[l] = if fi || fj { 1.0 } else { 0.0 };
    a.mfrozen[l] = if fj { mi } else { mj };
    let (vi, vj) = (ev.v[i], ev.v[j]);
    a.vrx[l] = vi[0] - vj[0];
    a.vry[l] = vi[1] - vj[1];
    a.vrz[l] = vi[2] - vj[2];
    let (wi, wj) = (ev.omega[i], ev.omega[j]);
    a.wix[l] = wi[0];
    a.wiy[l] = wi[1];
    a.wiz[l] = wi[2];
    a.wjx[l] = wj[0];
    a.wjy[l] = wj[1];
    a.wjz[l] = wj[2];
    if hl >= 3 {
        let h = &hist[k * hl..k * hl + 3];
        a.sx[l] = h[0];
        a.sy[l] = h[1];
        a.sz[l] = h[2];
    }
    let (ti, tj) = if uniform {
        (0, 0)
    } else {
        let t = (ev.kind[i] - 1, ev.kind[j] - 1);
        batch::set_coefficients(a, l, ev.mat, t.0, t.1);
        t
    };
    let conducting = match (ev.cond, ev.temp) {
        (Some(c), Some(temp)) if (ev.mask[i] | ev.mask[j]) & c.group != 0 => {
            a.ti[l] = temp[i];
            a.tj[l] = temp[j];
            if !uniform {
                a.factor[l] = b.factors[ti * c.ntypes + tj];
                if let Some(f) = &c.area_factor {
                    a.area_factor[l] = f[ti * c.ntypes + tj];
                }
            }
            true
        }
        _ => false,
    };
    b.conducting[l] = conducting;
    b.pos[l] = k as u32;
    b.n += 1;
    true
}

/// Evaluate the filled lanes and hand them to `sink` in order (writing back the history).
#[inline(never)]
fn scatter(
    params: BlockParams,
    b: &mut Block,
    pairs: &[[u32; 2]],
    hist: &mut [f64],
    hl: usize,
    write: bool,
    sink: &mut impl FnMut(usize, [u32; 2], &PairResult),
) {
    batch::evaluate(params, &b.inputs, &mut b.outputs, b.n);
    let o = &*b.outputs;
    for l in 0..b.n {
        let k = b.pos[l] as usize;
        if write {
            let h = &mut hist[k * hl..k * hl + 3];
            h[0] = o.sx[l];
            h[1] = o.sy[l];
            h[2] = o.sz[l];
        }
        let conducting = b.conducting[l];
        let r = PairResult {
            force: [o.fx[l], o.fy[l], o.fz[l]],
            torque_i: [o.tix[l], o.tiy[l], o.tiz[l]],
            torque_j: [o.tjx[l], o.tjy[l], o.tjz[l]],
            heat: if conducting { o.heat[l] } else { 0.0 },
            area: if conducting { o.area[l] } else { 0.0 },
            conductance: if conducting { o.conductance[l] } else { 0.0 },
            touching: true,
            conducting,
        };
        sink(k, pairs[k], &r);
    }
    b.n = 0;
}
