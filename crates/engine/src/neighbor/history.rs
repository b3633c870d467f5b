//! Carrying contact history across a neighbor rebuild, by the pairs' atom IDs.
//!
//! A rebuild re-orders the particles (the spatial sort), wraps them through
//! periodic boundaries and makes new ghosts, so a pair's particle indices
//! change; its atom IDs (the lower one first) do not. As in LIGGGHTS 3.8.0, a
//! pair keeps its history through a rebuild only when it touches at the rebuild
//! (`|x_a - x_b| < r_a + r_b`); a pair that does not starts again from zero.
//!
//! The old list is indexed by first ID ([`OldPairs`]): the pairs of one
//! first ID are one run of the old list (it is sorted by first particle, and
//! a particle has one ID), so the index holds each first ID's run, found by
//! the ID itself when the IDs are dense (the largest at most a few times the
//! number of pairs, as `read_data` and the insertion fixes number them), else
//! through a map of the IDs. A new pair looks through its first ID's run (a
//! particle's few contacts) for the last pair with its second ID, and takes
//! its history when it is not zero: what a map of the pairs with non-zero
//! history, filled in list order, would give. No pair is hashed and nothing
//! is allocated per pair (a map of the pairs took 38 % of a rebuild of the
//! 10 648-sphere bed). A list whose first IDs are not in runs goes through
//! such a map of the pairs: after `reset_atom_ids`, which gives the pairs of
//! deleted particles the IDs `[0, 0]`, or a list longer than `u32` counts.

use super::PairList;
use crate::particles::Particles;
use std::collections::HashMap;

/// No run (an ID that no old pair starts with).
const NO_RUN: (u32, u32) = (0, 0);

/// Where each first ID's run of the old list is.
enum Runs {
    /// Indexed by the ID.
    Dense(Vec<(u32, u32)>),
    /// Through a map of the IDs.
    Sparse(HashMap<i64, (u32, u32)>),
}

enum Index {
    Runs(Runs),
    /// The last pair with non-zero history of each pair of IDs (lists whose first IDs are
    /// not in runs).
    Pairs(HashMap<[i64; 2], usize>),
}

/// The old list, indexed by the pairs' first IDs.
pub(super) struct OldPairs<'a> {
    index: Index,
    old: &'a PairList,
}

/// IDs are taken as indices when the largest is below this many per old pair (and a fixed
/// allowance): the runs (8 bytes an ID) then cost at most 16 bytes per pair, a third of
/// what the list itself takes (a bed numbered from 1 has about one ID per four pairs).
const DENSE_IDS_PER_PAIR: usize = 2;
const DENSE_IDS_ALLOWANCE: usize = 4096;

impl<'a> OldPairs<'a> {
    /// The index of `old`, when it has history to carry into a list with `hl` values per
    /// pair.
    pub(super) fn index(old: &'a PairList, hl: usize) -> Option<Self> {
        if hl == 0 || old.hist_len != hl || old.ids.is_empty() {
            return None;
        }
        if !nonzero(&old.history) {
            return None;
        }
        let (lo, hi) = old.ids.iter().fold((i64::MAX, i64::MIN), |(lo, hi), id| {
            (lo.min(id[0]), hi.max(id[0]))
        });
        let limit = DENSE_IDS_PER_PAIR * old.ids.len() + DENSE_IDS_ALLOWANCE;
        let runs = if lo >= 0 && (hi as u64) < limit as u64 {
            Runs::Dense(vec![NO_RUN; hi as usize + 1])
        } else {
            Runs::Sparse(HashMap::new())
        };
        // runs are kept as u32 positions
        let fits = u32::try_from(old.ids.len()).is_ok();
        let index = match fits.then(|| find_runs(old, runs)).flatten() {
            Some(runs) => Index::Runs(runs),
            None => Index::Pairs(pairs_by_ids(old)),
        };
        Some(OldPairs { index, old })
    }

    /// The history of the last old pair with these IDs, when it is not zero.
    fn find(&self, first: i64, second: i64) -> Option<&'a [f64]> {
        let hl = self.old.hist_len;
        let history = |k: usize| &self.old.history[k * hl..(k + 1) * hl];
        let k = match &self.index {
            Index::Runs(runs) => {
                let (a, b) = match runs {
                    Runs::Dense(v) => usize::try_from(first)
                        .ok()
                        .and_then(|r| v.get(r).copied())
                        .unwrap_or(NO_RUN),
                    Runs::Sparse(m) => m.get(&first).copied().unwrap_or(NO_RUN),
                };
                (a as usize..b as usize)
                    .rev()
                    .find(|&k| self.old.ids[k][1] == second && nonzero(history(k)))?
            }
            Index::Pairs(m) => *m.get(&[first, second])?,
        };
        Some(history(k))
    }

    /// Fill `history` (`hl` values per new pair of `pairs`, zeros) with the old list's
    /// value for each pair that touches now and had a non-zero one; `ids` are the pairs'
    /// atom IDs.
    pub(super) fn carry(
        &self,
        p: &Particles,
        pairs: &[[u32; 2]],
        ids: &[[i64; 2]],
        history: &mut [f64],
    ) {
        let hl = self.old.hist_len;
        // the touching pairs' positions first, without a branch (about half the pairs
        // touch, and a branch on it was mispredicted about as often), then their lookups
        let mut touching = vec![0u32; pairs.len()];
        let mut n = 0;
        for (k, &pr) in pairs.iter().enumerate() {
            touching[n] = k as u32;
            n += usize::from(touches(p, pr));
        }
        for &k in &touching[..n] {
            let (k, id) = (k as usize, ids[k as usize]);
            let h = &mut history[k * hl..(k + 1) * hl];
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

/// Whether any value is not zero (a pair's history worth carrying).
fn nonzero(values: &[f64]) -> bool {
    values.iter().any(|&v| v != 0.0)
}

/// Whether the pair touches: `|x_a - x_b| < r_a + r_b`, with LIGGGHTS' arithmetic (the
/// squared distance against the squared radius sum).
#[inline]
fn touches(p: &Particles, [a, b]: [u32; 2]) -> bool {
    let (a, b) = (a as usize, b as usize);
    let d = [
        p.x[a][0] - p.x[b][0],
        p.x[a][1] - p.x[b][1],
        p.x[a][2] - p.x[b][2],
    ];
    let radsum = p.radius[a] + p.radius[b];
    d[0] * d[0] + d[1] * d[1] + d[2] * d[2] < radsum * radsum
}

/// Each first ID's run of the old list, or None when an ID starts two runs.
fn find_runs(old: &PairList, mut runs: Runs) -> Option<Runs> {
    let n = old.ids.len();
    let mut start = 0;
    while start < n {
        let first = old.ids[start][0];
        let mut end = start + 1;
        while end < n && old.ids[end][0] == first {
            end += 1;
        }
        let run = (start as u32, end as u32);
        let seen = match &mut runs {
            Runs::Dense(v) => std::mem::replace(&mut v[first as usize], run) != NO_RUN,
            Runs::Sparse(m) => m.insert(first, run).is_some(),
        };
        if seen {
            return None;
        }
        start = end;
    }
    Some(runs)
}

/// The last pair with non-zero history of each pair of IDs.
fn pairs_by_ids(old: &PairList) -> HashMap<[i64; 2], usize> {
    let hl = old.hist_len;
    let mut m = HashMap::new();
    for (k, id) in old.ids.iter().enumerate() {
        if nonzero(&old.history[k * hl..(k + 1) * hl]) {
            m.insert(*id, k);
        }
    }
    m
}
