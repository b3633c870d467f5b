//! The limit on one particle's neighbors (`neigh_modify one`, LIGGGHTS' default 2000).
//!
//! LIGGGHTS 3.8.0 keeps a half list (granular, newton off): each pair once,
//! with the particle that comes first in its order (a pair with a periodic
//! image with both owners), and a build that gives one particle more than
//! `one` pairs stops the run ("Neighbor list overflow, boost neigh_modify
//! one"). How many a particle gets there depends on LIGGGHTS' own order of
//! the particles, which granroast's is not: on a lattice of 1 000 spheres
//! with up to 178 neighbors each (the lattice's data file in order and
//! shuffled), LIGGGHTS' largest count is 113 and 120 with fixed boundaries,
//! 178 with periodic ones. granroast counts a particle's half of its
//! neighbors, which does not depend on any order: a build stops when a
//! particle has more than `2 one` neighbors (particles closer than the two
//! radii plus the skin, periodic images included), 89 on that lattice. So a
//! script that LIGGGHTS runs runs here, and some that it stops run here too
//! (only a particle with far more neighbors than the others, a large sphere
//! among small ones, could come out just below half of them in LIGGGHTS'
//! count, and so under its limit where granroast's half is just over).
//!
//! The count costs the build nothing measurable: the search counts each
//! particle's pairs as its search of the particle ends, while they are in the
//! cache (it counted them in a pass of their own before), each thread for its
//! part, and a particle whose count in one part alone passes the limit stops
//! that search at once, so a skin of `1e300` (every pair in the list: the
//! 10 648-sphere bed would take 2.7 GB) stops at the first particle, before
//! any list is made; the parts' counts are added when the pairs are placed.
//! The particle reported is the first over the limit in the bins' order, its
//! neighbors counted again one by one.

use super::bins::Bins;
use crate::particles::Particles;
use std::fmt;
use std::ops::Range;

/// LIGGGHTS' default `neigh_modify one`.
pub const DEFAULT_ONE: usize = 2000;
/// LIGGGHTS' default `neigh_modify page`.
pub const DEFAULT_PAGE: usize = 100_000;
/// LIGGGHTS requires `page` to be at least this many times `one`.
pub const PAGE_PER_ONE: usize = 10;

/// The particle of a build with more neighbors than `neigh_modify one` allows.
#[derive(Clone, Debug, PartialEq)]
pub struct Overflow {
    /// Its atom ID.
    pub tag: i64,
    /// Its radius.
    pub radius: f64,
    /// How many particles (periodic images included) are within reach of it.
    pub within: usize,
    /// The limit, `neigh_modify one`.
    pub one: usize,
    /// The skin.
    pub skin: f64,
    /// The largest radius of the owned particles.
    pub max_radius: f64,
    /// The step of the build.
    pub step: i64,
}

impl Overflow {
    /// The first owned particle in the bins' member order with more neighbors than
    /// `2 one` (the same for any number of threads), each particle's neighbors counted in
    /// its stencil of `bins` (periodic images included); when none has (the search said
    /// one has: it does not happen), the one with the most.
    pub(super) fn first(p: &Particles, bins: &Bins, one: usize, skin: f64, step: i64) -> Self {
        let most = most_neighbors(one) as usize;
        let mut worst = (0, 0);
        for &i in bins.members() {
            let i = i as usize;
            if i >= p.nlocal {
                continue;
            }
            let near = neighbors(p, bins, i, skin);
            if near > worst.1 {
                worst = (i, near);
            }
            if near > most {
                break;
            }
        }
        let (i, within) = worst;
        Overflow {
            tag: p.tag[i],
            radius: p.radius[i],
            within,
            one,
            skin,
            max_radius: p.max_radius(),
            step,
        }
    }

    /// The smallest `neigh_modify one` this particle needs.
    pub fn one_needed(&self) -> usize {
        self.within.div_ceil(2)
    }
}

/// The most neighbors a particle may have: twice `one` (its half of them at most `one`),
/// in the search's counters.
pub(super) fn most_neighbors(one: usize) -> u32 {
    u32::try_from(one.saturating_mul(2)).unwrap_or(u32::MAX)
}

/// The particles (periodic images included, the particle's own left out) closer to
/// particle `i` than their two radii plus `skin`, in its stencil of `bins`.
fn neighbors(p: &Particles, bins: &Bins, i: usize, skin: f64) -> usize {
    let mut runs: [Range<usize>; 9] = Default::default();
    let used = bins.stencil_runs(&p.x[i], &mut runs);
    runs[..used]
        .iter()
        .flat_map(|r| bins.members()[r.clone()].iter())
        .filter(|&&j| {
            let j = j as usize;
            let d: f64 = (0..3).map(|k| (p.x[i][k] - p.x[j][k]).powi(2)).sum();
            let cut = p.radius[i] + p.radius[j] + skin;
            p.tag[j] != p.tag[i] && d < cut * cut
        })
        .count()
}

impl fmt::Display for Overflow {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        let g = crate::simulation::fmt_g6;
        write!(
            f,
            "neighbor list overflow at step {}: particle {} has {} neighbors, more than twice neigh_modify one {} \
             (a neighbor is a particle closer than the two radii plus the skin, here up to {} + {} + {} = {}; \
             the list holds each pair once, so half of a particle's neighbors count against one, as in LIGGGHTS): \
             use a smaller skin (the neighbor command) or neigh_modify one {} or more",
            self.step,
            self.tag,
            self.within,
            self.one,
            g(self.radius),
            g(self.max_radius),
            g(self.skin),
            g(self.radius + self.max_radius + self.skin),
            self.one_needed(),
        )
    }
}

