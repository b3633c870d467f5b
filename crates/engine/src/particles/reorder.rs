//! Re-ordering the owned particles in place, by the cycles of the permutation.
//!
//! The spatial sort at a neighbor rebuild moves few particles: between two
//! rebuilds a particle rarely changes its cell. Re-ordering every column into
//! a new allocation ([`Particles::permute`]) copied all of them (and paid for
//! fresh pages) however few moved. Here the permutation is cut into its
//! cycles once, and each column is moved along them: a particle that keeps
//! its place is not touched, and nothing is allocated but the list of cycles.
//!
//! When many particles move (the first sort after `read_data` or an
//! insertion, where every particle moves), the columns are copied into new
//! allocations as before: a streaming copy is then faster than following
//! long cycles, and the columns land where the allocator puts fresh blocks.
//! That placement matters: `read_data`'s columns grew by doubling and sit in
//! blocks of their own, all at one offset from a 4 KiB page, and the
//! per-particle loops (a store to `v[i]` beside a load of `f[i]`) ran 2-8 %
//! slower on them than on the copies (bed10k, one thread, 2026-12-17).
//!
//! With `order[k]` the old index of the particle that goes to place `k`, a
//! cycle `k, order[k], order[order[k]], ...` is applied by saving the value at
//! `k`, moving each value back one place along the cycle, and putting the
//! saved value at the cycle's last place: `new[j] = old[order[j]]` for every
//! `j`, the same values in the same places as [`Particles::permute`].

use super::Particles;

impl Particles {
    /// Re-order the owned particles: new particle `k` is old particle `order[k]`, where
    /// `order` holds every owned index once (ghosts must be cleared). The result is that
    /// of [`Particles::permute`]; only the particles that move are touched.
    pub fn reorder(&mut self, order: &[usize]) {
        debug_assert_eq!(self.nghost(), 0);
        assert_eq!(
            order.len(),
            self.nlocal,
            "reorder takes every owned particle once"
        );
        let (starts, moved) = cycle_starts(order);
        if starts.is_empty() {
            return;
        }
        if moved > order.len() / MOVED_FOR_COPY {
            return self.permute(order);
        }
        apply(&mut self.tag, order, &starts);
        apply(&mut self.kind, order, &starts);
        apply(&mut self.mask, order, &starts);
        apply(&mut self.x, order, &starts);
        apply(&mut self.v, order, &starts);
        apply(&mut self.omega, order, &starts);
        apply(&mut self.f, order, &starts);
        apply(&mut self.torque, order, &starts);
        apply(&mut self.radius, order, &starts);
        apply(&mut self.rmass, order, &starts);
        apply(&mut self.density, order, &starts);
        apply(&mut self.image, order, &starts);
        for c in &mut self.extra {
            match c.spec.width {
                1 => apply(&mut c.data, order, &starts),
                3 => apply(c.data.as_chunks_mut::<3>().0, order, &starts),
                w => {
                    for d in 0..w {
                        apply_strided(&mut c.data, w, d, order, &starts);
                    }
                }
            }
        }
    }
}

/// Above one in this many particles moving, the columns are copied instead (see the
/// module notes).
const MOVED_FOR_COPY: usize = 4;

/// The first place of every cycle of `order` longer than one (a particle that keeps its
/// place is a cycle of one), and how many particles those cycles move. Panics when `order`
/// is not a permutation of `0..order.len()`.
fn cycle_starts(order: &[usize]) -> (Vec<usize>, usize) {
    let mut seen = vec![false; order.len()];
    let mut starts = Vec::new();
    let mut moved = 0;
    for k in 0..order.len() {
        if seen[k] {
            continue;
        }
        seen[k] = true;
        if order[k] == k {
            continue;
        }
        starts.push(k);
        moved += 1;
        let mut j = order[k];
        while j != k {
            assert!(!seen[j], "reorder: order is not a permutation");
            seen[j] = true;
            moved += 1;
            j = order[j];
        }
    }
    (starts, moved)
}

/// Move the values of `v` along the cycles starting at `starts`.
fn apply<T: Copy>(v: &mut [T], order: &[usize], starts: &[usize]) {
    for &k in starts {
        let saved = v[k];
        let mut j = k;
        loop {
            let from = order[j];
            if from == k {
                v[j] = saved;
                break;
            }
            v[j] = v[from];
            j = from;
        }
    }
}

