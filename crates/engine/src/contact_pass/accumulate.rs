//! Adding pair results to the particles: forces, torques and the heat columns,
//! for the particles of one index range (all of them with one thread).

use super::batch::LANES;
use super::kernel::Lanes;
use super::prefetch::prefetch;
use super::PairResult;
use crate::parallel::{split_at_bounds as split, PerThread};
use crate::particles::{Particles, PropId};

/// The per-particle heat columns the pass writes (None: not summed in this pass, left as
/// they are).
#[derive(Clone, Copy)]
pub(super) struct HeatCols {
    pub flux: PropId,
    pub dirflux: Option<PropId>,
    pub conductance: Option<PropId>,
    pub data: Option<(PropId, PropId)>,
}

/// The heat columns, taken out of the particle store for the duration of the pass.
#[derive(Default)]
pub(super) struct HeatData {
    flux: Vec<f64>,
    dir: Vec<f64>,
    g: Vec<f64>,
    count: Vec<f64>,
    area: Vec<f64>,
    on: HeatOn,
}

/// Which of the optional heat columns a pass sums.
#[derive(Clone, Copy, Default)]
struct HeatOn {
    /// `directionalHeatFlux`.
    dir: bool,
    /// The conductance sum.
    g: bool,
    /// `nContactsConduction` and `contactAreaConduction`.
    data: bool,
}

impl HeatData {
    pub fn take(p: &mut Particles, h: Option<HeatCols>) -> Option<HeatData> {
        let h = h?;
        let mut t = |c: PropId| std::mem::take(&mut p.extra[c.0].data);
        let mut d = HeatData {
            flux: t(h.flux),
            ..HeatData::default()
        };
        if let Some(c) = h.dirflux {
            d.dir = t(c);
            d.on.dir = true;
        }
        if let Some(c) = h.conductance {
            d.g = t(c);
            d.on.g = true;
        }
        if let Some((c, a)) = h.data {
            d.count = t(c);
            d.area = t(a);
            d.on.data = true;
        }
        Some(d)
    }

    pub fn put(self, p: &mut Particles, h: HeatCols) {
        p.extra[h.flux.0].data = self.flux;
        if let Some(c) = h.dirflux {
            p.extra[c.0].data = self.dir;
        }
        if let Some(c) = h.conductance {
            p.extra[c.0].data = self.g;
        }
        if let Some((c, a)) = h.data {
            p.extra[c.0].data = self.count;
            p.extra[a.0].data = self.area;
        }
    }
}

/// The heat columns of one index range.
struct HeatSlices<'a> {
    flux: &'a mut [f64],
    dir: &'a mut [f64],
    g: &'a mut [f64],
    count: &'a mut [f64],
    area: &'a mut [f64],
    on: HeatOn,
}

/// What the pass has summed for one range of particles, once it is done there: the forces
/// and torques of the particles `lo..lo + f.len()`, and their heat flow and conductance sum
/// (empty when the pass does not sum them). The fixes that follow the pass in its tasks add
/// to them (`fix::range_forces`).
pub(crate) struct RangeSums<'a> {
    pub lo: usize,
    pub f: &'a mut [[f64; 3]],
    pub torque: &'a mut [[f64; 3]],
    pub flux: &'a mut [f64],
    pub g: &'a mut [f64],
}

/// Adds pair results to the particles `lo..hi`, in the order it is given them;
/// the sides of a pair outside the range are left out.
pub(super) struct Accumulator<'a> {
    lo: usize,
    hi: usize,
    /// The particles below this index have zero forces and torques already (see
    /// [`Accumulator::forces_zero_below`]).
    zero_below: usize,
    f: &'a mut [[f64; 3]],
    torque: &'a mut [[f64; 3]],
    heat: Option<HeatSlices<'a>>,
}

impl<'a> Accumulator<'a> {
    /// All particles `0..f.len()`.
    pub fn new(
        f: &'a mut [[f64; 3]],
        torque: &'a mut [[f64; 3]],
        heat: Option<&'a mut HeatData>,
    ) -> Self {
        let hi = f.len();
        Accumulator {
            lo: 0,
            hi,
            zero_below: 0,
            f,
            torque,
            heat: heat.map(|h| HeatSlices {
                flux: &mut h.flux,
                dir: &mut h.dir,
                g: &mut h.g,
                count: &mut h.count,
                area: &mut h.area,
                on: h.on,
            }),
        }
    }

