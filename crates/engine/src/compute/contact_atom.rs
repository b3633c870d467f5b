//! `compute ID group contact/atom [skin S]` and `compute ID group contact/atom/gran
//! [skin S]`: the number of contacts of each particle, a per-particle vector.
//!
//! As LIGGGHTS 3.8.0 (`ComputeContactAtom`, `ComputeContactAtomGran`): a pair
//! `(i, j)` of a neighbor list is a contact when
//!
//! ```text
//! |x_i - x_j|^2 <= (r_i + r_j + S)^2          (S = the skin keyword, default 0)
//! ```
//!
//! or, for `contact/atom/gran` with a contact model that keeps history, when the
//! pair's history says it has touched since the last neighbor-list build
//! (LIGGGHTS's contact flag, which is not cleared when the spheres separate;
//! granroast reads it as "some history value of the pair is not 0").
//!
//! Which pairs are looked at and whom they are counted for follows LIGGGHTS's
//! half neighbor list with `newton off` (which granular pair styles with history
//! require): the list holds each pair of owned particles once, under the one
//! with the lower index, and a pair across a periodic boundary twice, once under
//! each particle (with the other's periodic image). For each listed particle in
//! the group, each contact of its row adds 1 to it and 1 to the partner when the
//! partner is an owned particle (counts on images are dropped). So in a group
//! other than `all`, a particle outside the group can have contacts counted
//! (from a partner of lower index in the group), and a particle in the group
//! misses the contacts with partners of lower index outside it: the counts
//! depend on the particle order. granroast's order is LIGGGHTS's when both keep
//! the order of the data file (`atom_modify sort 0 0.0`, no deletions).
//!
//! Both look at the pairs of the neighbor list as it was made at the last
//! rebuild (those within `r_i + r_j + skin`, the neighbor skin, then), at the
//! current positions: LIGGGHTS's list for these computes is a copy of the
//! contact pass's list. With `S = 0` every touching pair is in it; with `S > 0`
//! a pair that came closer since the rebuild can be missed, and with `S` above
//! the neighbor skin a pair that has moved apart since can still count.
//!
//! granroast's list (pairs with `|x_i - x_j| < r_i + r_j + skin` at the
//! rebuild, each once, lower atom ID first) holds the same pairs. A list that
//! does not match the particles (after `delete_atoms`, before the next run) is
//! refused with an error.

use super::{Compute, ComputeHeader};
use crate::error::Result;
use crate::particles::Particles;
use crate::script::Args;
use crate::simulation::Simulation;

/// Contact counts.
pub struct ContactAtom {
    header: ComputeHeader,
    /// The `skin` keyword's distance added to the sum of the radii.
    skin: f64,
    /// `contact/atom/gran`: the pairs' contact flags count too.
    gran: bool,
}

/// `compute ID group contact/atom [skin S]` and `contact/atom/gran [skin S]`.
pub fn create(
    _sim: &mut Simulation,
    header: ComputeHeader,
    args: &mut Args,
) -> Result<Box<dyn Compute>> {
    let mut skin = 0.0;
    if !args.is_done() {
        args.choice(&format!("compute {} keyword", header.style), &["skin"])?;
        skin = args.f64_where("skin distance", "a finite number", f64::is_finite)?;
    }
    args.finish()?;
    let gran = header.style == "contact/atom/gran";
    Ok(Box::new(ContactAtom { header, skin, gran }))
}

/// Adds the contacts of LIGGGHTS's rows to `count` (see the module docs).
struct Tally<'a> {
    p: &'a Particles,
    group: u32,
    skin: f64,
    count: Vec<f64>,
}

impl Tally<'_> {
    /// Squared distance of particles `i` and `j` (LIGGGHTS's order of operations).
    #[inline]
    fn rsq(&self, i: usize, j: usize) -> f64 {
        let (a, b) = (self.p.x[i], self.p.x[j]);
        let d = [a[0] - b[0], a[1] - b[1], a[2] - b[2]];
        d[0] * d[0] + d[1] * d[1] + d[2] * d[2]
    }

    /// Whether `rsq` is within the sum of the radii of `i` and `j` plus the skin keyword.
    #[inline]
    fn close(&self, i: usize, j: usize, rsq: f64) -> bool {
        let radsum = self.p.radius[i] + self.p.radius[j] + self.skin;
        rsq <= radsum * radsum
    }

    /// Row `i` (owned) lists `j` (owned or image), a contact: counted if `i` is in the group.
    #[inline]
    fn row_contact(&mut self, i: usize, j: usize) {
        if self.p.mask[i] & self.group != 0 {
            self.count[i] += 1.0;
            if j < self.p.nlocal {
                self.count[j] += 1.0;
            }
        }
    }
}

impl ContactAtom {
    /// The pairs of the contact pass's list. It holds a pair across a periodic boundary
    /// once (lower atom ID first), where LIGGGHTS's rows hold it under both particles: it
    /// is counted for each side's row.
    fn listed(&self, t: &mut Tally, sim: &Simulation) -> std::result::Result<(), String> {
        let p = t.p;
        let list = &sim.world.neighbor.list;
        let hl = list.hist_len;
        if !list.matches(p) {
            return Err(format!(
                "compute {} ({}): the neighbor list does not match the particles (evaluate it during a run)",
                self.header.id, self.header.style
            ));
        }
        for (k, &[i, j]) in list.pairs.iter().enumerate() {
            let (i, j) = (i as usize, j as usize);
            let rsq = t.rsq(i, j);
            let touched =
                self.gran && hl > 0 && list.history[k * hl..(k + 1) * hl].iter().any(|&h| h != 0.0);
            if !(t.close(i, j, rsq) || touched) {
                continue;
            }
            if j < p.nlocal {
                t.row_contact(i.min(j), i.max(j));
            } else {
                let owner = p.ghost_owner[j - p.nlocal];
                t.row_contact(i, j);
                // the owner's row, with the image of i
                if p.mask[owner] & t.group != 0 {
                    t.count[owner] += 1.0;
                }
            }
        }
        Ok(())
    }
}

impl Compute for ContactAtom {
    fn header(&self) -> &ComputeHeader {
        &self.header
    }
    fn per_particle(
        &self,
        sim: &Simulation,
        col: usize,
    ) -> Option<std::result::Result<Vec<f64>, String>> {
        if col != 0 {
            return None;
        }
        let w = &sim.world;
        if w.pair.is_none() {
            return Some(Err(format!(
                "compute {} ({}) needs a pair style (pair_style gran ...), as in LIGGGHTS",
                self.header.id, self.header.style
            )));
        }
        let p = &w.particles;
        let mut t = Tally {
            p,
            group: self.header.group,
            skin: self.skin,
            count: vec![0.0; p.len()],
        };
        if let Err(e) = self.listed(&mut t, sim) {
            return Some(Err(e));
        }
        t.count.truncate(p.nlocal);
        Some(Ok(t.count))
    }
}
