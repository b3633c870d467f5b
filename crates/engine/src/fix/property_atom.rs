//! `fix ID group property/atom NAME scalar|vector|vector_one_entry restart ghost reverse
//! V1 [V2 ...]`: a per-particle property of the user's own, `NAME`, with one value
//! (`scalar`) or as many values as defaults are given (`vector`: two or more;
//! `vector_one_entry`: one or more).
//!
//! The property is a registered column of the particles
//! ([`crate::particles::PropSpec`]): every particle that exists when the fix is defined,
//! and every particle created later (insertion, `create_atoms`), starts from the defaults,
//! component by component ([`crate::particles::Particles::set_defaults`]). It is read and
//! written as the built-in columns are:
//!
//! * `set ... property/atom NAME V1 .. Vn` sets it (by atom, type, group or region);
//! * `f_ID` (a `scalar`) and `f_ID[k]` (a vector, `k` = 1 .. n) name it in `dump custom`,
//!   atom-style variables and `compute reduce`;
//! * `set_property NAME V` of the insertion fixes gives new particles another value (a
//!   `scalar` only).
//!
//! What LIGGGHTS 3.8.0 does, measured with small scripts (and what granroast does the
//! same way unless said):
//!
//! * The group is ignored: every particle has the property.
//! * Exactly 4 words before the defaults; the three flags are `yes` or `no` (nothing
//!   else, not `on`/`off`); fewer words: "not enough arguments". A `scalar` takes one
//!   default, a `vector` two or more, `vector_one_entry` any number from one; a default
//!   must be a number.
//! * Outputs name the fix ID, not the property name: `f_NAME` is "Could not find dump
//!   custom fix ID" unless the fix ID is `NAME` too. `f_ID` of a vector and `f_ID[k]` with
//!   `k` = 0 or past the end are refused.
//! * Two property/atom fixes of one property name (different IDs) stop at the second:
//!   "there is already a fix that registers a variable of the same name". A fix defined
//!   again with the same ID (or after `unfix`) starts from its new defaults: the old
//!   values are gone.
//! * The heat fixes' properties (`Temp`, `heatFlux`, `heatSource`, ...) are property/atom
//!   fixes whose ID is the property name. A user's `fix Temp all property/atom Temp ...`
//!   (or `heatSource`, ...) defined before `fix heat/gran` is replaced by the heat fix's
//!   own: the values start again from the heat fix's (initial_temperature, 0), even a
//!   `vector` Temp ([`hand_over`]). Such a property under another fix ID stops at the heat
//!   fix ("already a fix that registers a variable of the same name"), and so does one
//!   defined after the heat fix under another ID.
//! * Restart files: with restart `yes`, the values go into the file under the fix ID; a
//!   property/atom fix defined with that ID after `read_restart` takes them back (whatever
//!   its property name is now). With `no`, or under another ID, it starts from its
//!   defaults.
//! * `set ... property/atom NAME` must be the last keyword of the line and be given
//!   exactly n values ("The number of values for the set property/atom does not match
//!   the number needed"), must come after a `run` following the fix ("May not use the set
//!   command right after fix property/atom without a prior run"), and reads a word that
//!   is not a number as 0.
//!
//! The ghost and reverse flags say whether a model that uses the property may copy it to
//! the periodic images and sum it back; no granroast model reads a user's property, and
//! LIGGGHTS copies it only when such a model asks, so they change nothing here (the
//! images always carry their owner's values).

use super::{Fix, FixHeader, Hooks, PerParticle};
use crate::error::{InputError, Result, Span};
use crate::particles::{PropId, PropSpec};
use crate::script::Args;
use crate::world::World;
use std::collections::HashMap;

/// The style name, as in the restart states' keys.
const STYLE: &str = "property/atom";

/// Which fix defines each user property: property name to fix ID
/// ([`World::atom_properties`]).
pub type Owners = HashMap<String, String>;

/// Properties the heat fixes define (in LIGGGHTS each is a property/atom fix whose ID is
/// its name; `roastDegree` is granroast's `heat/gran/roasting`).
pub const HEAT_PROPERTIES: &[&str] = &[
    "Temp",
    "heatFlux",
    "heatSource",
    crate::simulation::DIRFLUX,
    "nContactsConduction",
    "contactAreaConduction",
    "wallHeattransferCoeff",
    "wallTemp",
    "roastDegree",
];

