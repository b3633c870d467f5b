//! The batched pair kernel: the contact pass for the most used model,
//! `model hertz tangential history|no_history|off` (no cohesion, no rolling
//! friction), evaluated a block of [`LANES`] touching pairs at a time so that
//! the arithmetic runs in SIMD registers.
//!
//! A block is filled by a scalar *gather* (positions, the contact test, and
//! the per-pair inputs copied into lane arrays, so only touching pairs take a
//! lane), evaluated by straight-line loops over the lanes with every branch
//! written as a select (which the compiler turns into vector code), and then
//! *scattered*: the caller adds the lanes to the particles in list order.
//!
//! The equations are those of the scalar path ([`crate::contact`]: surface
//! geometry, [`crate::contact::hertz`], [`crate::contact::tangential`]; heat
//! from [`crate::heat`]) with the same operations in the same order. IEEE
//! addition, multiplication, division and square root round the same way in
//! a vector lane as in a scalar register, and Rust never fuses a multiply and
//! an add on its own, so every lane is bit-identical to the scalar evaluation
//! of that pair (`tests` below check it over random contacts, including
//! sliding, frozen and non-conducting pairs).
//!
//! The lane loops run through [`crate::simd::vectorised`]: compiled for AVX-512
//! or AVX2 when the CPU has them.

use crate::contact::tangential::coulomb_limit;
use crate::contact::{
    CohesionKind, ContactModel, MaterialTable, NormalKind, RollingKind, TangentialKind,
};
use crate::heat::{
    conductivity_factor, overlap_area, projection_area, scaled_distance, AreaMode, Conduction,
};

/// Touching pairs evaluated together (a power of two: the gather masks lane indices with it).
pub const LANES: usize = 64;
const _: () = assert!(LANES.is_power_of_two());

/// Which tangential model the batch evaluates.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
enum Tangential {
    Off,
    NoHistory,
    History,
}

/// The model variants the batched kernel covers.
#[derive(Clone, Copy, Debug)]
pub struct BatchModel {
    tangential: Tangential,
    damping: bool,
    limit_force: bool,
}

impl BatchModel {
    /// The batched form of `m`, or None when `m` needs the general path.
    pub fn new(m: &ContactModel) -> Option<BatchModel> {
        if m.normal != NormalKind::Hertz
            || m.cohesion != CohesionKind::Off
            || m.rolling != RollingKind::Off
        {
            return None;
        }
        let tangential = match m.tangential {
            TangentialKind::Off => Tangential::Off,
            TangentialKind::NoHistory => Tangential::NoHistory,
            TangentialKind::History => Tangential::History,
        };
        Some(BatchModel {
            tangential,
            damping: m.options.tangential_damping,
            limit_force: m.options.limit_force,
        })
    }

    /// Whether pairs carry three values of shear history.
    pub fn has_history(&self) -> bool {
        self.tangential == Tangential::History
    }
}

/// The per-lane inputs of a block.
///
/// Aligned to two cache lines (and so is [`Outputs`]): every lane array then starts on a
/// line, so a vector load never straddles two, and the buffers of two threads never share
/// a line (boxed without it, the end of one thread's buffer and the start of the other's
/// could share one, written for every pair by both: the two-thread step ran at about
/// 1.3 times one thread's speed in the runs where the allocator placed them so).
#[repr(C, align(128))]
pub struct Inputs {
    pub dx: [f64; LANES],
    pub dy: [f64; LANES],
    pub dz: [f64; LANES],
    pub radi: [f64; LANES],
    pub radj: [f64; LANES],
    pub massi: [f64; LANES],
    pub massj: [f64; LANES],
    /// 1.0 when a particle of the pair is frozen (then `mfrozen` is the effective mass).
    pub frozen: [f64; LANES],
    pub mfrozen: [f64; LANES],
    /// `v_i - v_j`.
    pub vrx: [f64; LANES],
    pub vry: [f64; LANES],
    pub vrz: [f64; LANES],
    pub wix: [f64; LANES],
    pub wiy: [f64; LANES],
    pub wiz: [f64; LANES],
    pub wjx: [f64; LANES],
    pub wjy: [f64; LANES],
    pub wjz: [f64; LANES],
    /// Wall lanes only: the overlap the wall computed (`radi` is the particle's radius,
    /// `massi` its mass, `vr` its velocity less the wall's, `wi` its angular velocity).
    pub overlap: [f64; LANES],
    /// Shear history before the step.
    pub sx: [f64; LANES],
    pub sy: [f64; LANES],
    pub sz: [f64; LANES],
    /// Coefficients of the pair's types.
    pub two_y: [f64; LANES],
    pub eight_g: [f64; LANES],
    pub four_thirds_y: [f64; LANES],
    pub hertz_damp: [f64; LANES],
    pub friction: [f64; LANES],
    /// Heat: `T_j - T_i`, conductivity factor `4 ki kj / (ki + kj)` and area factor.
    pub dtemp: [f64; LANES],
    pub factor: [f64; LANES],
    pub area_factor: [f64; LANES],
}

