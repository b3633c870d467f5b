//! `fix ID group freeze`: zero force and torque on the group after all other
//! forces, so the particles keep their velocity (usually zero). In contacts a
//! frozen particle acts as infinitely heavy (effective mass = the other
//! particle's), as in LIGGGHTS. The global vector `f_ID[1..3]` is the force
//! the group received before it was zeroed (summed over the group).

use super::{Fix, FixHeader, Hooks};
use crate::error::Result;
use crate::script::Args;
use crate::world::World;

/// Freezes its group.
pub struct Freeze {
    header: FixHeader,
    force: [f64; 3],
}

/// `fix ID group freeze`.
pub fn create(w: &mut World, header: FixHeader, args: &mut Args) -> Result<Box<dyn Fix>> {
    args.finish()?;
    w.frozen_bits |= header.group;
    Ok(Box::new(Freeze {
        header,
        force: [0.0; 3],
    }))
}

impl Fix for Freeze {
    fn header(&self) -> &FixHeader {
        &self.header
    }
    fn hooks(&self) -> Hooks {
        Hooks::POST_FORCE
    }
    fn post_force(&mut self, w: &mut World) {
        let p = &mut w.particles;
        let g = self.header.group;
        self.force = [0.0; 3];
        for i in 0..p.nlocal {
            if p.mask[i] & g != 0 {
                for d in 0..3 {
                    self.force[d] += p.f[i][d];
                }
                p.f[i] = [0.0; 3];
                p.torque[i] = [0.0; 3];
            }
        }
    }
    fn vector(&self, _w: &World, index: usize) -> Option<f64> {
        (1..=3).contains(&index).then(|| self.force[index - 1])
    }
    fn remove(&mut self, w: &mut World) {
        w.frozen_bits &= !self.header.group;
    }
}
