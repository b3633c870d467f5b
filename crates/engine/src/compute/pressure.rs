//! `compute ID all pressure temp-ID [ke] [pair] [bond] [angle] [dihedral] [improper]
//! [kspace] [fix] [virial]`: the pressure (a global scalar) and the pressure tensor (a
//! global vector of six: xx yy zz xy xz yz), as LIGGGHTS 3.8.0's `ComputePressure`:
//!
//! ```text
//! P    = ( dof kB T  + W_xx + W_yy + W_zz ) / 3 / V          (ke and the virial)
//! P_ab = ( K_ab + W_ab ) / V                                (K_ab = sum m v_a v_b)
//! W    = sum over touching pairs (i, j) of  d (x) F,  d = x_i - x_j,  F = force on i
//! ```
//!
//! with `V = Lx Ly Lz` the box volume (`1.0 / (Lx Ly Lz)` first, then the product, as
//! LIGGGHTS), `nktv2p = 1` in si and cgs. `T`, `dof` and `K` are those of the
//! temperature compute `temp-ID` (any compute of style temp, `thermo_temp` included): `T`
//! its scalar, `K` its vector, and `dof` its degrees of freedom (`3 N - extra`, recovered
//! exactly from `T` and the group's `sum m v^2`; when `T = 0` the term is 0 whatever
//! `dof` is). Without keywords every term is included; with keywords only those named:
//! `ke` the kinetic term, `pair` the pair virial, `virial` every term but `ke`. The
//! bond, angle, dihedral, improper and kspace terms are zero in any granular simulation
//! (LIGGGHTS accepts them and adds nothing for atom style granular); so is `fix`: no
//! granroast fix has a global virial, and neither have LIGGGHTS 3.8.0's granular walls
//! (measured: `compute pressure ... fix` prints 0 with walls in contact).
//!
//! The pair virial is LIGGGHTS's global tally (`Pair::ev_tally_xyz`, newton off: half to
//! each owned particle of a pair, so a pair of owned particles adds `d (x) F` and a pair
//! across a periodic face the same through its two list entries). granroast sums the
//! per-particle halves of the step's contact pass
//! ([`super::stress_atom::virial::PairVirial`], kept by a helper fix
//! `<ID>_pressure_virial` that the compute adds) over the particles in index order, where
//! LIGGGHTS adds them pair by pair in its list order: the same terms, equal to round-off.
//! LIGGGHTS evaluates the virial only on steps on which an output asked for it in advance
//! (it stops with "Virial was not tallied on needed timestep" otherwise); granroast has it
//! on every step of a run and after it. Both are intensive: `thermo_modify norm yes` does
//! not divide them.

use super::stress_atom::virial::PairVirial;
use super::stress_atom::VirialKeeper;
use super::{Compute, ComputeHeader};
use crate::error::{InputError, Result};
use crate::particles::groups::ALL_BIT;
use crate::script::Args;
use crate::simulation::Simulation;
use crate::world::World;
use std::sync::{Arc, Mutex, MutexGuard};

/// The store shared by the compute and its helper fix.
type Shared = Arc<Mutex<PairVirial>>;

fn lock(s: &Shared) -> MutexGuard<'_, PairVirial> {
    s.lock().unwrap_or_else(|e| e.into_inner())
}

/// The pressure compute.
pub struct Pressure {
    header: ComputeHeader,
    /// The temperature compute's ID.
    temp_id: String,
    /// The kinetic term is included.
    ke: bool,
    /// The pair virial is included.
    pair: bool,
    store: Shared,
}

/// `compute ID all pressure temp-ID [keywords]`.
pub fn create(
    sim: &mut Simulation,
    header: ComputeHeader,
    args: &mut Args,
) -> Result<Box<dyn Compute>> {
    if header.group != ALL_BIT {
        return Err(InputError::at(
            args.line().words[2].span.clone(),
            "compute pressure must use group all, as in LIGGGHTS",
        ));
    }
    let tw = args.word("temperature compute ID")?;
    check_temperature(sim, &tw.text).map_err(|e| InputError::at(tw.span.clone(), e))?;
    let (ke, pair) = parse_terms(args)?;
    let store = add_keeper(sim, &header, args)?;
    Ok(Box::new(Pressure {
        header,
        temp_id: tw.text.clone(),
        ke,
        pair,
        store,
    }))
}

/// Why `id` cannot be the temperature of a pressure, if it cannot.
fn check_temperature(sim: &Simulation, id: &str) -> std::result::Result<(), String> {
    match sim.computes.iter().find(|c| c.header().id == id) {
        None => Err(format!(
            "unknown compute ID '{id}' for the temperature of compute pressure"
        )),
        Some(c) if c.header().style != "temp" => Err(format!(
            "compute {id} ({}) does not compute a temperature: compute pressure needs a compute of style temp",
            c.header().style
        )),
        Some(_) => Ok(()),
    }
}

