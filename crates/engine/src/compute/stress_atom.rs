//! `compute ID group stress/atom [ke] [pair] [fix] [virial]`: the per-particle stress
//! tensor times volume, a per-particle array of six columns (xx yy zz xy xz yz), as
//! LIGGGHTS 3.8.0's `ComputeStressAtom` computes it for granular pairs:
//!
//! ```text
//! S_i,ab = -( m_i v_i,a v_i,b  +  W_i,ab )       (mvv2e = nktv2p = 1 in every unit style)
//! ```
//!
//! with the kinetic term (`ke`) summed as `(m v_a) v_b` and the pair virial `W_i` of the
//! step's contact pass (`pair`: half of `d F` of each of the particle's contacts, see
//! [`virial`]). In LIGGGHTS the whole sum is multiplied by `-nktv2p`, so a particle
//! of the group without contacts or velocity gets `-0`; particles outside the group get
//! `+0`. The velocities of the kinetic term are the current ones (after the step's final
//! half kick), the virial is the pass's. Without keywords both terms are included (and
//! LIGGGHTS's bond, angle, dihedral, improper, kspace and fix terms, all zero for a
//! granular system: no granroast fix has a per-particle virial, and neither have
//! LIGGGHTS 3.8.0's walls, measured); `virial` is every term but `ke`; `fix` alone gives
//! `-0` everywhere, as in LIGGGHTS. `bond`, `angle`, `dihedral`, `improper` and `kspace`
//! are refused: granroast has no bonds and no long-range solver.
//!
//! The virial is known on the steps of a run and after it (the store of [`virial`] is
//! filled after every contact pass by a helper fix, `<ID>_stress_atom_virial`, that the
//! compute adds; it goes idle once the compute is uncomputed). LIGGGHTS tallies it only on
//! the steps an output asks for it in advance and stops with "Per-atom virial was not
//! tallied on needed timestep" otherwise; granroast has it on every step.

pub mod virial;

use super::{Compute, ComputeHeader};
use crate::error::{InputError, Result};
use crate::fix::{Fix, FixHeader, Hooks};
use crate::script::Args;
use crate::simulation::Simulation;
use crate::world::World;
use std::sync::{Arc, Mutex, MutexGuard};
use virial::{PairVirial, Six};

/// The store shared by the compute and its helper fix.
type Shared = Arc<Mutex<PairVirial>>;

fn lock(s: &Shared) -> MutexGuard<'_, PairVirial> {
    s.lock().unwrap_or_else(|e| e.into_inner())
}

/// Which terms are summed.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
struct Terms {
    ke: bool,
    pair: bool,
}

/// The compute.
pub struct StressAtom {
    header: ComputeHeader,
    terms: Terms,
    store: Shared,
    /// The stresses of the last evaluation and the pass they are of.
    cache: Mutex<Option<(u64, Vec<Six>)>>,
}

/// `compute ID group stress/atom [keywords]`.
pub fn create(
    sim: &mut Simulation,
    header: ComputeHeader,
    args: &mut Args,
) -> Result<Box<dyn Compute>> {
    let terms = parse_terms(args)?;
    let store = VirialKeeper::install(sim, &header.id, "stress/atom", "stress/atom/virial", args)?;
    Ok(Box::new(StressAtom {
        header,
        terms,
        store,
        cache: Mutex::new(None),
    }))
}

/// The keywords (none: every term).
fn parse_terms(args: &mut Args) -> Result<Terms> {
    if args.is_done() {
        return Ok(Terms {
            ke: true,
            pair: true,
        });
    }
    let mut t = Terms {
        ke: false,
        pair: false,
    };
    while !args.is_done() {
        let w = args.word("stress/atom keyword")?;
        match w.text.as_str() {
            "ke" => t.ke = true,
            "pair" | "virial" => t.pair = true,
            "fix" => {}
            "bond" | "angle" | "dihedral" | "improper" | "kspace" => {
                return Err(InputError::at(
                    w.span.clone(),
                    format!(
                        "compute stress/atom {} is not supported by granroast (it has no bonds, angles, dihedrals, impropers or kspace; use ke, pair, fix or virial)",
                        w.text
                    ),
                ))
            }
            o => {
                return Err(InputError::at(
                    w.span.clone(),
                    format!(
                        "unknown compute stress/atom keyword '{o}': expected ke, pair, fix or virial"
                    ),
                ))
            }
        }
    }
    Ok(t)
}

