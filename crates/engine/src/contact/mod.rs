//! Granular contact models: the forces two touching spheres, or a sphere and a
//! wall, exert on each other.
//!
//! This module reproduces the contact models of LIGGGHTS 3.8.0
//! (`pair_style gran` and `fix wall/gran`), to round-off, for the model
//! combinations
//!
//! ```text
//! model hertz|hooke|hertz/stiffness|hooke/stiffness|hooke/hysteresis
//!     [tangential off|no_history|history] [cohesion off|sjkr]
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
//! 2. **normal** ([`hertz`], [`hooke`], [`stiffness`], [`hysteresis`]):
//!    spring-dashpot normal force `F_n`, and the stiffness `k_t` and damping
//!    `gamma_t` the tangential model uses.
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
//! * **History reset.** A new contact starts with zero history. For pairs,
//!   LIGGGHTS 3.8.0 does *not* clear the history when two particles
//!   separate: it is kept (and reused if they touch again) until the next
//!   neighbour-list rebuild, which keeps the history only of pairs that were
//!   touching in the last force computation (verified against LIGGGHTS with a
//!   sphere bouncing repeatedly on a frozen one). For a primitive wall the
//!   history is zeroed at once whenever the particle is in the wall's
//!   neighbour list but not touching (see [`primitive`]); a particle outside
//!   that list is not tested at all, even if it overlaps the wall.
//! * **Effective mass.** `m_eff = m_i m_j / (m_i + m_j)`, replaced by `m_j`
//!   if i is in the group of a `fix freeze`, and then by `m_i` if j
//!   is (so two frozen particles get `m_i`). Walls always use the particle
//!   mass, frozen or not.
//! * **Force order.** Forces are cleared, the pair style adds its forces
//!   (neighbour-list order), then every fix with a `post_force` adds its own
//!   in the order the fixes were defined (e.g. `fix gravity` before a
//!   `fix wall/gran` defined after it).

pub mod cohesion;
#[cfg(test)]
mod fixtures;
pub mod hertz;
pub mod hooke;
pub mod hysteresis;
pub mod material;
pub mod model;
pub mod primitive;
pub mod rolling;
pub mod stiffness;
mod surface;
pub mod tangential;
pub mod youngs_limits;

pub use material::MaterialTable;
pub use model::{CohesionKind, ContactModel, NormalKind, RollingKind, TangentialKind};
pub use primitive::PrimitiveWall;
use surface::Kinematics;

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
    /// i is in the group of a `fix freeze`.
    pub frozen_i: bool,
    /// j is in the group of a `fix freeze`.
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

impl PairContact {
    /// The contact of particles `i` and `j` of `p` (owned or ghost) whose separation
    /// `x_i - x_j` is `delta`, with their radii, masses, types and velocities, and those
    /// in a group of `frozen_bits` frozen; a reader outside the contact pass (which has
    /// its own columns) overrides the velocities it takes from elsewhere.
    pub fn between(
        p: &crate::particles::Particles,
        i: usize,
        j: usize,
        delta: [f64; 3],
        frozen_bits: u32,
        dt: f64,
        update_history: bool,
    ) -> PairContact {
        PairContact {
            delta,
            rsq: delta[0] * delta[0] + delta[1] * delta[1] + delta[2] * delta[2],
            radi: p.radius[i],
            radj: p.radius[j],
            massi: p.rmass[i],
            massj: p.rmass[j],
            frozen_i: p.mask[i] & frozen_bits != 0,
            frozen_j: p.mask[j] & frozen_bits != 0,
            vi: p.v[i],
            vj: p.v[j],
            omegai: p.omega[i],
            omegaj: p.omega[j],
            typei: p.kind[i] - 1,
            typej: p.kind[j] - 1,
            dt,
            update_history,
        }
    }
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
            NormalKind::HertzStiffness => stiffness::hertz(&self.options, p, k),
            NormalKind::HookeStiffness => stiffness::hooke(&self.options, p, k),
            NormalKind::HookeHysteresis => {
                let deltamax = &mut history[self.hysteresis_offset()];
                hysteresis::normal(&self.options, p, mat.characteristic_velocity(), k, deltamax)
            }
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

#[cfg(test)]
#[allow(clippy::excessive_precision)] // dump values kept as LIGGGHTS printed them (%.17g)
mod tests {
    use super::material::tests::reference_props;
    use super::*;

