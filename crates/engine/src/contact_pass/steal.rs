//! Sharing a segment's pairs between its owner and the threads that finish first.
//!
//! The threads of a pass ([`super::partition`]) are balanced by their measured speeds,
//! but a thread's time for the same work moves from one pass to the next by more than
//! the balance can follow: on the 10 648-particle bed the two threads' passes (about
//! 750 us) took 610-880 us (5th-95th percentile), their differences hardly correlated
//! from one pass to the next (0.16), and the thread that finished first waited 45 us a
//! pass on average for the other (3 % of the step, 2026-12-17).
//!
//! So each segment of the list is cut into chunks ([`chunk_len`] pairs). Its owner takes
//! runs of chunks from the front ([`Segment::claim_front`]); a thread that has done its
//! own work takes single chunks from the back of a segment that still has some
//! ([`Segment::claim_back`]), evaluates them, writes their history, and keeps their
//! results, in list order, in the segment's [`Stolen`] buffers. The owner, once no chunk
//! is left to take, adds the results of the chunks taken from it, in list order, after
//! its own (waiting for any not finished yet). Every particle still receives the
//! contributions of its pairs in list order, from a pair evaluated once from the same
//! history, so the sums are the same to the bit whoever evaluates which chunk.
//!
//! Claims are compare-and-swaps on one word per segment (the front in its low half,
//! the back in its high half), so a chunk is evaluated by exactly one thread.

use super::kernel::Sink;
use super::PairResult;
use std::marker::PhantomData;
use std::ops::Range;
use std::sync::atomic::{AtomicBool, AtomicU64, Ordering};
use std::sync::Mutex;

/// Chunks a segment is cut into, when that makes them at least [`MIN_CHUNK`] and at most
/// [`MAX_CHUNK`] pairs long.
const CHUNKS_PER_SEGMENT: usize = 128;

/// The fewest pairs a chunk holds (bar a segment's last): about 9 us of work on the
/// benchmark machine (a thread that takes the last chunk of a segment finishes at most
/// that much after its owner).
#[cfg(not(test))]
const MIN_CHUNK: usize = 256;
/// Small chunks in the tests, so that their lists have many.
#[cfg(test)]
const MIN_CHUNK: usize = 16;

/// The most pairs a chunk holds: the [`MAX_STOLEN`] buffers of a segment then hold at
/// most 65 536 results (about 9 MB, for a segment of over 500 000 pairs).
const MAX_CHUNK: usize = 4096;

/// The pairs per chunk of a segment of `pairs` pairs.
pub(super) fn chunk_len(pairs: usize) -> usize {
    (pairs / CHUNKS_PER_SEGMENT).clamp(MIN_CHUNK, MAX_CHUNK)
}

/// Chunks of one segment that other threads may take in one pass (each has a buffer for
/// its results, kept from pass to pass).
pub(super) const MAX_STOLEN: usize = 16;

/// The owner takes an eighth of the chunks left (at least one) at a time: large runs
/// while many are left (each run ends with a part-filled block of lanes), single chunks
/// at the end, where a thread that has finished may be waiting to take some.
const FRONT_RUN_DIVISOR: u32 = 8;

/// What one segment's threads share, kept from pass to pass (no allocation in a pass).
pub(super) struct Claims {
    /// Chunks taken from the front (low 32 bits) and from the back (high 32 bits).
    word: AtomicU64,
    /// The results of the chunks taken from the back, by their place from the back.
    stolen: Vec<Stolen>,
}

/// One chunk's results, by the thread that took it from the back.
pub(super) struct Stolen {
    /// The results are written.
    done: AtomicBool,
    /// The touching pairs and their results, in list order.
    results: Mutex<Vec<([u32; 2], PairResult)>>,
}

impl Default for Claims {
    fn default() -> Self {
        Claims {
            word: AtomicU64::new(0),
            stolen: (0..MAX_STOLEN)
                .map(|_| Stolen {
                    done: AtomicBool::new(false),
                    results: Mutex::new(Vec::new()),
                })
                .collect(),
        }
    }
}

impl Claims {
    /// Make every chunk free again (before a pass: no thread is looking).
    pub fn reset(&self) {
        self.word.store(0, Ordering::Relaxed);
    }

