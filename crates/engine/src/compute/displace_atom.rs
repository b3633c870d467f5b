//! `compute ID group displace/atom`: each particle's displacement from where it was
//! when the compute was defined, a per-particle array of 4 (`c_ID[1]` .. `c_ID[4]`).
//!
//! As LIGGGHTS 3.8.0 (`ComputeDisplaceAtom` with its `fix STORE`): at the
//! definition, each particle of the group stores its unwrapped position
//! `u0 = x + n L` (image count `n`, box length `L`), the others 0. Then
//!
//! ```text
//! d = (x + n L) - u0,   c_ID[1..3] = dx dy dz,   c_ID[4] = sqrt(dx dx + dy dy + dz dz)
//! ```
//!
//! for the particles of the group, 0 for the others.
//!
//! The stored positions are a particle column (`_ID_COMPUTE_STORE`, 3 values,
//! [`store`]): they follow the particles through sorting, deletion and ID
//! compression, and are written to restart files. A compute defined with the
//! same ID after `read_restart` takes them from the file instead of storing
//! the current positions, as LIGGGHTS's `fix STORE` does (`restart_reset`).
//! Particles created after the definition (insertion, `create_atoms`) store 0,
//! so their displacement is their unwrapped position: what LIGGGHTS gives them
//! in memory it has not used before (where its arrays reuse the slots of deleted
//! atoms it gives the stale values left there; granroast does not copy that).
//! `uncompute` drops the stored positions ([`forget`]).

use super::com::{box_lengths, centre_of_mass, group_mass, unwrapped};
use super::{Compute, ComputeHeader};
use crate::error::Result;
use crate::particles::{PropId, PropSpec};
use crate::script::Args;
use crate::simulation::Simulation;
use crate::world::World;

/// Name of the column holding compute `id`'s stored positions (LIGGGHTS's fix ID).
pub(crate) fn store_name(id: &str) -> String {
    format!("_{id}_COMPUTE_STORE")
}

/// Name a forgotten store takes (never looked up).
const FORGOTTEN: &str = "_uncomputed_COMPUTE_STORE";

/// The column of compute `id`'s stored positions. If the particles already hold it (read
/// from a restart file) its values are kept; else the owned particles of `group` store
/// their unwrapped positions, minus the group's centre of mass when `minus_com` (msd's
/// `com yes`), and the others 0.
pub(crate) fn store(w: &mut World, id: &str, group: u32, minus_com: bool) -> PropId {
    let name = store_name(id);
    let restored = w.particles.find(&name).is_some();
    let col = w.particles.register(PropSpec {
        name,
        width: 3,
        default: 0.0,
        forward: false,
        reverse: false,
    });
    if restored {
        return col;
    }
    let lens = box_lengths(w);
    let cm = if minus_com {
        centre_of_mass(w, group, group_mass(w, group))
    } else {
        [0.0; 3]
    };
    let n = w.particles.nlocal;
    let mut stored = vec![0.0; 3 * n];
    for i in 0..n {
        if w.particles.mask[i] & group != 0 {
            let u = unwrapped(w, &lens, i);
            for d in 0..3 {
                stored[3 * i + d] = if minus_com { u[d] - cm[d] } else { u[d] };
            }
        }
    }
    w.particles.values_mut(col)[..3 * n].copy_from_slice(&stored);
    col
}

/// On `uncompute` ([`Compute::remove`]): the stored positions of compute `id` (displace/atom, msd) are
/// no longer its own, so a compute defined again with that ID stores new ones (LIGGGHTS
/// deletes the compute's fix STORE). The column stays (other columns keep their handles)
/// under a name nothing looks up.
pub fn forget(w: &mut World, id: &str) {
    if let Some(col) = w.particles.find(&store_name(id)) {
        w.particles.extra[col.0].spec.name = FORGOTTEN.to_string();
    }
}

/// Displacements since the definition.
pub struct DisplaceAtom {
    header: ComputeHeader,
    store: PropId,
}

/// `compute ID group displace/atom` (no further arguments).
pub fn create(
    sim: &mut Simulation,
    header: ComputeHeader,
    args: &mut Args,
) -> Result<Box<dyn Compute>> {
    args.finish()?;
    let store = store(&mut sim.world, &header.id, header.group, false);
    Ok(Box::new(DisplaceAtom { header, store }))
}

impl Compute for DisplaceAtom {
    fn header(&self) -> &ComputeHeader {
        &self.header
    }
    /// Its stored positions go with it (LIGGGHTS deletes the compute's fix STORE).
    fn remove(&mut self, w: &mut World) {
        forget(w, &self.header.id);
    }
    fn per_particle(
        &self,
        sim: &Simulation,
        col: usize,
    ) -> Option<std::result::Result<Vec<f64>, String>> {
        if !(1..=4).contains(&col) {
            return None;
        }
        let w = &sim.world;
        let p = &w.particles;
        let lens = box_lengths(w);
        let stored = p.values(self.store);
        let values = (0..p.nlocal)
            .map(|i| {
                if p.mask[i] & self.header.group == 0 {
                    return 0.0;
                }
                let u = unwrapped(w, &lens, i);
                let d = [
                    u[0] - stored[3 * i],
                    u[1] - stored[3 * i + 1],
                    u[2] - stored[3 * i + 2],
                ];
                match col {
                    4 => (d[0] * d[0] + d[1] * d[1] + d[2] * d[2]).sqrt(),
                    c => d[c - 1],
                }
            })
            .collect();
        Some(Ok(values))
    }
}