impl Inputs {
    /// Give every lane radius `r` and mass `m` on both sides (see
    /// `contact_pass::same_size`: the gather then leaves them as they are).
    pub fn fill_sizes(&mut self, r: f64, m: f64) {
        self.radi.fill(r);
        self.radj.fill(r);
        self.massi.fill(m);
        self.massj.fill(m);
    }
}

const _: () = assert!(std::mem::align_of::<Inputs>() >= 128);
const _: () = assert!(std::mem::align_of::<Outputs>() >= 128);

/// The per-lane results of a block (aligned as [`Inputs`]).
#[repr(C, align(128))]
pub struct Outputs {
    pub fx: [f64; LANES],
    pub fy: [f64; LANES],
    pub fz: [f64; LANES],
    pub tix: [f64; LANES],
    pub tiy: [f64; LANES],
    pub tiz: [f64; LANES],
    pub tjx: [f64; LANES],
    pub tjy: [f64; LANES],
    pub tjz: [f64; LANES],
    /// Shear history after the step.
    pub sx: [f64; LANES],
    pub sy: [f64; LANES],
    pub sz: [f64; LANES],
    /// Heat flow into i, contact area, conductance.
    pub heat: [f64; LANES],
    pub area: [f64; LANES],
    pub conductance: [f64; LANES],
    /// Centre distance.
    pub r: [f64; LANES],
    /// Sliding lanes (1.0: the Coulomb limit applies; finished by [`Outputs::finish_sliding`]),
    /// and what finishing them needs: normal force vector, unit normal, contact radii,
    /// tangential stiffness, friction limit and elastic tangential force.
    pub sliding: [f64; LANES],
    pub fnx: [f64; LANES],
    pub fny: [f64; LANES],
    pub fnz: [f64; LANES],
    pub enx: [f64; LANES],
    pub eny: [f64; LANES],
    pub enz: [f64; LANES],
    pub cri: [f64; LANES],
    pub crj: [f64; LANES],
    pub kt: [f64; LANES],
    pub ft_friction: [f64; LANES],
    pub ft_shear: [f64; LANES],
    pub shrmag: [f64; LANES],
}

const ZERO: [f64; LANES] = [0.0; LANES];

impl Inputs {
    /// A block of zeros (boxed: it is about 16 KB).
    pub fn boxed() -> Box<Inputs> {
        Box::new(Inputs {
            dx: ZERO,
            dy: ZERO,
            dz: ZERO,
            radi: ZERO,
            radj: ZERO,
            massi: ZERO,
            massj: ZERO,
            frozen: ZERO,
            mfrozen: ZERO,
            vrx: ZERO,
            vry: ZERO,
            vrz: ZERO,
            wix: ZERO,
            wiy: ZERO,
            wiz: ZERO,
            wjx: ZERO,
            wjy: ZERO,
            wjz: ZERO,
            overlap: ZERO,
            sx: ZERO,
            sy: ZERO,
            sz: ZERO,
            two_y: ZERO,
            eight_g: ZERO,
            four_thirds_y: ZERO,
            hertz_damp: ZERO,
            friction: ZERO,
            dtemp: ZERO,
            factor: ZERO,
            area_factor: ZERO,
        })
    }
}

