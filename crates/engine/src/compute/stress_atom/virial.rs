//! The per-particle pair virial of a step's contact pass, as LIGGGHTS 3.8.0 tallies it
//! (`Pair::ev_tally_xyz`, called by the granular pair styles with the force on the first
//! particle of each touching pair of the half neighbor list):
//!
//! ```text
//! w  = (dx Fx, dy Fy, dz Fz, dx Fy, dx Fz, dy Fz)      d = x_i - x_j,  F = force on i
//! W_i += w / 2,   W_j += w / 2                          (newton off: j when owned)
//! ```
//!
//! With `newton off` a pair across a periodic face is in LIGGGHTS's list twice, under
//! each particle with the other's image, and each entry gives its own particle half; a
//! pair of owned particles is listed once and gives half to each. Primitive and mesh
//! walls (`fix wall/gran`) add nothing: in 3.8.0 they have no per-particle virial
//! (measured: `compute stress/atom fix` is -0 for every particle touching a wall).
//!
//! granroast's contact pass adds every force straight to the particles and keeps no
//! pair force, so the pairs are evaluated again, on the steps the virial is read, from
//! what the pass saw ([`PairVirial`]): the positions (unchanged until the next step's
//! drift), the velocities and angular velocities copied right after the pass (its
//! `post_force`, before the final half kick changes them), and the pair history as it
//! was *before* the pass (the copy taken after the previous step's pass; after a
//! neighbor rebuild in between, carried to the new list by the pairs' atom IDs as the
//! rebuild carries it: a pair that touches takes the last old pair's non-zero history
//! with its IDs). The contact model ([`crate::contact::ContactModel::pair`], the scalar
//! path, which gives the pass's bits) then updates a copy of that history as the pass
//! did, and its force is the pass's force. The contact pass itself is not changed and
//! costs nothing more; the copies cost a few memory copies a step, and only while a
//! reader exists.
//!
//! The contributions go to each particle in the order of the pair list (sorted by the
//! first particle), the order in which the pass adds the forces; a pair across a periodic
//! face gives both of its particles the half of the same `w` (LIGGGHTS computes the
//! second entry's `w` from its own evaluation, equal to round-off).

use crate::contact::PairContact;
use crate::world::World;
use std::collections::HashMap;

/// A copy of the pair list's history.
#[derive(Default)]
struct HistoryCopy {
    /// The step after whose contact pass it was taken.
    step: i64,
    /// The neighbor builds so far then (another value now: the list was rebuilt).
    builds: u64,
    /// Values per pair.
    hist_len: usize,
    /// The history, `hist_len` values per pair.
    history: Vec<f64>,
    /// The pairs' atom IDs.
    ids: Vec<[i64; 2]>,
    /// Whether the copy holds anything.
    valid: bool,
}

impl HistoryCopy {
    fn take_from(&mut self, w: &World) {
        let list = &w.neighbor.list;
        self.step = w.step;
        self.builds = w.neighbor.builds;
        self.hist_len = list.hist_len;
        self.history.clone_from(&list.history);
        self.ids.clone_from(&list.ids);
        self.valid = true;
    }
}

/// What one contact pass saw, besides the positions.
#[derive(Default)]
struct PassState {
    /// The step of the pass.
    step: i64,
    /// Whether the pass updated the history (not in a run's set-up).
    update_history: bool,
    /// Velocities and angular velocities of all particles (owned and ghosts).
    v: Vec<[f64; 3]>,
    omega: Vec<[f64; 3]>,
    /// The history before the pass (when it updated it).
    before: HistoryCopy,
    /// Whether the state holds anything.
    valid: bool,
    /// Counts the passes kept (readers cache their values by it).
    serial: u64,
}

/// Keeps what a step's contact pass saw, to evaluate its pair virial later
/// ([`PairVirial::virial`]). Its owner calls [`PairVirial::after_pass`] right after the
/// pass (a `post_force` hook, and a run's set-up).
#[derive(Default)]
pub struct PairVirial {
    /// The history after the last kept pass: the one before the next step's pass.
    after: HistoryCopy,
    state: PassState,
}

/// One particle's six virial components (xx yy zz xy xz yz).
pub type Six = [f64; 6];

impl PairVirial {
    /// A new, empty store.
    pub fn new() -> Self {
        PairVirial::default()
    }

    /// Right after a contact pass (`setup`: the set-up's pass, which left the history as
    /// it was): keep what the pass saw when `keep_pass` (its virial may be read this
    /// step), and the history it left when `keep_history` (the virial of the next step
    /// may be read).
    pub fn after_pass(&mut self, w: &World, setup: bool, keep_pass: bool, keep_history: bool) {
        if keep_pass {
            let s = &mut self.state;
            s.step = w.step;
            s.update_history = !setup;
            s.v.clone_from(&w.particles.v);
            s.omega.clone_from(&w.particles.omega);
            s.valid = true;
            s.serial += 1;
            std::mem::swap(&mut s.before, &mut self.after);
            // the history before this pass is the one the previous step's pass left
            s.before.valid &= !setup && s.before.step == w.step - 1;
        }
        if keep_history {
            self.after.take_from(w);
        } else {
            self.after.valid = false;
        }
    }

