//! Evaluating a run of pairs, in list order, with the scalar or the batched
//! kernel, and handing each touching pair's result to a sink in that order.

use super::batch::{self, BatchModel, BlockParams, HeatMode, Inputs, Outputs, Uniform, LANES};
use super::prefetch::{self, prefetch};
use super::{Columns, PairEval, PairResult};
use crate::heat::conductivity_factor;

/// Where the results of [`run`] go, in list order.
pub(super) trait Sink {
    /// The result `r` of touching pair `pr`, the `k`-th of the run.
    fn take(&mut self, k: usize, pr: [u32; 2], r: &PairResult);

    /// Hint that particle `j`'s sums will be added to soon (see [`prefetch()`]).
    #[inline(always)]
    fn prefetch(&self, _j: usize) {}

    /// The lanes of a block of the batched kernel (pairs of the run `pairs`), in order.
    #[inline(always)]
    fn take_lanes(&mut self, pairs: &[[u32; 2]], lanes: &Lanes<'_>) {
        for (l, &k) in lanes.pos.iter().enumerate() {
            let k = k as usize;
            self.take(k, pairs[k], &lanes.result(l & (LANES - 1)));
        }
    }
}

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
///
/// Aligned to two cache lines: the blocks of the threads sit side by side in one vector,
/// and the counters each thread writes for every pair must not share a line.
#[repr(align(128))]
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

const _: () = assert!(std::mem::align_of::<Block>() >= 128);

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
    sink: &mut impl Sink,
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
                    sink.take(k, pr, &r);
                }
            }
        }
        Kernel::Batch(model) => {
            let run = BatchRun {
                ev,
                model,
                pairs,
                hl,
                keep_history,
            };
            match ev.cols.same_size {
                Some(size) => {
                    block.inputs.fill_sizes(size.radius, size.mass);
                    let radsum = size.radius + size.radius;
                    run.run::<true>(block, hist, radsum * radsum, sink)
                }
                None => run.run::<false>(block, hist, 0.0, sink),
            }
        }
    }
}

/// What the batched kernel's part of [`run`] reads (see there).
#[derive(Clone, Copy)]
struct BatchRun<'e, 'p> {
    ev: &'e PairEval<'e>,
    model: BatchModel,
    pairs: &'p [[u32; 2]],
    hl: usize,
    keep_history: bool,
}

