//! `model hooke/hysteresis`: Hooke loading, a stiffer unloading and reloading
//! branch that depends on the largest overlap reached, and an adhesive branch
//! (an elastic-plastic-adhesive model in the manner of Walton & Braun 1986 and
//! Luding 2008).
//!
//! Source: LIGGGHTS 3.8.0 (no manual page; the tutorial
//! `Tutorials_public/hysteresis`); the property names, options, the history
//! handling and the order of operations measured on LIGGGHTS 3.8.0
//! (tests/data/liggghts/hooke_hysteresis matches it over a whole run).
//!
//! `k_n` is hooke's (from characteristicVelocity, see [`super::hooke`]),
//! `k_t = k_n`, and the damping takes the restitution `e` (or, with `viscous
//! on`, the Stokes-number restitution of hooke) in the form
//!
//! ```text
//! gamma_n = sqrt(4 m* k_n / (1 + (pi / ln e)^2))      gamma_t = gamma_n (0 with tangential_damping off)
//! ```
//!
//! With the per-type-pair coefficientMaxElasticStiffness `c2`,
//! coefficientAdhesionStiffness `cc` and coefficientPlasticityDepth `phi`:
//!
//! ```text
//! k2max = c2 k_n,  k_c = cc k_n
//! d_max = max(d_max, delta_n)                            (the contact history)
//! d_lim = (k2max / (k2max - k_n)) phi 2 R*
//! d_max >= d_lim:  k2 = k2max,  f = k2 (delta_n - d_lim) + k_n d_lim
//!                  F_hys = f if f >= -k_c delta_n, else adhesion
//! d_max <  d_lim:  k2 = k_n + (k2max - k_n) d_max / d_lim,  f = k2 (delta_n - d_max) + k_n d_max
//!                  F_hys = k_n delta_n if f >= k_n delta_n (loading),
//!                          f if f > -k_c delta_n, else adhesion
//! adhesion:        F_hys = -k_c delta_n, and (when the history is updated)
//!                  d_max = (delta_n + sqrt(delta_n^2 + 4 (k_n + k_c) delta_n d_lim / (k2max - k_n))) / 2
//! F_n = F_hys - gamma_n v_n
//! ```
//!
//! As in LIGGGHTS, `d_max` follows the overlap even in the setup force
//! computation (only the adhesive branch's update waits for a history update),
//! `limitForce` does not apply (refused by the parser), and the maximum overlap
//! of a pair that separates is kept until the next neighbor rebuild like the
//! tangential history, while a primitive wall's is zeroed as soon as the
//! particle is near it without touching.

use super::material::PairCoeffs;
use super::model::Options;
use super::surface::{Kinematics, NormalOut};
use std::f64::consts::PI;

/// The hooke/hysteresis normal force; `deltamax` is the contact's maximum overlap
/// (history), updated here.
#[inline(always)]
pub(crate) fn normal(
    opt: &Options,
    p: &PairCoeffs,
    char_vel: f64,
    k: &Kinematics,
    deltamax: &mut f64,
) -> NormalOut {
    let reff = k.reff;
    let meff = k.meff;
    let ln_e = if opt.viscous {
        let stokes = meff * k.vn / (6.0 * PI * p.fluid_mu * reff * reff);
        p.ln_e_max + p.stokes_crit / stokes
    } else {
        p.ln_e
    };
    let sqrtval = reff.sqrt();
    let y = p.y_eff;
    let kn = 16. / 15.
        * sqrtval
        * y
        * (15. * meff * char_vel * char_vel / (16. * sqrtval * y)).powf(0.2);
    let kt = kn;
    let gamman = (4. * meff * kn / (1. + (PI / ln_e) * (PI / ln_e))).sqrt();
    let gammat = if opt.tangential_damping { gamman } else { 0.0 };

    let k2max = kn * p.k2_max_ratio;
    let kc = kn * p.kc_ratio;
    let deltan = k.deltan;
    if deltan > *deltamax {
        *deltamax = deltan;
    }
    let dmax = *deltamax;
    let dlim = (k2max / (k2max - kn)) * p.plasticity_depth * 2. * reff;
    // the overlap at which the adhesive branch meets the unloading branch again
    let adhesion = |deltamax: &mut f64| {
        if k.update_history {
            let root = (deltan * deltan + 4. * ((kn + kc) * deltan * dlim / (k2max - kn))).sqrt();
            *deltamax = 0.5 * (deltan + root);
        }
        -kc * deltan
    };
    let f_hys = if dmax >= dlim {
        let f = k2max * (deltan - dlim) + kn * dlim;
        if f >= -kc * deltan {
            f
        } else {
            adhesion(deltamax)
        }
    } else {
        let k2 = kn + (k2max - kn) * dmax / dlim;
        let f = k2 * (deltan - dmax) + kn * dmax;
        if f >= kn * deltan {
            kn * deltan
        } else if f > -kc * deltan {
            f
        } else {
            adhesion(deltamax)
        }
    };
    let fn_damping = -gamman * k.vn;
    NormalOut {
        fn_: f_hys + fn_damping,
        kn,
        kt,
        gammat,
    }
}