/// [`apply`] to component `d` of a column of `w` values per particle.
fn apply_strided(v: &mut [f64], w: usize, d: usize, order: &[usize], starts: &[usize]) {
    for &k in starts {
        let saved = v[k * w + d];
        let mut j = k;
        loop {
            let from = order[j];
            if from == k {
                v[j * w + d] = saved;
                break;
            }
            v[j * w + d] = v[from * w + d];
            j = from;
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::particles::{NewParticle, PropSpec};

    fn particles(n: usize) -> Particles {
        let mut p = Particles::default();
        for w in [1, 2, 3] {
            p.register(PropSpec {
                name: format!("extra{w}"),
                width: w,
                default: 0.0,
                forward: false,
                reverse: false,
            });
        }
        for k in 0..n {
            let s = k as f64;
            p.push_local(
                NewParticle {
                    tag: k as i64 + 1,
                    kind: 1 + k % 3,
                    radius: 0.1 + s,
                    density: 2.0 + s,
                    x: [s, 2.0 * s, 3.0 * s],
                    v: [-s, 0.5 * s, s],
                    omega: [s, s, -s],
                },
                1 << (k % 4),
            );
            p.f[k] = [s + 0.25; 3];
            p.torque[k] = [s + 0.5; 3];
            p.image[k] = [k as i32, -(k as i32), 1];
        }
        for c in &mut p.extra {
            for (m, v) in c.data.iter_mut().enumerate() {
                *v = m as f64 * 0.125;
            }
        }
        p
    }

    /// Every column, as bits, for comparisons.
    fn columns(p: &Particles) -> Vec<Vec<u64>> {
        let f = |v: &[[f64; 3]]| v.iter().flatten().map(|x| x.to_bits()).collect::<Vec<_>>();
        let mut out = vec![
            p.tag.iter().map(|&t| t as u64).collect(),
            p.kind.iter().map(|&t| t as u64).collect(),
            p.mask.iter().map(|&t| t as u64).collect(),
            f(&p.x),
            f(&p.v),
            f(&p.omega),
            f(&p.f),
            f(&p.torque),
            p.radius.iter().map(|x| x.to_bits()).collect(),
            p.rmass.iter().map(|x| x.to_bits()).collect(),
            p.density.iter().map(|x| x.to_bits()).collect(),
            p.image.iter().flatten().map(|&i| i as u64).collect(),
        ];
        out.extend(
            p.extra
                .iter()
                .map(|c| c.data.iter().map(|x| x.to_bits()).collect()),
        );
        out
    }

    #[test]
    fn reorder_gives_what_permute_gives() {
        let n = 300;
        let mut lcg = crate::test_rng::Lcg::new(99);
        let mut next = move || (lcg.next_u64() >> 33) as usize;
        // the identity, a few swaps (as a rebuild sees), a rotation, a shuffle
        let mut orders: Vec<Vec<usize>> = vec![(0..n).collect()];
        let mut few: Vec<usize> = (0..n).collect();
        for _ in 0..5 {
            let (a, b) = (next() % n, next() % n);
            few.swap(a, b);
        }
        orders.push(few);
        orders.push((0..n).map(|k| (k + 7) % n).collect());
        let mut shuffled: Vec<usize> = (0..n).collect();
        for k in (1..n).rev() {
            shuffled.swap(k, next() % (k + 1));
        }
        orders.push(shuffled);
        for order in orders {
            let (mut a, mut b) = (particles(n), particles(n));
            a.permute(&order);
            b.reorder(&order);
            assert_eq!(columns(&a), columns(&b));
            // the cycles themselves, also where reorder would copy
            let (starts, moved) = cycle_starts(&order);
            assert_eq!(moved, (0..n).filter(|&k| order[k] != k).count());
            let mut c = particles(n);
            apply(&mut c.x, &order, &starts);
            apply_strided(&mut c.extra[1].data, 2, 1, &order, &starts);
            assert_eq!(
                c.x.iter().map(|x| x.map(f64::to_bits)).collect::<Vec<_>>(),
                a.x.iter().map(|x| x.map(f64::to_bits)).collect::<Vec<_>>()
            );
            let every_second = |p: &Particles| -> Vec<u64> {
                let data = &p.extra[1].data;
                data.iter()
                    .skip(1)
                    .step_by(2)
                    .map(|x| x.to_bits())
                    .collect()
            };
            assert_eq!(every_second(&c), every_second(&a));
        }
    }

    #[test]
    #[should_panic(expected = "not a permutation")]
    fn an_order_that_repeats_a_particle_is_refused() {
        particles(4).reorder(&[1, 1, 2, 3]);
    }
}
