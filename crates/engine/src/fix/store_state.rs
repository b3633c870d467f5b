//! `fix ID group store/state N input1 input2 ... [com yes|no]`: per-particle values kept
//! from one moment of the simulation (each particle's start position, for a later
//! displacement), as LIGGGHTS 3.8.0 keeps them, given to dumps and other per-particle
//! readers as `f_ID` (one input) or `f_ID[1]` .. `f_ID[n]`.
//!
//! The inputs are attributes (`id type mass x y z xs ys zs xu yu zu ix iy iz vx vy vz fx fy
//! fz radius omegax omegay omegaz tqx tqy tqz`) and references (`c_ID`, `c_ID[I]`, `f_ID`,
//! `f_ID[I]` per-particle, `v_name` atom-style). What LIGGGHTS 3.8.0 does (measured):
//!
//! * The attributes are stored when the fix is defined; the references in the set-up of
//!   the first run after it (`run 0` counts), not again in later set-ups.
//! * With `N > 0` both are stored again at the end of every step that is a multiple of
//!   `N` (not in a set-up); with `N = 0` never again.
//! * An attribute is 0 for particles outside the group; a compute or fix value is not
//!   written for them (it keeps what it held: 0 unless the particle was in the group
//!   before); an atom-style variable gives them 0.
//! * Scaled positions `xs = (x − lo) · (1 / L)`; unwrapped `xu = x + n L` (image count
//!   `n`, box length `L`); with `com yes` the group's centre of mass at that moment,
//!   `c = (Σ m_i u_i) / Σ m_i` over the group (LIGGGHTS' `Group::xcm`; the sums alone
//!   when the mass is 0), is subtracted from `xu yu zu`. The sums run in the order of the
//!   atom IDs ([`in_id_order`]), so they are the same bits on any number of threads;
//!   LIGGGHTS sums in its storage order, which is that of the IDs with
//!   `atom_modify sort 0 0.0` (and before its first atom sort).
//! * The values are kept in restart files: a fix of the same ID defined again after
//!   `read_restart` holds them back (not the values of its definition), and stores its
//!   references again in the set-up of its first run.
//! * A particle inserted later holds 0 until the next store (LIGGGHTS leaves its row
//!   undefined).
//!
//! LIGGGHTS 3.8.0 crashes (segmentation fault) on `N > 0` with references when the fix
//! is defined before the first run; granroast stores them as it would after a run.

use super::spring::in_id_order;
use super::{Answer, Checks, Fix, FixHeader, Hooks, PerParticle, Query};
use crate::compute::com::box_lengths;
use crate::error::{InputError, Result};
use crate::output::values::parse_reference;
use crate::particles::{PropId, PropSpec};
use crate::script::{Args, Word};
use crate::world::World;

/// A particle attribute the fix can store.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
enum Attribute {
    Id,
    Type,
    Mass,
    Radius,
    /// Position component.
    X(usize),
    /// Scaled position component.
    Scaled(usize),
    /// Unwrapped position component (less the centre of mass with `com yes`).
    Unwrapped(usize),
    /// Image count component.
    Image(usize),
    V(usize),
    F(usize),
    Omega(usize),
    Torque(usize),
}

/// The attribute `name` stands for, if any.
fn attribute(name: &str) -> Option<Attribute> {
    use Attribute::*;
    let axis = |c: u8| (c - b'x') as usize;
    let b = name.as_bytes();
    Some(match name {
        "id" => Id,
        "type" => Type,
        "mass" => Mass,
        "radius" => Radius,
        "x" | "y" | "z" => X(axis(b[0])),
        "xs" | "ys" | "zs" => Scaled(axis(b[0])),
        "xu" | "yu" | "zu" => Unwrapped(axis(b[0])),
        "ix" | "iy" | "iz" => Image(axis(b[1])),
        "vx" | "vy" | "vz" => V(axis(b[1])),
        "fx" | "fy" | "fz" => F(axis(b[1])),
        "omegax" | "omegay" | "omegaz" => Omega(axis(b[5])),
        "tqx" | "tqy" | "tqz" => Torque(axis(b[2])),
        _ => return None,
    })
}

/// Attributes of LIGGGHTS' list that a granular particle does not have.
const NOT_ALLOCATED: &[&str] = &[
    "mol", "q", "mux", "muy", "muz", "angmomx", "angmomy", "angmomz",
];

/// The inputs, for messages.
const INPUTS: &str = "id, type, mass, x, y, z, xs, ys, zs, xu, yu, zu, ix, iy, iz, vx, vy, vz, fx, fy, fz, radius, omegax, omegay, omegaz, tqx, tqy, tqz, c_ID, c_ID[I], f_ID, f_ID[I] or v_name";

