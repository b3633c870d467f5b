//! The contact history of one particle with the triangles of one mesh, kept as LIGGGHTS
//! 3.8.0's `fix contact/history/mesh` keeps it (`fix_contact_history_mesh.cpp`,
//! `fix_contact_history_mesh_I.h`; facts read off them and measured).
//!
//! A particle holds a row of slots, each empty or a contact with one triangle (its ID and
//! the model's history values). Each step, for one mesh:
//!
//! 1. every slot is marked not kept;
//! 2. for each triangle the particle touches, in ascending triangle index
//!    ([`Contacts::touch`]): a slot of that triangle is kept and its history used;
//!    otherwise, for a face contact (the centre projects inside the triangle), if a slot of
//!    a *coplanar node neighbour* ([`Mesh::coplanar_node_neighbours`]) is already kept in
//!    this step, the contact is skipped (the particle feels that neighbour only: one
//!    contact across a flat surface made of several triangles); else the contact takes the
//!    first empty slot with zero history and, for a face contact, copies the history of
//!    every coplanar node neighbour's slot in slot order (the last wins), so that a
//!    particle sliding from one triangle of a flat surface onto the next keeps its
//!    tangential spring;
//! 3. slots not kept are emptied ([`Contacts::clean_up`]).
//!
//! At a neighbor build the slots are packed (the last full slot moved into the first
//! empty one, again and again) and the contacts with triangles the particle no longer lists
//! are dropped (each swapped with the last full slot), as LIGGGHTS's `sort_contacts` and
//! `cleanUpContactJumps` do ([`Contacts::rebuilt`]). The slot order only decides which
//! history a new face contact copies when several coplanar neighbours had one.

use crate::mesh::Mesh;
use smallvec::SmallVec;

/// One contact with a triangle.
#[derive(Clone, Debug, PartialEq)]
pub struct Slot {
    /// The triangle's index (its LIGGGHTS ID).
    pub tri: u32,
    /// Whether the contact was seen in the current step.
    pub keep: bool,
    /// The contact model's history values.
    pub hist: SmallVec<[f64; 8]>,
}

/// The slots of one particle with one mesh.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct Contacts {
    pub slots: Vec<Option<Slot>>,
}

impl Contacts {
    /// Whether there is no contact.
    pub fn is_empty(&self) -> bool {
        self.slots.iter().all(Option::is_none)
    }

    /// Step 1: mark every contact not kept.
    pub fn mark(&mut self) {
        for s in self.slots.iter_mut().flatten() {
            s.keep = false;
        }
    }

    /// Step 2: the particle touches triangle `tri` (`face`: inside its face); the slot
    /// whose history the contact uses (`hl` values), or None when the contact is skipped.
    pub fn touch(&mut self, mesh: &Mesh, tri: u32, face: bool, hl: usize) -> Option<usize> {
        if let Some(k) = self
            .slots
            .iter()
            .position(|s| s.as_ref().is_some_and(|s| s.tri == tri))
        {
            if let Some(s) = &mut self.slots[k] {
                s.keep = true;
            }
            return Some(k);
        }
        let coplanar =
            |s: &Slot| s.tri != tri && mesh.coplanar_node_neighbours(s.tri as usize, tri as usize);
        if face && self.slots.iter().flatten().any(|s| s.keep && coplanar(s)) {
            return None;
        }
        let k = match self.slots.iter().position(Option::is_none) {
            Some(k) => k,
            None => {
                self.slots.push(None);
                self.slots.len() - 1
            }
        };
        let mut hist: SmallVec<[f64; 8]> = smallvec::smallvec![0.0; hl];
        if face {
            for s in self.slots.iter().flatten() {
                if coplanar(s) {
                    hist.copy_from_slice(&s.hist);
                }
            }
        }
        self.slots[k] = Some(Slot {
            tri,
            keep: true,
            hist,
        });
        Some(k)
    }

    /// The history of slot `k`.
    pub fn history(&mut self, k: usize) -> &mut [f64] {
        match &mut self.slots[k] {
            Some(s) => &mut s.hist,
            None => &mut [],
        }
    }

    /// Step 3: empty the slots not kept.
    pub fn clean_up(&mut self) {
        for s in &mut self.slots {
            if s.as_ref().is_some_and(|s| !s.keep) {
                *s = None;
            }
        }
    }

