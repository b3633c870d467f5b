//! The walls' near particles, listed at each neighbor build.
//!
//! Only the particles of a wall's group within `radius + skin` of it at a build
//! can touch it before the next build (no particle moves more than half the
//! skin in between), so each wall keeps their indices, in index order, and
//! computes contacts for them alone. The lists are made for all the walls of a
//! call at once, in one look through the particles, on the threads (each over
//! its range of the contact pass's ranges), and joined in range order: the
//! same lists as one look per wall through all particles, which took about
//! 160-200 us a build on the main thread for the bench bed's five walls
//! (10 648 particles) while the other thread waited, a twentieth of a rebuild.

use super::group::PerWall;
use super::WallGran;
use crate::parallel::{range_bounds, PerThread};
use crate::particles::Particles;
use crate::world::World;
use std::ops::Range;

/// Particles per thread below which the lists are made on the calling thread (a call on
/// the workers costs a few microseconds, a particle's look a few nanoseconds a wall).
const MIN_PARTICLES_PER_THREAD: usize = if cfg!(test) { 16 } else { 2048 };

/// Push the particles of `range` near each of `walls` (at the build, `skin` the neighbor
/// skin) onto that wall's list of `out`, in index order.
fn near_in(
    walls: &[&WallGran],
    p: &Particles,
    skin: f64,
    range: Range<usize>,
    out: &mut [Vec<u32>],
) {
    for i in range {
        let (x, r, mask) = (p.x[i], p.radius[i], p.mask[i]);
        for (wall, list) in walls.iter().zip(out.iter_mut()) {
            if mask & wall.header.group != 0 && wall.wall.near(x, r, skin) {
                list.push(i as u32);
            }
        }
    }
}

/// Make the near lists of the `walls` not yet made for neighbor build `builds`, each
/// thread over its range of `w`'s ranges (or all on the calling thread, for a small
/// system or one thread).
pub(super) fn update(walls: &mut [&mut WallGran], w: &World, builds: u64) {
    let mut stale: PerWall<&mut WallGran> = walls
        .iter_mut()
        .filter(|x| x.near_build != Some(builds))
        .map(|x| &mut **x)
        .collect();
    if stale.is_empty() {
        return;
    }
    let skin = w.neighbor.settings.skin;
    let p = &w.particles;
    let n = p.nlocal;
    let mut bounds = range_bounds(&w.ranges, n);
    if n < (bounds.len() - 1) * MIN_PARTICLES_PER_THREAD {
        // one range, on the calling thread
        bounds = smallvec::smallvec![0, n];
    }
    // per range, per wall: the range's near particles; the walls' own lists serve the
    // first range
    let mut lists: PerWall<Vec<u32>> = stale
        .iter_mut()
        .map(|x| {
            let mut near = std::mem::take(&mut x.near);
            near.clear();
            near
        })
        .collect();
    let mut later: PerThread<PerWall<Vec<u32>>> = (2..bounds.len())
        .map(|_| stale.iter().map(|_| Vec::new()).collect())
        .collect();
    {
        let walls: PerWall<&WallGran> = stale.iter().map(|x| &**x).collect();
        let walls = &walls[..];
        let parts: PerThread<&mut PerWall<Vec<u32>>> = std::iter::once(&mut lists)
            .chain(later.iter_mut())
            .collect();
        // (one range runs on this thread)
        w.workers
            .run_ranges(parts.into_iter().zip(bounds.windows(2)), |(out, r)| {
                near_in(walls, p, skin, r[0]..r[1], out);
            });
    }
    for (k, (x, mut near)) in stale.into_iter().zip(lists).enumerate() {
        for part in &later {
            near.extend_from_slice(&part[k]);
        }
        x.near = near;
        x.near_build = Some(builds);
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::contact_pass::tests::{packing_file, setup, FOUR_WALLS};

    #[test]
    fn the_lists_made_on_the_threads_are_those_of_one_look_through_all_particles() {
        let (dir, data) = packing_file("nearlists", 20, 3);
        let walls = FOUR_WALLS.join("\n") + "\nrun 1\n";
        for threads in [2, 3] {
            let mut sim = setup(&data, "model hertz tangential history", "", threads);
            sim.command(&walls).unwrap_or_else(|e| panic!("{e}"));
            let n = sim.world.particles.nlocal;
            let skin = sim.world.neighbor.settings.skin;
            let cuts: Vec<Vec<usize>> = if threads == 2 {
                vec![
                    vec![0, n / 2, n],
                    vec![0, 1, n],
                    vec![0, n - 1, n],
                    vec![0, 0, n],
                ]
            } else {
                vec![vec![0, n / 3, 2 * n / 3, n], vec![0, 5, n - 5, n]]
            };
            for ranges in cuts {
                let w = &mut sim.world;
                w.ranges.clone_from(&ranges);
                w.neighbor.builds += 1;
                let mut fixes: Vec<&mut WallGran> = sim
                    .fixes
                    .iter_mut()
                    .filter_map(|f| f.as_wall_gran())
                    .collect();
                update(&mut fixes, &sim.world, sim.world.neighbor.builds);
                for x in &fixes {
                    let mut want = [Vec::new()];
                    near_in(&[&**x], &sim.world.particles, skin, 0..n, &mut want);
                    assert!(want[0].len() > 50, "{} near particles", want[0].len());
                    assert_eq!(x.near, want[0], "{threads} threads, ranges {ranges:?}");
                }
            }
        }
        let _ = std::fs::remove_dir_all(&dir);
    }
}
