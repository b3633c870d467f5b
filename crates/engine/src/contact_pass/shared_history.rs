//! The contact history of the list during a threaded pass, shared by its threads.
//!
//! Each thread writes the history of its own segment's pairs, and reads (to copy
//! them) those of the cross pairs it evaluates for their second particles, which
//! lie in other threads' segments. Slices of one vector cannot express that
//! (a thread's `&mut` slice of its segment would alias the others' reads of its
//! cross pairs), so the threads reach the history through a raw pointer, each
//! access promising that nobody writes the values it touches meanwhile.

use std::marker::PhantomData;
use std::ops::Range;

/// The list's history during a pass, shared by its threads.
pub(super) struct SharedHistory<'a> {
    ptr: *mut f64,
    /// Pairs.
    pairs: usize,
    hl: usize,
    _borrow: PhantomData<&'a mut [f64]>,
}

// SAFETY: the threads of a pass reach the history only through the unsafe methods below,
// whose callers promise that no thread writes a pair's values while another reads or
// writes them (`partition::run`: each thread writes only its own segment's pairs, and
// the cross pairs among them only after every thread has copied those it reads).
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
    /// No other slice of pairs that overlaps `r` may be alive at the same time, and nobody
    /// may read those pairs' values while it lives.
    #[allow(clippy::mut_from_ref)]
    pub unsafe fn of(&self, r: Range<usize>) -> &mut [f64] {
        assert!(
            r.start <= r.end && r.end <= self.pairs,
            "pairs {r:?} of {}",
            self.pairs
        );
        // SAFETY: within the borrowed history (checked above), and not aliased (the caller's
        // promise)
        unsafe {
            std::slice::from_raw_parts_mut(self.ptr.add(r.start * self.hl), r.len() * self.hl)
        }
    }
}