/// Stores per-particle values.
pub struct StoreState {
    header: FixHeader,
    /// Store again every this many steps (0: never).
    nevery: i64,
    /// Values per particle.
    width: usize,
    /// The column of values.
    col: PropId,
    /// The attributes and the component each goes to.
    attributes: Vec<(usize, Attribute)>,
    /// The references as written, and the component each goes to.
    references: Vec<Word>,
    reference_slots: Vec<usize>,
    /// Per reference: an atom-style variable (0 outside the group, not left alone).
    reference_is_variable: Vec<bool>,
    /// `com yes`.
    com: bool,
    /// The references have not been stored yet (the next set-up stores them).
    first: bool,
    /// The references were checked ([`Fix::checks_passed`]).
    checked: bool,
    /// `com yes`: the group's particles in ID order (kept to reuse its allocation).
    order: Vec<usize>,
}

/// Parse `N input ... [com yes|no]` and store the attributes.
pub fn create(w: &mut World, header: FixHeader, args: &mut Args) -> Result<Box<dyn Fix>> {
    let nevery = args.usize("N (store every this many steps, 0 for once)")? as i64;
    let mut attributes = Vec::new();
    let mut references = Vec::new();
    let mut reference_slots = Vec::new();
    let mut reference_is_variable = Vec::new();
    let mut slot = 0;
    while let Some(v) = args.peek() {
        let name = v.text.as_str();
        if let Some(a) = attribute(name) {
            attributes.push((slot, a));
        } else if NOT_ALLOCATED.contains(&name) {
            return Err(InputError::at(
                v.span.clone(),
                format!("fix store/state: granular particles have no attribute '{name}' (LIGGGHTS: Fix store/state for atom property that isn't allocated)"),
            ));
        } else if let Some(r) = parse_reference(name) {
            let r = r.map_err(|m| InputError::at(v.span.clone(), m))?;
            if r.kind == 'f' && r.id == header.id {
                return Err(InputError::at(
                    v.span.clone(),
                    format!("'{name}': fix {} cannot store its own values", header.id),
                ));
            }
            references.push(v.clone());
            reference_slots.push(slot);
            reference_is_variable.push(r.kind == 'v');
        } else {
            break;
        }
        args.word("input")?;
        slot += 1;
    }
    if slot == 0 {
        return Err(args.error_next(format!("expected a value to store: {INPUTS}")));
    }
    let (com, warnings) = parse_keywords(args)?;
    w.warnings.extend(warnings);
    let width = slot;
    let name = format!("_store_state_{}", header.id);
    // a fix defined again after read_restart takes its values back from the particles
    let kept = header.restarted(w)
        && w.particles
            .find(&name)
            .is_some_and(|c| w.particles.column(c).spec.width == width);
    let col = w.particles.register(PropSpec {
        name,
        width,
        default: 0.0,
        forward: false,
        reverse: false,
    });
    let mut fix = StoreState {
        header,
        nevery,
        width,
        col,
        attributes,
        first: !references.is_empty(),
        references,
        reference_slots,
        reference_is_variable,
        com,
        checked: false,
        order: Vec::new(),
    };
    if !kept {
        w.particles.values_mut(col).fill(0.0);
        fix.store_attributes(w);
    }
    Ok(Box::new(fix))
}

/// The keywords after the inputs: `com yes|no` (repeatable, the last counts); anything
/// else is an error. Also the warnings on repeats.
fn parse_keywords(args: &mut Args) -> Result<(bool, Vec<String>)> {
    let mut com = false;
    let mut seen = crate::script::cursor::Seen::new();
    while let Some(k) = args.peek() {
        let at = args.position();
        match k.text.as_str() {
            "com" => {
                args.word("keyword")?;
                com = args.yes_no("com")?;
                seen.given(args, at);
            }
            other if attribute(other).is_some() || parse_reference(other).is_some() => {
                return Err(InputError::at(
                    k.span.clone(),
                    format!("fix store/state: the values to store come before the keyword com, found '{other}' after it"),
                ));
            }
            other => {
                return Err(InputError::at(
                    k.span.clone(),
                    format!("unknown fix store/state value or keyword '{other}': expected {INPUTS}, or the keyword com (the only keyword of LIGGGHTS 3.8.0)"),
                ));
            }
        }
    }
    Ok((com, seen.take_warnings()))
}