    /// The particles `0..n` have zero forces and torques already (the integrator's sweep
    /// set them after its kicks): [`Accumulator::clear`] leaves them as they are.
    pub fn forces_zero_below(mut self, n: usize) -> Self {
        self.zero_below = n;
        self
    }

    /// One accumulator per range `bounds[t]..bounds[t + 1]` (`bounds` runs from 0 to all particles).
    pub fn split(self, bounds: &[usize]) -> PerThread<Accumulator<'a>> {
        debug_assert_eq!((bounds[0], *bounds.last().unwrap_or(&0)), (0, self.hi));
        let n = bounds.len() - 1;
        let zero_below = self.zero_below;
        let f = split(self.f, 1, bounds);
        let torque = split(self.torque, 1, bounds);
        let mut heat: PerThread<Option<HeatSlices<'a>>> = match self.heat {
            None => (0..n).map(|_| None).collect(),
            Some(h) => {
                let on = h.on;
                let w = usize::from(on.data);
                let mut flux = split(h.flux, 1, bounds).into_iter();
                let mut dir = split(h.dir, 3 * usize::from(on.dir), bounds).into_iter();
                let mut g = split(h.g, usize::from(on.g), bounds).into_iter();
                let mut count = split(h.count, w, bounds).into_iter();
                let mut area = split(h.area, w, bounds).into_iter();
                (0..n)
                    .map(|_| {
                        Some(HeatSlices {
                            flux: flux.next().unwrap_or_default(),
                            dir: dir.next().unwrap_or_default(),
                            g: g.next().unwrap_or_default(),
                            count: count.next().unwrap_or_default(),
                            area: area.next().unwrap_or_default(),
                            on,
                        })
                    })
                    .collect()
            }
        };
        f.into_iter()
            .zip(torque)
            .zip(heat.iter_mut())
            .zip(bounds.windows(2))
            .map(|(((f, torque), h), w)| Accumulator {
                lo: w[0],
                hi: w[1],
                zero_below,
                f,
                torque,
                heat: h.take(),
            })
            .collect()
    }

    /// Set every value of the range to zero (the forces and torques from
    /// [`Accumulator::forces_zero_below`] on).
    pub fn clear(&mut self) {
        let from = self.zero_below.clamp(self.lo, self.hi) - self.lo;
        self.f[from..].fill([0.0; 3]);
        self.torque[from..].fill([0.0; 3]);
        if let Some(h) = self.heat.as_mut() {
            for col in [&mut h.flux, &mut h.dir, &mut h.g, &mut h.count, &mut h.area] {
                col.fill(0.0);
            }
        }
    }

    /// The range's sums, for the work that follows the pass in a thread's task
    /// (`fix::range_forces`).
    pub fn sums(&mut self) -> RangeSums<'_> {
        let (flux, g): (&mut [f64], &mut [f64]) = match self.heat.as_mut() {
            Some(h) => (&mut *h.flux, &mut *h.g),
            None => (&mut [], &mut []),
        };
        RangeSums {
            lo: self.lo,
            f: &mut *self.f,
            torque: &mut *self.torque,
            flux,
            g,
        }
    }

    /// Whether particle `a` is in this accumulator's range.
    #[inline(always)]
    pub fn owns(&self, a: usize) -> bool {
        a.wrapping_sub(self.lo) < self.hi - self.lo
    }

    /// Add one pair's contribution to those of its two particles in the range.
    #[inline(always)]
    pub fn add(&mut self, pr: [u32; 2], r: &PairResult) {
        if !r.touching {
            return;
        }
        let (i, j) = (pr[0] as usize, pr[1] as usize);
        if self.owns(i) {
            self.add_side(i, false, r);
        }
        if self.owns(j) {
            self.add_side(j, true, r);
        }
    }

    /// Add the contribution of a pair to one of its particles, `a` (`second`: it is the
    /// pair's second particle).
    #[inline(always)]
    fn add_side(&mut self, a: usize, second: bool, r: &PairResult) {
        let k = a - self.lo;
        let torque = if second { r.torque_j } else { r.torque_i };
        add_force(&mut self.f[k], &mut self.torque[k], r.force, torque, second);
        if let (Some(h), true) = (self.heat.as_mut(), r.conducting) {
            let half = 0.5 * r.heat;
            let v = [half * r.delta[0], half * r.delta[1], half * r.delta[2]];
            let on = h.on;
            h.add(on, k, r.heat, v, r.conductance, r.area, second);
        }
    }
}

