//! Spatial sorting of the particles at neighbor rebuilds: particles close in
//! space get close indices, so the contact pass reads memory in order.
//!
//! Particles are ordered by the cell of a grid of cubes of the neighbor
//! cutoff, ties kept in their current order (a stable sort), as LAMMPS'
//! `atom_modify sort` does. The order never affects which contacts exist,
//! only the order of floating-point sums; it is the same for any number of
//! threads.
//!
//! The cells are taken with the axis of the fewest cells fastest and the axis
//! of the most cells slowest (ties in x, y, z order). A particle's neighbours
//! then lie in three runs of indices: its own row, and the rows of the two
//! slabs next to it along the slowest axis, one slab (fast x middle cells)
//! away. For a bed (wide, flat) that puts the height fastest: the slab of a
//! 96 000-sphere bed holds about 1 700 spheres instead of the 6 700 of a
//! horizontal layer in x-fastest order, so the particles a pass reads
//! around the current one stay in the core's cache (1 MiB here), and for a
//! million spheres 5 700 instead of 72 000.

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
    let [fast, mid, slow] = axis_order(dims);
    let inv = 1.0 / cell;
    let key = |x: &[f64; 3]| -> u64 {
        let c = |d: usize| (((x[d] - lo[d]) * inv) as u64).min(dims[d] - 1);
        (c(slow) * dims[mid] + c(mid)) * dims[fast] + c(fast)
    };
    let keys: Vec<u64> = p.x[..n].iter().map(key).collect();
    if keys.windows(2).all(|w| w[0] <= w[1]) {
        return;
    }
    let mut order: Vec<usize> = (0..n).collect();
    order.sort_by_key(|&i| keys[i]);
    // in place, along the permutation's cycles: between two rebuilds few particles move
    p.reorder(&order);
}

/// The axes from the one with the fewest cells (fastest in the order) to the one with the
/// most (slowest); ties in x, y, z order.
pub(super) fn axis_order(dims: [u64; 3]) -> [usize; 3] {
    let mut axes = [0, 1, 2];
    axes.sort_by_key(|&d| dims[d]);
    axes
}

#[cfg(test)]
mod tests {
    use super::axis_order;

    #[test]
    fn fewest_cells_fastest_ties_in_axis_order() {
        assert_eq!(axis_order([19, 19, 15]), [2, 0, 1]);
        assert_eq!(axis_order([58, 58, 15]), [2, 0, 1]);
        assert_eq!(axis_order([4, 9, 30]), [0, 1, 2]);
        assert_eq!(axis_order([7, 7, 7]), [0, 1, 2]);
        assert_eq!(axis_order([30, 2, 9]), [1, 2, 0]);
    }
}
