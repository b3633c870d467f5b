//! What `fix setforce` and `fix addforce` share: their three force components (a number,
//! `NULL` for setforce, or `v_name`, a variable) and the `region` keyword that restricts
//! them to the particles inside a region.
//!
//! A variable component is evaluated every time the fix's `post_force` runs (each step,
//! and the set-up of a run), right before it, as LIGGGHTS 3.8.0 does (measured): an
//! equal-style variable gives one value for all particles, an atom-style one a value per
//! particle, and both see that moment's state: the positions and velocities after the
//! step's first half (`step`, `time` of the step), the forces of the contact pass plus what
//! the `post_force` fixes defined before it added. The variable need not exist when the
//! fix is defined, only when a run starts; an undefined one, or one of another style, stops
//! the run (the fix asks the simulation through [`Fix::post_force_variables`]).
//!
//! [`Fix::post_force_variables`]: super::Fix::post_force_variables

use crate::domain::region::region_word;
use crate::domain::Region;
use crate::error::{InputError, Result};
use crate::particles::Particles;
use crate::script::cursor::Seen;
use crate::script::Args;
use crate::world::World;

/// One force component as written.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Component {
    /// A constant (force units).
    Value(f64),
    /// `NULL`: leave this component alone (setforce).
    Null,
    /// `v_name`: the variable at this index of [`Components::variables`].
    Variable(usize),
}

/// The three components of a fix, with the names of the variables among them and their
/// values of the current `post_force` (one per owned particle, handed over by the run
/// loop through [`Components::set_values`]).
#[derive(Clone, Debug, PartialEq)]
pub struct Components {
    /// `fx fy fz` as written.
    pub comps: [Component; 3],
    /// The names of the variables (without `v_`), in the order they were written.
    pub variables: Vec<String>,
    /// Their values per owned particle, as last evaluated.
    values: Vec<Vec<f64>>,
}

impl Components {
    /// Whether a component is a variable.
    pub fn has_variables(&self) -> bool {
        !self.variables.is_empty()
    }
    /// The values of [`Components::variables`] for this `post_force`.
    pub fn set_values(&mut self, values: Vec<Vec<f64>>) {
        self.values = values;
    }
    /// Component `d` for owned particle `i`; None for `NULL`. A variable whose values were
    /// not handed over (cannot happen in a run) counts as `NULL`.
    pub fn get(&self, d: usize, i: usize) -> Option<f64> {
        match self.comps[d] {
            Component::Value(v) => Some(v),
            Component::Null => None,
            Component::Variable(k) => self.values.get(k).and_then(|v| v.get(i)).copied(),
        }
    }
}

/// The three components `fx fy fz` of fix `style`; `NULL` is allowed where `null_ok`.
pub fn components(args: &mut Args, style: &str, null_ok: bool) -> Result<Components> {
    let mut out = Components {
        comps: [Component::Null; 3],
        variables: Vec::new(),
        values: Vec::new(),
    };
    for (d, name) in ["fx", "fy", "fz"].iter().enumerate() {
        let w = args.word(&format!(
            "{name} (a number{})",
            if null_ok { " or NULL" } else { "" }
        ))?;
        out.comps[d] = match w.text.as_str() {
            "NULL" if null_ok => Component::Null,
            t if t.starts_with("v_") => {
                let var = &t[2..];
                if var.is_empty() {
                    return Err(InputError::at(
                        w.span.clone(),
                        format!("fix {style}: expected a variable name after 'v_' for {name}"),
                    ));
                }
                out.variables.push(var.to_string());
                Component::Variable(out.variables.len() - 1)
            }
            t => Component::Value(t.parse::<f64>().ok().filter(|v| v.is_finite()).ok_or_else(
                || {
                    InputError::at(
                        w.span.clone(),
                        format!(
                            "fix {style}: expected a number{} for {name}, found '{t}' (or v_name for a variable)",
                            if null_ok { " or NULL" } else { "" }
                        ),
                    )
                },
            )?),
        };
    }
    Ok(out)
}

/// The keywords after the components: `region ID` (the region must exist). `energy v_name`
/// of fix addforce is named as not supported yet. A keyword given twice keeps its last
/// value and warns.
pub fn region_keyword(w: &mut World, args: &mut Args, style: &str) -> Result<Option<String>> {
    let mut region = None;
    let mut seen = Seen::new();
    while let Some(k) = args.peek() {
        let at = args.position();
        args.word("keyword")?;
        match k.text.as_str() {
            "region" => {
                let r = region_word(args, &w.regions, None)?;
                region = Some(r.text.clone());
            }
            "energy" if style == "addforce" => {
                return Err(InputError::at(
                    k.span.clone(),
                    "fix addforce keyword 'energy' is not supported yet by granroast (the potential energy f_ID is -x·F, from the unwrapped positions)",
                ))
            }
            other => {
                let expected = if style == "addforce" {
                    "region (energy is not supported yet)"
                } else {
                    "region"
                };
                return Err(InputError::at(
                    k.span.clone(),
                    format!("unknown fix {style} keyword '{other}': expected {expected}"),
                ));
            }
        }
        seen.given(args, at);
    }
    w.warnings.extend(seen.take_warnings());
    Ok(region)
}

/// The region named by `id` among `regions`, looked up once per `post_force` (None: no
/// region named, every particle of the group takes the force).
pub fn find_region<'a>(regions: &'a [Region], id: Option<&str>) -> Option<&'a Region> {
    id.and_then(|id| regions.iter().find(|r| r.id == id))
}

/// Whether owned particle `i` takes the force: in `group`, and inside `region` if one is
/// given (tested at its current position, as LIGGGHTS does).
pub fn applies(p: &Particles, group: u32, region: Option<&Region>, i: usize) -> bool {
    p.mask[i] & group != 0 && region.is_none_or(|r| r.contains(p.x[i]))
}
