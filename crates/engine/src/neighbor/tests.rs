//! The list build against a direct search over all pairs, and the history carried
//! across a rebuild against a map of the pairs' IDs.

use super::*;
use crate::particles::NewParticle;
use rand::seq::SliceRandom;
use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;
use std::collections::HashMap;

const BOX: [f64; 3] = [6.0, 5.0, 4.0];
const SKIN: f64 = 0.3;

/// The IDs of [`spheres`]: `k * step + offset` for k = 1..=n.
#[derive(Clone, Copy)]
struct Ids {
    step: i64,
    offset: i64,
}

const IDS: Ids = Ids { step: 1, offset: 0 };
const SPARSE_IDS: Ids = Ids {
    step: 1_000_003,
    offset: 0,
};
/// Negative, zero and positive IDs.
const SIGNED_IDS: Ids = Ids {
    step: 7,
    offset: -1_500,
};

/// `n` spheres (radii 0.3-0.6, overlaps allowed) in the box, `BOX` but `length` along x,
/// with shuffled IDs; for those within 1.5 of the x = 0 face, a ghost image one length
/// away along x (as a periodic boundary makes). In a box shorter than twice the reach a
/// sphere may reach both another one and its image: the same pair of IDs twice.
fn spheres_in(rng: &mut ChaCha8Rng, n: usize, ids: Ids, length: f64) -> Particles {
    let mut tags: Vec<i64> = (1..=n as i64).map(|k| k * ids.step + ids.offset).collect();
    tags.shuffle(rng);
    let mut p = Particles::default();
    let size = [length, BOX[1], BOX[2]];
    for &tag in &tags {
        let x = [0, 1, 2].map(|d| rng.random_range(0.0..size[d]));
        let radius = rng.random_range(0.3..0.6);
        let new = NewParticle {
            tag,
            kind: 1,
            radius,
            density: 1.0,
            x,
            v: [0.0; 3],
            omega: [0.0; 3],
        };
        p.push_local(new, 1);
    }
    add_ghosts(&mut p, length);
    p
}

fn spheres(rng: &mut ChaCha8Rng, n: usize, ids: Ids) -> Particles {
    spheres_in(rng, n, ids, BOX[0])
}

fn add_ghosts(p: &mut Particles, length: f64) {
    for i in 0..p.nlocal {
        if p.x[i][0] < 1.5 {
            p.push_ghost(i, [length, 0.0, 0.0]);
        }
    }
}

fn dist2(p: &Particles, a: usize, b: usize) -> f64 {
    (0..3).map(|d| (p.x[a][d] - p.x[b][d]).powi(2)).sum()
}

/// Every pair within reach, lower ID first, the lower one owned, in index order.
fn direct_search(p: &Particles) -> Vec<[u32; 2]> {
    let mut pairs = Vec::new();
    for a in 0..p.nlocal {
        for b in 0..p.len() {
            let cut = p.radius[a] + p.radius[b] + SKIN;
            if p.tag[a] < p.tag[b] && dist2(p, a, b) < cut * cut {
                pairs.push([a as u32, b as u32]);
            }
        }
    }
    pairs
}

fn neighbor() -> Neighbor {
    let mut nb = Neighbor::default();
    nb.settings.skin = SKIN;
    nb
}

#[test]
fn the_list_holds_every_pair_within_reach_once_lower_id_first_in_index_order() {
    let mut rng = ChaCha8Rng::seed_from_u64(7);
    // one to three threads: the search, the order and the history split between them
    let cases = [
        (0, IDS, 1),
        (1, IDS, 2),
        (400, IDS, 1),
        (400, IDS, 2),
        (400, SPARSE_IDS, 3),
        (400, SIGNED_IDS, 2),
    ];
    for (n, ids, threads) in cases {
        let p = spheres(&mut rng, n, ids);
        let mut nb = neighbor();
        nb.build(0, &p, 3, &Workers::new(threads));
        let want = direct_search(&p);
        assert!(
            n < 400 || want.len() > 2 * n,
            "a dense enough test: {}",
            want.len()
        );
        assert_eq!(
            nb.list.pairs, want,
            "{n} spheres, IDs {} apart from {}, {threads} thread(s)",
            ids.step, ids.offset
        );
        assert_eq!(nb.list.history, vec![0.0; 3 * want.len()]);
        let ids: Vec<[i64; 2]> = want
            .iter()
            .map(|pr| [p.tag[pr[0] as usize], p.tag[pr[1] as usize]])
            .collect();
        assert_eq!(nb.list.ids, ids);
    }
}

