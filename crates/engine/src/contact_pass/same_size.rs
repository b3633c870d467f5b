//! One radius and one mass for every particle: the batched kernel's path for beds of equal
//! spheres.
//!
//! When every particle has the same radius and the same mass (bit for bit), the contact
//! test compares `rsq` with one constant `(R + R)^2` instead of loading both radii, and
//! the gather copies neither the radii nor the masses of a pair: the lanes hold `R` and
//! `m` from the start of the run. The lane evaluation reads the same values and computes
//! the same operations on them, so the results are the same to the bit as with the radii
//! and masses loaded pair by pair; only the loads go (the radius column is one of the two
//! the test reads per listed pair, and the radii and masses four of the gather's loads per
//! touching pair: bed10k's one-thread step about 7 % shorter, 2026-12-18).
//!
//! The particles are looked at on every pass (a radius or mass can change between passes:
//! `fix adapt`, `set`, insertion, restart), an equality test of two columns, stopped at the
//! first block that differs; on the steps nve/sphere's put-off sweep ran, that sweep has
//! compared them on the way, range by range on the threads (`World::swept`),
//! and the pass takes its answer.

/// The radius and mass every particle (owned and ghost) has.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct SameSize {
    pub radius: f64,
    pub mass: f64,
}

/// Values compared per block before looking whether one differed (a polydisperse bed
/// stops within the first block).
const BLOCK: usize = 1024;

impl SameSize {
    /// The common radius and mass of `radius` and `mass`, or None when a value differs
    /// from the first one's bits (or there are no particles).
    pub fn of(radius: &[f64], mass: &[f64]) -> Option<SameSize> {
        let (&r, &m) = (radius.first()?, mass.first()?);
        (all_equal(radius, r) && all_equal(mass, m)).then_some(SameSize { radius: r, mass: m })
    }
}

/// Whether every value of `col` has the bits of `v`.
fn all_equal(col: &[f64], v: f64) -> bool {
    let bits = v.to_bits();
    crate::simd::vectorised(
        #[inline(always)]
        || {
            col.chunks(BLOCK).all(|c| {
                // a fold without an early exit, so the block's compares vectorise
                c.iter().fold(0u64, |diff, &x| diff | (x.to_bits() ^ bits)) == 0
            })
        },
    )
}

#[cfg(test)]
mod tests {
    use super::SameSize;

    #[test]
    fn equal_spheres_are_found_and_any_difference_is_not_missed() {
        let n = 3000;
        let (radius, mass) = (vec![0.002; n], vec![3.2e-5; n]);
        assert_eq!(
            SameSize::of(&radius, &mass),
            Some(SameSize {
                radius: 0.002,
                mass: 3.2e-5
            })
        );
        for at in [0, 1, 1023, 1024, n - 1] {
            let mut r = radius.clone();
            r[at] = f64::from_bits(r[at].to_bits() + 1);
            assert_eq!(SameSize::of(&r, &mass), None, "radius changed at {at}");
            let mut m = mass.clone();
            m[at] = 3.3e-5;
            assert_eq!(SameSize::of(&radius, &m), None, "mass changed at {at}");
        }
        // -0.0 and 0.0 compare equal but are different bits: not the same
        assert_eq!(SameSize::of(&[0.0, -0.0], &[1.0, 1.0]), None);
        assert_eq!(SameSize::of(&[], &[]), None);
    }
}