impl StoreState {
    /// Store every attribute input for the owned particles (0 outside the group).
    fn store_attributes(&mut self, w: &mut World) {
        if self.attributes.is_empty() {
            return;
        }
        let group = self.header.group;
        let lens = box_lengths(w);
        let lo = w.domain.bounds.as_ref().map_or([0.0; 3], |b| b.lo);
        let inv = lens.map(|l| 1.0 / l);
        let cm = if self.com {
            self.centre_of_mass(w, lens)
        } else {
            [0.0; 3]
        };
        let n = w.particles.nlocal;
        let width = self.width;
        let p = &mut w.particles;
        let mut data = std::mem::take(&mut p.extra[self.col.0].data);
        for i in 0..n {
            let inside = p.mask[i] & group != 0;
            for &(slot, a) in &self.attributes {
                let v = if !inside {
                    0.0
                } else {
                    match a {
                        Attribute::Id => p.tag[i] as f64,
                        Attribute::Type => p.kind[i] as f64,
                        Attribute::Mass => p.rmass[i],
                        Attribute::Radius => p.radius[i],
                        Attribute::X(d) => p.x[i][d],
                        Attribute::Scaled(d) => (p.x[i][d] - lo[d]) * inv[d],
                        Attribute::Unwrapped(d) => {
                            let u = p.x[i][d] + p.image[i][d] as f64 * lens[d];
                            if self.com {
                                u - cm[d]
                            } else {
                                u
                            }
                        }
                        Attribute::Image(d) => p.image[i][d] as f64,
                        Attribute::V(d) => p.v[i][d],
                        Attribute::F(d) => p.f[i][d],
                        Attribute::Omega(d) => p.omega[i][d],
                        Attribute::Torque(d) => p.torque[i][d],
                    }
                };
                data[i * width + slot] = v;
            }
        }
        p.extra[self.col.0].data = data;
    }

    /// The group's centre of mass from the unwrapped positions, summed in ID order.
    fn centre_of_mass(&mut self, w: &World, lens: [f64; 3]) -> [f64; 3] {
        let p = &w.particles;
        let group = self.header.group;
        in_id_order(p, &mut self.order, |i| p.mask[i] & group != 0);
        let mass = self.order.iter().fold(0.0, |m, &i| m + p.rmass[i]);
        let mut c = [0.0; 3];
        for &i in &self.order {
            let u = p.unwrapped(i, lens);
            for d in 0..3 {
                c[d] += u[d] * p.rmass[i];
            }
        }
        if mass > 0.0 {
            c.iter_mut().for_each(|v| *v /= mass);
        }
        c
    }

    /// Store the references' values (`columns`, one per reference, owned particles in
    /// index order): for the group's particles; a variable gives the others 0.
    fn store_references(&self, w: &mut World, columns: &[Vec<f64>]) {
        let n = w.particles.nlocal;
        let group = self.header.group;
        let width = self.width;
        let p = &mut w.particles;
        let data = &mut p.extra[self.col.0].data;
        for (k, values) in columns.iter().enumerate() {
            let slot = self.reference_slots[k];
            let variable = self.reference_is_variable[k];
            for (i, &x) in values.iter().enumerate().take(n) {
                if p.mask[i] & group != 0 {
                    data[i * width + slot] = x;
                } else if variable {
                    data[i * width + slot] = 0.0;
                }
            }
        }
    }
}

impl Fix for StoreState {
    fn header(&self) -> &FixHeader {
        &self.header
    }
    fn hooks(&self) -> Hooks {
        if self.nevery > 0 {
            Hooks::END_OF_STEP
        } else {
            Hooks::NONE
        }
    }
    fn part(&self) -> crate::timing::Part {
        crate::timing::Part::Output
    }
    fn leaves_motion_alone(&self) -> bool {
        // it reads velocities only on its steps, which count as output steps
        true
    }
    fn wants_evaluation(&self, w: &World, setup: bool) -> Option<Query<'_>> {
        let due = if setup {
            self.first
        } else {
            self.nevery > 0 && w.step % self.nevery == 0
        };
        due.then_some(Query::PerParticle(&self.references))
    }
    fn evaluated(&mut self, w: &mut World, answer: Answer) -> Result<()> {
        let Answer::PerParticle(columns) = answer else {
            return Ok(());
        };
        if self.first {
            // the set-up of the first run: the references only
            self.first = false;
        } else {
            self.store_attributes(w);
        }
        self.store_references(w, &columns);
        Ok(())
    }
    fn pending_checks(&self) -> Option<Checks<'_>> {
        (!self.checked).then_some(Checks {
            file: None,
            values: &[],
            per_particle: &self.references,
            every: self.nevery,
        })
    }
    fn checks_passed(&mut self) -> Result<()> {
        self.checked = true;
        Ok(())
    }
    fn per_particle(&self) -> Option<PerParticle> {
        Some(PerParticle::Column(self.col, self.width))
    }
    fn restart_state(&self, _w: &World) -> Option<Vec<f64>> {
        // the values travel with the particles; this marks the fix as saved
        Some(vec![self.width as f64])
    }
    fn remove(&mut self, w: &mut World) {
        w.particles
            .retire(self.col, format!("_unfixed_store_state_{}", self.header.id));
    }
}