    /// After a neighbor build: pack the slots, then drop the contacts with triangles not in
    /// `listed` (the particle's triangles now, ascending).
    pub fn rebuilt(&mut self, listed: &[u32]) {
        loop {
            let first_empty = self.slots.iter().position(Option::is_none);
            let last_full = self.slots.iter().rposition(Option::is_some);
            match (first_empty, last_full) {
                (Some(e), Some(f)) if e < f => self.slots.swap(e, f),
                _ => break,
            }
        }
        let mut full = self.slots.iter().filter(|s| s.is_some()).count();
        self.slots.truncate(full);
        let mut k = 0;
        while k < full {
            let tri = self.slots[k].as_ref().map_or(0, |s| s.tri);
            if listed.binary_search(&tri).is_ok() {
                k += 1;
            } else {
                self.slots[k] = None;
                self.slots.swap(k, full - 1);
                full -= 1;
            }
        }
        self.slots.truncate(full);
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::mesh::{Options, RawTriangle};

    /// Two coplanar triangles sharing an edge (0 and 1), and a steep one (2) on 1's far edge.
    fn mesh() -> Mesh {
        let t = |nodes, line| RawTriangle { nodes, line };
        let raw = [
            t([[0.0, 0.0, 0.0], [1.0, 0.0, 0.0], [1.0, 1.0, 0.0]], 1),
            t([[0.0, 0.0, 0.0], [1.0, 1.0, 0.0], [0.0, 1.0, 0.0]], 2),
            t([[0.0, 1.0, 0.0], [1.0, 1.0, 0.0], [0.5, 1.5, 1.0]], 3),
        ];
        let opt = Options::default();
        let (mut m, _) = Mesh::from_triangles("m", &raw, &opt);
        m.build(&opt, None).unwrap();
        m
    }

    #[test]
    fn a_face_contact_next_to_a_kept_coplanar_one_is_skipped() {
        let m = mesh();
        let mut c = Contacts::default();
        c.mark();
        assert_eq!(c.touch(&m, 0, true, 3), Some(0));
        c.history(0).copy_from_slice(&[1.0, 2.0, 3.0]);
        // 1 is coplanar with 0, whose contact is kept: skipped
        assert_eq!(c.touch(&m, 1, true, 3), None);
        // an edge contact with 1 is not skipped, and copies nothing
        assert_eq!(c.touch(&m, 1, false, 3), Some(1));
        assert_eq!(c.history(1), &[0.0; 3]);
        // 2 is steep: its own contact
        assert_eq!(c.touch(&m, 2, true, 3), Some(2));
        c.clean_up();
        assert_eq!(c.slots.iter().flatten().count(), 3);
    }

    #[test]
    fn sliding_onto_a_coplanar_triangle_takes_the_history_along() {
        let m = mesh();
        let mut c = Contacts::default();
        c.mark();
        c.touch(&m, 0, true, 3);
        c.history(0).copy_from_slice(&[1.0, 2.0, 3.0]);
        c.clean_up();
        // next step: the particle is over 1 only
        c.mark();
        assert_eq!(c.touch(&m, 1, true, 3), Some(1));
        assert_eq!(c.history(1), &[1.0, 2.0, 3.0]);
        c.clean_up();
        assert_eq!(c.slots[0], None);
        assert!(!c.is_empty());
        // a new contact fills the first empty slot
        c.mark();
        c.touch(&m, 1, true, 3);
        assert_eq!(c.touch(&m, 2, false, 3), Some(0));
    }

    #[test]
    fn a_build_packs_the_slots_and_drops_triangles_no_longer_listed() {
        let m = mesh();
        let mut c = Contacts::default();
        c.mark();
        for t in [0, 2, 1] {
            c.touch(&m, t, false, 1);
        }
        c.slots[0] = None;
        // [_, 2, 1]: packed to [1, 2]; 1 no longer listed: [2]
        c.rebuilt(&[0, 2]);
        let tris: Vec<u32> = c.slots.iter().flatten().map(|s| s.tri).collect();
        assert_eq!(tris, [2]);
        assert_eq!(c.slots.len(), 1);
        let mut d = Contacts::default();
        d.mark();
        for t in [0, 2, 1] {
            d.touch(&m, t, false, 1);
        }
        d.slots[0] = None;
        d.rebuilt(&[0, 1, 2]);
        let tris: Vec<u32> = d.slots.iter().flatten().map(|s| s.tri).collect();
        assert_eq!(tris, [1, 2]);
    }
}
