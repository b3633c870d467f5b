//! Granular contact models: the forces two touching spheres, or a sphere and a
//! wall, exert on each other.
//!
//! This module reproduces the contact models of LIGGGHTS 3.8.0
//! (`pair_style gran` and `fix wall/gran`), to round-off, for the model
//! combinations
//!
//! ```text
//! model hertz|hooke [tangential off|no_history|history] [cohesion off|sjkr]
//!     [rolling_friction off|cdt|epsd2] [surface default] [option on|off ...]
//! ```
//!
//! # How a contact is evaluated
//!
//! LIGGGHTS splits a contact into five sub-models that run in a fixed order,
//! each reading what the previous ones stored; [`ContactModel::pair`] and
//! [`ContactModel::wall`] keep that order because later models use earlier
//! results (the tangential model needs the normal force, the rolling model the
//! stiffness):
//!
//! 1. **surface** (the geometry, in this file): unit normal
//!    `en = delta / r`, overlap `delta_n = R_i + R_j - r`, normal relative
//!    velocity `v_n = (v_i - v_j) . en` (negative while approaching), the
//!    contact-point radii `c_i = R_i - delta_n / 2`, `c_j = R_j - delta_n / 2`
//!    and the relative tangential velocity at the contact point
//!    `v_tr = v_t - delta x w_r` with `w_r = (c_i w_i + c_j w_j) / r`
//!    (LIGGGHTS manual, `gran_surface_sphere`; the torque arm `c` follows
//!    the pair_gran manual: "contactradius = particle radius - 0.5 delta_n").
//! 2. **normal** ([`hertz`], [`hooke`]): spring-dashpot normal force `F_n`,
//!    and the stiffness `k_t` and damping `gamma_t` the tangential model uses.
//! 3. **cohesion** ([`cohesion`]): an extra normal force.
//! 4. **tangential** ([`tangential`]): Coulomb-limited friction force and its
//!    torque `-c (en x F_t)`.
//! 5. **rolling** ([`rolling`]): a torque opposing relative rotation.
//!
//! The force on particle i is accumulated in that order (normal, cohesion,
//! tangential), starting from zero, as LIGGGHTS does, so the caller adds
//! [`ContactForces::force_i`] to the particle's force (and subtracts it from
//! j's) with the same rounding as LIGGGHTS.
//!
//! # What the caller must reproduce
//!
//! * **Setup (step 0).** LIGGGHTS computes forces once before the first
//!   step (`setup`) with the history update switched off (`shearupdate = 0`),
//!   for pairs and for walls: set `update_history = false` then, `true` in
//!   every step of the run.
//! * **Contact test.** A pair is in contact when `rsq < (R_i + R_j)^2`
//!   (strict); a primitive wall touches when the (negative) gap LIGGGHTS
//!   computes is `<= 0` (see [`primitive`]).
//! * **History reset.** A wall contact's history is zeroed whenever the
//!   particle is in the wall's neighbour list and not touching. Shear history
//!   starts at zero for a new contact.
//! * **Effective mass.** `m_eff = m_i m_j / (m_i + m_j)`, replaced by `m_j`
//!   if i is in the group of the first `fix freeze`, and then by `m_i` if j
//!   is (so two frozen particles get `m_i`). Walls always use the particle
//!   mass, frozen or not.
//! * **Force order.** Forces are cleared, the pair style adds its forces
//!   (neighbour-list order), then every fix with a `post_force` adds its own
//!   in the order the fixes were defined (e.g. `fix gravity` before a
//!   `fix wall/gran` defined after it).

pub mod cohesion;
pub mod hertz;
pub mod hooke;
pub mod material;
pub mod model;
pub mod primitive;
pub mod rolling;
pub mod tangential;

pub use material::MaterialTable;
pub use model::{CohesionKind, ContactModel, NormalKind, RollingKind, TangentialKind};
pub use primitive::PrimitiveWall;