/// Add a pair's force (subtracted for its second particle) and torque to one particle.
#[inline(always)]
fn add_force(f: &mut [f64; 3], t: &mut [f64; 3], force: [f64; 3], torque: [f64; 3], second: bool) {
    for d in 0..3 {
        if second {
            f[d] -= force[d];
        } else {
            f[d] += force[d];
        }
        t[d] += torque[d];
    }
}

/// Add the forces and torques of the lanes (and with `FLUX` the heat flow of the conducting
/// ones, into `flux`) to the particles `lo..lo + f.len()`, in lane order.
///
/// Both particles' sums are added to in memory, lane by lane. The first particle's sums
/// were carried in registers through its run of lanes (from 5984e07 to 2026-12-18), stored
/// when the next particle's run began: a run of a first particle is about two touching pairs
/// long, so the branch on its end was a coin toss (callgrind's branch simulation: 1.1 million
/// mispredictions in 100 steps of bed10k's rebuild case, a quarter of the run's), and
/// without it the one-thread step took 0.96 of the time on bed10k and 0.90 on bed3x3 (16 and
/// 12 paired rounds, 2026-12-18, AMD EPYC), the two-thread bed10k step 0.94.
#[inline(always)]
fn add_force_lanes<const FLUX: bool>(
    lo: usize,
    f: &mut [[f64; 3]],
    t: &mut [[f64; 3]],
    flux: &mut [f64],
    pairs: &[[u32; 2]],
    lanes: &Lanes<'_>,
) {
    let len = f.len();
    let (t, flux) = (&mut t[..len], &mut flux[..if FLUX { len } else { 0 }]);
    let o = lanes.outputs;
    for (l, &k) in lanes.pos.iter().enumerate() {
        // `l` < LANES: the mask changes nothing, but shows the lane arrays' checks away
        let l = l & (LANES - 1);
        let [i, j] = pairs[k as usize];
        let force = [o.fx[l], o.fy[l], o.fz[l]];
        let (q, conducting) = if FLUX {
            (o.heat[l], lanes.conducting[l])
        } else {
            (0.0, false)
        };
        let ii = (i as usize).wrapping_sub(lo);
        if ii < len {
            let torque = [o.tix[l], o.tiy[l], o.tiz[l]];
            add_force(&mut f[ii], &mut t[ii], force, torque, false);
            if conducting {
                flux[ii] += q;
            }
        }
        let jj = (j as usize).wrapping_sub(lo);
        if jj < len {
            let torque = [o.tjx[l], o.tjy[l], o.tjz[l]];
            add_force(&mut f[jj], &mut t[jj], force, torque, true);
            if conducting {
                flux[jj] -= q;
            }
        }
    }
}

