//! Adding pair results to the particles: forces, torques and the heat columns,
//! for the particles of one index range (all of them with one thread).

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
    x: &'a [[f64; 3]],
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
        x: &'a [[f64; 3]],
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
            x,
        }
    }

    /// One accumulator per range `bounds[t]..bounds[t + 1]` (`bounds` runs from 0 to all particles).
    pub fn split(self, bounds: &[usize]) -> Vec<Accumulator<'a>> {
        debug_assert_eq!((bounds[0], *bounds.last().unwrap_or(&0)), (0, self.hi));
        let n = bounds.len() - 1;
        let x = self.x;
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
                x,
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
            self.add_side(i, j, false, r);
        }
        if self.owns(j) {
            self.add_side(j, i, true, r);
        }
    }

    /// Add the contribution of a pair to one of its particles, `a` (`second`: it is the
    /// pair's second particle; `b` is the other one).
    #[inline(always)]
    fn add_side(&mut self, a: usize, b: usize, second: bool, r: &PairResult) {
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
        let (xi, xj) = if second {
            (self.x[b], self.x[a])
        } else {
            (self.x[a], self.x[b])
        };
        let half = 0.5 * r.heat;
        if second {
            h.flux[k] -= r.heat;
        } else {
            h.flux[k] += r.heat;
        }
        for d in 0..3 {
            h.dir[3 * k + d] += half * (xi[d] - xj[d]);
        }
        h.g[k] += r.conductance;
        if h.data {
            h.count[k] += 1.0;
            h.area[k] += r.area;
        }
    }
}