#[cfg(test)]
mod tests {
    use super::super::material::tests::props;
    use super::super::{parse_model, MaterialTable, WallContact};
    use crate::properties::{GlobalProperties, GlobalValue};

    fn materials() -> GlobalProperties {
        let pair = |v: [f64; 4]| GlobalValue::PerTypePair {
            n: 2,
            values: v.to_vec(),
        };
        props(&[
            ("youngsModulus", GlobalValue::PerType(vec![5e6, 1e7])),
            ("poissonsRatio", GlobalValue::PerType(vec![0.45, 0.3])),
            ("coefficientRestitution", pair([0.9, 0.85, 0.85, 0.8])),
            ("characteristicVelocity", GlobalValue::Scalar(2.0)),
            ("coefficientMaxElasticStiffness", pair([2.0, 2.5, 2.5, 3.0])),
            ("coefficientAdhesionStiffness", pair([0.2, 0.1, 0.1, 0.3])),
            ("coefficientPlasticityDepth", pair([0.05, 0.04, 0.04, 0.06])),
        ])
    }

    /// A particle pressed into a wall to `overlap` at speed `vz` (negative: approaching).
    fn wall(overlap: f64, vz: f64) -> WallContact {
        WallContact {
            delta: [0.0, 0.0, 0.005 - overlap],
            overlap,
            radius: 0.005,
            mass: 1.3e-3,
            v: [0.0, 0.0, vz],
            typei: 0,
            wall_type: 1,
            dt: 1e-6,
            update_history: true,
            ..Default::default()
        }
    }

    #[test]
    fn loading_unloading_and_adhesion() {
        let m = parse_model("model hooke/hysteresis");
        assert_eq!(m.history_len(), 1);
        let t = MaterialTable::build(&m, &materials(), 2).unwrap();
        let mut h = [0.0];
        // loading: k_n delta_n plus the dashpot
        let first = m.wall(&t, &wall(2e-4, 0.0), &mut h);
        let (load, dn) = (first.force_i[2], first.delta_n);
        assert!(load > 0.0);
        assert_eq!(h[0], dn);
        // unloading at half the overlap: stiffer branch, less force than loading would give
        let back = m.wall(&t, &wall(1e-4, 0.0), &mut h).force_i[2];
        assert!(back < 0.5 * load, "{back} vs {load}");
        assert_eq!(h[0], dn, "the maximum overlap stays");
        // nearly separated: the adhesive branch pulls, and moves the maximum overlap
        let pull = m.wall(&t, &wall(1e-6, 0.0), &mut h).force_i[2];
        assert!(pull < 0.0, "{pull}");
        assert!(h[0] < dn && h[0] > 1e-6, "{}", h[0]);
        // the setup computation follows the overlap but not the adhesive update
        let mut h = [0.0];
        let mut w = wall(2e-4, 0.0);
        w.update_history = false;
        m.wall(&t, &w, &mut h);
        assert_eq!(h[0], dn);
        let mut w = wall(1e-6, 0.0);
        w.update_history = false;
        assert!(m.wall(&t, &w, &mut h).force_i[2] < 0.0);
        assert_eq!(h[0], dn);
    }

    #[test]
    fn coefficients_are_checked() {
        let m = parse_model("model hooke/hysteresis");
        let mut list = materials();
        list.define(crate::properties::GlobalProperty {
            name: "coefficientMaxElasticStiffness".into(),
            fix_id: "m6".into(),
            value: GlobalValue::PerTypePair {
                n: 2,
                values: vec![2.0, 1.0, 1.0, 2.0],
            },
            span: list.get("youngsModulus").unwrap().span.clone(),
            value_spans: Vec::new(),
        });
        let e = MaterialTable::build(&m, &list, 2).unwrap_err();
        assert!(
            e.message
                .contains("coefficientMaxElasticStiffness must be > 1"),
            "{}",
            e.message
        );
    }
}