    /// Make room in the buffers for the results of chunks of `chunk` pairs (when the
    /// partition is made: a pass allocates nothing).
    pub fn make_room(&mut self, chunk: usize) {
        for slot in &mut self.stolen {
            let results = slot.results.get_mut().unwrap_or_else(|e| e.into_inner());
            results.clear();
            results.reserve(chunk);
        }
    }
}

/// A segment of the list during one pass: its pairs `lo..hi` and their claims.
#[derive(Clone, Copy)]
pub(super) struct Segment<'a> {
    lo: usize,
    hi: usize,
    /// Pairs per chunk ([`chunk_len`]).
    chunk: usize,
    /// The first of its pairs that another thread evaluates too (on a copy of its history).
    first_cross: usize,
    claims: &'a Claims,
}

const LOW: u64 = 0xffff_ffff;

impl<'a> Segment<'a> {
    /// The segment of `pairs`, whose first cross pair is `first_cross` (see
    /// [`Segment::holds_cross_pairs`]).
    pub fn new(pairs: Range<usize>, first_cross: usize, claims: &'a Claims) -> Self {
        Segment {
            lo: pairs.start,
            hi: pairs.end,
            chunk: chunk_len(pairs.len()),
            first_cross,
            claims,
        }
    }

    /// Whether the pairs `r` of this segment, or those before them, hold a pair that
    /// another thread evaluates too: their history must be copied before it is written.
    pub fn holds_cross_pairs(&self, r: &Range<usize>) -> bool {
        r.end > self.first_cross
    }

    /// The end of the segment's pairs.
    pub fn end(&self) -> usize {
        self.hi
    }

    fn chunks(&self) -> u64 {
        (self.hi - self.lo).div_ceil(self.chunk) as u64
    }

    /// The pairs of chunks `c`.
    fn pairs(&self, c: Range<u64>) -> Range<usize> {
        let at = |c: u64| (self.lo + c as usize * self.chunk).min(self.hi);
        at(c.start)..at(c.end)
    }

    /// Chunks nobody has taken.
    pub fn free(&self) -> u64 {
        let w = self.claims.word.load(Ordering::Relaxed);
        self.chunks() - (w & LOW) - (w >> 32)
    }

    /// The owner: take the next run of chunks from the front; their pairs, or None when
    /// none is left.
    pub fn claim_front(&self) -> Option<Range<usize>> {
        let n = self.chunks();
        let word = &self.claims.word;
        let mut w = word.load(Ordering::Relaxed);
        loop {
            let (front, back) = (w & LOW, w >> 32);
            let free = n - front - back;
            if free == 0 {
                return None;
            }
            let take = (free / u64::from(FRONT_RUN_DIVISOR)).max(1);
            match word.compare_exchange_weak(w, w + take, Ordering::Relaxed, Ordering::Relaxed) {
                Ok(_) => return Some(self.pairs(front..front + take)),
                Err(now) => w = now,
            }
        }
    }

    /// Another thread: take the last free chunk; its pairs and its place from the back,
    /// or None when no chunk is free (or [`MAX_STOLEN`] are taken).
    pub fn claim_back(&self) -> Option<(Range<usize>, usize)> {
        let n = self.chunks();
        let word = &self.claims.word;
        let mut w = word.load(Ordering::Relaxed);
        loop {
            let (front, back) = (w & LOW, w >> 32);
            if front + back == n || back as usize == MAX_STOLEN {
                return None;
            }
            match word.compare_exchange_weak(w, w + (1 << 32), Ordering::Relaxed, Ordering::Relaxed)
            {
                Ok(_) => {
                    let c = n - back - 1;
                    return Some((self.pairs(c..c + 1), back as usize));
                }
                Err(now) => w = now,
            }
        }
    }

