//! Binning: particles sorted into cells at least one cutoff wide, and half
//! as wide along the fastest axis of the cell order, so that every candidate
//! pair lies in the same or an adjacent row of cells, within one cell width
//! along the rows.
//!
//! A particle's candidates are the particles of nine runs of consecutive
//! cells ([`Bins::stencil_runs`]): along the fastest axis, the cells that
//! reach from one width below it to one width above, five half cells (2.5
//! widths, fewer at the grid's faces) instead of the three cubic cells (3
//! widths): a sixth fewer candidates to test. The search, which takes each
//! pair from the particle that comes first in the cell order, needs only the
//! five of them from the particle's own row on ([`Bins::later_runs`]); the
//! nine are the stencil's definition and the tests' reference.

use crate::particles::Particles;
use std::ops::Range;

/// Cells over the bounding box of all particles (local and ghost).
#[derive(Clone, Debug, Default)]
pub struct Bins {
    lo: [f64; 3],
    /// Cells per unit length along each axis.
    inv: [f64; 3],
    /// The width of a cubic cell (at least the cutoff): the reach along the rows.
    width: f64,
    dims: [usize; 3],
    /// The axes from the fastest in the cell order to the slowest (the fewest cells
    /// fastest, as in the spatial sort, so that the particles a sorted list takes one
    /// after the other read mostly the same cells).
    axes: [usize; 3],
    /// `start[c]..start[c+1]` indexes `members` for cell c (u32: 4 bytes a cell; a
    /// million-sphere bed has a million cells).
    start: Vec<u32>,
    members: Vec<u32>,
    cell_of: Vec<u32>,
}

/// A stencil's place in the grid (see [`Bins::stencil_runs`]).
struct Around {
    /// The cell along the middle axis.
    row: usize,
    /// The cell along the slowest axis.
    slab: usize,
    /// The first and last cells along the rows.
    first: usize,
    last: usize,
}

/// Cells are at least this wide relative to the cutoff; the grid is limited to this many cells.
const MAX_CELLS: usize = 1 << 24;

impl Bins {
    /// Sort all particles into cells at least `cutoff` wide (half that along the fastest
    /// axis).
    pub fn setup(&mut self, p: &Particles, cutoff: f64) {
        let n = p.len();
        let mut lo = [f64::INFINITY; 3];
        let mut hi = [f64::NEG_INFINITY; 3];
        for x in &p.x {
            for d in 0..3 {
                lo[d] = lo[d].min(x[d]);
                hi[d] = hi[d].max(x[d]);
            }
        }
        if n == 0 {
            lo = [0.0; 3];
            hi = [0.0; 3];
        }
        let mut width = cutoff.max(1e-300);
        let mut dims = [1usize; 3];
        loop {
            let mut total = 1usize;
            for d in 0..3 {
                dims[d] = (((hi[d] - lo[d]) / width).floor() as usize + 1).max(1);
                total = total.saturating_mul(dims[d]);
            }
            // (the fastest axis is cut in two below)
            if total.saturating_mul(2) <= MAX_CELLS.max(2 * n) {
                break;
            }
            width *= 2.0;
        }
        self.lo = lo;
        self.axes = super::sort::axis_order(dims.map(|d| d as u64));
        // half-width cells along the rows (the fastest axis)
        let fast = self.axes[0];
        let half = 0.5 * width;
        dims[fast] = (((hi[fast] - lo[fast]) / half).floor() as usize + 1).max(1);
        self.inv = [1.0 / width; 3];
        self.inv[fast] = 1.0 / half;
        self.width = width;
        self.dims = dims;
        let ncell = dims[0] * dims[1] * dims[2];
        // the columns are worked on outside `self` (the loops then keep their blocks'
        // addresses in registers: a store into one could otherwise change another's)
        let (mut start, mut members, mut cell_of) = (
            std::mem::take(&mut self.start),
            std::mem::take(&mut self.members),
            std::mem::take(&mut self.cell_of),
        );
        // counts, then exclusive prefix sums: start[c] is where cell c begins
        start.clear();
        start.resize(ncell + 1, 0);
        cell_of.clear();
        cell_of.extend(p.x.iter().map(|x| self.cell(x) as u32));
        for &c in &cell_of {
            start[c as usize] += 1;
        }
        let mut sum = 0u32;
        for s in start.iter_mut() {
            let count = *s;
            *s = sum;
            sum += count;
        }
        // filled in index order, start[c] moves to the end of cell c (where c + 1 begins);
        // then every start is moved up one cell (no second array for the fill)
        members.clear();
        members.resize(n, 0);
        for (i, &c) in cell_of.iter().enumerate() {
            let at = &mut start[c as usize];
            members[*at as usize] = i as u32;
            *at += 1;
        }
        start.copy_within(..ncell, 1);
        start[0] = 0;
        (self.start, self.members, self.cell_of) = (start, members, cell_of);
    }