/// Why `neigh_modify page` and `one` do not go together (LIGGGHTS checks it when a run
/// starts), if they do not.
pub fn page_error(one: usize, page: usize) -> Option<String> {
    (page < one.saturating_mul(PAGE_PER_ONE)).then(|| {
        format!(
            "neigh_modify page {page} must be at least {PAGE_PER_ONE} times neigh_modify one {one} \
             ({} or more), as LIGGGHTS requires: set page {} or larger (granroast's list has no pages, \
             the rule is kept so that scripts are accepted as LIGGGHTS accepts them)",
            one.saturating_mul(PAGE_PER_ONE),
            one.saturating_mul(PAGE_PER_ONE)
        )
    })
}

#[cfg(test)]
mod tests {
    use super::super::Neighbor;
    use crate::parallel::Workers;
    use crate::particles::{NewParticle, Particles};
    use crate::test_rng::Lcg;

    const SKIN: f64 = 0.3;

    /// `n` spheres (radii 0.3-0.6) in a box 4 x 3 x 3, periodic along x: the images of
    /// those within `reach` of either x face, on both sides, as the domain makes them.
    fn periodic_spheres(n: usize, seed: u64, reach: f64) -> Particles {
        let mut lcg = Lcg::new(seed);
        let mut p = Particles::default();
        let size = [4.0, 3.0, 3.0];
        for k in 0..n {
            let x = [0, 1, 2].map(|d| size[d] * lcg.uniform());
            let new = NewParticle {
                // IDs not in space order
                tag: ((k * 7919) % n) as i64 + 1,
                kind: 1,
                radius: 0.3 + 0.3 * lcg.uniform(),
                density: 1.0,
                x,
                v: [0.0; 3],
                omega: [0.0; 3],
            };
            p.push_local(new, 1);
        }
        for i in 0..p.nlocal {
            if p.x[i][0] < reach {
                p.push_ghost(i, [size[0], 0.0, 0.0]);
            }
            if p.x[i][0] >= size[0] - reach {
                p.push_ghost(i, [-size[0], 0.0, 0.0]);
            }
        }
        p
    }

    /// Each owned particle's neighbors, by a direct search over all particles.
    fn direct_neighbors(p: &Particles) -> Vec<usize> {
        (0..p.nlocal)
            .map(|a| {
                (0..p.len())
                    .filter(|&b| {
                        let d: f64 = (0..3).map(|k| (p.x[a][k] - p.x[b][k]).powi(2)).sum();
                        let cut = p.radius[a] + p.radius[b] + SKIN;
                        p.tag[a] != p.tag[b] && d < cut * cut
                    })
                    .count()
            })
            .collect()
    }

    #[test]
    fn a_build_stops_when_a_particle_has_more_than_twice_one_neighbors() {
        let p = periodic_spheres(400, 3, 1.5);
        let near = direct_neighbors(&p);
        let most = *near.iter().max().unwrap();
        assert!(most > 20, "a dense enough test: {most}");
        let mut reported = Vec::new();
        for threads in 1..=3 {
            let workers = Workers::new(threads);
            // the smallest limit that lets the build through: half the most neighbors
            let mut nb = Neighbor::default();
            nb.settings.skin = SKIN;
            nb.settings.one = most.div_ceil(2);
            nb.try_build(0, &p, 3, &workers).expect("within the limit");
            let list = nb.list.clone();
            // one fewer stops it, with a particle over the limit and the list kept
            nb.settings.one -= 1;
            let e = nb
                .try_build(1, &p, 3, &workers)
                .expect_err("over the limit");
            let i = p.tag.iter().position(|&t| t == e.tag).unwrap();
            assert_eq!(e.within, near[i], "{threads} thread(s): {e:?}");
            assert!(e.within > 2 * nb.settings.one, "{e:?}");
            assert_eq!((e.one, e.skin, e.step), (most.div_ceil(2) - 1, SKIN, 1));
            assert_eq!(nb.list.pairs, list.pairs, "the list before stays");
            assert!(nb.force_rebuild, "a build is still due");
            reported.push(e);
        }
        assert!(
            reported.windows(2).all(|w| w[0] == w[1]),
            "the same particle on any number of threads: {reported:?}"
        );
    }

    #[test]
    fn a_skin_that_reaches_every_particle_stops_at_the_first() {
        // every pair in reach: the first particle has all the others as neighbors
        let p = periodic_spheres(300, 5, 1e300);
        for threads in 1..=2 {
            let mut nb = Neighbor::default();
            nb.settings.skin = 1e300;
            nb.settings.one = 100;
            let e = nb
                .try_build(0, &p, 3, &Workers::new(threads))
                .expect_err("over the limit");
            // the 299 others and their two images each (its own are not neighbors)
            assert_eq!(e.within, 299 * 3, "{e:?}");
            assert_eq!(e.one_needed(), 449);
            let msg = e.to_string();
            assert!(
                msg.starts_with("neighbor list overflow at step 0: particle ")
                    && msg.contains(" has 897 neighbors, more than twice neigh_modify one 100 ")
                    && msg.ends_with(
                        "use a smaller skin (the neighbor command) or neigh_modify one 449 or more"
                    ),
                "{msg}"
            );
        }
    }

    #[test]
    fn page_must_be_ten_times_one() {
        assert_eq!(super::page_error(2000, 100_000), None);
        assert_eq!(super::page_error(10_000, 100_000), None);
        let e = super::page_error(10_001, 100_000).expect("an error");
        assert!(
            e.starts_with("neigh_modify page 100000 must be at least 10 times neigh_modify one 10001 (100010 or more)"),
            "{e}"
        );
        assert!(super::page_error(usize::MAX, usize::MAX - 1).is_some());
    }
}
