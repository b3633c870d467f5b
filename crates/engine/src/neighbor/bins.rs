//! Binning: particles sorted into cubic cells at least one cutoff wide, so
//! every candidate pair lies in the same or an adjacent cell.

use crate::particles::Particles;

/// Cells over the bounding box of all particles (local and ghost).
#[derive(Clone, Debug, Default)]
pub struct Bins {
    lo: [f64; 3],
    inv: f64,
    dims: [usize; 3],
    /// `start[c]..start[c+1]` indexes `members` for cell c.
    start: Vec<usize>,
    members: Vec<u32>,
    cell_of: Vec<usize>,
}

/// Cells are at least this wide relative to the cutoff; the grid is limited to this many cells.
const MAX_CELLS: usize = 1 << 24;

impl Bins {
    /// Sort all particles into cells of width >= `cutoff`.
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
            if total <= MAX_CELLS.max(2 * n) {
                break;
            }
            width *= 2.0;
        }
        self.lo = lo;
        self.inv = 1.0 / width;
        self.dims = dims;
        let ncell = dims[0] * dims[1] * dims[2];
        self.start.clear();
        self.start.resize(ncell + 1, 0);
        self.cell_of.clear();
        for x in &p.x {
            let c = self.cell(x);
            self.cell_of.push(c);
            self.start[c + 1] += 1;
        }
        for c in 0..ncell {
            self.start[c + 1] += self.start[c];
        }
        let mut fill = self.start.clone();
        self.members.clear();
        self.members.resize(n, 0);
        for (i, &c) in self.cell_of.iter().enumerate() {
            self.members[fill[c]] = i as u32;
            fill[c] += 1;
        }
    }

    fn coord(&self, x: &[f64; 3], d: usize) -> usize {
        let k = ((x[d] - self.lo[d]) * self.inv).floor();
        (k.max(0.0) as usize).min(self.dims[d] - 1)
    }

    fn cell(&self, x: &[f64; 3]) -> usize {
        let (a, b, c) = (self.coord(x, 0), self.coord(x, 1), self.coord(x, 2));
        (c * self.dims[1] + b) * self.dims[0] + a
    }

    /// Call `f(i, j)` with `i < j` for every pair in the same or adjacent cells where
    /// at least one of the two is a local particle.
    pub fn for_each_candidate(&self, p: &Particles, mut f: impl FnMut(usize, usize)) {
        let nl = p.nlocal;
        for i in 0..nl {
            let x = &p.x[i];
            let (a, b, c) = (self.coord(x, 0), self.coord(x, 1), self.coord(x, 2));
            for cz in c.saturating_sub(1)..=(c + 1).min(self.dims[2] - 1) {
                for cy in b.saturating_sub(1)..=(b + 1).min(self.dims[1] - 1) {
                    for cx in a.saturating_sub(1)..=(a + 1).min(self.dims[0] - 1) {
                        let cell = (cz * self.dims[1] + cy) * self.dims[0] + cx;
                        for &j in &self.members[self.start[cell]..self.start[cell + 1]] {
                            let j = j as usize;
                            // each local-local pair once (from the lower index); local-ghost from the local side
                            if j > i {
                                f(i, j);
                            }
                        }
                    }
                }
            }
        }
    }
}
