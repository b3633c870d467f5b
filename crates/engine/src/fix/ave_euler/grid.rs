//! The cell grid of `fix ave/euler`, as LIGGGHTS 3.8.0's `FixAveEuler::setup_bins` and
//! `coord2bin` make it (one process, orthogonal box).
//!
//! * ideal cell size `h = c (cutneighmax - skin)`: `c` the `cell_size_relative`, the
//!   neighbor cutoff less the skin being the largest contact distance `2 r_max`;
//! * per axis `n_d = int((hi_d - lo_d) / h)` cells (at least one, with a warning), of size
//!   `s_d = (hi_d - lo_d) / n_d` (so cells are at least `h`), over the whole box
//!   (`parallel no`: the global box; `parallel yes`: the process's sub-box, the same on
//!   one process);
//! * cell `(ix, iy, iz)` is number `iz n_y n_x + iy n_x + ix`, centre
//!   `lo_d + (i_d + 1/2) s_d`, volume `(s_x s_y) s_z`;
//! * a point is in no cell when `x_d <= lo_d` or `x_d >= hi_d` on some axis, else in cell
//!   `i_d = int((x_d - lo_d) (1 / s_d))` (the same flat number, even where rounding gives
//!   `i_d = n_d`, as LIGGGHTS: such a point lands in the next row or beyond the grid).
//!
//! With `basevolume_region`, each cell's weight is the fraction of it inside the region,
//! found by LIGGGHTS's Monte Carlo: `50 n_cells` points drawn uniformly in the grid's
//! bounds, `x`, `y`, `z` in that order, by a Park-Miller generator seeded once with
//! 15485863 when the fix is created (and drawing on at each new grid); each point in the
//! region adds 1/50 to its cell's weight, capped at 1. granroast draws the same numbers
//! ([`crate::random_park::RanPark`]), so the weights are LIGGGHTS's to
//! the bit. Without the region every weight is 1.

use crate::domain::Region;

/// Monte Carlo points per cell (LIGGGHTS's `ntry_per_cell`).
pub const TRIES_PER_CELL: usize = 50;

/// The seed LIGGGHTS hard-codes for the Monte Carlo.
pub const SEED: i32 = 15485863;

use crate::random_park::RanPark;

/// The cells.
#[derive(Clone, Debug, Default)]
pub struct Grid {
    /// Lower bounds of the grid.
    pub lo: [f64; 3],
    /// Upper bounds of the grid.
    pub hi: [f64; 3],
    /// Cells per axis.
    pub n: [usize; 3],
    /// Cell size per axis.
    pub size: [f64; 3],
    /// Its inverse.
    pub inv: [f64; 3],
    /// Cell volume.
    pub volume: f64,
    /// Cell centres, by cell number.
    pub centre: Vec<[f64; 3]>,
    /// The fraction of each cell in the base volume region (1 without one).
    pub weight: Vec<f64>,
}

impl Grid {
    /// The grid over `lo..hi` for ideal cell size `ideal`; `few` is told of an axis that
    /// gets one cell because it is shorter than `ideal` (LIGGGHTS warns).
    pub fn new(lo: [f64; 3], hi: [f64; 3], ideal: f64, mut few: impl FnMut()) -> Self {
        let mut n = [1usize; 3];
        let mut size = [0.0; 3];
        for d in 0..3 {
            let cells = ((hi[d] - lo[d]) / ideal) as i64;
            if cells < 1 {
                few();
            }
            n[d] = cells.max(1) as usize;
            size[d] = (hi[d] - lo[d]) / n[d] as f64;
        }
        let inv = size.map(|s| 1.0 / s);
        let total = n[0] * n[1] * n[2];
        let mut centre = vec![[0.0; 3]; total];
        for iz in 0..n[2] {
            for iy in 0..n[1] {
                for ix in 0..n[0] {
                    let c = &mut centre[iz * n[1] * n[0] + iy * n[0] + ix];
                    for (d, i) in [ix, iy, iz].into_iter().enumerate() {
                        c[d] = lo[d] + (i as f64 + 0.5) * size[d];
                    }
                }
            }
        }
        Grid {
            lo,
            hi,
            n,
            size,
            inv,
            volume: size[0] * size[1] * size[2],
            centre,
            weight: vec![1.0; total],
        }
    }

    /// Number of cells.
    pub fn len(&self) -> usize {
        self.centre.len()
    }

    /// Whether the grid has no cells (never, once made).
    pub fn is_empty(&self) -> bool {
        self.centre.is_empty()
    }

    /// The cell number of point `x` (see the module notes), None outside the grid.
    pub fn cell_of(&self, x: [f64; 3]) -> Option<usize> {
        let mut i = [0usize; 3];
        for d in 0..3 {
            if x[d] <= self.lo[d] || x[d] >= self.hi[d] {
                return None;
            }
            i[d] = ((x[d] - self.lo[d]) * self.inv[d]) as usize;
        }
        let k = i[2] * self.n[1] * self.n[0] + i[1] * self.n[0] + i[0];
        (k < self.len()).then_some(k)
    }

    /// The weights from `region` by LIGGGHTS's Monte Carlo, drawing on `rng`.
    pub fn weigh(&mut self, region: &Region, rng: &mut RanPark) {
        let tries = self.len() * TRIES_PER_CELL;
        let contribution = 1.0 / TRIES_PER_CELL as f64;
        self.weight.iter_mut().for_each(|w| *w = 0.0);
        for _ in 0..tries {
            let mut x = [0.0; 3];
            for (d, c) in x.iter_mut().enumerate() {
                *c = self.lo[d] + (self.hi[d] - self.lo[d]) * rng.uniform();
            }
            if region.contains(x) {
                if let Some(k) = self.cell_of(x) {
                    self.weight[k] += contribution;
                }
            }
        }
        for w in self.weight.iter_mut() {
            if *w > 1.0 {
                *w = 1.0;
            }
        }
    }
}