#[test]
fn history_survives_a_rebuild_for_the_pairs_that_still_touch() {
    // dense and sparse IDs; a list in another order than the build's (its first IDs not
    // in runs: the index falls back to a map of the pairs)
    // (IDs, threads, list shuffled, box length along x, spheres, the second build
    // re-ordering through `build_after`: the old list indexed while the particles are
    // re-ordered and their ghosts made)
    let cases = [
        (IDS, 1, false, BOX[0], 500, false),
        (IDS, 2, false, BOX[0], 500, false),
        (SPARSE_IDS, 1, false, BOX[0], 500, false),
        (SPARSE_IDS, 3, false, BOX[0], 500, false),
        (SIGNED_IDS, 2, false, BOX[0], 500, false),
        (IDS, 2, true, BOX[0], 500, false),
        // a box 1.6 long: pairs with a sphere and with its image, the same IDs twice
        (IDS, 2, false, 1.6, 160, false),
        (IDS, 1, false, 1.6, 160, false),
        (IDS, 1, false, BOX[0], 500, true),
        (IDS, 2, false, BOX[0], 500, true),
        (SPARSE_IDS, 3, true, BOX[0], 500, true),
        (IDS, 2, false, 1.6, 160, true),
    ];
    for (ids, threads, shuffled, length, n, after) in cases {
        let workers = Workers::new(threads);
        let mut rng = ChaCha8Rng::seed_from_u64(11);
        let mut p = spheres_in(&mut rng, n, ids, length);
        let mut nb = neighbor();
        nb.build(0, &p, 3, &workers);
        // history on two thirds of the pairs (the others keep zeros)
        let mut by_ids = HashMap::new();
        for k in 0..nb.list.pairs.len() {
            if k % 3 != 0 {
                let h = [0, 1, 2].map(|_| rng.random_range(-1.0..1.0));
                nb.list.history[3 * k..3 * k + 3].copy_from_slice(&h);
                by_ids.insert(nb.list.ids[k], h);
            }
        }
        if shuffled {
            let mut order: Vec<usize> = (0..nb.list.pairs.len()).collect();
            order.shuffle(&mut rng);
            let l = &nb.list;
            let history = order
                .iter()
                .flat_map(|&k| l.history[3 * k..3 * k + 3].to_vec());
            nb.list = PairList {
                pairs: order.iter().map(|&k| l.pairs[k]).collect(),
                ids: order.iter().map(|&k| l.ids[k]).collect(),
                history: history.collect(),
                hist_len: 3,
            };
        }
        // the particles move a little and are re-ordered; the ghosts are made again
        p.clear_ghosts();
        for x in p.x.iter_mut() {
            for c in x.iter_mut() {
                *c += rng.random_range(-0.1..0.1);
            }
        }
        let mut order: Vec<usize> = (0..p.nlocal).collect();
        order.shuffle(&mut rng);
        let reorder = |p: &mut Particles| {
            p.permute(&order);
            add_ghosts(p, length);
        };
        if after {
            nb.build_after(1, &mut p, 3, &workers, reorder)
                .expect("within the limit");
        } else {
            reorder(&mut p);
            nb.build(1, &p, 3, &workers);
        }
        assert_eq!(nb.list.pairs, direct_search(&p));
        let (mut kept, mut dropped) = (0, 0);
        for (k, pr) in nb.list.pairs.iter().enumerate() {
            let (a, b) = (pr[0] as usize, pr[1] as usize);
            let radsum = p.radius[a] + p.radius[b];
            let old = by_ids.get(&[p.tag[a], p.tag[b]]);
            let want = match old {
                Some(h) if dist2(&p, a, b) < radsum * radsum => {
                    kept += 1;
                    *h
                }
                Some(_) => {
                    dropped += 1;
                    [0.0; 3]
                }
                None => [0.0; 3],
            };
            assert_eq!(nb.list.history[3 * k..3 * k + 3], want, "pair {k}");
        }
        assert!(kept > 100 && dropped > 10, "kept {kept}, dropped {dropped}");
        if length < 2.0 {
            let mut seen = std::collections::HashSet::new();
            let twice = nb.list.ids.iter().filter(|id| !seen.insert(**id)).count();
            assert!(twice > 5, "pairs of IDs listed twice: {twice}");
        }
    }
}

#[test]
fn builds_one_after_another_reuse_the_blocks_without_their_old_values() {
    // each build writes into the blocks of the list before the old one: a list that
    // shrinks, grows, loses its history and gets it back keeps no value of an older list
    // (the pairs and IDs are those of a direct search, the history carried or zero)
    let workers = Workers::new(2);
    let mut rng = ChaCha8Rng::seed_from_u64(23);
    let mut nb = neighbor();
    let steps = [
        (400, 3),
        (150, 3),
        (500, 3),
        (300, 0),
        (500, 3),
        (450, 3),
        (80, 3),
    ];
    for (step, &(n, hist_len)) in steps.iter().enumerate() {
        // the old list's history, non-zero everywhere, as a run leaves it
        let old_len = nb.list.hist_len;
        let mut by_ids = HashMap::new();
        for k in 0..nb.list.pairs.len() {
            let h: Vec<f64> = (0..old_len).map(|_| rng.random_range(1.0..2.0)).collect();
            nb.list.history[old_len * k..old_len * (k + 1)].copy_from_slice(&h);
            by_ids.insert(nb.list.ids[k], h);
        }
        let p = spheres(&mut rng, n, IDS);
        nb.build(step as i64, &p, hist_len, &workers);
        let want = direct_search(&p);
        assert_eq!(nb.list.pairs, want, "build {step}");
        let ids: Vec<[i64; 2]> = want
            .iter()
            .map(|pr| [p.tag[pr[0] as usize], p.tag[pr[1] as usize]])
            .collect();
        assert_eq!(nb.list.ids, ids, "build {step}");
        assert_eq!(nb.list.history.len(), hist_len * want.len());
        let (mut carried, mut zero) = (0, 0);
        for (k, pr) in want.iter().enumerate() {
            let (a, b) = (pr[0] as usize, pr[1] as usize);
            let radsum = p.radius[a] + p.radius[b];
            let touching = dist2(&p, a, b) < radsum * radsum;
            let old = by_ids
                .get(&ids[k])
                .filter(|_| touching && old_len == hist_len);
            let got = &nb.list.history[hist_len * k..hist_len * (k + 1)];
            match old {
                Some(h) => {
                    carried += 1;
                    assert_eq!(got, &h[..], "build {step}, pair {k}");
                }
                None => {
                    zero += 1;
                    assert!(
                        got.iter().all(|&v| v == 0.0),
                        "build {step}, pair {k}: {got:?}"
                    );
                }
            }
        }
        assert!(zero > 50, "build {step}: {zero} pairs without history");
        if step > 0 && hist_len == 3 && old_len == 3 {
            assert!(carried > 0, "build {step}: no history carried");
        }
    }
}
