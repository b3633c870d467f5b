//! Adding pair results to the particles: forces, torques and the heat columns,
//! for the particles of one index range (all of them with one thread).

use super::kernel::Lanes;
use super::PairResult;
use crate::particles::{Particles, PropId};

/// The per-particle heat columns the pass writes.
#[derive(Clone, Copy)]
pub(super) struct HeatCols {
    pub flux: PropId,
    pub dirflux: PropId,
    pub conductance: PropId,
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
    data: bool,
}

impl HeatData {
    pub fn take(p: &mut Particles, h: Option<HeatCols>) -> Option<HeatData> {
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
            d.data = true;
        }
        Some(d)
    }

    pub fn put(self, p: &mut Particles, h: HeatCols) {
        p.extra[h.flux.0].data = self.flux;
        p.extra[h.dirflux.0].data = self.dir;
        p.extra[h.conductance.0].data = self.g;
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
    data: bool,
}

/// Adds pair results to the particles `lo..hi`, in the order it is given them;
/// the sides of a pair outside the range are left out.
pub(super) struct Accumulator<'a> {
    lo: usize,
    hi: usize,
    f: &'a mut [[f64; 3]],
    torque: &'a mut [[f64; 3]],
    heat: Option<HeatSlices<'a>>,
}

/// Cut `s` (with `width` values per particle, starting at particle `lo`) at the particle `bounds`.
fn split<'a, T>(mut s: &'a mut [T], width: usize, bounds: &[usize]) -> Vec<&'a mut [T]> {
    let mut parts = Vec::with_capacity(bounds.len().saturating_sub(1));
    for w in bounds.windows(2) {
        let (a, b) = std::mem::take(&mut s).split_at_mut((w[1] - w[0]) * width);
        parts.push(a);
        s = b;
    }
    parts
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
            f,
            torque,
            heat: heat.map(|h| HeatSlices {
                flux: &mut h.flux,
                dir: &mut h.dir,
                g: &mut h.g,
                count: &mut h.count,
                area: &mut h.area,
                data: h.data,
            }),
        }
    }

    /// One accumulator per range `bounds[t]..bounds[t + 1]` (`bounds` runs from 0 to all particles).
    pub fn split(self, bounds: &[usize]) -> Vec<Accumulator<'a>> {
        debug_assert_eq!((bounds[0], *bounds.last().unwrap_or(&0)), (0, self.hi));
        let n = bounds.len() - 1;
        let f = split(self.f, 1, bounds);
        let torque = split(self.torque, 1, bounds);
        let mut heat: Vec<Option<HeatSlices<'a>>> = match self.heat {
            None => (0..n).map(|_| None).collect(),
            Some(h) => {
                let data = h.data;
                let w = usize::from(data);
                let mut flux = split(h.flux, 1, bounds).into_iter();
                let mut dir = split(h.dir, 3, bounds).into_iter();
                let mut g = split(h.g, 1, bounds).into_iter();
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
                            data,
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
                f,
                torque,
                heat: h.take(),
            })
            .collect()
    }

    /// Whether particle `a` is in this accumulator's range.
    #[inline(always)]
    pub fn owns(&self, a: usize) -> bool {
        a >= self.lo && a < self.hi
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
        let f = &mut self.f[k];
        let t = &mut self.torque[k];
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
        let Some(h) = self.heat.as_mut() else {
            return;
        };
        if !r.conducting {
            return;
        }
        let half = 0.5 * r.heat;
        if second {
            h.flux[k] -= r.heat;
        } else {
            h.flux[k] += r.heat;
        }
        for d in 0..3 {
            h.dir[3 * k + d] += half * r.delta[d];
        }
        h.g[k] += r.conductance;
        if h.data {
            h.count[k] += 1.0;
            h.area[k] += r.area;
        }
    }
}

impl super::kernel::Sink for Accumulator<'_> {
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
        let (a, o) = (lanes.inputs, lanes.outputs);
        let f = &mut self.f[..len];
        let t = &mut self.torque[..len];
        for (l, &k) in lanes.pos.iter().enumerate() {
            let [i, j] = pairs[k as usize];
            let force = [o.fx[l], o.fy[l], o.fz[l]];
            let ii = (i as usize).wrapping_sub(lo);
            if ii < len {
                let (fi, ti) = (&mut f[ii], &mut t[ii]);
                fi[0] += force[0];
                fi[1] += force[1];
                fi[2] += force[2];
                ti[0] += o.tix[l];
                ti[1] += o.tiy[l];
                ti[2] += o.tiz[l];
            }
            let jj = (j as usize).wrapping_sub(lo);
            if jj < len {
                let (fj, tj) = (&mut f[jj], &mut t[jj]);
                fj[0] -= force[0];
                fj[1] -= force[1];
                fj[2] -= force[2];
                tj[0] += o.tjx[l];
                tj[1] += o.tjy[l];
                tj[2] += o.tjz[l];
            }
        }
        let Some(h) = self.heat.as_mut() else {
            return;
        };
        let flux = &mut h.flux[..len];
        let dir = &mut h.dir[..3 * len];
        let g = &mut h.g[..len];
        let (count, area) = if h.data {
            (&mut h.count[..len], &mut h.area[..len])
        } else {
            (&mut [][..], &mut [][..])
        };
        for (l, &k) in lanes.pos.iter().enumerate() {
            if !lanes.conducting[l] {
                continue;
            }
            let [i, j] = pairs[k as usize];
            let q = o.heat[l];
            let half = 0.5 * q;
            let v = [half * a.dx[l], half * a.dy[l], half * a.dz[l]];
            let hc = o.conductance[l];
            for (p, sign) in [(i, 1.0), (j, -1.0)] {
                let pp = (p as usize).wrapping_sub(lo);
                if pp >= len {
                    continue;
                }
                if sign > 0.0 {
                    flux[pp] += q;
                } else {
                    flux[pp] -= q;
                }
                let d = &mut dir[3 * pp..3 * pp + 3];
                d[0] += v[0];
                d[1] += v[1];
                d[2] += v[2];
                g[pp] += hc;
                if h.data {
                    count[pp] += 1.0;
                    area[pp] += o.area[l];
                }
            }
        }
    }
}