impl HeatSlices<'_> {
    /// Add a conducting pair's heat flow `q` into the first particle (subtracted for the
    /// second), and those of its directional part `v`, conductance `hc` and area that `on`
    /// names, to particle `k`.
    #[allow(clippy::too_many_arguments)]
    #[inline(always)]
    fn add(&mut self, on: HeatOn, k: usize, q: f64, v: [f64; 3], hc: f64, area: f64, second: bool) {
        if second {
            self.flux[k] -= q;
        } else {
            self.flux[k] += q;
        }
        if on.dir {
            let d = &mut self.dir[3 * k..3 * k + 3];
            d[0] += v[0];
            d[1] += v[1];
            d[2] += v[2];
        }
        if on.g {
            self.g[k] += hc;
        }
        if on.data {
            self.count[k] += 1.0;
            self.area[k] += area;
        }
    }

    /// [`HeatSlices::add`] for the conducting lanes, with `on` fixed at compile time
    /// (`DIR`, `G`, `DATA`) so that the loop carries no test of it.
    #[inline(always)]
    fn add_lanes<const DIR: bool, const G: bool, const DATA: bool>(
        &mut self,
        lo: usize,
        pairs: &[[u32; 2]],
        lanes: &Lanes<'_>,
    ) {
        let on = HeatOn {
            dir: DIR,
            g: G,
            data: DATA,
        };
        let len = self.flux.len();
        let (a, o) = (lanes.inputs, lanes.outputs);
        for (l, &k) in lanes.pos.iter().enumerate() {
            let l = l & (LANES - 1);
            if !lanes.conducting[l] {
                continue;
            }
            let [i, j] = pairs[k as usize];
            let q = o.heat[l];
            let v = if DIR {
                let half = 0.5 * q;
                [half * a.dx[l], half * a.dy[l], half * a.dz[l]]
            } else {
                [0.0; 3]
            };
            for (p, second) in [(i, false), (j, true)] {
                let pp = (p as usize).wrapping_sub(lo);
                if pp < len {
                    self.add(on, pp, q, v, o.conductance[l], o.area[l], second);
                }
            }
        }
    }
}

impl super::kernel::Sink for Accumulator<'_> {
    #[inline(always)]
    fn prefetch(&self, j: usize) {
        // only a particle of the range: a hint past its end would pull lines of the next
        // range's sums, which its own thread is adding to, into this core's cache
        if self.owns(j) {
            let j = j - self.lo;
            prefetch(self.f, j);
            prefetch(self.torque, j);
            if let Some(h) = &self.heat {
                prefetch(h.flux, j);
            }
        }
    }

    #[inline(always)]
    fn take(&mut self, _k: usize, pr: [u32; 2], r: &PairResult) {
        self.add(pr, r);
    }

    /// As [`Accumulator::add`] for each lane, straight from the lane arrays: the forces
    /// and torques first, then the heat columns (each column still receives its
    /// additions in list order, so the sums are the same).
    #[inline(always)]
    fn take_lanes(&mut self, pairs: &[[u32; 2]], lanes: &Lanes<'_>) {
        let (lo, len) = (self.lo, self.hi - self.lo);
        let f = &mut self.f[..len];
        let t = &mut self.torque[..len];
        // the usual step sums only the heat flow of the heat columns: then it goes in the
        // same loop as the forces (one pass over the lanes)
        if let Some(h) = self.heat.as_mut() {
            if !(h.on.dir || h.on.g || h.on.data) {
                add_force_lanes::<true>(lo, f, t, &mut h.flux[..len], pairs, lanes);
                return;
            }
        }
        add_force_lanes::<false>(lo, f, t, &mut [], pairs, lanes);
        let Some(h) = self.heat.as_mut() else {
            return;
        };
        // the columns cut to the range here, so that `pp < len` covers their index checks
        let on = h.on;
        let width = |on: bool, w: usize| if on { w * len } else { 0 };
        let mut h = HeatSlices {
            flux: &mut h.flux[..len],
            dir: &mut h.dir[..width(on.dir, 3)],
            g: &mut h.g[..width(on.g, 1)],
            count: &mut h.count[..width(on.data, 1)],
            area: &mut h.area[..width(on.data, 1)],
            on,
        };
        match (on.dir, on.g, on.data) {
            (false, false, false) => h.add_lanes::<false, false, false>(lo, pairs, lanes),
            (false, false, true) => h.add_lanes::<false, false, true>(lo, pairs, lanes),
            (false, true, false) => h.add_lanes::<false, true, false>(lo, pairs, lanes),
            (false, true, true) => h.add_lanes::<false, true, true>(lo, pairs, lanes),
            (true, false, false) => h.add_lanes::<true, false, false>(lo, pairs, lanes),
            (true, false, true) => h.add_lanes::<true, false, true>(lo, pairs, lanes),
            (true, true, false) => h.add_lanes::<true, true, false>(lo, pairs, lanes),
            (true, true, true) => h.add_lanes::<true, true, true>(lo, pairs, lanes),
        }
    }
}