impl Outputs {
    /// A block of zeros (boxed).
    pub fn boxed() -> Box<Outputs> {
        Box::new(Outputs {
            fx: ZERO,
            fy: ZERO,
            fz: ZERO,
            tix: ZERO,
            tiy: ZERO,
            tiz: ZERO,
            tjx: ZERO,
            tjy: ZERO,
            tjz: ZERO,
            sx: ZERO,
            sy: ZERO,
            sz: ZERO,
            heat: ZERO,
            area: ZERO,
            conductance: ZERO,
            r: ZERO,
            sliding: ZERO,
            fnx: ZERO,
            fny: ZERO,
            fnz: ZERO,
            enx: ZERO,
            eny: ZERO,
            enz: ZERO,
            cri: ZERO,
            crj: ZERO,
            kt: ZERO,
            ft_friction: ZERO,
            ft_shear: ZERO,
            shrmag: ZERO,
        })
    }
}

/// What the heat part of a block computes.
#[derive(Clone, Copy, Debug)]
pub enum HeatMode {
    /// No conduction in this pass.
    Off,
    /// Overlap area from the centre distance.
    Overlap,
    /// Overlap area from the overlap scaled by the area factor.
    OverlapScaled,
    /// `pi min(ri, rj)^2`.
    Projection,
    /// A given area.
    Constant(f64),
}

impl HeatMode {
    /// The mode of a conduction model (`Off` when there is none).
    pub fn of(cond: Option<&Conduction>) -> HeatMode {
        match cond.map(|c| (c.area, c.area_factor.is_some())) {
            None => HeatMode::Off,
            Some((AreaMode::Overlap, false)) => HeatMode::Overlap,
            Some((AreaMode::Overlap, true)) => HeatMode::OverlapScaled,
            Some((AreaMode::Projection, _)) => HeatMode::Projection,
            Some((AreaMode::Constant(a), _)) => HeatMode::Constant(a),
        }
    }
}

/// Coefficients that are the same for every lane (one atom type), or None.
#[derive(Clone, Copy, Debug)]
pub struct Uniform {
    pub two_y: f64,
    pub eight_g: f64,
    pub four_thirds_y: f64,
    pub hertz_damp: f64,
    pub friction: f64,
    pub factor: f64,
    pub area_factor: f64,
}

impl Uniform {
    /// The coefficients of a one-type system (conductivity factor and area factor from the
    /// heat model, when there is one).
    pub fn of(mat: &MaterialTable, cond: Option<&Conduction>) -> Option<Uniform> {
        if mat.ntypes() != 1 {
            return None;
        }
        let c = mat.get(0, 0);
        let (factor, area_factor) = match cond {
            Some(h) => (
                conductivity_factor(h.conductivity[0], h.conductivity[0]),
                h.area_factor.as_ref().map_or(0.0, |f| f[0]),
            ),
            None => (0.0, 0.0),
        };
        Some(Uniform {
            two_y: c.two_y,
            eight_g: c.eight_g,
            four_thirds_y: c.four_thirds_y,
            hertz_damp: c.hertz_damp,
            friction: c.friction,
            factor,
            area_factor,
        })
    }
}

/// Per-block settings that are the same for every lane.
#[derive(Clone, Copy, Debug)]
pub struct BlockParams {
    pub model: BatchModel,
    pub heat: HeatMode,
    pub dt: f64,
    pub update_history: bool,
    /// Whether a particle can be frozen (a freeze fix exists); when not, the lanes'
    /// `frozen` and `mfrozen` inputs are neither gathered nor read.
    pub frozen: bool,
    /// One-type coefficients (then the per-lane coefficient arrays are not read).
    pub uniform: Option<Uniform>,
}

/// Copy the coefficients of 0-based types `ti`, `tj` into lane `l` (not needed with
/// [`BlockParams::uniform`]).
#[inline(always)]
pub fn set_coefficients(a: &mut Inputs, l: usize, mat: &MaterialTable, ti: usize, tj: usize) {
    let c = mat.get(ti, tj);
    a.two_y[l] = c.two_y;
    a.eight_g[l] = c.eight_g;
    a.four_thirds_y[l] = c.four_thirds_y;
    a.hertz_damp[l] = c.hertz_damp;
    a.friction[l] = c.friction;
}

