//! Sums over the particles that come out the same to the bit on any number of threads.
//!
//! A floating-point sum depends on the order of its additions, so a sum made of one
//! partial sum per thread changes with the thread count. Here the particles are cut
//! into blocks of [`SUM_BLOCK`] consecutive indices, fixed by the indices alone: each
//! block is summed in index order into its own slot, and the slots are then added in
//! block order on the calling thread,
//!
//! ```text
//! S = (...((s_0 + s_1) + s_2) + ...) + s_{B-1},    s_b = sum_{i in block b} x_i (in order)
//! ```
//!
//! The threads' ranges are rounded to whole blocks ([`block_aligned`]), so that no
//! block is shared by two threads; which thread sums a block then does not change a bit.

use super::Bounds;

/// Particles per block of a thread-count-independent sum.
pub const SUM_BLOCK: usize = 256;

/// The range `bounds` (increasing, from 0, the last taken as `n`) with every inner
/// bound moved to the nearest multiple of [`SUM_BLOCK`] (never past `n`, never below the
/// bound before it): ranges of whole blocks, the last ending at `n`.
pub fn block_aligned(bounds: &[usize], n: usize) -> Bounds {
    let b = super::range_bounds(bounds, n);
    let last = b.len() - 1;
    let mut out = Bounds::with_capacity(b.len());
    for (k, &x) in b.iter().enumerate() {
        let x = match k {
            0 => 0,
            _ if k == last => n,
            _ => ((x + SUM_BLOCK / 2) / SUM_BLOCK * SUM_BLOCK).min(n),
        };
        let floor = out.last().copied().unwrap_or(0);
        out.push(x.max(floor));
    }
    out
}

/// The blocks of block-aligned particle `bounds` ([`block_aligned`]): for each bound, the
/// number of blocks before it (the last block may be short).
pub fn block_bounds(bounds: &[usize]) -> Bounds {
    bounds.iter().map(|&b| b.div_ceil(SUM_BLOCK)).collect()
}

/// The slots of `sums` added in order, value by value.
pub fn add_in_order<const K: usize>(sums: &[[f64; K]]) -> [f64; K] {
    let mut total = [0.0; K];
    for s in sums {
        for (t, v) in total.iter_mut().zip(s) {
            *t += v;
        }
    }
    total
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn inner_bounds_go_to_the_nearest_block_and_stay_in_order() {
        let b = SUM_BLOCK;
        assert_eq!(block_aligned(&[0, 100], 100).to_vec(), [0, 100]);
        assert_eq!(
            block_aligned(&[0, b + 10, 3 * b - 10, 4 * b], 4 * b + 5).to_vec(),
            [0, b, 3 * b, 4 * b + 5]
        );
        // a range shorter than a block can vanish, but never goes backwards or past n
        assert_eq!(block_aligned(&[0, 10, 20, 30], 30).to_vec(), [0, 0, 0, 30]);
        assert_eq!(
            block_aligned(&[0, 3 * b, 9 * b], 2 * b).to_vec(),
            [0, 2 * b, 2 * b]
        );
        assert_eq!(block_bounds(&[0, b, 2 * b + 1]).to_vec(), [0, 1, 3]);
    }

    #[test]
    fn a_sum_by_blocks_does_not_depend_on_the_cut() {
        let n = 10 * SUM_BLOCK + 17;
        let x: Vec<f64> = (0..n).map(|i| 1.0 / (1.0 + i as f64).powf(1.3)).collect();
        let by_cut = |cut: &[usize]| {
            let bounds = block_aligned(cut, n);
            let blocks = block_bounds(&bounds);
            let mut sums = vec![[0.0]; blocks[blocks.len() - 1]];
            for (r, s) in bounds.windows(2).zip(blocks.windows(2)) {
                let chunks = x[r[0]..r[1]].chunks(SUM_BLOCK);
                for (slot, c) in sums[s[0]..s[1]].iter_mut().zip(chunks) {
                    slot[0] = c.iter().fold(0.0, |a, v| a + v);
                }
            }
            add_in_order(&sums)[0]
        };
        let one = by_cut(&[0, n]);
        for cut in [&[0, 3000, n][..], &[0, 700, 1900, n], &[0, 5, 6, 2000, n]] {
            assert_eq!(one.to_bits(), by_cut(cut).to_bits(), "{cut:?}");
        }
    }
}
