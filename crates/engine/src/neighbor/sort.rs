//! Spatial sorting of the particles at neighbor rebuilds: particles close in
//! space get close indices, so the contact pass reads memory in order.
//!
//! Particles are ordered by the cell of a grid of cubes of the neighbor
//! cutoff, cells taken in x-fastest order, ties kept in their current order
//! (a stable sort), as LAMMPS' `atom_modify sort` does. The order never
//! affects which contacts exist, only the order of floating-point sums; it
//! is the same for any number of threads.

use crate::particles::Particles;

/// Sort the owned particles (ghosts must be cleared) along cells of width `cell`.
pub fn spatial_sort(p: &mut Particles, cell: f64) {
    let n = p.nlocal;
    if n < 2 || cell <= 0.0 {
        return;
    }
    let mut lo = [f64::INFINITY; 3];
    let mut hi = [f64::NEG_INFINITY; 3];
    for x in &p.x[..n] {
        for d in 0..3 {
            lo[d] = lo[d].min(x[d]);
            hi[d] = hi[d].max(x[d]);
        }
    }
    let mut dims = [1u64; 3];
    for d in 0..3 {
        dims[d] = (((hi[d] - lo[d]) / cell) as u64 + 1).clamp(1, 1 << 20);
    }
    let inv = 1.0 / cell;
    let key = |x: &[f64; 3]| -> u64 {
        let c = |d: usize| (((x[d] - lo[d]) * inv) as u64).min(dims[d] - 1);
        (c(2) * dims[1] + c(1)) * dims[0] + c(0)
    };
    let keys: Vec<u64> = p.x[..n].iter().map(key).collect();
    if keys.windows(2).all(|w| w[0] <= w[1]) {
        return;
    }
    let mut order: Vec<usize> = (0..n).collect();
    order.sort_by_key(|&i| keys[i]);
    p.permute(&order);
}
