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

/// Hint that `column[index]` will be read soon (`index` may be out of range: a hint for an
/// address outside the column, or outside memory, is dropped by the CPU).
///
/// No bounds check: a prefetch hint reads nothing in the program's terms and cannot
/// fault, so the address is only computed (a check for every hint, with its branch, cost
/// three instructions each, nine hints per wall contact).
#[inline(always)]
pub(crate) fn prefetch<T>(column: &[T], index: usize) {
    #[cfg(target_arch = "x86_64")]
    {
        use std::arch::x86_64::{_mm_prefetch, _MM_HINT_T0};
        // `wrapping_add` computes the address without claiming it points into the column
        let at = column.as_ptr().wrapping_add(index).cast::<i8>();
        // SAFETY: prefetching is a hint: it dereferences nothing, whatever the address
        unsafe { _mm_prefetch::<_MM_HINT_T0>(at) };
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