    /// The cell coordinate along `d`: `floor((x - lo) / width)` clamped to the grid. The
    /// conversion truncates, which is the floor for the values at or above zero and
    /// saturates to 0 below (as the clamp would): a call to `floor` is left out (it is not
    /// an instruction without SSE4.1).
    #[inline]
    fn coord(&self, x: &[f64; 3], d: usize) -> usize {
        self.coord_of(x[d], d)
    }

    /// [`Bins::coord`] of the value `v` along `d`.
    #[inline]
    fn coord_of(&self, v: f64, d: usize) -> usize {
        (((v - self.lo[d]) * self.inv[d]) as usize).min(self.dims[d] - 1)
    }

    #[inline]
    fn cell(&self, x: &[f64; 3]) -> usize {
        let [fast, mid, slow] = self.axes;
        let (a, b, c) = (self.coord(x, fast), self.coord(x, mid), self.coord(x, slow));
        (c * self.dims[mid] + b) * self.dims[fast] + a
    }

    /// The positions in [`Bins::members`] of the particles around the point `x`, as at
    /// most nine runs: its own row of cells along the fastest axis and the adjacent rows
    /// (fewer at the grid's faces), each from one cell width below `x` to one width above
    /// along the row (the cells of a row have consecutive indices, so each is one run).
    /// Fills `runs` from the start and returns how many it filled (written into the
    /// caller's array: returned by value, the array was copied by `memcpy`).
    #[inline]
    pub fn stencil_runs(&self, x: &[f64; 3], runs: &mut [Range<usize>; 9]) -> usize {
        let around = self.around(x);
        let (b, c) = (around.row, around.slab);
        let mut used = 0;
        for cz in c.saturating_sub(1)..=(c + 1).min(self.dims[self.axes[2]] - 1) {
            for cy in b.saturating_sub(1)..=(b + 1).min(self.dims[self.axes[1]] - 1) {
                runs[used] = self.run(&around, cz, cy);
                used += 1;
            }
        }
        used
    }

    /// The runs of [`Bins::stencil_runs`] of a particle at `x` (in the bins) cut to the
    /// member positions from `from` on, where `from` is past the particle's own: the rows
    /// before the particle's own in the cell order lie wholly before it and are left out
    /// (five rows of the nine: its own, the next one along the middle axis, and the three
    /// of the next slab). The same candidates as the nine runs so cut, in the same order.
    #[inline]
    pub fn later_runs(&self, x: &[f64; 3], from: usize, runs: &mut [Range<usize>; 9]) -> usize {
        let around = self.around(x);
        let (b, c) = (around.row, around.slab);
        let (mid, slow) = (self.axes[1], self.axes[2]);
        let mut used = 0;
        let mut later = |cz: usize, cy: usize| {
            let run = self.run(&around, cz, cy);
            runs[used] = run.start.max(from).min(run.end)..run.end;
            used += 1;
        };
        for cy in b..=(b + 1).min(self.dims[mid] - 1) {
            later(c, cy);
        }
        if c + 1 < self.dims[slow] {
            for cy in b.saturating_sub(1)..=(b + 1).min(self.dims[mid] - 1) {
                later(c + 1, cy);
            }
        }
        used
    }

    /// Where the stencil of the point `x` lies: its cell along the middle and slowest axes,
    /// and the cells within one width of it along the rows (monotonic in the value, so
    /// every particle that close lies in them).
    #[inline]
    fn around(&self, x: &[f64; 3]) -> Around {
        let [fast, mid, slow] = self.axes;
        Around {
            row: self.coord(x, mid),
            slab: self.coord(x, slow),
            first: self.coord_of(x[fast] - self.width, fast),
            last: self.coord_of(x[fast] + self.width, fast),
        }
    }