impl StressAtom {
    /// The six columns of every owned particle.
    fn stresses(&self, sim: &Simulation) -> std::result::Result<Vec<Six>, String> {
        let w = &sim.world;
        let store = lock(&self.store);
        let serial = store.serial(w);
        let mut cache = self.cache.lock().unwrap_or_else(|e| e.into_inner());
        if let (Some(s), Some((cs, values))) = (serial, cache.as_ref()) {
            if *cs == s && values.len() == w.particles.nlocal {
                return Ok(values.clone());
            }
        }
        let prefix = |e: String| format!("compute {} (stress/atom): {e}", self.header.id);
        let mut s = if self.terms.pair {
            store.virial(w).map_err(prefix)?
        } else {
            vec![[0.0; 6]; w.particles.nlocal]
        };
        drop(store);
        finish(w, self.header.group, self.terms.ke, &mut s);
        if let Some(serial) = serial {
            *cache = Some((serial, s.clone()));
        }
        Ok(s)
    }
}

/// LIGGGHTS's last steps on the summed virial `s`: zero outside `group`, add the kinetic
/// term `(m v_a) v_b` when `ke`, multiply the group's values by `-nktv2p = -1`.
pub fn finish(w: &World, group: u32, ke: bool, s: &mut [Six]) {
    let p = &w.particles;
    for (i, si) in s.iter_mut().enumerate() {
        if p.mask[i] & group == 0 {
            *si = [0.0; 6];
            continue;
        }
        if ke {
            let m = p.rmass[i];
            let v = p.v[i];
            si[0] += m * v[0] * v[0];
            si[1] += m * v[1] * v[1];
            si[2] += m * v[2] * v[2];
            si[3] += m * v[0] * v[1];
            si[4] += m * v[0] * v[2];
            si[5] += m * v[1] * v[2];
        }
        for c in si.iter_mut() {
            *c *= -1.0;
        }
    }
}

impl Compute for StressAtom {
    fn header(&self) -> &ComputeHeader {
        &self.header
    }

    fn per_particle(
        &self,
        sim: &Simulation,
        col: usize,
    ) -> Option<std::result::Result<Vec<f64>, String>> {
        if !(1..=6).contains(&col) {
            return None;
        }
        Some(
            self.stresses(sim)
                .map(|s| s.iter().map(|v| v[col - 1]).collect()),
        )
    }
}

/// The helper fix: fills the store after every contact pass while the compute exists
/// (also compute pressure's).
pub(crate) struct VirialKeeper {
    header: FixHeader,
    store: Shared,
}

impl VirialKeeper {
    /// Add the helper fix `<compute ID>_<suffix>` of style `style` (`stress/atom/virial`,
    /// `pressure/virial`) that keeps each contact pass for compute `compute` of style
    /// `what`, replacing one of an earlier compute of the same ID; returns the store it
    /// fills. An error at the compute's ID when a user fix has the helper's ID.
    pub(crate) fn install(
        sim: &mut Simulation,
        compute: &str,
        what: &str,
        style: &str,
        args: &Args,
    ) -> Result<Shared> {
        let store: Shared = Arc::new(Mutex::new(PairVirial::new()));
        let id = format!("{compute}_{}", style.replace('/', "_"));
        if let Some(k) = sim.fixes.iter().position(|f| f.header().id == id) {
            if sim.fixes[k].header().style != style {
                let other = &sim.fixes[k].header().style;
                return Err(InputError::at(
                    args.line().words[1].span.clone(),
                    format!(
                        "compute {what} {compute} keeps its contact virial in a fix {id}, but fix {id} ({other}) exists: give the compute another ID"
                    ),
                ));
            }
            let mut old = sim.fixes.remove(k);
            old.remove(&mut sim.world);
        }
        sim.fixes.push(Box::new(VirialKeeper {
            header: FixHeader {
                id,
                group_name: "all".to_string(),
                group: crate::particles::groups::ALL_BIT,
                style: style.to_string(),
            },
            store: store.clone(),
        }));
        Ok(store)
    }

    fn keep(&mut self, w: &World, setup: bool) {
        // the compute was uncomputed: nothing reads the store any more
        if Arc::strong_count(&self.store) < 2 {
            return;
        }
        lock(&self.store).after_pass(w, setup, true, true);
    }
}

impl Fix for VirialKeeper {
    fn header(&self) -> &FixHeader {
        &self.header
    }
    /// No hook once the compute is gone (`uncompute`), so that the walls and gravity go
    /// back into the contact pass's threads.
    fn hooks(&self) -> Hooks {
        if Arc::strong_count(&self.store) < 2 {
            Hooks::NONE
        } else {
            Hooks::POST_FORCE
        }
    }
    fn part(&self) -> crate::timing::Part {
        crate::timing::Part::Output
    }
    fn setup(&mut self, w: &mut World) {
        self.keep(w, true);
    }
    fn post_force(&mut self, w: &mut World) {
        self.keep(w, false);
    }
}