/// Evaluate the first `n` lanes of `a` into `o` (in whole vectors: lanes past `n`
/// compute garbage, unused), sliding lanes included.
pub fn evaluate(p: BlockParams, a: &Inputs, o: &mut Outputs, n: usize) {
    crate::simd::vectorised(
        #[inline(always)]
        || evaluate_lanes(p, a, o),
    );
    if p.model.has_history() {
        o.finish_sliding_lanes(n, p.update_history);
    }
}

/// [`evaluate`] for wall lanes (see [`Inputs::overlap`]): forces and torques on the
/// particle, no heat.
pub fn evaluate_walls(p: BlockParams, a: &Inputs, o: &mut Outputs, n: usize) {
    crate::simd::vectorised(
        #[inline(always)]
        || forces_of::<true>(p, a, o),
    );
    if p.model.has_history() {
        o.finish_sliding_lanes(n, p.update_history);
    }
}

/// [`forces`] with the constants of `p` (`WALL`: wall lanes).
#[inline(always)]
fn forces_of<const WALL: bool>(p: BlockParams, a: &Inputs, o: &mut Outputs) {
    match (p.uniform, p.model.tangential, p.update_history) {
        (Some(u), Tangential::History, true) => forces::<true, true, true, WALL>(p, u, a, o),
        (Some(u), Tangential::History, false) => forces::<true, true, false, WALL>(p, u, a, o),
        (Some(u), _, _) => forces::<true, false, false, WALL>(p, u, a, o),
        (None, Tangential::History, true) => forces::<false, true, true, WALL>(p, NO_UNIFORM, a, o),
        (None, Tangential::History, false) => {
            forces::<false, true, false, WALL>(p, NO_UNIFORM, a, o)
        }
        (None, _, _) => forces::<false, false, false, WALL>(p, NO_UNIFORM, a, o),
    }
}

#[inline(always)]
fn evaluate_lanes(p: BlockParams, a: &Inputs, o: &mut Outputs) {
    forces_of::<false>(p, a, o);
    let u = p.uniform.unwrap_or(NO_UNIFORM);
    match (p.heat, p.uniform.is_some()) {
        (HeatMode::Off, _) => {}
        (HeatMode::Overlap, true) => heat::<true, 0>(u, a, o, 0.0),
        (HeatMode::Overlap, false) => heat::<false, 0>(u, a, o, 0.0),
        (HeatMode::OverlapScaled, true) => heat::<true, 1>(u, a, o, 0.0),
        (HeatMode::OverlapScaled, false) => heat::<false, 1>(u, a, o, 0.0),
        (HeatMode::Projection, true) => heat::<true, 2>(u, a, o, 0.0),
        (HeatMode::Projection, false) => heat::<false, 2>(u, a, o, 0.0),
        (HeatMode::Constant(c), true) => heat::<true, 3>(u, a, o, c),
        (HeatMode::Constant(c), false) => heat::<false, 3>(u, a, o, c),
    }
}

const NO_UNIFORM: Uniform = Uniform {
    two_y: 0.0,
    eight_g: 0.0,
    four_thirds_y: 0.0,
    hertz_damp: 0.0,
    friction: 0.0,
    factor: 0.0,
    area_factor: 0.0,
};

/// Lane `l` of `arr`, or `u` when the coefficients are uniform.
macro_rules! coef {
    ($uniform:expr, $u:expr, $arr:expr, $l:expr) => {
        if $uniform {
            $u
        } else {
            $arr[$l]
        }
    };
}

/// The surface geometry and motion of a lane (as `contact::surface::Kinematics`).
#[derive(Clone, Copy)]
struct Geometry {
    r: f64,
    en: [f64; 3],
    vn: f64,
    vtr: [f64; 3],
    deltan: f64,
    cri: f64,
    crj: f64,
    reff: f64,
    meff: f64,
}

/// The arms and masses of a lane's contact: overlap `deltan`, torque arms `cri`, `crj`,
/// effective radius and mass.
#[derive(Clone, Copy)]
struct Arms {
    deltan: f64,
    cri: f64,
    crj: f64,
    reff: f64,
    meff: f64,
}

