//! A cutoff as long as the periodic box or longer.
//!
//! granroast gives each particle within the cutoff of a periodic face one
//! image beyond it ([`crate::domain::Domain::make_ghosts`]); LIGGGHTS 3.8.0
//! makes as many layers of images as the cutoff reaches (a box of 0.02 with a
//! cutoff of 0.021: 4 471 neighbors a sphere on a lattice of 1 000), and stops
//! with "Cannot use neighbor bins - box size << cutoff" when the cutoff is
//! astronomically longer (`neighbor 1e300 bin`). So with a cutoff longer than
//! the box the list leaves out the images farther than one box length: the
//! run warns ([`beyond_box`]). Such a cutoff also gives every particle an image
//! on both sides, up to 26 ghosts a particle in a box periodic along all three
//! axes, made before the list and its limit ([`super::limit`]) are reached:
//! [`ghosts_error`] stops a build whose ghosts the machine could not hold.

use crate::domain::Domain;

const AXES: [&str; 3] = ["x", "y", "z"];

/// The warning for the periodic axes of `domain` not longer than `cutoff` (the largest
/// two radii, `2 max_radius`, plus `skin`), if there are any.
pub fn beyond_box(domain: &Domain, cutoff: f64, max_radius: f64, skin: f64) -> Option<String> {
    let b = domain.bounds.as_ref()?;
    let short: Vec<String> = (0..3)
        .filter(|&d| domain.periodic(d) && cutoff >= b.hi[d] - b.lo[d])
        .map(|d| format!("{} ({})", AXES[d], g(b.hi[d] - b.lo[d])))
        .collect();
    if short.is_empty() {
        return None;
    }
    // particles as large as the box touch their own images' neighbours: no skin helps
    let large = (0..3).any(|d| domain.periodic(d) && 2.0 * max_radius >= b.hi[d] - b.lo[d]);
    let advice = if large {
        "the largest particles are as wide as the box along it, so only a longer box avoids it"
    } else {
        "they can touch only when particles move about half a box between two builds; a smaller skin avoids it"
    };
    Some(format!(
        "the neighbor cutoff {} (the largest two radii {} plus the skin {}) is not shorter than the periodic box along {}: \
         granroast gives each particle one periodic image on each side, so the list leaves out the images \
         one box length or more away, which LIGGGHTS lists ({advice})",
        g(cutoff),
        g(2.0 * max_radius),
        g(skin),
        short.join(", ")
    ))
}

/// The error when the ghosts that `cutoff` would make of `nlocal` particles in `domain`
/// are more than the machine can hold (see [`crate::particles::capacity_error`]); checked
/// only when the cutoff is longer than half a periodic box (a particle may then have an
/// image on both sides, and the bound is three times the particles along such an axis,
/// twice along the other periodic ones).
pub fn ghosts_error(domain: &Domain, cutoff: f64, nlocal: usize) -> Option<String> {
    let b = domain.bounds.as_ref()?;
    let periodic = || (0..3).filter(|&d| domain.periodic(d));
    let both_sides = |d: usize| 2.0 * cutoff > b.hi[d] - b.lo[d];
    if !periodic().any(both_sides) {
        return None;
    }
    let most = periodic().fold(nlocal, |n, d| {
        n.saturating_mul(if both_sides(d) { 3 } else { 2 })
    });
    let msg = crate::particles::capacity_error(most)?;
    Some(format!(
        "the neighbor cutoff {} is longer than half the periodic box, so {nlocal} particles may be up to {most} \
         with their periodic images, and {msg}: use a smaller skin",
        g(cutoff)
    ))
}

fn g(v: f64) -> String {
    crate::simulation::fmt_g6(v)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::domain::{BoxBounds, Face};

    fn periodic_box(len: f64, periodic: [bool; 3]) -> Domain {
        let mut d = Domain {
            bounds: Some(BoxBounds {
                lo: [0.0; 3],
                hi: [len; 3],
            }),
            ..Domain::default()
        };
        for (k, p) in periodic.into_iter().enumerate() {
            d.faces[k] = [if p { Face::Periodic } else { Face::Fixed }; 2];
        }
        d
    }

    #[test]
    fn a_cutoff_as_long_as_a_periodic_axis_is_warned_about() {
        let d = periodic_box(0.02, [true, false, true]);
        assert_eq!(beyond_box(&d, 0.0199, 0.001, 0.0179), None);
        let w = beyond_box(&d, 0.021, 0.001, 0.019).expect("a warning");
        assert!(w.contains("along x (0.02), z (0.02)"), "{w}");
        assert!(
            w.contains("cutoff 0.021 (the largest two radii 0.002 plus the skin 0.019)"),
            "{w}"
        );
        // fixed axes have no images
        let fixed = periodic_box(0.02, [false; 3]);
        assert_eq!(beyond_box(&fixed, 1e300, 0.001, 1e300), None);
    }

    #[test]
    fn ghosts_beyond_the_machine_are_an_error_before_they_are_made() {
        let d = periodic_box(0.02, [true; 3]);
        // a usual cutoff: nothing to check
        assert_eq!(ghosts_error(&d, 0.009, usize::MAX / 2), None);
        assert_eq!(ghosts_error(&d, 1e300, 1000), None);
        let e = ghosts_error(&d, 1e300, 4_000_000_000).expect("an error");
        assert!(
            e.contains("may be up to 108000000000 with their periodic images"),
            "{e}"
        );
    }
}
