//! `model hooke`: a linear spring-dashpot whose stiffness is chosen from a
//! characteristic impact velocity.
//!
//! Source: LIGGGHTS 3.8.0 manual, `gran_model_hooke`; the stiffness is the
//! Hertzian stiffness at the maximum overlap of an impact at speed `v_c`
//! (characteristicVelocity), the damping gives the coefficient of
//! restitution `e` of a linear oscillator (Tsuji 1992 style
//! `gamma ~ sqrt(m* k)`); the `viscous` variant takes the restitution from
//! the Stokes number as in Legendre et al. (2006) with Schmeeckle's (2001)
//! Stokes number.
//!
//! ```text
//! k_n     = 16/15 sqrt(R*) Y* (15 m* v_c^2 / (16 sqrt(R*) Y*))^(1/5)
//! k_t     = k_n                                 (2/7 k_n with ktToKnUser on)
//! gamma_n = sqrt(4 m* k_n (ln e)^2 / ((ln e)^2 + pi^2))
//! gamma_t = gamma_n                             (0 with tangential_damping off)
//! F_n     = k_n delta_n - gamma_n v_n           (limitForce: F_n >= 0)
//! ```
//!
//! With `viscous on`, `ln e` is replaced per contact by
//! `ln e_max + St_c / St` with `St = m* v_n / (6 pi mu R*^2)` (FluidViscosity
//! `mu`, CriticalStokes `St_c`, MaximumRestitution `e_max`; `v_n` is the
//! signed normal velocity, as in LIGGGHTS).
//!
//! Unlike hertz, the stiffness does not depend on the overlap, but it does
//! depend on the contact's `m*` and `R*`, so it is computed per contact.

use super::material::PairCoeffs;
use super::model::Options;
use super::surface::{spring_dashpot, Kinematics, NormalOut};
use std::f64::consts::PI;

/// The Hooke normal force and the stiffness/damping handed on.
#[inline(always)]
pub(crate) fn normal(opt: &Options, p: &PairCoeffs, char_vel: f64, k: &Kinematics) -> NormalOut {
    let sqrtval = k.reff.sqrt();
    let meff = k.meff;

    // (ln e)^2 and its damping denominator: per pair, or per contact when
    // the restitution follows the Stokes number.
    let (ln_sq, den) = if opt.viscous {
        let stokes = meff * k.vn / (6.0 * PI * p.fluid_mu * k.reff * k.reff);
        let ln = p.ln_e_max + p.stokes_crit / stokes;
        let ln_sq = ln * ln;
        (ln_sq, ln_sq + PI * PI)
    } else {
        (p.ln_e_sq, p.hooke_damp_den)
    };

    // Stiffness, evaluated left to right as LIGGGHTS writes it.
    let y = p.y_eff;
    let ratio = 15. * meff * char_vel * char_vel / (16. * sqrtval * y);
    let kn = 16. / 15. * sqrtval * y * ratio.powf(0.2);
    let kt = if opt.kt_to_kn { kn * 0.285714286 } else { kn };

    let gamman = (4. * meff * kn * ln_sq / den).sqrt();
    let gammat = if opt.tangential_damping { gamman } else { 0.0 };

    spring_dashpot(opt, kn, kt, gamman, gammat, k)
}

#[cfg(test)]
mod tests {
    use super::super::material::tests::{props, reference_props};
    use super::super::{parse_model, MaterialTable};
    use crate::properties::GlobalValue;

    use super::super::fixtures::head_on as contact;

    #[test]
    fn stiffness_from_characteristic_velocity() {
        let m = parse_model("model hooke");
        let t = MaterialTable::build(&m, &reference_props(), 2).unwrap();
        let c = contact();
        let f = m.pair(&t, &c, &mut []);
        let p = t.get(0, 1);
        let reff: f64 = 0.005 * 0.004 / 0.009;
        let meff = 1.3e-3 * 2.1e-3 / 3.4e-3;
        let kn = 16.0 / 15.0
            * reff.sqrt()
            * p.y_eff
            * (15.0 * meff * 1.5 * 1.5 / (16.0 * reff.sqrt() * p.y_eff)).powf(0.2);
        let ln = 0.6f64.ln();
        let gn = (4.0 * meff * kn * ln * ln / (ln * ln + std::f64::consts::PI.powi(2))).sqrt();
        let fnorm = kn * f.delta_n + gn * 1.5;
        assert!(
            (f.force_i[0] + fnorm).abs() <= 1e-12 * fnorm,
            "{} vs {}",
            f.force_i[0],
            fnorm
        );
        // the impact is damped: restitution < 1 means gamma_n > 0
        assert!(gn > 0.0);
    }

    #[test]
    fn kt_to_kn_and_viscous_options() {
        let m = parse_model("model hooke tangential history ktToKnUser on viscous on");
        assert!(m.options.kt_to_kn && m.options.viscous);
        let pair = |v: f64| GlobalValue::PerTypePair {
            n: 2,
            values: vec![v; 4],
        };
        let mut list = vec![
            ("youngsModulus", GlobalValue::PerType(vec![5e6, 2e7])),
            ("poissonsRatio", GlobalValue::PerType(vec![0.45, 0.3])),
            ("coefficientFriction", pair(0.5)),
            ("characteristicVelocity", GlobalValue::Scalar(1.5)),
            ("FluidViscosity", pair(1e-3)),
            ("CriticalStokes", pair(10.0)),
        ];
        let e = MaterialTable::build(&m, &props(&list), 2).unwrap_err();
        assert!(e.message.contains("MaximumRestitution"), "{}", e.message);
        list.push(("MaximumRestitution", pair(0.9)));
        let t = MaterialTable::build(&m, &props(&list), 2).unwrap();
        let f = m.pair(&t, &contact(), &mut [0.0; 3]);
        assert!(f.force_i[0] < 0.0 && f.force_i[0].is_finite());
    }
}
