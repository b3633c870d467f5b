//! What `fix setforce` and `fix addforce` share: their three force components (a number,
//! `NULL` for setforce, or a variable, which is not supported yet) and the `region`
//! keyword that restricts them to the particles inside a region.

use crate::error::{InputError, Result};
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
}

/// The three components `fx fy fz` of fix `style`; `NULL` is allowed where `null_ok`.
pub fn components(args: &mut Args, style: &str, null_ok: bool) -> Result<[Component; 3]> {
    let mut out = [Component::Null; 3];
    for (d, name) in ["fx", "fy", "fz"].iter().enumerate() {
        let w = args.word(&format!(
            "{name} (a number{})",
            if null_ok { " or NULL" } else { "" }
        ))?;
        out[d] = match w.text.as_str() {
            "NULL" if null_ok => Component::Null,
            t if t.starts_with("v_") => {
                return Err(InputError::at(
                    w.span.clone(),
                    format!(
                        "fix {style}: a variable as force component ({t}) is not supported yet by granroast: give a number"
                    ),
                ))
            }
            t => Component::Value(t.parse::<f64>().ok().filter(|v| v.is_finite()).ok_or_else(
                || {
                    InputError::at(
                        w.span.clone(),
                        format!(
                            "fix {style}: expected a number{} for {name}, found '{t}'",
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
                let r = args.word("region ID")?;
                if w.region(&r.text).is_none() {
                    return Err(InputError::at(
                        r.span.clone(),
                        format!("unknown region ID '{}'", r.text),
                    ));
                }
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

/// Whether owned particle `i` takes the force: in `group`, and inside `region` if one is
/// named (tested at its current position, as LIGGGHTS does).
pub fn applies(w: &World, group: u32, region: Option<&str>, i: usize) -> bool {
    let p = &w.particles;
    p.mask[i] & group != 0
        && region.is_none_or(|id| w.region(id).is_none_or(|r| r.contains(p.x[i])))
}