impl BatchRun<'_, '_> {
    /// The batched kernel's part of [`run`]. `SAME`: every particle has one radius and
    /// mass (see [`super::same_size`]): the lanes already hold them, and the contact test
    /// compares with `radsum_sq`, the square of their radius sum.
    #[inline(always)]
    fn run<const SAME: bool>(
        self,
        block: &mut Block,
        hist: &mut [f64],
        radsum_sq: f64,
        sink: &mut impl Sink,
    ) {
        let BatchRun {
            ev,
            model,
            pairs,
            hl,
            keep_history,
        } = self;
        let uniform = Uniform::of(ev.mat, ev.cond);
        let params = BlockParams {
            model,
            heat: HeatMode::of(ev.cond),
            dt: ev.dt,
            update_history: ev.update_history,
            frozen: ev.frozen != 0,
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
        let cols = ev.cols.cut();
        let write = keep_history && model.has_history();
        let gather = match (params.frozen, all_conduct(ev)) {
            (false, false) => gather::<false, false, SAME>,
            (false, true) => gather::<false, true, SAME>,
            (true, false) => gather::<true, false, SAME>,
            (true, true) => gather::<true, true, SAME>,
        };
        // the lane count lives in a register through the loop (kept in the block, it
        // made every pair wait for the previous pair's store of it)
        let mut n = 0;
        let mut front = 0;
        // test pair `k`, and evaluate the block when its lanes are full
        macro_rules! take {
            ($k:expr, $pr:expr) => {
                n = test::<SAME>(
                    &cols,
                    &mut block.inputs,
                    &mut block.pos,
                    n,
                    $k,
                    $pr,
                    radsum_sq,
                );
                if n == LANES {
                    block.n = n;
                    gather(ev, &cols, block, pairs, hist, hl, uniform);
                    scatter(params, block, pairs, hist, hl, write, sink);
                    n = 0;
                }
            };
        }
        // the pairs that have a pair `DISTANCE` places after them, walked together with
        // that one (no check per pair for the end of the list), then the last `DISTANCE`
        let ahead = pairs.get(prefetch::DISTANCE..).unwrap_or(&[]);
        let (hinted, last) = pairs.split_at(ahead.len());
        for (k, (&pr, q)) in hinted.iter().zip(ahead).enumerate() {
            let j = q[1] as usize;
            // only a particle beyond the highest one met so far: the others
            // were read a short while ago and are still in the cache (a hint
            // for every pair cost more than it saved)
            if j > front {
                front = j;
                prefetch_particle::<SAME>(&cols, j);
                sink.prefetch(j);
            }
            take!(k, pr);
        }
        for (k, &pr) in last.iter().enumerate() {
            take!(hinted.len() + k, pr);
        }
        if n > 0 {
            block.n = n;
            gather(ev, &cols, block, pairs, hist, hl, uniform);
            scatter(params, block, pairs, hist, hl, write, sink);
        }
    }
}

/// Test pair `k` for contact and write its centre offset into the next free lane; the
/// lane is taken (the count advanced) only when the pair touches.
///
/// Branch-free: whether a listed pair touches is close to a coin toss in a dense bed (57 %
/// of the listed pairs touch in the 10k benchmark bed), and a mispredicted branch per pair
/// cost more than the test itself (this made the whole step 1.3 times faster).
///
/// `n` lanes are filled; returns the new count. `SAME`: every particle has the radius sum
/// whose square is `radsum_sq` (see [`BatchRun::run`]), and the radii are not loaded.
#[inline(always)]
fn test<const SAME: bool>(
    cols: &Columns<'_>,
    a: &mut Inputs,
    pos: &mut [u32; LANES],
    n: usize,
    k: usize,
    pr: [u32; 2],
    radsum_sq: f64,
) -> usize {
    let (i, j) = (pr[0] as usize, pr[1] as usize);
    assert!(i < cols.n && j < cols.n, "pair ({i}, {j}) out of range");
    let (xi, xj) = (cols.x[i], cols.x[j]);
    let d = [xi[0] - xj[0], xi[1] - xj[1], xi[2] - xj[2]];
    let rsq = d[0] * d[0] + d[1] * d[1] + d[2] * d[2];
    let radsum_sq = if SAME {
        radsum_sq
    } else {
        let radsum = cols.radius[i] + cols.radius[j];
        radsum * radsum
    };
    let l = n & (LANES - 1);
    a.dx[l] = d[0];
    a.dy[l] = d[1];
    a.dz[l] = d[2];
    // the radii and the squared distance are not stored: the gather loads the radii of the
    // touching pairs only, and the kernel recomputes rsq from dx, dy, dz (the same bits)
    pos[l] = k as u32;
    // LIGGGHTS 3.8.0 keeps the history of a pair that separated until the next neighbor
    // rebuild (see neighbor::Neighbor::build): a pair that does not touch is left as it
    // is. `rsq >= radsum^2` is "apart" as in the scalar path (a NaN distance touches in both).
    let apart = rsq >= radsum_sq;
    n + usize::from(!apart)
}

/// Whether every pair conducts heat (the heat fix's group is `all`), so the gather need
/// not look at the particles' groups.
fn all_conduct(ev: &PairEval<'_>) -> bool {
    ev.cond
        .is_some_and(|c| c.group & crate::particles::groups::ALL_BIT != 0)
}

/// Fill the remaining inputs of the taken lanes (radii, velocities, masses, history,
/// coefficients, temperatures) from the particles of their pairs.
///
/// `FROZEN`: a particle can be frozen (else the frozen inputs are left as they are: the
/// kernel does not read them); `ALL_CONDUCT`: see [`all_conduct`]; `SAME`: every particle
/// has the radius and mass the lanes were filled with (see [`BatchRun::run`]), not copied.
///
/// One loop over the lanes reads each pair's two indices once, the heat inputs with the
/// rest (a second loop for them read the pair and checked its indices again: 13
/// instructions a touching pair, a tenth of the gather).
#[inline(never)]
fn gather<const FROZEN: bool, const ALL_CONDUCT: bool, const SAME: bool>(
    ev: &PairEval<'_>,
    cols: &Columns<'_>,
    b: &mut Block,
    pairs: &[[u32; 2]],
    hist: &[f64],
    hl: usize,
    uniform: bool,
) {
    // every column cut to `np` here, where the loop sees it: the one check of a pair's
    // indices against `np` then covers every load (a check per column and particle was
    // a third of the gather's instructions)
    let cols = cols.cut();
    let np = cols.n;
    let n = b.n;
    let a = &mut *b.inputs;
    let pos = &b.pos[..n];
    // the batched kernel reads the history only with three values per pair (see
    // Kernel::choose); without, the pairs find none (`get` gives None)
    let hist: &[[f64; 3]] = if hl == 3 {
        &hist.as_chunks::<3>().0[..pairs.len()]
    } else {
        &[]
    };
    // the temperatures are cut to `np` too when heat flows (else never read)
    let heat = ev.cond.map(|c| (c, &cols.temp[..np]));
    // all the lanes (not only the `n` filled): the masked lane index needs no check
    let conducting = &mut b.conducting;
    let same_mass = cols.same_size.map_or(0.0, |s| s.mass);
    for (l, &k) in pos.iter().enumerate() {
        let k = k as usize;
        let [i, j] = pairs[k];
        let (i, j) = (i as usize, j as usize);
        assert!(i < np && j < np, "pair ({i}, {j}) out of range");
        // `l < n <= LANES`: the mask changes nothing, but shows the lane arrays' checks away
        let l = l & (LANES - 1);
        let (mi, mj) = if SAME {
            (same_mass, same_mass)
        } else {
            a.radi[l] = cols.radius[i];
            a.radj[l] = cols.radius[j];
            let (mi, mj) = (cols.rmass[i], cols.rmass[j]);
            a.massi[l] = mi;
            a.massj[l] = mj;
            (mi, mj)
        };
        if FROZEN {
            let (fi, fj) = (cols.mask[i] & ev.frozen != 0, cols.mask[j] & ev.frozen != 0);
            a.frozen[l] = if fi || fj { 1.0 } else { 0.0 };
            a.mfrozen[l] = if fj { mi } else { mj };
        }
        let (vi, vj) = (cols.v[i], cols.v[j]);
        a.vrx[l] = vi[0] - vj[0];
        a.vry[l] = vi[1] - vj[1];
        a.vrz[l] = vi[2] - vj[2];
        let (wi, wj) = (cols.omega[i], cols.omega[j]);
        a.wix[l] = wi[0];
        a.wiy[l] = wi[1];
        a.wiz[l] = wi[2];
        a.wjx[l] = wj[0];
        a.wjy[l] = wj[1];
        a.wjz[l] = wj[2];
        if let Some(h) = hist.get(k) {
            a.sx[l] = h[0];
            a.sy[l] = h[1];
            a.sz[l] = h[2];
        }
        if !uniform {
            batch::set_coefficients(a, l, ev.mat, cols.kind[i] - 1, cols.kind[j] - 1);
        }
        if let Some((c, temp)) = heat {
            conducting[l] = ALL_CONDUCT || (cols.mask[i] | cols.mask[j]) & c.group != 0;
            a.dtemp[l] = temp[j] - temp[i];
            if !uniform {
                let t = (cols.kind[i] - 1) * c.ntypes + (cols.kind[j] - 1);
                a.factor[l] = b.factors[t];
                if let Some(f) = &c.area_factor {
                    a.area_factor[l] = f[t];
                }
            }
        }
    }
    if heat.is_none() {
        conducting[..n].fill(false);
    }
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
    sink: &mut impl Sink,
) {
    batch::evaluate(params, &b.inputs, &mut b.outputs, b.n);
    let lanes = Lanes {
        inputs: &b.inputs,
        outputs: &b.outputs,
        pos: &b.pos[..b.n],
        conducting: &b.conducting,
    };
    // the batched kernel writes history only with three values per pair (see
    // Kernel::choose)
    if write && hl == 3 {
        let hist = hist.as_chunks_mut::<3>().0;
        for (l, &k) in lanes.pos.iter().enumerate() {
            let l = l & (LANES - 1);
            hist[k as usize] = [
                lanes.outputs.sx[l],
                lanes.outputs.sy[l],
                lanes.outputs.sz[l],
            ];
        }
    }
    sink.take_lanes(pairs, &lanes);
    b.n = 0;
}

/// The evaluated lanes of a block, in list order.
pub(super) struct Lanes<'a> {
    pub inputs: &'a Inputs,
    pub outputs: &'a Outputs,
    /// Index in the run of pairs of each lane's pair (one per filled lane).
    pub pos: &'a [u32],
    /// Whether each lane's pair conducts (all the block's lanes: those past the filled ones
    /// are never read; the whole array lets a masked lane index go unchecked).
    pub conducting: &'a [bool; LANES],
}

