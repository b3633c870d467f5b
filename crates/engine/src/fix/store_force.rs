//! `fix ID group store/force`: each particle's force as it stands when this fix's turn
//! comes in `post_force` (fixes run in definition order, so the force of the contacts and
//! of the fixes defined before it), as a per-particle array of 3 (`f_ID[1]`..`f_ID[3]`);
//! 0 for particles outside the group. As LIGGGHTS 3.8.0: the values are taken at each
//! step's `post_force` and in the set-up of each run, and are 0 before the first run.
//!
//! A particle inserted later holds 0 until the next `post_force`, as in LIGGGHTS; the
//! values travel with the particles (LIGGGHTS keeps them by storage index, which is the
//! same at every output since they are taken again each step).

use super::{Fix, FixHeader, Hooks, PerParticle};
use crate::error::Result;
use crate::particles::{PropId, PropSpec};
use crate::script::Args;
use crate::world::World;

/// Stores forces.
pub struct StoreForce {
    header: FixHeader,
    col: PropId,
}

/// `fix ID group store/force` (no arguments).
pub fn create(w: &mut World, header: FixHeader, args: &mut Args) -> Result<Box<dyn Fix>> {
    args.finish()?;
    let col = w.particles.register(PropSpec {
        name: format!("_store_force_{}", header.id),
        width: 3,
        default: 0.0,
        forward: false,
        reverse: false,
    });
    w.particles.values_mut(col).fill(0.0);
    Ok(Box::new(StoreForce { header, col }))
}

impl Fix for StoreForce {
    fn header(&self) -> &FixHeader {
        &self.header
    }
    fn hooks(&self) -> Hooks {
        Hooks::POST_FORCE
    }
    fn post_force(&mut self, w: &mut World) {
        let n = w.particles.nlocal;
        let group = self.header.group;
        let p = &mut w.particles;
        let data = &mut p.extra[self.col.0].data[..n * 3];
        for (i, out) in data.chunks_exact_mut(3).enumerate() {
            let v = if p.mask[i] & group != 0 {
                p.f[i]
            } else {
                [0.0; 3]
            };
            out.copy_from_slice(&v);
        }
    }
    fn per_particle(&self) -> Option<PerParticle> {
        Some(PerParticle::Column(self.col, 3))
    }
    fn remove(&mut self, w: &mut World) {
        w.particles
            .retire(self.col, format!("_unfixed_store_force_{}", self.header.id));
    }
}