/// A user's per-particle property.
pub struct PropertyAtom {
    header: FixHeader,
    /// The property name (`set ... property/atom NAME`).
    name: String,
    /// Its column.
    col: PropId,
    /// Values per particle.
    width: usize,
    /// `restartvalue yes`: the values go into restart files.
    restart: bool,
}

/// The shape a style gives, checked against the number of defaults; the message when
/// they do not fit.
fn shape_problem(style: &str, n: usize) -> Option<String> {
    match style {
        "scalar" if n != 1 => Some(format!(
            "style scalar takes exactly 1 default value, found {n}: give one value, or use style vector (or vector_one_entry) for {n} values per particle"
        )),
        "vector" if n < 2 => Some(
            "style vector takes 2 or more default values, found 1: use style scalar for one value per particle (or vector_one_entry for a vector of one, read as f_ID[1])".into(),
        ),
        _ => None,
    }
}

/// Parse the fix line, register the column and give every particle the defaults (or the
/// values a restart file kept for this fix ID).
pub fn create(w: &mut World, header: FixHeader, args: &mut Args) -> Result<Box<dyn Fix>> {
    let name_word = args.word("property name")?;
    let name = name_word.text.clone();
    if name.starts_with('_') {
        return Err(InputError::at(
            name_word.span.clone(),
            format!("property name '{name}' starts with '_', which marks granroast's internal columns: choose a name that starts with a letter"),
        ));
    }
    let style = args.choice(
        "property/atom style",
        &["scalar", "vector", "vector_one_entry"],
    )?;
    let restart = args.choice("restartvalue", &["yes", "no"])? == "yes";
    args.choice("comm_ghost_value", &["yes", "no"])?;
    args.choice("comm_reverse_ghost_value", &["yes", "no"])?;
    if args.is_done() {
        return Err(args.error_next(format!(
            "missing argument: expected the default value(s) of {name} (one for scalar, one per component for vector)"
        )));
    }
    let first_value = args.peek().map(|w| w.span.clone());
    let mut defaults = Vec::new();
    let mut spans = Vec::new();
    while !args.is_done() {
        defaults.push(args.f64(&format!("default value {} of {name}", defaults.len() + 1))?);
        spans.push(args.last().span.clone());
    }
    if let Some(msg) = shape_problem(style, defaults.len()) {
        let at = if style == "scalar" {
            spans[1].clone()
        } else {
            first_value.expect("a value")
        };
        return Err(InputError::at(at, msg));
    }
    check_name_free(w, &header, &name, &name_word.span)?;
    // values a restart file kept for this fix ID, read before the column is reset
    let kept = restart_values(w, &header.id, defaults.len());
    keep_restart_column(w, &header.id, &name);
    let width = defaults.len();
    let col = w.particles.register(PropSpec {
        name: name.clone(),
        width,
        default: defaults[0],
        forward: true,
        reverse: false,
    });
    w.particles.set_defaults(col, defaults.clone());
    let data = w.particles.values_mut(col);
    match kept {
        Some(v) if v.len() <= data.len() => {
            data[..v.len()].copy_from_slice(&v);
            for (i, x) in data[v.len()..].iter_mut().enumerate() {
                *x = defaults[i % width];
            }
        }
        _ => {
            for (i, x) in data.iter_mut().enumerate() {
                *x = defaults[i % width];
            }
        }
    }
    w.atom_properties.insert(name.clone(), header.id.clone());
    Ok(Box::new(PropertyAtom {
        header,
        name,
        col,
        width,
        restart,
    }))
}

/// Fail when `name` is taken: by another property/atom fix, or by the heat fix.
fn check_name_free(w: &World, header: &FixHeader, name: &str, at: &Span) -> Result<()> {
    if let Some(owner) = w.atom_properties.get(name).filter(|o| **o != header.id) {
        return Err(InputError::at(
            at.clone(),
            format!(
                "the per-particle property {name} is already defined by fix {owner} (property/atom): one fix per property name (unfix {owner} first, or define fix {owner} again to replace it)"
            ),
        ));
    }
    if let Some(heat) = w.heat_owner.as_ref() {
        if HEAT_PROPERTIES.contains(&name) && w.particles.find(name).is_some() {
            return Err(InputError::at(
                at.clone(),
                format!(
                    "the per-particle property {name} is already defined by the heat fix {heat}: set its values with `set ... property/atom {name} V`, or define this fix before the heat fix"
                ),
            ));
        }
    }
    Ok(())
}

