//! `tangential history` and `tangential no_history`: Coulomb-limited
//! friction.
//!
//! Source: LIGGGHTS 3.8.0 manual, `gran_tangential_history` and
//! `gran_tangential_no_history`; the incremental shear spring is that of
//! Cundall & Strack (1979), with Mindlin's stiffness `k_t` from the normal
//! model (see [`super::hertz`], [`super::hooke`]).
//!
//! **history.** The shear displacement `xi` (3 history values) integrates
//! the relative tangential velocity at the contact point and is projected
//! back onto the tangent plane every step (so it turns with the contact):
//!
//! ```text
//! xi   += v_tr dt
//! xi   -= (xi . en) en
//! F_t   = -k_t xi - gamma_t v_tr            if k_t |xi| <= mu |F_n|
//! F_t   = -k_t xi * mu |F_n| / (k_t |xi|)    otherwise (sliding), and then
//! xi    = -F_t / k_t                          (the spring is cut back)
//! ```
//!
//! While sliding there is no dashpot term. Both history updates (the
//! increment and the cut-back) happen only when the history is updated (not
//! in the setup force computation before step 1).
//!
//! **no_history.** A pure dashpot, limited the same way:
//!
//! ```text
//! gamma = mu |F_n| / |v_tr|   if mu |F_n| < gamma_t |v_tr|,  else gamma_t
//! F_t   = -gamma v_tr
//! ```
//!
//! With either model the torques are `-c_i (en x F_t)` on i and
//! `-c_j (en x F_t)` on j, `c` the contact-point radius (computed by the
//! caller in [`super`]).

use super::material::PairCoeffs;
use super::surface::{Kinematics, NormalOut};

/// Tangential force with shear history; updates `shear` if the contact's
/// history is to be updated.
#[inline(always)]
pub(crate) fn history(
    p: &PairCoeffs,
    k: &Kinematics,
    n: &NormalOut,
    shear: &mut [f64; 3],
) -> [f64; 3] {
    let [enx, eny, enz] = k.en;
    if k.update_history {
        let dt = k.dt;
        shear[0] += k.vtr[0] * dt;
        shear[1] += k.vtr[1] * dt;
        shear[2] += k.vtr[2] * dt;
        // project onto the tangent plane
        let rsht = shear[0] * enx + shear[1] * eny + shear[2] * enz;
        shear[0] -= rsht * enx;
        shear[1] -= rsht * eny;
        shear[2] -= rsht * enz;
    }
    let shrmag = (shear[0] * shear[0] + shear[1] * shear[1] + shear[2] * shear[2]).sqrt();
    let kt = n.kt;
    let mut ft = [-(kt * shear[0]), -(kt * shear[1]), -(kt * shear[2])];

    let ft_shear = kt * shrmag;
    let ft_friction = p.friction * n.fn_.abs();
    if ft_shear > ft_friction {
        ft = coulomb_limit(kt, shear, shrmag, ft_friction, ft_shear, k.update_history);
    } else {
        let gammat = n.gammat;
        ft[0] -= gammat * k.vtr[0];
        ft[1] -= gammat * k.vtr[1];
        ft[2] -= gammat * k.vtr[2];
    }
    ft
}

/// The tangential force of a sliding contact: the spring force `-kt shear` scaled down to
/// the Coulomb limit `ft_friction` (`ft_shear = kt shrmag` exceeds it), zero if the spring
/// is unstretched; with `update`, the shear is cut back to match the force.
#[inline(always)]
pub(crate) fn coulomb_limit(
    kt: f64,
    shear: &mut [f64; 3],
    shrmag: f64,
    ft_friction: f64,
    ft_shear: f64,
    update: bool,
) -> [f64; 3] {
    if shrmag == 0.0 {
        return [0.0; 3];
    }
    let ratio = ft_friction / ft_shear;
    let ft = [
        -(kt * shear[0]) * ratio,
        -(kt * shear[1]) * ratio,
        -(kt * shear[2]) * ratio,
    ];
    if update {
        shear[0] = -ft[0] / kt;
        shear[1] = -ft[1] / kt;
        shear[2] = -ft[2] / kt;
    }
    ft
}

/// Tangential force of the history-free (viscous) friction model.
#[inline(always)]
pub(crate) fn no_history(p: &PairCoeffs, k: &Kinematics, n: &NormalOut) -> [f64; 3] {
    let [v1, v2, v3] = k.vtr;
    let vrel = (v1 * v1 + v2 * v2 + v3 * v3).sqrt();
    let ft_friction = p.friction * n.fn_.abs();
    let gamma = if ft_friction < n.gammat * vrel {
        ft_friction / vrel
    } else {
        n.gammat
    };
    [-gamma * v1, -gamma * v2, -gamma * v3]
}

#[cfg(test)]
mod tests {
    use super::super::material::tests::reference_props;
    use super::super::{parse_model, MaterialTable, PairContact};

    /// A sliding contact: large tangential velocity, small overlap.
    fn sliding() -> PairContact {
        let d = [0.0, 0.0, 0.008_99];
        PairContact {
            delta: d,
            rsq: d[2] * d[2],
            radi: 0.005,
            radj: 0.004,
            massi: 1.3e-3,
            massj: 2.1e-3,
            vi: [3.0, 0.0, -0.1],
            typei: 0,
            typej: 1,
            dt: 1e-5,
            update_history: true,
            ..Default::default()
        }
    }

    #[test]
    fn history_respects_coulomb_limit_and_cuts_back_the_spring() {
        let m = parse_model("model hertz tangential history");
        let t = MaterialTable::build(&m, &reference_props(), 2).unwrap();
        let c = sliding();
        let mut h = [0.0; 3];
        let f = m.pair(&t, &c, &mut h);
        let fn_ = f.force_i[2];
        let ft = (f.force_i[0].powi(2) + f.force_i[1].powi(2)).sqrt();
        // sliding: |F_t| = mu |F_n| exactly up to round-off, opposing +x
        assert!(f.force_i[0] < 0.0);
        assert!((ft - 0.3 * fn_).abs() <= 1e-12 * ft, "{ft} {fn_}");
        // shear spring cut back to the limit: k_t |xi| = mu F_n (not v dt)
        assert!(h[0] > 0.0 && h[0] < 3.0 * 1e-5);
        assert_eq!(h[2], 0.0);
        // torque on i: -c_i en x F_t, with en = +z, F_t = -x => +y (and +y on j)
        assert!(f.torque_i[1] > 0.0 && f.torque_j[1] > 0.0);
        // no update in the setup pass: history unchanged
        let mut h2 = h;
        let mut c0 = c;
        c0.update_history = false;
        m.pair(&t, &c0, &mut h2);
        assert_eq!(h, h2);
    }

    #[test]
    fn no_history_is_a_limited_dashpot() {
        let m = parse_model("model hertz tangential no_history");
        assert_eq!(m.history_len(), 0);
        let t = MaterialTable::build(&m, &reference_props(), 2).unwrap();
        let f = m.pair(&t, &sliding(), &mut []);
        let ft = f.force_i[0].abs();
        assert!((ft - 0.3 * f.force_i[2]).abs() <= 1e-12 * ft);
        // slow sliding: below the limit, the dashpot gamma_t v applies
        let mut c = sliding();
        c.vi = [1e-6, 0.0, -0.1];
        let f = m.pair(&t, &c, &mut []);
        assert!(f.force_i[0].abs() < 0.3 * f.force_i[2]);
    }
}