impl Lanes<'_> {
    /// The result of lane `l`.
    #[inline(always)]
    pub fn result(&self, l: usize) -> PairResult {
        let (a, o) = (self.inputs, self.outputs);
        let conducting = self.conducting[l];
        PairResult {
            force: [o.fx[l], o.fy[l], o.fz[l]],
            torque_i: [o.tix[l], o.tiy[l], o.tiz[l]],
            torque_j: [o.tjx[l], o.tjy[l], o.tjz[l]],
            delta: [a.dx[l], a.dy[l], a.dz[l]],
            heat: if conducting { o.heat[l] } else { 0.0 },
            area: if conducting { o.area[l] } else { 0.0 },
            conductance: if conducting { o.conductance[l] } else { 0.0 },
            touching: true,
            conducting,
        }
    }
}

/// Hint that the values of particle `j` that the test and the gather read will be read soon
/// (`SAME`: not the radius and mass, see [`BatchRun::run`]).
#[inline(always)]
fn prefetch_particle<const SAME: bool>(cols: &Columns<'_>, j: usize) {
    prefetch(cols.x, j);
    prefetch(cols.v, j);
    prefetch(cols.omega, j);
    if !SAME {
        prefetch(cols.radius, j);
        prefetch(cols.rmass, j);
    }
    prefetch(cols.temp, j);
}
