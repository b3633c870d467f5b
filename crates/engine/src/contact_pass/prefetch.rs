//! Software prefetch of a particle's values ahead of the pair that reads them.
//!
//! The pair list is walked in order, so the second particle of a pair a few dozen
//! places ahead is known long before its values are loaded. In a bed larger than the
//! caches the first load of a particle's values as a second particle misses to main
//! memory (160-220 ns on the 2026-12-17 benchmark machine), and those loads jump about
//! within a window the hardware prefetchers do not follow. A hint for those lines,
//! issued [`DISTANCE`] pairs ahead, hides that wait. Hints change no value.

/// How many pairs ahead of the one being tested the hints are issued.
pub(super) const DISTANCE: usize = 64;

/// Hint that `column[index]` will be read soon (nothing when `index` is out of range).
#[inline(always)]
pub(crate) fn prefetch<T>(column: &[T], index: usize) {
    #[cfg(target_arch = "x86_64")]
    if let Some(value) = column.get(index) {
        use std::arch::x86_64::{_mm_prefetch, _MM_HINT_T0};
        // SAFETY: a prefetch hint reads nothing and cannot fault; the pointer is to a
        // live element anyway
        unsafe { _mm_prefetch::<_MM_HINT_T0>((value as *const T).cast::<i8>()) };
    }
    #[cfg(not(target_arch = "x86_64"))]
    let _ = (column, index);
}

#[cfg(test)]
mod tests {
    use super::prefetch;

    #[test]
    fn a_hint_changes_nothing_and_ignores_indices_out_of_range() {
        let column = vec![[1.0, 2.0, 3.0]; 5];
        for index in [0, 4, 5, usize::MAX] {
            prefetch(&column, index);
        }
        prefetch::<f64>(&[], 0);
        assert_eq!(column, vec![[1.0, 2.0, 3.0]; 5]);
    }
}
