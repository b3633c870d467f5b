//! An insert fix's copy of its distribution against the fixes it was made from.
//!
//! A distribution copies its templates when it is defined, and an insert fix
//! copies its distribution (see the module docs): what a fix inserts is fixed
//! when it is defined. When the script later defines one of those fixes again
//! with other values, the copy no longer says what the script says. LIGGGHTS
//! 3.8.0 keeps pointers to the fixes instead: a template or distribution
//! defined again leaves it reading the replaced fix (the new values came out
//! in a test, but nothing promises it), and one removed by `unfix` makes it
//! crash. granroast stops with an error in the first case, where the particles
//! would differ from what the script says, and goes on with its copy in the
//! second (the script removed the fix, the copy is all there is):
//!
//! - an insert fix is defined with a distribution made from a template that
//!   has been defined again since: error at the `distributiontemplate` ID;
//! - before a run, an insert fix that still has particles to insert holds a
//!   distribution, or a template in it, that has been defined again since:
//!   error at the new definition. An insert fix that is done inserting
//!   (`insert_every once` after its insertion, or its total reached) does not
//!   care, so a script may define new templates for a next insert fix.
//!
//! A definition again with the same values changes nothing and is no error.

use super::{Distribution, Registry, Template};
use crate::error::{InputError, Result, Span};

/// `file:line` of a definition.
fn place(span: &Option<Span>) -> String {
    match span {
        Some(s) => s.place(),
        None => "an earlier line".to_string(),
    }
}

/// The first template of `d` whose fix has since been defined again with other
/// values: (the copy in `d`, the fix's current template).
fn stale_template<'a>(
    d: &'a Distribution,
    reg: &'a Registry,
) -> Option<(&'a Template, &'a Template)> {
    d.components.iter().find_map(|c| {
        reg.template(&c.template.id)
            .filter(|now| !now.same_definition(&c.template))
            .map(|now| (&c.template, now))
    })
}

/// At an insert fix's definition: its distribution `d` (from the registry)
/// against the templates it was made from. The error is located at `at`, the
/// `distributiontemplate` ID word.
pub fn check_at_definition(d: &Distribution, reg: &Registry, at: &Span) -> Result<()> {
    let Some((copy, now)) = stale_template(d, reg) else {
        return Ok(());
    };
    Err(InputError::at(
        at.clone(),
        format!(
            "distribution {dist} ({dist_at}) holds template {t} as {copy_at} defined it, but \
             {now_at} defined {t} again with other values: define {dist} again after {now_at} \
             to insert the new template, or give the new template an ID of its own",
            dist = d.id,
            dist_at = place(&d.defined_at),
            t = copy.id,
            copy_at = place(&copy.defined_at),
            now_at = place(&now.defined_at),
        ),
    ))
}

/// Before a run, for the insert fix `user` (defined at `user_at`) that still
/// has particles to insert: its copy `d` against the distribution and
/// template fixes as they are now. The error is located at the new definition.
pub fn check_before_run(
    d: &Distribution,
    reg: &Registry,
    user: &str,
    user_at: &Span,
) -> Result<()> {
    let user_place = user_at.place();
    if let Some(now) = reg.distribution(&d.id) {
        if !now.same_definition(d) {
            return Err(InputError::at(
                now.defined_at.clone().unwrap_or_else(|| user_at.clone()),
                format!(
                    "fix {dist} is defined again here with other values, but fix {user} \
                     ({user_place}) copied the earlier {dist} ({dist_at}) and has particles \
                     left to insert: define {user} again after this line to insert the new \
                     distribution (or unfix it before this line), or give the new \
                     distribution an ID of its own",
                    dist = d.id,
                    dist_at = place(&d.defined_at),
                ),
            ));
        }
    }
    let Some((copy, now)) = stale_template(d, reg) else {
        return Ok(());
    };
    Err(InputError::at(
        now.defined_at.clone().unwrap_or_else(|| user_at.clone()),
        format!(
            "fix {t} is defined again here with other values, but fix {user} ({user_place}) \
             inserts distribution {dist} ({dist_at}), made from the earlier {t} ({copy_at}), \
             and has particles left to insert: define {dist} and {user} again after this \
             line, or give the new template an ID of its own",
            t = copy.id,
            dist = d.id,
            dist_at = place(&d.defined_at),
            copy_at = place(&copy.defined_at),
        ),
    ))
}