/// The geometry of a lane at centre offset `d` (length `r`, `rinv = 1 / r`), relative
/// velocity `vr` and weighted angular velocity `wsum` (`cri wi + crj wj`), as
/// `Kinematics`: `en = d / r`, `wr = wsum / r`, `vn = vr . en`, the tangential velocity
/// at the contact point `vt - d x wr` with `vt = vr - vn en`.
#[inline(always)]
fn geometry(d: [f64; 3], r: f64, rinv: f64, vr: [f64; 3], wsum: [f64; 3], m: Arms) -> Geometry {
    let [dx, dy, dz] = d;
    let [enx, eny, enz] = [dx * rinv, dy * rinv, dz * rinv];
    let [wrx, wry, wrz] = [wsum[0] * rinv, wsum[1] * rinv, wsum[2] * rinv];
    let [vrx, vry, vrz] = vr;
    let vn = vrx * enx + vry * eny + vrz * enz;
    let (vtx, vty, vtz) = (vrx - vn * enx, vry - vn * eny, vrz - vn * enz);
    Geometry {
        r,
        en: [enx, eny, enz],
        vn,
        vtr: [
            vtx - (dz * wry - dy * wrz),
            vty - (dx * wrz - dz * wrx),
            vtz - (dy * wrx - dx * wry),
        ],
        deltan: m.deltan,
        cri: m.cri,
        crj: m.crj,
        reff: m.reff,
        meff: m.meff,
    }
}

/// A pair lane's geometry (`Kinematics::pair`, the same operations in the same order).
#[inline(always)]
fn pair_geometry(p: &BlockParams, a: &Inputs, l: usize) -> Geometry {
    let d = [a.dx[l], a.dy[l], a.dz[l]];
    // as in the contact test (kernel::test): the same operations, so the same bits
    let rsq = d[0] * d[0] + d[1] * d[1] + d[2] * d[2];
    let r = rsq.sqrt();
    let rinv = 1.0 / r;
    let (mi, mj) = (a.massi[l], a.massj[l]);
    let meff_free = mi * mj / (mi + mj);
    let meff = if p.frozen && a.frozen[l] != 0.0 {
        a.mfrozen[l]
    } else {
        meff_free
    };
    let (radi, radj) = (a.radi[l], a.radj[l]);
    let deltan = (radi + radj) - r;
    let cri = radi - 0.5 * deltan;
    let crj = radj - 0.5 * deltan;
    let wsum = [
        cri * a.wix[l] + crj * a.wjx[l],
        cri * a.wiy[l] + crj * a.wjy[l],
        cri * a.wiz[l] + crj * a.wjz[l],
    ];
    let reff = radi * radj / (radi + radj);
    let vr = [a.vrx[l], a.vry[l], a.vrz[l]];
    geometry(
        d,
        r,
        rinv,
        vr,
        wsum,
        Arms {
            deltan,
            cri,
            crj,
            reff,
            meff,
        },
    )
}

/// A wall lane's geometry (`Kinematics::wall`: the distance `r = R - overlap`, the overlap
/// again as `R - r`, the torque arm from the wall's overlap; reff = R, meff = m).
#[inline(always)]
fn wall_geometry(a: &Inputs, l: usize) -> Geometry {
    let (radius, overlap) = (a.radi[l], a.overlap[l]);
    let r = radius - overlap;
    let rinv = 1.0 / r;
    let cri = radius - 0.5 * overlap;
    let wsum = [cri * a.wix[l], cri * a.wiy[l], cri * a.wiz[l]];
    let arms = Arms {
        deltan: radius - r,
        cri,
        crj: 0.0,
        reff: radius,
        meff: a.massi[l],
    };
    let (d, vr) = ([a.dx[l], a.dy[l], a.dz[l]], [a.vrx[l], a.vry[l], a.vrz[l]]);
    geometry(d, r, rinv, vr, wsum, arms)
}