/// The keywords: which of the kinetic term and the pair virial are included.
fn parse_terms(args: &mut Args) -> Result<(bool, bool)> {
    if args.is_done() {
        return Ok((true, true));
    }
    let (mut ke, mut pair) = (false, false);
    while !args.is_done() {
        let w = args.word("compute pressure keyword")?;
        match w.text.as_str() {
            "ke" => ke = true,
            "pair" | "virial" => pair = true,
            // zero in a granular simulation (see the module docs)
            "fix" | "bond" | "angle" | "dihedral" | "improper" | "kspace" => {}
            o => {
                return Err(InputError::at(
                    w.span.clone(),
                    format!(
                        "unknown compute pressure keyword '{o}': expected ke, pair, bond, angle, dihedral, improper, kspace, fix or virial"
                    ),
                ))
            }
        }
    }
    Ok((ke, pair))
}

/// Add the helper fix that keeps each contact pass for the pair virial (replacing one
/// of an earlier compute of the same ID).
fn add_keeper(sim: &mut Simulation, header: &ComputeHeader, args: &Args) -> Result<Shared> {
    VirialKeeper::install(sim, &header.id, "pressure", KEEPER_STYLE, args)
}

impl Pressure {
    /// The temperature compute, checked again (it may have been uncomputed).
    fn temperature<'a>(&self, sim: &'a Simulation) -> std::result::Result<&'a dyn Compute, String> {
        check_temperature(sim, &self.temp_id).map_err(|e| self.prefix(e))?;
        let c = sim.computes.iter().find(|c| c.header().id == self.temp_id);
        c.map(|c| c.as_ref())
            .ok_or_else(|| self.prefix("no temperature".into()))
    }

    fn prefix(&self, e: String) -> String {
        format!("compute {} (pressure): {e}", self.header.id)
    }

    /// The six components of the pair virial `W` (zeros without the `pair` term).
    fn virial(&self, w: &World) -> std::result::Result<[f64; 6], String> {
        let mut sum = [0.0; 6];
        if !self.pair {
            return Ok(sum);
        }
        let per_particle = lock(&self.store).virial(w).map_err(|e| self.prefix(e))?;
        for wi in &per_particle {
            for (s, v) in sum.iter_mut().zip(wi) {
                *s += v;
            }
        }
        Ok(sum)
    }

    /// `dof kB T` of the temperature compute (0 without the `ke` term).
    fn kinetic_scalar(&self, sim: &Simulation, depth: usize) -> std::result::Result<f64, String> {
        if !self.ke {
            return Ok(0.0);
        }
        let temp = self.temperature(sim)?;
        let t = match temp.scalar(sim, depth) {
            Some(r) => r?,
            None => return Err(self.prefix("its temperature has no scalar".into())),
        };
        if t == 0.0 {
            return Ok(0.0);
        }
        let kb = super::temp::boltzmann(sim.world.units);
        let p = &sim.world.particles;
        let group = temp.header().group;
        let mut mv2 = 0.0;
        for i in 0..p.nlocal {
            if p.mask[i] & group != 0 {
                let v = p.v[i];
                mv2 += (v[0] * v[0] + v[1] * v[1] + v[2] * v[2]) * p.rmass[i];
            }
        }
        // T = mv2 / (dof kB): dof is a whole number, so this recovers it exactly
        let dof = (mv2 / (kb * t)).round();
        Ok(dof * kb * t)
    }

    /// `1 / V` as LIGGGHTS computes it.
    fn inverse_volume(w: &World) -> f64 {
        let l = super::com::box_lengths(w);
        1.0 / (l[0] * l[1] * l[2])
    }
}

impl Compute for Pressure {
    fn header(&self) -> &ComputeHeader {
        &self.header
    }
    fn scalar(&self, sim: &Simulation, depth: usize) -> Option<std::result::Result<f64, String>> {
        let run = || -> std::result::Result<f64, String> {
            let ke = self.kinetic_scalar(sim, depth)?;
            let v = self.virial(&sim.world)?;
            let inv_volume = Self::inverse_volume(&sim.world);
            Ok(if self.ke {
                (ke + v[0] + v[1] + v[2]) / 3.0 * inv_volume
            } else {
                (v[0] + v[1] + v[2]) / 3.0 * inv_volume
            })
        };
        Some(run())
    }
    fn vector(
        &self,
        sim: &Simulation,
        index: usize,
        depth: usize,
    ) -> Option<std::result::Result<f64, String>> {
        if !(1..=6).contains(&index) {
            return None;
        }
        let run = || -> std::result::Result<f64, String> {
            let v = self.virial(&sim.world)?;
            let inv_volume = Self::inverse_volume(&sim.world);
            if !self.ke {
                return Ok(v[index - 1] * inv_volume);
            }
            let temp = self.temperature(sim)?;
            let k = match temp.vector(sim, index, depth) {
                Some(r) => r?,
                None => return Err(self.prefix("its temperature has no tensor".into())),
            };
            Ok((k + v[index - 1]) * inv_volume)
        };
        Some(run())
    }
}

/// The style of the helper fix.
const KEEPER_STYLE: &str = "pressure/virial";
