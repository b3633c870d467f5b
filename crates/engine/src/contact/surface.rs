//! The contact geometry: what LIGGGHTS 3.8.0's default surface model
//! (`surface default`, manual `gran_surface_sphere`) computes before any force
//! model runs.
//!
//! For a pair with `delta = x_i - x_j` and `r = |delta|`:
//!
//! ```text
//! en     = delta / r
//! m*     = m_i m_j / (m_i + m_j)     (m_j if i is frozen, then m_i if j is)
//! R*     = R_i R_j / (R_i + R_j)
//! v_r    = v_i - v_j
//! v_n    = v_r . en                  (negative while approaching)
//! v_t    = v_r - v_n en
//! delta_n = (R_i + R_j) - r
//! c_i    = R_i - delta_n / 2,   c_j = R_j - delta_n / 2
//! w_r    = (c_i w_i + c_j w_j) / r
//! v_tr   = v_t - delta x w_r     (relative tangential velocity at the contact point)
//! ```
//!
//! At a wall, `delta` is the vector from the wall point to the centre and
//! LIGGGHTS takes a detour through the wall's overlap `o`: `r = R - o`,
//! `en = delta / r`, `delta_n = R - r`, `c_i = R - o/2`, `w_r = c_i w_i / r`,
//! `v_r = v_i - v_wall`, `m* = m_i` (frozen or not) and `R* = R_i`. Each step
//! is kept because it rounds differently from the direct formula.

use super::model::Options;
use super::{PairContact, WallContact};

/// Contact geometry and relative motion: what LIGGGHTS' default surface
/// model computes before the force models run.
#[derive(Clone, Copy, Debug, Default)]
pub(crate) struct Kinematics {
    /// Unit normal, pointing from j (or the wall) to i.
    pub en: [f64; 3],
    /// Centre distance.
    pub r: f64,
    /// Overlap.
    pub deltan: f64,
    /// Normal relative velocity (negative while approaching).
    pub vn: f64,
    /// Relative tangential velocity at the contact point.
    pub vtr: [f64; 3],
    /// Scaled relative rotation `(c_i w_i + c_j w_j) / r` (used by the
    /// rolling models at walls).
    pub wr: [f64; 3],
    /// Contact-point radius of i.
    pub cri: f64,
    /// Contact-point radius of j (0 for walls).
    pub crj: f64,
    /// Effective radius.
    pub reff: f64,
    /// Effective mass.
    pub meff: f64,
    /// Radius of i.
    pub radi: f64,
    /// Radius of j (0 for walls).
    pub radj: f64,
    /// Relative angular velocity `w_i - w_j` (pairs; the cdt and epsd2
    /// rolling models use it).
    pub w_rel: [f64; 3],
    /// Index `typei * ntypes + typej` into the material table.
    pub pair_index: usize,
    /// Time step.
    pub dt: f64,
    /// Whether the history is updated.
    pub update_history: bool,
    /// True for a wall contact.
    pub is_wall: bool,
}

/// What the normal model hands to the later models.
#[derive(Clone, Copy, Debug, Default)]
pub(crate) struct NormalOut {
    /// Normal force magnitude `F_n` (after limitForce; cohesion with
    /// `tangential_reduce` adds to it).
    pub fn_: f64,
    /// Normal stiffness.
    pub kn: f64,
    /// Tangential stiffness.
    pub kt: f64,
    /// Tangential damping coefficient.
    pub gammat: f64,
}

/// The normal force of a spring `kn` and a dashpot `gamman`, added in LIGGGHTS' order
/// (dashpot first, then spring, then their sum) and clamped at 0 by `limitForce`, with the
/// stiffnesses and the tangential damping (0 without `tangential_damping`) handed on: the
/// last step of every normal model.
#[inline(always)]
pub(crate) fn spring_dashpot(
    opt: &Options,
    kn: f64,
    kt: f64,
    gamman: f64,
    gammat: f64,
    k: &Kinematics,
) -> NormalOut {
    let fn_damping = -gamman * k.vn;
    let fn_contact = kn * k.deltan;
    let mut fn_ = fn_damping + fn_contact;
    if opt.limit_force && fn_ < 0.0 {
        fn_ = 0.0;
    }
    NormalOut {
        fn_,
        kn,
        kt,
        gammat: if opt.tangential_damping { gammat } else { 0.0 },
    }
}

