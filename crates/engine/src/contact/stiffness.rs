//! `model hooke/stiffness` and `model hertz/stiffness`: spring-dashpots whose
//! stiffness and damping are given per type pair instead of derived from the
//! elastic constants.
//!
//! Source: LIGGGHTS 3.8.0 manual, `gran_model_hooke_stiffness` and
//! `gran_model_hertz_stiffness`; the property names, the option lists and the
//! order of operations measured on LIGGGHTS 3.8.0 (tests/data/liggghts/
//! hooke_stiffness and hertz_stiffness match it over whole runs).
//!
//! With the per-type-pair tables `kn`, `kt`, `gamman`, `gammat` (fix
//! property/global ... peratomtypepair), effective mass `m*` and radius `R*`
//! (the particle's at a wall):
//!
//! ```text
//! hooke/stiffness                       hertz/stiffness, with s = sqrt(R* delta_n)
//! k_n     = kn                          k_n     = s kn
//! k_t     = kt                          k_t     = s kt
//! gamma_n = m* gamman                   gamma_n = (s m*) gamman
//! gamma_t = m* gammat                   gamma_t = (s m*) gammat
//! F_n     = -gamma_n v_n + k_n delta_n  (v_n < 0 while approaching; limitForce: F_n >= 0)
//! ```
//!
//! `gamma_t` is 0 with `tangential_damping off`. hooke/stiffness with
//! `absolute_damping on` reads `gamman_abs`, `gammat_abs` instead and uses them
//! as the dashpots themselves (`gamma_n = gamman_abs`, no `m*`).

use super::material::PairCoeffs;
use super::model::Options;
use super::surface::{spring_dashpot, Kinematics, NormalOut};

/// The hooke/stiffness normal force and the stiffness/damping handed on.
#[inline(always)]
pub(crate) fn hooke(opt: &Options, p: &PairCoeffs, k: &Kinematics) -> NormalOut {
    let (gamman, gammat) = if opt.absolute_damping {
        (p.gamman, p.gammat)
    } else {
        (k.meff * p.gamman, k.meff * p.gammat)
    };
    spring_dashpot(opt, p.kn, p.kt, gamman, gammat, k)
}

/// The hertz/stiffness normal force and the stiffness/damping handed on.
#[inline(always)]
pub(crate) fn hertz(opt: &Options, p: &PairCoeffs, k: &Kinematics) -> NormalOut {
    let s = (k.reff * k.deltan).sqrt();
    let sm = s * k.meff;
    spring_dashpot(opt, s * p.kn, s * p.kt, sm * p.gamman, sm * p.gammat, k)
}

#[cfg(test)]
mod tests {
    use super::super::material::tests::props;
    use super::super::{parse_model, MaterialTable};
    use crate::properties::{GlobalProperties, GlobalValue};

    fn tables() -> GlobalProperties {
        let pair = |v: [f64; 4]| GlobalValue::PerTypePair {
            n: 2,
            values: v.to_vec(),
        };
        props(&[
            ("kn", pair([2e3, 3e3, 3e3, 5e3])),
            ("kt", pair([1e3, 1.5e3, 1.5e3, 2.5e3])),
            ("gamman", pair([300.0, 250.0, 250.0, 200.0])),
            ("gammat", pair([150.0, 120.0, 120.0, 100.0])),
            ("gamman_abs", pair([2.0, 2.5, 2.5, 3.0])),
            ("gammat_abs", pair([1.0, 1.2, 1.2, 1.5])),
            ("coefficientFriction", pair([0.5, 0.3, 0.3, 0.4])),
        ])
    }

    use super::super::fixtures::{head_on, on_floor};

    #[test]
    fn hooke_stiffness_uses_the_tables_and_the_effective_mass() {
        let m = parse_model("model hooke/stiffness tangential history");
        let t = MaterialTable::build(&m, &tables(), 2).unwrap();
        let c = head_on();
        let f = m.pair(&t, &c, &mut [0.0; 3]);
        let meff = 1.3e-3 * 2.1e-3 / 3.4e-3;
        let want = -(meff * 250.0) * -1.5 + 3e3 * f.delta_n;
        assert_eq!(f.force_i[0], -want);
    }

    #[test]
    fn absolute_damping_reads_the_abs_tables() {
        let m = parse_model("model hooke/stiffness absolute_damping on");
        let e = MaterialTable::build(&m, &props(&[]), 2).unwrap_err();
        assert!(e.message.contains("kn"), "{}", e.message);
        let t = MaterialTable::build(&m, &tables(), 2).unwrap();
        let f = m.pair(&t, &head_on(), &mut []);
        assert_eq!(f.force_i[0], -(-2.5 * -1.5 + 3e3 * f.delta_n));
    }

    #[test]
    fn hertz_stiffness_scales_with_the_root_of_the_overlap() {
        let m = parse_model("model hertz/stiffness");
        let t = MaterialTable::build(&m, &tables(), 2).unwrap();
        let w = on_floor(0.004_999, 1e-3, -1.0);
        let f = m.wall(&t, &w, &mut []);
        let s = (0.005 * f.delta_n).sqrt();
        let want = -((s * 1e-3) * 250.0) * -1.0 + s * 3e3 * f.delta_n;
        assert_eq!(f.force_i[2], want);
    }

    #[test]
    fn limit_force_and_tangential_damping() {
        let mut c = head_on();
        c.vi = [-1.0, 0.0, 0.0];
        c.vj = [1.0, 0.0, 0.0];
        let free = parse_model("model hooke/stiffness");
        let lim = parse_model("model hooke/stiffness limitForce on");
        let t = MaterialTable::build(&free, &tables(), 2).unwrap();
        assert!(free.pair(&t, &c, &mut []).force_i[0] > 0.0);
        assert_eq!(lim.pair(&t, &c, &mut []).force_i, [0.0; 3]);
        // without tangential damping an unstretched spring (setup: no shear update) gives
        // no friction; with it the dashpot acts on the sliding velocity
        let mut c = head_on();
        c.vi = [1.0, 0.3, 0.0];
        c.update_history = false;
        for (model, zero) in [
            (
                "model hertz/stiffness tangential history tangential_damping off",
                true,
            ),
            ("model hertz/stiffness tangential history", false),
        ] {
            let m = parse_model(model);
            let t = MaterialTable::build(&m, &tables(), 2).unwrap();
            let f = m.pair(&t, &c, &mut [0.0; 3]);
            assert_eq!(f.force_i[1] == 0.0, zero, "{model}: {:?}", f.force_i);
        }
    }
}
