//! `rolling_friction cdt` and `rolling_friction epsd2`: torques resisting
//! relative rotation.
//!
//! Source: LIGGGHTS 3.8.0 manual, `gran_rolling_friction_cdt` (constant
//! directional torque, Zhou et al. 1999) and `gran_rolling_friction_epsd2`
//! (elastic-plastic spring-dashpot, spring part only, Iwashita & Oda 1998 /
//! Ai et al. 2011 "model B" without the dashpot).
//!
//! Both use the rolling friction coefficient `mu_r`
//! (coefficientRollingFriction) and the effective radius `R*` (the particle
//! radius at a wall). The relative rotation is `w = w_i - w_j` for a pair;
//! at a wall LIGGGHTS uses the scaled rotation `c_i w_i / r` the surface
//! model computed (`c_i` the contact-point radius, `r` the centre-to-wall
//! distance), which is kept here. The returned torque `T` is subtracted from
//! i's torque and added to j's.
//!
//! **cdt.**
//!
//! ```text
//! T = mu_r k_n delta_n R* w / |w|        (0 when |w| = 0)
//! ```
//!
//! (`k_n delta_n` is the elastic normal force, no damping or cohesion), with
//! the component along `en` removed unless `torsionTorque on`.
//!
//! **epsd2.** A rotational spring of stiffness `k_r = k_t R*^2` whose torque
//! (3 history values) is capped at `mu_r |F_n| R*`:
//!
//! ```text
//! w_t = w - (w . en) en                  (w itself with torsionTorque on)
//! T   = T_old + k_r w_t dt
//! T   = T mu_r |F_n| R* / |T|            if |T| > mu_r |F_n| R*
//! T_old = T                              (when the history is updated)
//! ```

use super::material::PairCoeffs;
use super::model::Options;
use super::surface::{Kinematics, NormalOut};

/// The relative rotation the rolling models use (see the module doc).
#[inline(always)]
fn rotation(k: &Kinematics) -> [f64; 3] {
    if k.is_wall {
        k.wr
    } else {
        k.w_rel
    }
}

/// Remove the component of `t` along the unit normal `en`.
#[inline(always)]
fn remove_normal(t: [f64; 3], en: [f64; 3]) -> [f64; 3] {
    let d = t[0] * en[0] + t[1] * en[1] + t[2] * en[2];
    [t[0] - en[0] * d, t[1] - en[1] * d, t[2] - en[2] * d]
}

/// Constant directional torque.
#[inline(always)]
pub(crate) fn cdt(opt: &Options, p: &PairCoeffs, k: &Kinematics, n: &NormalOut) -> [f64; 3] {
    let rmu = p.rolling_friction;
    let w = rotation(k);
    let wmag = (w[0] * w[0] + w[1] * w[1] + w[2] * w[2]).sqrt();
    if wmag <= 0.0 {
        return [0.0; 3];
    }
    // LIGGGHTS writes the wall and the pair formula with a different
    // grouping; each is kept.
    let t = if k.is_wall {
        let fn_ = k.deltan * n.kn;
        [
            rmu * fn_ * w[0] / wmag * k.reff,
            rmu * fn_ * w[1] / wmag * k.reff,
            rmu * fn_ * w[2] / wmag * k.reff,
        ]
    } else {
        let s = rmu * n.kn * k.deltan * k.reff / wmag;
        [w[0] * s, w[1] * s, w[2] * s]
    };
    if opt.torsion_torque {
        t
    } else {
        remove_normal(t, k.en)
    }
}

