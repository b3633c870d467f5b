//! `fix ID group property/global NAME STYLE values...`: defines a material
//! property (see [`crate::properties`]). Styles:
//!
//! ```text
//! scalar V
//! vector V1 V2 ...
//! peratomtype V1 .. VN            one value per atom type
//! peratomtypepair N V11 .. VNN    N x N values, row by row
//! matrix NCOLS V...               row-major
//! ```
//!
//! The values are checked when a model reads them (it knows the valid
//! range); here only the shape is checked. A name no model reads but close to
//! one that a model does (a typo: see [`super::property_names`]) gets a
//! warning with a suggestion.

use super::property_names;
use super::{Fix, FixHeader, Hooks};
use crate::error::{InputError, Result, Span};
use crate::properties::{GlobalProperty, GlobalValue};
use crate::script::Args;
use crate::world::World;

/// Holds nothing at run time: the values live in the world's material database.
pub struct PropertyGlobal {
    header: FixHeader,
    name: String,
    value: GlobalValue,
}

/// Parse the property and store it in the material database.
pub fn create(w: &mut World, header: FixHeader, args: &mut Args) -> Result<Box<dyn Fix>> {
    let name_word = args.word("property name (e.g. youngsModulus)")?;
    let first = args.line().words[0].span.clone();
    let style = args.choice(
        "property/global style",
        &[
            "scalar",
            "vector",
            "peratomtype",
            "peratomtypepair",
            "matrix",
            "atomtype",
            "atomtypepair",
        ],
    )?;
    let mut spans = Vec::new();
    let read_rest = |args: &mut Args, spans: &mut Vec<Span>| -> Result<Vec<f64>> {
        let mut vals = Vec::new();
        while !args.is_done() {
            vals.push(args.f64(&format!("value of {}", name_word.text))?);
            spans.push(args.last().span.clone());
        }
        Ok(vals)
    };
    let value = match style {
        "scalar" => {
            let v = args.f64(&format!("value of {}", name_word.text))?;
            spans.push(args.last().span.clone());
            args.finish()?;
            GlobalValue::Scalar(v)
        }
        "vector" | "peratomtype" | "atomtype" => {
            let vals = read_rest(args, &mut spans)?;
            if vals.is_empty() {
                return Err(args.error_next(format!(
                    "missing argument: expected the values of {}",
                    name_word.text
                )));
            }
            if style == "vector" {
                GlobalValue::Vector(vals)
            } else {
                GlobalValue::PerType(vals)
            }
        }
        "peratomtypepair" | "atomtypepair" => {
            let n = args.positive("number of atom types N")?;
            let nspan = args.last().span.clone();
            let vals = read_rest(args, &mut spans)?;
            if n.checked_mul(n) != Some(vals.len()) {
                return Err(InputError::at(
                    nspan,
                    format!(
                        "{} peratomtypepair {n} needs {} values ({n} x {n}), found {}",
                        name_word.text,
                        n as u128 * n as u128,
                        vals.len()
                    ),
                ));
            }
            GlobalValue::PerTypePair { n, values: vals }
        }
        _ => {
            let cols = args.positive("number of matrix columns")?;
            let cspan = args.last().span.clone();
            let vals = read_rest(args, &mut spans)?;
            if vals.is_empty() || vals.len() % cols != 0 {
                return Err(InputError::at(
                    cspan,
                    format!(
                        "matrix with {cols} columns needs a multiple of {cols} values, found {}",
                        vals.len()
                    ),
                ));
            }
            GlobalValue::Matrix { cols, values: vals }
        }
    };
    // as LIGGGHTS: one fix per property name (a second one would silently win)
    if let Some(other) = w.props.get(&name_word.text) {
        return Err(InputError::at(
            name_word.span.clone(),
            format!(
                "{} is already defined by fix {}: one fix per property (unfix {} first, or define fix {} again to replace it)",
                name_word.text, other.fix_id, other.fix_id, other.fix_id
            ),
        ));
    }
    if let Some(msg) = typo_warning(&name_word.text, &name_word.span) {
        w.warnings.push(msg);
    }
    w.props.define(GlobalProperty {
        name: name_word.text.clone(),
        fix_id: header.id.clone(),
        value: value.clone(),
        span: first,
        value_spans: spans,
    });
    Ok(Box::new(PropertyGlobal {
        header,
        name: name_word.text.clone(),
        value,
    }))
}

/// The warning for a name that reads as a misspelling of a property a model
/// reads: `FILE:LINE:COL: no model reads ...; did you mean ...?`, the line and
/// a caret line under the name.
fn typo_warning(name: &str, at: &Span) -> Option<String> {
    let known = property_names::typo_of(name);
    if known.is_empty() {
        return None;
    }
    let names: Vec<String> = known.iter().map(|k| format!("'{k}'")).collect();
    let msg = format!(
        "no model reads a property '{name}'; did you mean {}?",
        names.join(" or ")
    );
    Some(crate::error::located(at, &msg))
}

impl Fix for PropertyGlobal {
    fn header(&self) -> &FixHeader {
        &self.header
    }
    fn hooks(&self) -> Hooks {
        Hooks::NONE
    }
    fn scalar(&self, _w: &World) -> Option<f64> {
        match &self.value {
            GlobalValue::Scalar(v) => Some(*v),
            _ => None,
        }
    }
    fn vector(&self, _w: &World, index: usize) -> Option<f64> {
        let vals = match &self.value {
            GlobalValue::Scalar(_) => return None,
            GlobalValue::Vector(v) | GlobalValue::PerType(v) => v,
            GlobalValue::PerTypePair { values, .. } | GlobalValue::Matrix { values, .. } => values,
        };
        index.checked_sub(1).and_then(|k| vals.get(k)).copied()
    }
    fn remove(&mut self, w: &mut World) {
        let _ = &self.name;
        w.props.remove_fix(&self.header.id);
    }
}
