//! `model hertz`: the Hertz normal force with Mindlin tangential stiffness
//! and restitution-based damping.
//!
//! Source: LIGGGHTS 3.8.0 manual, `gran_model_hertz` and `pair_gran`
//! (Section_gran_models); Hertz (1882) for the elastic normal law, Mindlin
//! (1949) for the tangential stiffness, Tsuji, Tanaka & Ishida (1992) for the
//! damping proportional to `sqrt(m* k)`; the damping prefactor is the one of
//! Antypov & Elliott (2011), as used by LIGGGHTS.
//!
//! For overlap `delta_n`, effective radius `R* = R_i R_j / (R_i + R_j)` (the
//! particle radius at a wall) and effective mass `m*`:
//!
//! ```text
//! S_n     = 2 Y* sqrt(R* delta_n)
//! S_t     = 8 G* sqrt(R* delta_n)
//! k_n     = 4/3 Y* sqrt(R* delta_n)
//! k_t     = S_t
//! gamma_n = -2 sqrt(5/6) beta sqrt(S_n m*)
//! gamma_t = -2 sqrt(5/6) beta sqrt(S_t m*)      (0 with tangential_damping off)
//! F_n     = k_n delta_n - gamma_n v_n            (v_n < 0 while approaching)
//! ```
//!
//! with `Y*`, `G*`, `beta` from [`super::material`]. With `limitForce on` a
//! negative `F_n` (the dashpot pulling at the end of an impact) is set to 0.
//! The force on i is `F_n en`. `k_t` and `gamma_t` are passed on to the
//! tangential model, `k_n` to the rolling models.
//!
//! This file is the template for the other model files: one `pub(crate)`
//! function per model that takes the precomputed pair coefficients and the
//! contact kinematics and returns what later models need, written so that
//! every floating-point operation happens in LIGGGHTS' order.

use super::material::PairCoeffs;
use super::model::Options;
use super::surface::{spring_dashpot, Kinematics, NormalOut};

/// The Hertz normal force and the stiffness/damping handed to the
/// tangential and rolling models.
#[inline(always)]
pub(crate) fn normal(opt: &Options, p: &PairCoeffs, k: &Kinematics) -> NormalOut {
    // sqrt(R* delta_n): the one square root all stiffnesses share.
    let sqrtval = (k.reff * k.deltan).sqrt();

    // Stiffnesses. The type-pair factors 2 Y*, 8 G* and 4/3 Y* are folded in
    // the material table; LIGGGHTS multiplies them first too, so the
    // rounding is the same.
    let sn = p.two_y * sqrtval;
    let st = p.eight_g * sqrtval;
    let kn = p.four_thirds_y * sqrtval;
    let kt = st;

    // Damping: hertz_damp = -2 sqrt(5/6) beta (positive, as beta < 0).
    let gamman = p.hertz_damp * (sn * k.meff).sqrt();
    let gammat = if opt.tangential_damping {
        p.hertz_damp * (st * k.meff).sqrt()
    } else {
        0.0
    };

    // LIGGGHTS divides kn and kt by force->nktv2p here; that factor is 1 in
    // the unit systems granular runs use (si, cgs, lj), so it is left out.

    spring_dashpot(opt, kn, kt, gamman, gammat, k)
}

#[cfg(test)]
mod tests {
    use super::super::material::tests::reference_props;
    use super::super::{parse_model as model, MaterialTable, PairContact};

    /// The first contact step of the two_spheres reference case, in which
    /// the two spheres overlap by 1e-6.
    fn head_on(update_history: bool) -> PairContact {
        let d = [-0.008_999, 0.0, 0.0];
        PairContact {
            delta: d,
            rsq: d[0] * d[0],
            radi: 0.005,
            radj: 0.004,
            massi: 2500.0 * 4.0 * std::f64::consts::PI / 3.0 * 0.005 * 0.005 * 0.005,
            massj: 7800.0 * 4.0 * std::f64::consts::PI / 3.0 * 0.004 * 0.004 * 0.004,
            vi: [1.0, 0.0, 0.0],
            vj: [-0.5, 0.0, 0.0],
            typei: 0,
            typej: 1,
            dt: 1e-6,
            update_history,
            ..Default::default()
        }
    }

    #[test]
    fn head_on_force_is_spring_plus_dashpot() {
        let m = model("model hertz tangential history");
        let t = MaterialTable::build(&m, &reference_props(), 2).unwrap();
        let c = head_on(true);
        let mut h = [0.0; 3];
        let f = m.pair(&t, &c, &mut h);
        // by hand, in the same order
        let p = t.get(0, 1);
        let reff: f64 = 0.005 * 0.004 / 0.009;
        let dn: f64 = 0.009 - 0.008_999;
        let meff = c.massi * c.massj / (c.massi + c.massj);
        let sq = (reff * dn).sqrt();
        let fnorm =
            -(p.hertz_damp * (p.two_y * sq * meff).sqrt()) * -1.5 + p.four_thirds_y * sq * dn;
        // en points from j to i: -x
        assert!((f.force_i[0] + fnorm).abs() <= 1e-12 * fnorm);
        assert_eq!(f.force_i[1], 0.0);
        assert_eq!(f.torque_i, [0.0; 3]);
        assert!(fnorm > 0.0);
        assert!((f.delta_n - dn).abs() < 1e-9 * dn);
    }

    #[test]
    fn limit_force_clamps_attraction() {
        // separating fast with a tiny overlap: the dashpot wins
        let mut c = head_on(true);
        c.vi = [-1.0, 0.0, 0.0];
        c.vj = [1.0, 0.0, 0.0];
        let free = model("model hertz");
        let lim = model("model hertz limitForce on");
        let t = MaterialTable::build(&free, &reference_props(), 2).unwrap();
        let f = free.pair(&t, &c, &mut []);
        assert!(
            f.force_i[0] > 0.0,
            "attractive: force on i points to j (+x)"
        );
        let f = lim.pair(&t, &c, &mut []);
        assert_eq!(f.force_i, [0.0; 3]);
    }

    #[test]
    fn wall_uses_particle_radius_and_mass() {
        let m = model("model hertz");
        let t = MaterialTable::build(&m, &reference_props(), 2).unwrap();
        let w = super::super::fixtures::on_floor(0.004_999, 1e-3, -1.0);
        let f = m.wall(&t, &w, &mut []);
        let p = t.get(0, 1);
        let dn = f.delta_n;
        let sq = (0.005 * dn).sqrt();
        let fz = p.hertz_damp * (p.two_y * sq * 1e-3).sqrt() + p.four_thirds_y * sq * dn;
        assert!((f.force_i[2] - fz).abs() <= 1e-12 * fz);
        assert!((f.r - 0.004_999).abs() < 1e-15);
    }
}