impl Kinematics {
    /// The surface model for a particle pair.
    #[inline(always)]
    pub(crate) fn pair(c: &PairContact, ntypes: usize) -> Kinematics {
        let r = c.rsq.sqrt();
        let rinv = 1.0 / r;
        let [dx, dy, dz] = c.delta;
        let en = [dx * rinv, dy * rinv, dz * rinv];
        let mut meff = c.massi * c.massj / (c.massi + c.massj);
        if c.frozen_i {
            meff = c.massj;
        }
        if c.frozen_j {
            meff = c.massi;
        }
        let vr = [c.vi[0] - c.vj[0], c.vi[1] - c.vj[1], c.vi[2] - c.vj[2]];
        let vn = vr[0] * en[0] + vr[1] * en[1] + vr[2] * en[2];
        let vt = [vr[0] - vn * en[0], vr[1] - vn * en[1], vr[2] - vn * en[2]];
        let deltan = (c.radi + c.radj) - r;
        let cri = c.radi - 0.5 * deltan;
        let crj = c.radj - 0.5 * deltan;
        let wr = [
            (cri * c.omegai[0] + crj * c.omegaj[0]) * rinv,
            (cri * c.omegai[1] + crj * c.omegaj[1]) * rinv,
            (cri * c.omegai[2] + crj * c.omegaj[2]) * rinv,
        ];
        Kinematics {
            en,
            r,
            deltan,
            vn,
            vtr: tangential_velocity(vt, c.delta, wr),
            wr,
            cri,
            crj,
            reff: c.radi * c.radj / (c.radi + c.radj),
            meff,
            radi: c.radi,
            radj: c.radj,
            w_rel: [
                c.omegai[0] - c.omegaj[0],
                c.omegai[1] - c.omegaj[1],
                c.omegai[2] - c.omegaj[2],
            ],
            pair_index: c.typei * ntypes + c.typej,
            dt: c.dt,
            update_history: c.update_history,
            is_wall: false,
        }
    }

    /// The surface model for a particle-wall contact.
    ///
    /// LIGGGHTS recomputes the distance as `r = R - overlap`, the overlap
    /// again as `R - r`, and uses the wall's own overlap for the torque arm;
    /// the rounding of each step is kept.
    #[inline(always)]
    pub(crate) fn wall(w: &WallContact, ntypes: usize) -> Kinematics {
        let r = w.radius - w.overlap;
        let rinv = 1.0 / r;
        let [dx, dy, dz] = w.delta;
        let en = [dx * rinv, dy * rinv, dz * rinv];
        let vr = [
            w.v[0] - w.v_wall[0],
            w.v[1] - w.v_wall[1],
            w.v[2] - w.v_wall[2],
        ];
        let vn = vr[0] * en[0] + vr[1] * en[1] + vr[2] * en[2];
        let vt = [vr[0] - vn * en[0], vr[1] - vn * en[1], vr[2] - vn * en[2]];
        let deltan = w.radius - r;
        let cri = w.radius - 0.5 * w.overlap;
        let wr = [
            cri * w.omega[0] * rinv,
            cri * w.omega[1] * rinv,
            cri * w.omega[2] * rinv,
        ];
        Kinematics {
            en,
            r,
            deltan,
            vn,
            vtr: tangential_velocity(vt, w.delta, wr),
            wr,
            cri,
            crj: 0.0,
            reff: w.radius,
            meff: w.mass,
            radi: w.radius,
            radj: 0.0,
            w_rel: [0.0; 3],
            pair_index: w.typei * ntypes + w.wall_type,
            dt: w.dt,
            update_history: w.update_history,
            is_wall: true,
        }
    }
}

/// `v_t - delta x w_r`, component by component as LIGGGHTS writes it.
#[inline(always)]
fn tangential_velocity(vt: [f64; 3], d: [f64; 3], wr: [f64; 3]) -> [f64; 3] {
    let [dx, dy, dz] = d;
    [
        vt[0] - (dz * wr[1] - dy * wr[2]),
        vt[1] - (dx * wr[2] - dz * wr[0]),
        vt[2] - (dy * wr[0] - dx * wr[1]),
    ]
}