    /// Integrates the two_spheres reference case (tests/data/reference/
    /// two_spheres: oblique impact with spin, velocity Verlet as LIGGGHTS'
    /// nve/sphere) for 1000 steps and returns (x, v, omega, f) of both atoms.
    fn two_spheres(model: &str) -> [[[f64; 3]; 4]; 2] {
        let m = parse_model(model);
        let t = MaterialTable::build(&m, &reference_props(), 2).unwrap();
        let dt = 1e-6;
        let pi = std::f64::consts::PI;
        let rad = [0.005, 0.004];
        let mass = [
            4.0 * pi / 3.0 * rad[0] * rad[0] * rad[0] * 2500.0,
            4.0 * pi / 3.0 * rad[1] * rad[1] * rad[1] * 7800.0,
        ];
        let mut x = [[0.0, 0.0, 0.0], [0.0095, 0.001, 0.0005]];
        let mut v = [[1.0, 0.2, 0.0], [-0.5, 0.0, 0.1]];
        let mut w = [[0.0, 0.0, 10.0], [5.0, 0.0, 0.0]];
        let mut f = [[0.0; 3]; 2];
        let mut tq = [[0.0; 3]; 2];
        let mut hist = vec![0.0; m.history_len()];
        let mut forces = |x: &[[f64; 3]; 2], v: &[[f64; 3]; 2], w: &[[f64; 3]; 2], update: bool| {
            let d = [x[0][0] - x[1][0], x[0][1] - x[1][1], x[0][2] - x[1][2]];
            let rsq = d[0] * d[0] + d[1] * d[1] + d[2] * d[2];
            let mut f = [[0.0; 3]; 2];
            let mut tq = [[0.0; 3]; 2];
            if rsq < (rad[0] + rad[1]) * (rad[0] + rad[1]) {
                let c = PairContact {
                    delta: d,
                    rsq,
                    radi: rad[0],
                    radj: rad[1],
                    massi: mass[0],
                    massj: mass[1],
                    vi: v[0],
                    vj: v[1],
                    omegai: w[0],
                    omegaj: w[1],
                    typei: 0,
                    typej: 1,
                    dt,
                    update_history: update,
                    ..Default::default()
                };
                let r = m.pair(&t, &c, &mut hist);
                for k in 0..3 {
                    f[0][k] += r.force_i[k];
                    f[1][k] += -r.force_i[k];
                    tq[0][k] += r.torque_i[k];
                    tq[1][k] += r.torque_j[k];
                }
            } else {
                hist.iter_mut().for_each(|h| *h = 0.0);
            }
            (f, tq)
        };
        let dtf = 0.5 * dt;
        let dtfrot = dtf / 0.4;
        for _ in 0..1000 {
            for a in 0..2 {
                let dtfm = dtf / mass[a];
                let dtir = dtfrot / (rad[a] * rad[a] * mass[a]);
                for k in 0..3 {
                    v[a][k] += dtfm * f[a][k];
                    x[a][k] += dt * v[a][k];
                    w[a][k] += dtir * tq[a][k];
                }
            }
            (f, tq) = forces(&x, &v, &w, true);
            for a in 0..2 {
                let dtfm = dtf / mass[a];
                let dtir = dtfrot / (rad[a] * rad[a] * mass[a]);
                for k in 0..3 {
                    v[a][k] += dtfm * f[a][k];
                    w[a][k] += dtir * tq[a][k];
                }
            }
        }
        [[x[0], v[0], w[0], f[0]], [x[1], v[1], w[1], f[1]]]
    }

    fn check(got: [[[f64; 3]; 4]; 2], want: [[f64; 12]; 2]) {
        for q in 0..4 {
            for k in 0..3 {
                let scale = want[0][3 * q + k].abs().max(want[1][3 * q + k].abs());
                for a in 0..2 {
                    let e = (got[a][q][k] - want[a][3 * q + k]).abs();
                    assert!(
                        e <= 1e-13 * scale,
                        "atom {a} quantity {q} comp {k}: {} vs {}",
                        got[a][q][k],
                        want[a][3 * q + k]
                    );
                }
            }
        }
    }

    /// LIGGGHTS 3.8.0 dump at step 1000 (x, v, omega, f), in the middle of
    /// the impact.
    #[test]
    fn two_spheres_hertz_matches_liggghts() {
        check(
            two_spheres("model hertz tangential history"),
            [
                [
                    0.00069825879180279303,
                    0.00015845399403331486,
                    2.2902403414816482e-06,
                    -0.15269297259275982,
                    0.05479048225716257,
                    -0.019602815505947942,
                    3.672705554377595,
                    -27.547111020143149,
                    -3.0925345397664943,
                    -2.5382808858606096,
                    -0.22976871893607057,
                    -0.23503921429354691,
                ],
                [
                    0.0091888904798909082,
                    0.0010260078663152851,
                    0.00059856630587595502,
                    0.22158764810744735,
                    0.090901390814577002,
                    0.112271393921492,
                    7.8517163932893803,
                    -21.38901475244873,
                    -10.166921639778831,
                    2.5382808858606096,
                    0.22976871893607057,
                    0.23503921429354691,
                ],
            ],
        );
    }

    #[test]
    fn two_spheres_hooke_matches_liggghts() {
        check(
            two_spheres("model hooke tangential history"),
            [
                [
                    0.0006905826018461309,
                    0.00015783829694718664,
                    1.4841816524154498e-06,
                    -0.09006213629309108,
                    0.063782774161655093,
                    -0.020619787388459859,
                    3.319032245079903,
                    -24.924266900367282,
                    -1.8580656246525813,
                    -2.2913156327563846,
                    -0.21725587422134479,
                    -0.1915905222015484,
                ],
                [
                    0.0091936957871053479,
                    0.0010263932936778895,
                    0.00059907089990707252,
                    0.1823806442139243,
                    0.085272201671639819,
                    0.11290801994970698,
                    7.5805477401655903,
                    -19.37828380492348,
                    -9.2208072528419471,
                    2.2913156327563846,
                    0.21725587422134479,
                    0.1915905222015484,
                ],
            ],
        );
    }
}