/// One particle-particle contact, as the pair style sees it.
///
/// Types are 0-based (LIGGGHTS type 1 is 0). Call [`ContactModel::pair`] only
/// when `rsq < (radi + radj)^2`.
#[derive(Clone, Copy, Debug, Default)]
pub struct PairContact {
    /// `x_i - x_j`.
    pub delta: [f64; 3],
    /// `delta . delta`, summed as `dx*dx + dy*dy + dz*dz`.
    pub rsq: f64,
    /// Radius of i.
    pub radi: f64,
    /// Radius of j.
    pub radj: f64,
    /// Mass of i.
    pub massi: f64,
    /// Mass of j.
    pub massj: f64,
    /// i is in the group of the (first) `fix freeze`.
    pub frozen_i: bool,
    /// j is in the group of the (first) `fix freeze`.
    pub frozen_j: bool,
    /// Velocity of i.
    pub vi: [f64; 3],
    /// Velocity of j.
    pub vj: [f64; 3],
    /// Angular velocity of i.
    pub omegai: [f64; 3],
    /// Angular velocity of j.
    pub omegaj: [f64; 3],
    /// Type of i, 0-based.
    pub typei: usize,
    /// Type of j, 0-based.
    pub typej: usize,
    /// Time step.
    pub dt: f64,
    /// Update the contact history (false only for the setup force
    /// computation before step 1, as LIGGGHTS' `shearupdate`).
    pub update_history: bool,
}

/// One particle-wall contact.
///
/// `delta` and `overlap` are the wall geometry exactly as LIGGGHTS' primitive
/// walls produce them; build them with [`PrimitiveWall::contact`] so the
/// round-off matches.
#[derive(Clone, Copy, Debug, Default)]
pub struct WallContact {
    /// Vector from the wall contact point to the particle centre (its length
    /// is the centre-to-wall distance).
    pub delta: [f64; 3],
    /// Overlap `radius - distance` as the wall computed it (>= 0 in contact).
    pub overlap: f64,
    /// Particle radius.
    pub radius: f64,
    /// Particle mass (the effective mass of a wall contact).
    pub mass: f64,
    /// Particle velocity.
    pub v: [f64; 3],
    /// Particle angular velocity.
    pub omega: [f64; 3],
    /// Wall velocity at the contact (non-zero for `shear`).
    pub v_wall: [f64; 3],
    /// Particle type, 0-based.
    pub typei: usize,
    /// The wall's material type (`primitive type N` is N-1).
    pub wall_type: usize,
    /// Time step.
    pub dt: f64,
    /// Update the contact history (false in the setup force computation).
    pub update_history: bool,
}

/// What a contact produces.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct ContactForces {
    /// Force on i (j, if a particle, gets the negative).
    pub force_i: [f64; 3],
    /// Torque on i.
    pub torque_i: [f64; 3],
    /// Torque on j (zero for walls).
    pub torque_j: [f64; 3],
    /// Overlap `delta_n` as the normal model used it.
    pub delta_n: f64,
    /// Centre distance (pair) or centre-to-wall distance (wall).
    pub r: f64,
}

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

#[inline(always)]
fn add3(a: &mut [f64; 3], b: [f64; 3]) {
    a[0] += b[0];
    a[1] += b[1];
    a[2] += b[2];
}