    /// The member positions of the row `(cz, cy)` (slowest, middle axis) of the stencil
    /// `around` (the cells of a row have consecutive indices: one run).
    #[inline]
    fn run(&self, around: &Around, cz: usize, cy: usize) -> Range<usize> {
        let [fast, mid, _] = self.axes;
        let row = (cz * self.dims[mid] + cy) * self.dims[fast];
        self.start[row + around.first] as usize..self.start[row + around.last + 1] as usize
    }

    /// The particle indices in cell order: the particles of cell `c` are
    /// `members[start[c]..start[c + 1]]`, in index order.
    pub fn members(&self) -> &[u32] {
        &self.members
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::particles::NewParticle;

    /// 400 particles spread at random in a box of `size` unit cells.
    fn spread(size: [f64; 3], seed: u64) -> Particles {
        let mut lcg = crate::test_rng::Lcg::new(seed);
        let mut uniform = move |hi: f64| hi * lcg.uniform();
        let mut p = Particles::default();
        for k in 0..400 {
            let at = [uniform(size[0]), uniform(size[1]), uniform(size[2])];
            let new = NewParticle {
                tag: k + 1,
                kind: 1,
                radius: 0.1,
                density: 1.0,
                x: at,
                v: [0.0; 3],
                omega: [0.0; 3],
            };
            p.push_local(new, 1);
        }
        p
    }

    #[test]
    fn the_later_runs_are_the_stencil_runs_cut_at_the_next_member() {
        // the runs left out lie wholly before the particle: the same candidates in the same
        // order, for every particle (at the grid's faces too: boxes one and two cells thick)
        for (size, seed) in [
            ([5.0, 4.0, 3.0], 1),
            ([1.0, 6.0, 2.0], 2),
            ([3.0, 1.0, 1.0], 3),
        ] {
            let p = spread(size, seed);
            let mut bins = Bins::default();
            bins.setup(&p, 1.0);
            let members = bins.members().to_vec();
            for (k, &i) in members.iter().enumerate() {
                let x = &p.x[i as usize];
                let mut runs: [Range<usize>; 9] = Default::default();
                let used = bins.stencil_runs(x, &mut runs);
                let want: Vec<usize> = runs[..used]
                    .iter()
                    .flat_map(|r| r.start.max(k + 1).min(r.end)..r.end)
                    .collect();
                let used = bins.later_runs(x, k + 1, &mut runs);
                let got: Vec<usize> = runs[..used].iter().flat_map(|r| r.clone()).collect();
                assert_eq!(got, want, "box {size:?}, member {k}");
            }
        }
    }

    #[test]
    fn the_stencil_runs_hold_every_particle_within_one_width_once() {
        // a box of 5 x 4 x 3 unit cells (the third axis the fastest), particles spread at
        // random
        let p = spread([5.0, 4.0, 3.0], 12345);
        let mut bins = Bins::default();
        bins.setup(&p, 1.0);
        assert_eq!(
            bins.axes[0], 2,
            "the axis of the fewest cells is the fastest"
        );
        for i in 0..p.len() {
            let mut runs: [Range<usize>; 9] = Default::default();
            let used = bins.stencil_runs(&p.x[i], &mut runs);
            let mut got: Vec<usize> = runs[..used]
                .iter()
                .flat_map(|r| bins.members()[r.clone()].iter().map(|&j| j as usize))
                .collect();
            got.sort_unstable();
            let len = got.len();
            got.dedup();
            assert_eq!(got.len(), len, "particle {i}: a particle twice");
            let dx = |j: usize, d: usize| (p.x[j][d] - p.x[i][d]).abs();
            for j in 0..p.len() {
                let near = (0..3).all(|d| dx(j, d) < 1.0);
                let taken = got.binary_search(&j).is_ok();
                assert!(!near || taken, "particle {i}: {j} within reach left out");
                // what is taken lies in the adjacent rows, and within 1.5 widths along them
                let close = dx(j, 0) < 2.0 && dx(j, 1) < 2.0 && dx(j, 2) < 1.5;
                assert!(!taken || close, "particle {i}: {j} taken from too far");
            }
        }
    }
}