/// Normal and tangential forces and torques of every lane.
///
/// `UNIFORM`: coefficients from `u`; `HISTORY`: tangential history (else `no_history` or
/// `off`, by `p.model`); `UPDATE`: update the shear history (false in the setup pass);
/// `WALL`: wall lanes (the second body is the wall; its torque is not used).
/// A lane whose elastic tangential force exceeds the Coulomb limit is marked `sliding`
/// and left with the force of a sticking contact: [`Outputs::finish_sliding`] completes it.
#[inline(always)]
fn forces<const UNIFORM: bool, const HISTORY: bool, const UPDATE: bool, const WALL: bool>(
    p: BlockParams,
    u: Uniform,
    a: &Inputs,
    o: &mut Outputs,
) {
    let dt = p.dt;
    let damping = p.model.damping;
    let limit = p.model.limit_force;
    let no_history = p.model.tangential == Tangential::NoHistory;
    let tangential_off = p.model.tangential == Tangential::Off;
    for l in 0..LANES {
        let g = if WALL {
            wall_geometry(a, l)
        } else {
            pair_geometry(&p, a, l)
        };
        let Geometry {
            r,
            en: [enx, eny, enz],
            vn,
            vtr: [vtrx, vtry, vtrz],
            deltan,
            cri,
            crj,
            reff,
            meff,
        } = g;

        // Hertz normal force (contact::hertz::normal)
        let hertz_damp = coef!(UNIFORM, u.hertz_damp, a.hertz_damp, l);
        let sqrtval = (reff * deltan).sqrt();
        let sn = coef!(UNIFORM, u.two_y, a.two_y, l) * sqrtval;
        let st = coef!(UNIFORM, u.eight_g, a.eight_g, l) * sqrtval;
        let kn = coef!(UNIFORM, u.four_thirds_y, a.four_thirds_y, l) * sqrtval;
        let kt = st;
        let gamman = hertz_damp * (sn * meff).sqrt();
        let gammat = if damping {
            hertz_damp * (st * meff).sqrt()
        } else {
            0.0
        };
        let fn_damping = -gamman * vn;
        let fn_contact = kn * deltan;
        let mut fn_ = fn_damping + fn_contact;
        if limit && fn_ < 0.0 {
            fn_ = 0.0;
        }
        let fnx = 0.0 + fn_ * enx;
        let fny = 0.0 + fn_ * eny;
        let fnz = 0.0 + fn_ * enz;
        let friction = coef!(UNIFORM, u.friction, a.friction, l);

        // tangential force (contact::tangential); sliding lanes are finished later
        let (ftx, fty, ftz);
        if HISTORY {
            let (mut sx, mut sy, mut sz) = (a.sx[l], a.sy[l], a.sz[l]);
            if UPDATE {
                sx += vtrx * dt;
                sy += vtry * dt;
                sz += vtrz * dt;
                let rsht = sx * enx + sy * eny + sz * enz;
                sx -= rsht * enx;
                sy -= rsht * eny;
                sz -= rsht * enz;
            }
            let shrmag = (sx * sx + sy * sy + sz * sz).sqrt();
            let ft_shear = kt * shrmag;
            let ft_friction = friction * fn_.abs();
            o.sliding[l] = if ft_shear > ft_friction { 1.0 } else { 0.0 };
            ftx = -(kt * sx) - gammat * vtrx;
            fty = -(kt * sy) - gammat * vtry;
            ftz = -(kt * sz) - gammat * vtrz;
            o.sx[l] = sx;
            o.sy[l] = sy;
            o.sz[l] = sz;
            o.fnx[l] = fnx;
            o.fny[l] = fny;
            o.fnz[l] = fnz;
            o.enx[l] = enx;
            o.eny[l] = eny;
            o.enz[l] = enz;
            o.cri[l] = cri;
            o.crj[l] = crj;
            o.kt[l] = kt;
            o.ft_friction[l] = ft_friction;
            o.ft_shear[l] = ft_shear;
            o.shrmag[l] = shrmag;
        } else if no_history {
            let vrel = (vtrx * vtrx + vtry * vtry + vtrz * vtrz).sqrt();
            let ft_friction = friction * fn_.abs();
            let gamma = if ft_friction < gammat * vrel {
                ft_friction / vrel
            } else {
                gammat
            };
            ftx = -gamma * vtrx;
            fty = -gamma * vtry;
            ftz = -gamma * vtrz;
        } else {
            ftx = 0.0;
            fty = 0.0;
            ftz = 0.0;
        }
        o.r[l] = r;
        if tangential_off {
            o.fx[l] = fnx;
            o.fy[l] = fny;
            o.fz[l] = fnz;
            o.tix[l] = 0.0;
            o.tiy[l] = 0.0;
            o.tiz[l] = 0.0;
            o.tjx[l] = 0.0;
            o.tjy[l] = 0.0;
            o.tjz[l] = 0.0;
        } else {
            o.set_tangential(
                l,
                [fnx, fny, fnz],
                [enx, eny, enz],
                cri,
                crj,
                [ftx, fty, ftz],
            );
        }
    }
}

