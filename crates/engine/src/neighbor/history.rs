//! Carrying contact history across a neighbor rebuild, by the pairs' atom IDs.
//!
//! A rebuild re-orders the particles (the spatial sort), wraps them through
//! periodic boundaries and makes new ghosts, so a pair's particle indices
//! change; its atom IDs (the lower one first) do not. As in LIGGGHTS 3.8.0, a
//! pair keeps its history through a rebuild only when it touches at the rebuild
//! (`|x_a - x_b| < r_a + r_b`); a pair that does not starts again from zero.
//!
//! The old list's pairs with non-zero history are indexed by their first ID
//! ([`OldPairs`]): one row per first ID, holding the second IDs and the list
//! positions of the old pairs that start with it, in list order (a compressed
//! row table: counted, summed, filled). A new pair looks in its first ID's row
//! (a particle's few contacts) for the last entry with its second ID, as a map
//! filled in list order would give. The row is the ID itself when the IDs are
//! dense (the largest at most a few times the number of pairs, as `read_data`
//! and the insertion fixes number them); sparse IDs go through a hash map, one
//! look-up per first ID. No pair is hashed and nothing is allocated per pair
//! (the map of pairs this replaced took 38 % of a rebuild of the 10 648-sphere
//! bed).

use super::PairList;
use std::collections::HashMap;

/// Where the row of a first ID is.
enum Rows {
    /// Row `id` (IDs from 0 to the number of rows).
    Dense,
    /// Through the map.
    Sparse(HashMap<i64, usize>),
}

/// The old list's pairs with non-zero history, by first ID.
pub(super) struct OldPairs<'a> {
    rows: Rows,
    /// `start[r]..start[r + 1]` are row r's entries.
    start: Vec<u32>,
    /// (second ID, position in the old list) of each pair, by row, in list order.
    entries: Vec<(i64, u32)>,
    old: &'a PairList,
}

/// IDs are taken as rows when the largest is below this many per indexed pair (and a
/// fixed allowance): the rows then cost at most a few bytes per pair.
const DENSE_ROWS_PER_PAIR: usize = 8;
const DENSE_ROWS_ALLOWANCE: usize = 4096;

impl<'a> OldPairs<'a> {
    /// The index of `old`, when it has history to carry into a list with `hl` values per
    /// pair.
    pub(super) fn index(old: &'a PairList, hl: usize) -> Option<Self> {
        if hl == 0 || old.hist_len != hl || old.ids.is_empty() {
            return None;
        }
        let table = Self::new(old);
        (!table.entries.is_empty()).then_some(table)
    }

    fn new(old: &'a PairList) -> Self {
        let hl = old.hist_len;
        let live: Vec<u32> = (0..old.ids.len())
            .filter(|&k| old.history[k * hl..(k + 1) * hl].iter().any(|&v| v != 0.0))
            .map(|k| k as u32)
            .collect();
        let (lo, hi) = live.iter().fold((i64::MAX, i64::MIN), |(lo, hi), &k| {
            let id = old.ids[k as usize][0];
            (lo.min(id), hi.max(id))
        });
        let dense_limit = DENSE_ROWS_PER_PAIR * live.len() + DENSE_ROWS_ALLOWANCE;
        let dense = live.is_empty() || (lo >= 0 && (hi as u64) < dense_limit as u64);
        let rows = if dense {
            Rows::Dense
        } else {
            let mut map = HashMap::new();
            for &k in &live {
                let next = map.len();
                map.entry(old.ids[k as usize][0]).or_insert(next);
            }
            Rows::Sparse(map)
        };
        let nrows = match &rows {
            Rows::Dense if live.is_empty() => 0,
            Rows::Dense => hi as usize + 1,
            Rows::Sparse(map) => map.len(),
        };
        let mut table = OldPairs {
            rows,
            start: vec![0; nrows + 1],
            entries: Vec::new(),
            old,
        };
        let row = |t: &OldPairs<'_>, k: u32| {
            t.row(old.ids[k as usize][0])
                .expect("every indexed first ID has a row")
        };
        for &k in &live {
            let r = row(&table, k);
            table.start[r + 1] += 1;
        }
        for r in 0..nrows {
            table.start[r + 1] += table.start[r];
        }
        let mut fill: Vec<u32> = table.start[..nrows].to_vec();
        table.entries = vec![(0, 0); live.len()];
        for &k in &live {
            let r = row(&table, k);
            table.entries[fill[r] as usize] = (old.ids[k as usize][1], k);
            fill[r] += 1;
        }
        table
    }

    fn row(&self, first: i64) -> Option<usize> {
        match &self.rows {
            Rows::Dense => usize::try_from(first)
                .ok()
                .filter(|&r| r + 1 < self.start.len()),
            Rows::Sparse(map) => map.get(&first).copied(),
        }
    }

    /// The history of the old pair with these IDs (the last one in the old list), when it
    /// had a non-zero one.
    fn find(&self, first: i64, second: i64) -> Option<&'a [f64]> {
        let r = self.row(first)?;
        let (a, b) = (self.start[r] as usize, self.start[r + 1] as usize);
        let k = self.entries[a..b].iter().rev().find(|e| e.0 == second)?.1 as usize;
        let hl = self.old.hist_len;
        Some(&self.old.history[k * hl..(k + 1) * hl])
    }
}

impl OldPairs<'_> {
    /// Fill `history` (`hl` values per pair of `pairs`, zeros) with the old list's value
    /// for each pair that touches now (`touching`) and had a non-zero one; `ids` are the
    /// pairs' atom IDs.
    pub(super) fn carry(
        &self,
        pairs: &[[u32; 2]],
        touching: &[bool],
        ids: &[[i64; 2]],
        history: &mut [f64],
    ) {
        let hl = self.old.hist_len;
        let new = touching.iter().zip(ids).zip(history.chunks_exact_mut(hl));
        debug_assert_eq!(pairs.len(), ids.len());
        for ((_, id), h) in new.filter(|((&touch, _), _)| touch) {
            if let Some(old_h) = self.find(id[0], id[1]) {
                // three values (Hertz's tangential history) copied as one chunk: a
                // `copy_from_slice` of unknown length calls `memcpy`
                match (
                    <&mut [f64; 3]>::try_from(&mut *h),
                    <&[f64; 3]>::try_from(old_h),
                ) {
                    (Ok(h), Ok(old_h)) => *h = *old_h,
                    _ => h.copy_from_slice(old_h),
                }
            }
        }
    }
}