    /// Another thread: evaluate the pairs of the chunk taken at place `back` with `eval`
    /// (which hands their results to the sink in list order), and publish the results.
    pub fn steal(&self, back: usize, eval: impl FnOnce(&mut Keep<'_>)) {
        let slot = &self.claims.stolen[back];
        // done also when `eval` panics (the results are then poisoned, and the owner
        // panics instead of waiting for good)
        let _done = SetOnDrop(&slot.done);
        let mut results = slot.results.lock().unwrap_or_else(|e| e.into_inner());
        results.clear();
        eval(&mut Keep(&mut results));
    }

    /// The owner, once [`Segment::claim_front`] found no chunk left: hand the results of
    /// the chunks the other threads took to `add`, in list order (waiting for those not
    /// done yet); the number of chunks taken.
    pub fn take_stolen(&self, mut add: impl FnMut([u32; 2], &PairResult)) -> usize {
        let back = (self.claims.word.load(Ordering::Relaxed) >> 32) as usize;
        // the chunk taken first is the last of the segment
        for slot in self.claims.stolen[..back].iter().rev() {
            let mut spins = 0u32;
            while !slot.done.load(Ordering::Acquire) {
                crate::parallel::spin(&mut spins);
            }
            slot.done.store(false, Ordering::Relaxed);
            let Ok(results) = slot.results.lock() else {
                panic!("the thread that took a chunk of this segment panicked");
            };
            for (pr, r) in results.iter() {
                add(*pr, r);
            }
        }
        back
    }
}

/// Sets its flag when dropped (with release ordering).
struct SetOnDrop<'a>(&'a AtomicBool);

impl Drop for SetOnDrop<'_> {
    fn drop(&mut self) {
        self.0.store(true, Ordering::Release);
    }
}

/// The sink of a stolen chunk: its touching pairs' results, kept in list order.
pub(super) struct Keep<'a>(&'a mut Vec<([u32; 2], PairResult)>);

impl Sink for Keep<'_> {
    #[inline(always)]
    fn take(&mut self, _k: usize, pr: [u32; 2], r: &PairResult) {
        self.0.push((pr, *r));
    }
}

/// The list's history during a pass, shared by its threads: the history of a pair is
/// only handed to the thread that claimed the pair's chunk.
pub(super) struct SharedHistory<'a> {
    ptr: *mut f64,
    /// Pairs.
    pairs: usize,
    hl: usize,
    _borrow: PhantomData<&'a mut [f64]>,
}

// SAFETY: the threads of a pass only reach the history through `SharedHistory::of`, for
// the pairs of the chunks each one claimed, and a claim is exclusive.
unsafe impl Send for SharedHistory<'_> {}
unsafe impl Sync for SharedHistory<'_> {}

impl<'a> SharedHistory<'a> {
    /// The history of all pairs, `hl` values each.
    pub fn new(history: &'a mut [f64], pairs: usize, hl: usize) -> Self {
        assert_eq!(history.len(), pairs * hl, "history of {pairs} pairs");
        SharedHistory {
            ptr: history.as_mut_ptr(),
            pairs,
            hl,
            _borrow: PhantomData,
        }
    }

    /// Values per pair.
    pub fn hl(&self) -> usize {
        self.hl
    }

    /// The history of pair `k`, which has `N` values.
    ///
    /// # Safety
    ///
    /// Nobody may write pair `k`'s history at the same time.
    pub unsafe fn read<const N: usize>(&self, k: usize) -> [f64; N] {
        assert!(N == self.hl && k < self.pairs, "pair {k} of {}", self.pairs);
        // SAFETY: within the borrowed history (checked above); not written meanwhile (the
        // caller's promise)
        unsafe { *self.ptr.add(k * N).cast::<[f64; N]>() }
    }

    /// The history of pair `k`.
    ///
    /// # Safety
    ///
    /// Nobody may write pair `k`'s history while the slice lives.
    pub unsafe fn read_slice(&self, k: usize) -> &[f64] {
        assert!(k < self.pairs, "pair {k} of {}", self.pairs);
        // SAFETY: within the borrowed history (checked above); not written meanwhile (the
        // caller's promise)
        unsafe { std::slice::from_raw_parts(self.ptr.add(k * self.hl), self.hl) }
    }

    /// The history of the pairs `r`.
    ///
    /// # Safety
    ///
    /// No other slice of pairs that overlaps `r` may be alive at the same time: the caller
    /// claimed the pairs' chunks ([`Segment::claim_front`], [`Segment::claim_back`]).
    #[allow(clippy::mut_from_ref)]
    pub unsafe fn of(&self, r: Range<usize>) -> &mut [f64] {
        assert!(
            r.start <= r.end && r.end <= self.pairs,
            "pairs {r:?} of {}",
            self.pairs
        );
        // SAFETY: within the borrowed history (checked above), and not aliased (the caller's
        // claim)
        unsafe {
            std::slice::from_raw_parts_mut(self.ptr.add(r.start * self.hl), r.len() * self.hl)
        }
    }
}
