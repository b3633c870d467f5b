//! `compute_modify ID keyword value ...`: change the degrees of freedom of a temperature
//! compute (see [`crate::compute::temp`]), as LIGGGHTS 3.8.0 does:
//!
//! * `extra N`: subtract the integer `N` instead of 3 from `3 N_particles`;
//! * `dynamic yes|no`: count the group's particles at every evaluation (`yes`) or once per
//!   run, when it starts (`no`, the default).
//!
//! Keywords are read in order; one given twice keeps its last value (with a warning).
//! Measured on LIGGGHTS 3.8.0, where granroast is stricter:
//!
//! * LIGGGHTS accepts `extra` and `dynamic` on any compute (a `ke`, a `reduce`) and
//!   ignores them there; granroast refuses them on a compute that is not a temperature.
//! * LIGGGHTS' `thermo yes|no` concerns only `compute pe`, which granroast does not have:
//!   it is refused as unsupported.
//! * LIGGGHTS reads `extra` with C `atoi` after checking that it holds only digits and
//!   signs (`--3` gives 0, `3-` gives 3, an overflow anything); granroast wants a plain
//!   integer that fits a 32-bit `int`.
//! * The later LAMMPS names `extra/dof` and `dynamic/dof` are errors in LIGGGHTS 3.8.0 and
//!   here (the message names the 3.8.0 keyword).
//! * LIGGGHTS warns on any `compute_modify thermo_temp` that changing the thermo_temp
//!   compute is deprecated (even before an error in the same command); granroast warns
//!   the same once the command has been read without error.

use crate::compute::{self, temp::DofSettings};
use crate::error::{InputError, Result};
use crate::script::cursor::Seen;
use crate::script::{Args, Word};
use crate::simulation::Simulation;

/// The keywords of LIGGGHTS 3.8.0's `compute_modify` that granroast has.
const KEYWORDS: &[&str] = &["extra", "dynamic"];

/// `compute_modify ID keyword value ...`.
pub fn compute_modify(sim: &mut Simulation, args: &mut Args) -> Result<()> {
    let idw = args.word("compute ID")?;
    let k = find_compute(sim, idw)?;
    if args.is_done() {
        return Err(args.error_next(format!(
            "missing argument: expected a compute_modify keyword ({})",
            KEYWORDS.join(", ")
        )));
    }
    let header = sim.computes[k].header().clone();
    let mut settings = sim.computes[k].dof_settings_mut().map(|d| *d);
    let mut seen = Seen::new();
    while let Some(kw) = args.peek() {
        let at = args.position();
        keyword_known(kw)?;
        let Some(s) = settings.as_mut() else {
            return Err(InputError::at(
                kw.span.clone(),
                format!(
                    "compute_modify {}: compute {} is style {}, which has no degrees of freedom (extra and dynamic apply to compute temp only; LIGGGHTS accepts and ignores them here)",
                    kw.text, header.id, header.style
                ),
            ));
        };
        args.word("compute_modify keyword")?;
        read_value(args, &kw.text, s)?;
        seen.given(args, at);
    }
    if let Some(d) = sim.computes[k].dof_settings_mut() {
        *d = settings.expect("a temperature has settings");
    }
    for text in seen.take_warnings() {
        sim.log.warn(&text);
    }
    if idw.text == compute::THERMO_TEMP {
        seen.warn(
            &idw.span,
            "changing compute thermo_temp: LIGGGHTS 3.8.0 warns that changing the thermo_temp compute is deprecated; a compute temp of another ID does the same without this warning",
        );
        for text in seen.take_warnings() {
            sim.log.warn(&text);
        }
    }
    Ok(())
}

/// The index of compute `idw` in the simulation's computes.
fn find_compute(sim: &Simulation, idw: &Word) -> Result<usize> {
    sim.computes
        .iter()
        .position(|c| c.header().id == idw.text)
        .ok_or_else(|| {
            let ids: Vec<&str> = sim
                .computes
                .iter()
                .map(|c| c.header().id.as_str())
                .collect();
            let known = if ids.is_empty() {
                "there are no computes".to_string()
            } else {
                format!("the computes are {}", ids.join(", "))
            };
            InputError::at(
                idw.span.clone(),
                format!(
                    "unknown compute ID '{}' for compute_modify: {known}",
                    idw.text
                ),
            )
        })
}

/// Fail unless `kw` is a keyword granroast has ([`KEYWORDS`]), naming LIGGGHTS' other
/// ones as unsupported or misnamed.
fn keyword_known(kw: &Word) -> Result<()> {
    let msg = match kw.text.as_str() {
        "extra" | "dynamic" => return Ok(()),
        "thermo" => "compute_modify keyword 'thermo' is not supported by granroast: it says whether compute pe adds the fixes' energies, and granroast has no compute pe".to_string(),
        t @ ("extra/dof" | "dynamic/dof") => format!(
            "compute_modify keyword '{t}' is from later LAMMPS versions: LIGGGHTS 3.8.0 and granroast call it '{}'",
            t.trim_end_matches("/dof")
        ),
        t => format!(
            "unknown compute_modify keyword '{t}': expected {}",
            KEYWORDS.join(" or ")
        ),
    };
    Err(InputError::at(kw.span.clone(), msg))
}

/// Read the value of keyword `kw` (just read) into `s`.
fn read_value(args: &mut Args, kw: &str, s: &mut DofSettings) -> Result<()> {
    if kw == "extra" {
        let v = args.i64("extra (the degrees of freedom to subtract)")?;
        s.extra = i32::try_from(v).map_err(|_| {
            args.error_last(format!(
                "extra {v} is out of range: it must lie between {} and {} (LIGGGHTS keeps it in a C int)",
                i32::MIN,
                i32::MAX
            ))
        })?;
    } else {
        s.dynamic = args.choice("dynamic value", &["yes", "no"])? == "yes";
    }
    Ok(())
}