    /// The pass kept for the current step, if any: a number that changes with every pass
    /// kept (for caches).
    pub fn serial(&self, w: &World) -> Option<u64> {
        let s = &self.state;
        (s.valid && s.step == w.step && s.v.len() == w.particles.len()).then_some(s.serial)
    }

    /// The pair virial of this step's pass for the owned particles (LIGGGHTS's `vatom`,
    /// without its sign change); an error when the pass was not kept.
    pub fn virial(&self, w: &World) -> Result<Vec<Six>, String> {
        let p = &w.particles;
        let mut out = vec![[0.0; 6]; p.len()];
        let Some(pair) = w.pair.as_ref() else {
            out.truncate(p.nlocal);
            return Ok(out);
        };
        let s = &self.state;
        if self.serial(w).is_none() {
            return Err(format!(
                "the pair forces of step {} were not kept (the per-particle virial is known on the steps of a run, and after it until the particles change)",
                w.step
            ));
        }
        let list = &w.neighbor.list;
        if list.pairs.is_empty() {
            out.truncate(p.nlocal);
            return Ok(out);
        }
        let Some(mat) = pair.material.as_ref() else {
            return Err("the pair style's materials are not set up yet (run first)".to_string());
        };
        let hl = pair.model.history_len();
        let before = self.history_before(w, hl)?;
        let mut hist = vec![0.0; hl];
        for (k, pr) in list.pairs.iter().enumerate() {
            let (i, j) = (pr[0] as usize, pr[1] as usize);
            let (xi, xj) = (p.x[i], p.x[j]);
            let delta = [xi[0] - xj[0], xi[1] - xj[1], xi[2] - xj[2]];
            // the velocities the pass saw, saved before the integration moved them on
            let c = PairContact {
                vi: s.v[i],
                vj: s.v[j],
                omegai: s.omega[i],
                omegaj: s.omega[j],
                ..PairContact::between(p, i, j, delta, w.frozen_bits, w.dt, s.update_history)
            };
            let radsum = c.radi + c.radj;
            if c.rsq >= radsum * radsum {
                continue;
            }
            hist.copy_from_slice(before.get(k * hl..(k + 1) * hl).unwrap_or(&[]));
            let f = pair.model.pair(mat, &c, &mut hist).force_i;
            let d = delta;
            let v = [
                d[0] * f[0],
                d[1] * f[1],
                d[2] * f[2],
                d[0] * f[1],
                d[0] * f[2],
                d[1] * f[2],
            ];
            let owner_j = if j < p.nlocal {
                j
            } else {
                p.ghost_owner[j - p.nlocal]
            };
            for c in 0..6 {
                out[i][c] += 0.5 * v[c];
            }
            for c in 0..6 {
                out[owner_j][c] += 0.5 * v[c];
            }
        }
        out.truncate(p.nlocal);
        Ok(out)
    }

    /// The history of the current list before this step's pass (`hl` values per pair).
    fn history_before<'a>(&'a self, w: &'a World, hl: usize) -> Result<Vec<f64>, String> {
        let list = &w.neighbor.list;
        let s = &self.state;
        let n = list.pairs.len();
        if hl == 0 {
            return Ok(Vec::new());
        }
        if !s.update_history {
            // the set-up's pass did not change it
            return Ok(Self::sized(&list.history, list.hist_len, hl, n));
        }
        let b = &s.before;
        if !b.valid {
            return Err(format!(
                "the contact history before the pass of step {} was not kept",
                w.step
            ));
        }
        if b.builds == w.neighbor.builds {
            return Ok(Self::sized(&b.history, b.hist_len, hl, n));
        }
        // rebuilt since: carried by atom IDs, as the rebuild did
        let mut carried = vec![0.0; n * hl];
        if b.hist_len != hl {
            return Ok(carried);
        }
        let mut last: HashMap<[i64; 2], usize> = HashMap::new();
        for (k, id) in b.ids.iter().enumerate() {
            if b.history[k * hl..(k + 1) * hl].iter().any(|&v| v != 0.0) {
                last.insert(*id, k);
            }
        }
        let p = &w.particles;
        for (k, pr) in list.pairs.iter().enumerate() {
            let (i, j) = (pr[0] as usize, pr[1] as usize);
            let d = [
                p.x[i][0] - p.x[j][0],
                p.x[i][1] - p.x[j][1],
                p.x[i][2] - p.x[j][2],
            ];
            let radsum = p.radius[i] + p.radius[j];
            if d[0] * d[0] + d[1] * d[1] + d[2] * d[2] >= radsum * radsum {
                continue;
            }
            if let Some(&o) = list.ids.get(k).and_then(|id| last.get(id)) {
                carried[k * hl..(k + 1) * hl].copy_from_slice(&b.history[o * hl..(o + 1) * hl]);
            }
        }
        Ok(carried)
    }

    /// `history` (`have` values per pair) as `want` values per pair for `n` pairs (zeros
    /// where the list keeps none for the model).
    fn sized(history: &[f64], have: usize, want: usize, n: usize) -> Vec<f64> {
        if have == want && history.len() == n * want {
            return history.to_vec();
        }
        vec![0.0; n * want]
    }
}