impl Outputs {
    /// Total force and the torques of lane `l` from its normal force `fnv` and tangential
    /// force `ft` (torque `-c (en x ft)` on each particle).
    #[inline(always)]
    fn set_tangential(
        &mut self,
        l: usize,
        fnv: [f64; 3],
        en: [f64; 3],
        cri: f64,
        crj: f64,
        ft: [f64; 3],
    ) {
        self.fx[l] = fnv[0] + ft[0];
        self.fy[l] = fnv[1] + ft[1];
        self.fz[l] = fnv[2] + ft[2];
        let [enx, eny, enz] = en;
        let torx = eny * ft[2] - enz * ft[1];
        let tory = enz * ft[0] - enx * ft[2];
        let torz = enx * ft[1] - eny * ft[0];
        self.tix[l] = 0.0 + -cri * torx;
        self.tiy[l] = 0.0 + -cri * tory;
        self.tiz[l] = 0.0 + -cri * torz;
        self.tjx[l] = 0.0 + -crj * torx;
        self.tjy[l] = 0.0 + -crj * tory;
        self.tjz[l] = 0.0 + -crj * torz;
    }

    /// [`Outputs::finish_sliding`] for every sliding lane of the first `n`, in lane order.
    ///
    /// Few lanes slide (one in 25 in the 10k benchmark bed): the lanes' flags are turned
    /// into one bit per lane in vector registers (`simd::vectorised`), and only the set bits
    /// are visited (a test and a branch for each lane were 2 % of the step's instructions).
    pub fn finish_sliding_lanes(&mut self, n: usize, update_history: bool) {
        const _: () = assert!(LANES <= 64);
        let sliding = &self.sliding;
        let mut mask = crate::simd::vectorised(
            #[inline(always)]
            || {
                sliding
                    .iter()
                    .enumerate()
                    .fold(0u64, |m, (l, &s)| m | (u64::from(s != 0.0) << l))
            },
        );
        if n < 64 {
            mask &= (1u64 << n) - 1;
        }
        while mask != 0 {
            let l = mask.trailing_zeros() as usize;
            mask &= mask - 1;
            self.finish_sliding(l, update_history);
        }
    }

    /// Finish a sliding lane (tangential history): the tangential force is cut back to
    /// the Coulomb limit and, when updating, the shear history to match it.
    #[inline(never)]
    fn finish_sliding(&mut self, l: usize, update: bool) {
        let mut shear = [self.sx[l], self.sy[l], self.sz[l]];
        let ft = coulomb_limit(
            self.kt[l],
            &mut shear,
            self.shrmag[l],
            self.ft_friction[l],
            self.ft_shear[l],
            update,
        );
        [self.sx[l], self.sy[l], self.sz[l]] = shear;
        let fnv = [self.fnx[l], self.fny[l], self.fnz[l]];
        let en = [self.enx[l], self.eny[l], self.enz[l]];
        self.set_tangential(l, fnv, en, self.cri[l], self.crj[l], ft);
    }
}

/// Contact area, conductance and heat flow of every lane (crate::heat).
///
/// `MODE`: 0 overlap, 1 overlap with the area factor, 2 projection, 3 constant `area`.
#[inline(always)]
fn heat<const UNIFORM: bool, const MODE: u8>(
    u: Uniform,
    a: &Inputs,
    o: &mut Outputs,
    constant: f64,
) {
    for l in 0..LANES {
        let (ri, rj) = (a.radi[l], a.radj[l]);
        let area = match MODE {
            0 => overlap_area(o.r[l], ri, rj),
            1 => {
                let factor = coef!(UNIFORM, u.area_factor, a.area_factor, l);
                overlap_area(scaled_distance(o.r[l], ri, rj, factor), ri, rj)
            }
            2 => projection_area(ri, rj),
            _ => constant,
        };
        let hc = coef!(UNIFORM, u.factor, a.factor, l) * area.sqrt();
        o.heat[l] = hc * a.dtemp[l];
        o.area[l] = area;
        o.conductance[l] = hc;
    }
}
