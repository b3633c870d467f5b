//! The batched kernel for primitive walls: a wall's touching particles are
//! collected [`LANES`] at a time and their forces, torques and shear history
//! evaluated by the same straight-line lane loops as the pairs ([`batch`]),
//! with the geometry of `contact::surface::Kinematics::wall` (the wall as a
//! body of infinite mass and radius: `reff = R`, `meff = m`).
//!
//! Scalar, one contact at a time, a wall contact is a chain of dependent
//! divisions and square roots (the distance's inverse, `sqrt(reff dn)`, the
//! damping roots, the shear magnitude); in lanes they run side by side in
//! vector registers. Each lane gives the bits of `ContactModel::wall` for
//! that contact (the same operations in the same order; see the module
//! documentation of [`batch`]).

use super::batch::{self, BatchModel, BlockParams, HeatMode, Inputs, Outputs, Uniform, LANES};
use crate::contact::{ContactModel, MaterialTable, WallContact};

/// Lane buffers for a wall's contacts.
///
/// Aligned to two cache lines: the buffers of the threads sit side by side in one vector,
/// and the lane count and tags each thread writes for every contact must not share a line
/// with the other thread's (they did: with two threads each wall contact cost 1.6 times
/// its one-thread time).
#[repr(align(128))]
pub struct WallLanes {
    inputs: Box<Inputs>,
    outputs: Box<Outputs>,
    /// The caller's tag of each filled lane (its index in the wall's near list).
    tags: [u32; LANES],
    /// Lanes filled.
    n: usize,
}

const _: () = assert!(std::mem::align_of::<WallLanes>() >= 128);

impl Default for WallLanes {
    fn default() -> Self {
        WallLanes {
            inputs: Inputs::boxed(),
            outputs: Outputs::boxed(),
            tags: [0; LANES],
            n: 0,
        }
    }
}

/// The settings of a wall's batched evaluation.
#[derive(Clone, Copy, Debug)]
pub struct WallBatch {
    params: BlockParams,
}

impl WallBatch {
    /// The batched form of `model` with `hist_len` history values per contact, or None
    /// when the model needs the scalar path (the models of [`BatchModel::new`]).
    pub fn new(
        model: &ContactModel,
        hist_len: usize,
        mat: &MaterialTable,
        dt: f64,
        update_history: bool,
    ) -> Option<WallBatch> {
        let m = BatchModel::new(model).filter(|m| m.has_history() == (hist_len == 3))?;
        Some(WallBatch {
            params: BlockParams {
                model: m,
                heat: HeatMode::Off,
                dt,
                update_history,
                frozen: false,
                uniform: Uniform::of(mat, None),
            },
        })
    }
}

/// One evaluated lane: the caller's tag, the contact's overlap, and the force, torque and
/// shear history after the step of the contact.
pub struct WallLane {
    /// What [`WallLanes::push`] was given with the contact.
    pub tag: u32,
    /// The overlap the wall computed.
    pub overlap: f64,
    /// Force on the particle.
    pub force: [f64; 3],
    /// Torque on the particle.
    pub torque: [f64; 3],
    /// Shear history after the step (as before it when the history is not updated).
    pub shear: [f64; 3],
}

impl WallLanes {
    /// Put contact `c` (shear history `shear`, empty without history) into the next lane;
    /// true when the lanes are full (then [`WallLanes::evaluate`] them).
    #[inline(always)]
    pub fn push(
        &mut self,
        b: &WallBatch,
        mat: &MaterialTable,
        tag: u32,
        c: &WallContact,
        shear: &[f64],
    ) -> bool {
        let l = self.n;
        let a = &mut *self.inputs;
        [a.dx[l], a.dy[l], a.dz[l]] = c.delta;
        a.overlap[l] = c.overlap;
        a.radi[l] = c.radius;
        a.massi[l] = c.mass;
        a.vrx[l] = c.v[0] - c.v_wall[0];
        a.vry[l] = c.v[1] - c.v_wall[1];
        a.vrz[l] = c.v[2] - c.v_wall[2];
        [a.wix[l], a.wiy[l], a.wiz[l]] = c.omega;
        if let [sx, sy, sz] = *shear {
            [a.sx[l], a.sy[l], a.sz[l]] = [sx, sy, sz];
        }
        if b.params.uniform.is_none() {
            batch::set_coefficients(a, l, mat, c.typei, c.wall_type);
        }
        self.tags[l] = tag;
        self.n += 1;
        self.n == LANES
    }

    /// Evaluate the filled lanes, give each to `take` in the order they were pushed, and
    /// empty the lanes.
    #[inline(always)]
    pub fn evaluate(&mut self, b: &WallBatch, mut take: impl FnMut(WallLane)) {
        let n = self.n;
        if n == 0 {
            return;
        }
        batch::evaluate_walls(b.params, &self.inputs, &mut self.outputs, n);
        let (a, o) = (&*self.inputs, &*self.outputs);
        for (l, &tag) in self.tags[..n].iter().enumerate() {
            take(WallLane {
                tag,
                overlap: a.overlap[l],
                force: [o.fx[l], o.fy[l], o.fz[l]],
                torque: [o.tix[l], o.tiy[l], o.tiz[l]],
                shear: [o.sx[l], o.sy[l], o.sz[l]],
            });
        }
        self.n = 0;
    }
}