/// Elastic-plastic rolling spring; `hist` is the spring torque of the
/// previous step.
#[inline(always)]
pub(crate) fn epsd2(
    opt: &Options,
    p: &PairCoeffs,
    k: &Kinematics,
    n: &NormalOut,
    hist: &mut [f64; 3],
) -> [f64; 3] {
    let w = rotation(k);
    let wt = if opt.torsion_torque {
        w
    } else {
        let [enx, eny, enz] = k.en;
        let d = w[0] * enx + w[1] * eny + w[2] * enz;
        [w[0] - enx * d, w[1] - eny * d, w[2] - enz * d]
    };
    let kr = n.kt * k.reff * k.reff;
    let s = k.dt * kr;
    let mut t = [
        hist[0] + wt[0] * s,
        hist[1] + wt[1] * s,
        hist[2] + wt[2] * s,
    ];
    let tmag = (t[0] * t[0] + t[1] * t[1] + t[2] * t[2]).sqrt();
    let tmax = n.fn_.abs() * k.reff * p.rolling_friction;
    if tmag > tmax {
        let factor = tmax / tmag;
        t[0] *= factor;
        t[1] *= factor;
        t[2] *= factor;
    }
    if k.update_history {
        *hist = t;
    }
    t
}

#[cfg(test)]
mod tests {
    use super::super::material::tests::reference_props;
    use super::super::{parse_model, MaterialTable, PairContact, WallContact};

    fn rolling_pair() -> PairContact {
        let d = [0.0, 0.0, 0.008_99];
        PairContact {
            delta: d,
            rsq: d[2] * d[2],
            radi: 0.005,
            radj: 0.004,
            massi: 1.3e-3,
            massj: 2.1e-3,
            omegai: [0.0, 50.0, 3.0],
            typei: 0,
            typej: 1,
            dt: 1e-5,
            update_history: true,
            ..Default::default()
        }
    }

    #[test]
    fn cdt_opposes_rolling_and_drops_torsion() {
        let m = parse_model("model hertz rolling_friction cdt");
        let t = MaterialTable::build(&m, &reference_props(), 2).unwrap();
        let c = rolling_pair();
        let f = m.pair(&t, &c, &mut []);
        // torque on i opposes omega_i (y); the torsional z part is removed
        assert!(f.torque_i[1] < 0.0);
        assert_eq!(f.torque_i[2], 0.0);
        assert_eq!(f.torque_j[1], -f.torque_i[1]);
        // magnitude mu_r k_n delta_n R* (w_y / |w|)
        let reff = 0.005 * 0.004 / 0.009;
        let p = t.get(0, 1);
        let kn = p.four_thirds_y * (reff * f.delta_n).sqrt();
        let expect = 0.05 * kn * f.delta_n * reff * 50.0 / (50.0f64 * 50.0 + 9.0).sqrt();
        assert!((f.torque_i[1] + expect).abs() <= 1e-12 * expect);
        let m2 = parse_model("model hertz rolling_friction cdt torsionTorque on");
        let f2 = m2.pair(&t, &c, &mut []);
        assert!(f2.torque_i[2] < 0.0);
    }

    #[test]
    fn epsd2_builds_up_then_saturates() {
        let m = parse_model("model hertz rolling_friction epsd2");
        assert_eq!(m.history_len(), 3);
        let t = MaterialTable::build(&m, &reference_props(), 2).unwrap();
        let c = rolling_pair();
        let mut h = [0.0; 3];
        let f1 = m.pair(&t, &c, &mut h);
        assert_eq!(h, [-f1.torque_i[0], -f1.torque_i[1], -f1.torque_i[2]]);
        let mut last = f1.torque_i[1].abs();
        for _ in 0..2000 {
            let f = m.pair(&t, &c, &mut h);
            assert!(f.torque_i[1].abs() >= last * (1.0 - 1e-12));
            last = f.torque_i[1].abs();
        }
        // saturated at mu_r |F_n| R*
        let fn_ = m.pair(&t, &c, &mut h.clone()).force_i[2];
        let reff = 0.005 * 0.004 / 0.009;
        assert!((last - 0.05 * fn_ * reff).abs() <= 1e-9 * last, "{last}");
    }

    #[test]
    fn wall_rolling_uses_scaled_rotation() {
        let m = parse_model("model hertz rolling_friction cdt");
        let t = MaterialTable::build(&m, &reference_props(), 2).unwrap();
        let w = WallContact {
            omega: [0.0, 20.0, 0.0],
            ..super::super::fixtures::on_floor(0.004_99, 1e-3, 0.0)
        };
        let f = m.wall(&t, &w, &mut []);
        assert!(f.torque_i[1] < 0.0);
        assert_eq!(f.torque_j, [0.0; 3]);
    }
}