/// The values of the column a restart file kept for fix `id` (restart `yes`), when it has
/// `width` values per particle; taken out of the world's restart states.
fn restart_values(w: &mut World, id: &str, width: usize) -> Option<Vec<f64>> {
    let state = w
        .restart_states
        .remove(&(id.to_string(), STYLE.to_string()))?;
    let (col, saved_width) = (*state.first()? as usize, *state.get(1)? as usize);
    let p = &w.particles;
    (saved_width == width && col < p.extra.len() && p.extra[col].spec.width == width)
        .then(|| p.extra[col].data[..p.nlocal * width].to_vec())
}

/// A column `name` read from a restart file that another fix ID's saved values point to
/// (a fix renamed its property) is renamed internal, so that this fix starts a column of
/// its own and the other can still take the saved values back.
fn keep_restart_column(w: &mut World, id: &str, name: &str) {
    let Some(col) = w.particles.find(name) else {
        return;
    };
    let pending = w.restart_states.iter().any(|((other, style), s)| {
        style == STYLE && other != id && s.first() == Some(&(col.0 as f64))
    });
    if pending {
        w.particles.extra[col.0].spec.name = format!("_restart_{name}");
    }
}

/// A heat fix (`heat_id`) is about to register its property `name` with the value
/// `default`. A user's property/atom fix of that name whose ID is `name` too is replaced,
/// as in LIGGGHTS: its values start again from `default` and the heat fix owns the
/// column from now on. One under another ID is an error at `span`, as in LIGGGHTS.
pub fn hand_over(
    w: &mut World,
    name: &str,
    default: f64,
    heat_id: &str,
    span: &Span,
) -> Result<()> {
    let Some(owner) = w.atom_properties.get(name).cloned() else {
        return Ok(());
    };
    if owner != name {
        return Err(InputError::at(
            span.clone(),
            format!(
                "fix {heat_id}: the per-particle property {name} is already defined by fix {owner} (property/atom): a heat fix replaces a property/atom fix of its own properties only when its ID is the property name (fix {name} all property/atom {name} ...); unfix {owner} first"
            ),
        ));
    }
    w.atom_properties.remove(name);
    if let Some(col) = w.particles.find(name) {
        w.particles.values_mut(col).fill(default);
        w.particles.component_defaults.remove(&col);
    }
    Ok(())
}

impl Fix for PropertyAtom {
    fn header(&self) -> &FixHeader {
        &self.header
    }
    fn hooks(&self) -> Hooks {
        Hooks::NONE
    }
    fn leaves_motion_alone(&self) -> bool {
        true
    }
    fn per_particle(&self) -> Option<PerParticle> {
        Some(PerParticle::Column(self.col, self.width))
    }
    /// With restart `yes`: the column's index and width (the restart file holds every
    /// column, in order, so the index finds it again after `read_restart`).
    fn restart_state(&self, _w: &World) -> Option<Vec<f64>> {
        self.restart
            .then(|| vec![self.col.0 as f64, self.width as f64])
    }
    /// `unfix`: the property is gone (`set` and outputs no longer know it); its column is
    /// emptied and renamed internal, so a fix defined again starts from its defaults.
    fn remove(&mut self, w: &mut World) {
        if w.atom_properties.get(&self.name) != Some(&self.header.id) {
            // a heat fix took the column over (see `hand_over`): it is the heat fix's now
            return;
        }
        w.atom_properties.remove(&self.name);
        w.particles
            .retire(self.col, format!("_unfixed_{}", self.name));
    }
}

#[cfg(test)]
mod tests {
    use super::shape_problem;

    #[test]
    fn each_style_takes_its_number_of_defaults() {
        assert!(shape_problem("scalar", 1).is_none());
        assert!(shape_problem("scalar", 2).is_some());
        assert!(shape_problem("vector", 1).is_some());
        assert!(shape_problem("vector", 2).is_none());
        assert!(shape_problem("vector_one_entry", 1).is_none());
        assert!(shape_problem("vector_one_entry", 3).is_none());
    }
}