#[inline(always)]
fn sub3(a: &mut [f64; 3], b: [f64; 3]) {
    a[0] -= b[0];
    a[1] -= b[1];
    a[2] -= b[2];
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

impl ContactModel {
    /// Forces and torques of one particle-particle contact.
    ///
    /// Call only when `c.rsq < (c.radi + c.radj)^2`. `history` holds
    /// [`ContactModel::history_len`] values for this pair (zero for a new
    /// contact) and is updated when `c.update_history` is set.
    #[inline]
    pub fn pair(&self, mat: &MaterialTable, c: &PairContact, history: &mut [f64]) -> ContactForces {
        let k = Kinematics::pair(c, mat.ntypes());
        self.evaluate(mat, &k, history)
    }

    /// Forces and torque of one particle-wall contact (`torque_j` is zero).
    ///
    /// Call only when the wall reports contact (overlap `>= 0`, see
    /// [`PrimitiveWall::contact`]); zero `history` when the particle is near
    /// the wall but not touching it.
    #[inline]
    pub fn wall(&self, mat: &MaterialTable, w: &WallContact, history: &mut [f64]) -> ContactForces {
        let k = Kinematics::wall(w, mat.ntypes());
        self.evaluate(mat, &k, history)
    }

    /// Runs normal, cohesion, tangential and rolling models in LIGGGHTS'
    /// order and accumulates their forces and torques.
    #[inline(always)]
    fn evaluate(&self, mat: &MaterialTable, k: &Kinematics, history: &mut [f64]) -> ContactForces {
        let p = mat.pair(k.pair_index);
        let mut out = ContactForces {
            delta_n: k.deltan,
            r: k.r,
            ..ContactForces::default()
        };

        // normal
        let mut n = match self.normal {
            NormalKind::Hertz => hertz::normal(&self.options, p, k),
            NormalKind::Hooke => hooke::normal(&self.options, p, mat.characteristic_velocity(), k),
        };
        add3(&mut out.force_i, scale(k.en, n.fn_));

        // cohesion
        if self.cohesion == CohesionKind::Sjkr {
            let fcoh = cohesion::sjkr(p, k);
            if self.options.tangential_reduce {
                n.fn_ += fcoh;
            }
            add3(&mut out.force_i, scale(k.en, fcoh));
        }

        // tangential
        let ft = match self.tangential {
            TangentialKind::Off => None,
            TangentialKind::NoHistory => Some(tangential::no_history(p, k, &n)),
            TangentialKind::History => {
                let shear: &mut [f64; 3] =
                    (&mut history[..3]).try_into().expect("history too short");
                Some(tangential::history(p, k, &n, shear))
            }
        };
        if let Some(ft) = ft {
            add3(&mut out.force_i, ft);
            let [ex, ey, ez] = k.en;
            let tor = [
                ey * ft[2] - ez * ft[1],
                ez * ft[0] - ex * ft[2],
                ex * ft[1] - ey * ft[0],
            ];
            add3(
                &mut out.torque_i,
                [-k.cri * tor[0], -k.cri * tor[1], -k.cri * tor[2]],
            );
            if !k.is_wall {
                add3(
                    &mut out.torque_j,
                    [-k.crj * tor[0], -k.crj * tor[1], -k.crj * tor[2]],
                );
            }
        }

        // rolling
        let rt = match self.rolling {
            RollingKind::Off => None,
            RollingKind::Cdt => Some(rolling::cdt(&self.options, p, k, &n)),
            RollingKind::Epsd2 => {
                let off = self.rolling_offset();
                let hist: &mut [f64; 3] = (&mut history[off..off + 3])
                    .try_into()
                    .expect("history too short");
                Some(rolling::epsd2(&self.options, p, k, &n, hist))
            }
        };
        if let Some(rt) = rt {
            sub3(&mut out.torque_i, rt);
            if !k.is_wall {
                add3(&mut out.torque_j, rt);
            }
        }
        out
    }
}

#[inline(always)]
fn scale(v: [f64; 3], s: f64) -> [f64; 3] {
    [s * v[0], s * v[1], s * v[2]]
}

/// Parse a model line (test helper).
#[cfg(test)]
pub(crate) fn parse_model(src: &str) -> ContactModel {
    use crate::script::lexer::{logical_lines, parse_line, Substitution};
    let raw = logical_lines("in.t", src);
    let mut s = |_r: Substitution<'_>| -> crate::error::Result<String> { Ok(String::new()) };
    let l = parse_line(&raw[0], &mut s).unwrap();
    ContactModel::parse(&mut crate::script::Args::new(&l, 0)).unwrap()
}
