//! `cohesion sjkr`: the simplified JKR cohesion force, proportional to the
//! contact area.
//!
//! Source: LIGGGHTS 3.8.0 manual, `gran_cohesion_sjkr` (after Johnson,
//! Kendall & Roberts 1971, simplified to a constant energy density).
//!
//! With `k` the cohesionEnergyDensity of the type pair and `A` the area of
//! the circle in which the two spheres intersect,
//!
//! ```text
//! F_coh = -k A                     (along en, i.e. attractive)
//! A     = -pi/4 (r - R_i - R_j)(r + R_i - R_j)(r - R_i + R_j)(r + R_i + R_j) / r^2
//! A     = pi (R_i^2 - r^2)         (wall, r = centre-to-wall distance)
//! ```
//!
//! The force acts only while the particles overlap. With
//! `tangential_reduce on` it is also added to `F_n` before the tangential and
//! rolling models read it (so cohesion lowers the Coulomb limit `mu |F_n|`).

use super::material::PairCoeffs;
use super::surface::Kinematics;
use std::f64::consts::PI;

/// The (negative) cohesion force magnitude along `en`.
#[inline(always)]
pub(crate) fn sjkr(p: &PairCoeffs, k: &Kinematics) -> f64 {
    let r = k.r;
    let ri = k.radi;
    let area = if k.is_wall {
        (ri * ri - r * r) * PI
    } else {
        let rj = k.radj;
        -PI / 4. * ((r - ri - rj) * (r + ri - rj) * (r - ri + rj) * (r + ri + rj)) / (r * r)
    };
    -p.cohesion_energy * area
}

#[cfg(test)]
mod tests {
    use super::super::material::tests::reference_props;
    use super::super::{parse_model, MaterialTable, PairContact, WallContact};

    #[test]
    fn cohesion_pulls_together_with_the_lens_area() {
        let plain = parse_model("model hertz");
        let coh = parse_model("model hertz cohesion sjkr");
        let t = MaterialTable::build(&coh, &reference_props(), 2).unwrap();
        let d = [0.0, 0.0, 0.0089];
        let c = PairContact {
            delta: d,
            rsq: d[2] * d[2],
            radi: 0.005,
            radj: 0.004,
            massi: 1.3e-3,
            massj: 2.1e-3,
            typei: 0,
            typej: 1,
            dt: 1e-6,
            update_history: true,
            ..Default::default()
        };
        let f0 = plain.pair(&t, &c, &mut []).force_i[2];
        let f1 = coh.pair(&t, &c, &mut []).force_i[2];
        // lens radius a: a^2 = R_i^2 - x^2, x = (r^2 + R_i^2 - R_j^2) / (2 r)
        let (r, ri, rj): (f64, f64, f64) = (0.0089, 0.005, 0.004);
        let x = (r * r + ri * ri - rj * rj) / (2.0 * r);
        let area = std::f64::consts::PI * (ri * ri - x * x);
        let expect = -2e4 * area;
        assert!(
            ((f1 - f0) - expect).abs() <= 1e-9 * expect.abs(),
            "{} {}",
            f1 - f0,
            expect
        );
    }

    #[test]
    fn wall_area_is_the_cap_base() {
        let coh = parse_model("model hertz cohesion sjkr");
        let t = MaterialTable::build(&coh, &reference_props(), 2).unwrap();
        let w = WallContact {
            delta: [0.0, 0.0, 0.0049],
            overlap: 0.0001,
            radius: 0.005,
            mass: 1e-3,
            typei: 0,
            wall_type: 0,
            dt: 1e-6,
            update_history: true,
            ..Default::default()
        };
        let f1 = coh.wall(&t, &w, &mut []).force_i[2];
        let f0 = parse_model("model hertz").wall(&t, &w, &mut []).force_i[2];
        let area = std::f64::consts::PI * (0.005f64.powi(2) - 0.0049f64.powi(2));
        assert!(((f1 - f0) + 3e4 * area).abs() <= 1e-9 * 3e4 * area);
    }
}
