//! LIGGGHTS 3.8.0's bounds on `youngsModulus`, lifted by `soft_particles yes` and
//! `hard_particles yes`.
//!
//! The contact models that read Young's modulus (hertz, hooke, hooke/hysteresis: not the
//! `*/stiffness` ones, which take `kn`, `kt` directly) refuse, per atom type,
//!
//! | units | below (unless `soft_particles yes`) | above (unless `hard_particles yes`) |
//! |---|---|---|
//! | si  | 5e6 Pa       | 1e9 Pa        |
//! | cgs | 5e7 dyne/cm² | 1e10 dyne/cm² |
//!
//! (LIGGGHTS' `createYoungsModulus` in global_properties.cpp). The bounds guard the time
//! step: a stiffer contact lasts shorter (the Hertz contact time goes as Y^(-2/5)) and needs
//! a smaller step, a softer one lets particles overlap deeply. The check runs where the
//! material tables are made, when a run is set up, as in LIGGGHTS.

use super::model::{ContactModel, NormalKind};
use crate::error::{InputError, Result};
use crate::properties::GlobalProperties;
use crate::world::Units;

/// What the script allows: `soft_particles yes` and `hard_particles yes` lift the bounds.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub struct Allowed {
    /// `soft_particles yes`: no lower bound.
    pub soft: bool,
    /// `hard_particles yes`: no upper bound.
    pub hard: bool,
}

/// The bounds of `units`: (lower, upper).
pub fn bounds(units: Units) -> (f64, f64) {
    match units {
        Units::Si => (5e6, 1e9),
        Units::Cgs => (5e7, 1e10),
    }
}

/// Check every type's Young's modulus of `model` against the bounds of `units` that
/// `allowed` leaves; the error points at the value.
pub fn check(
    model: &ContactModel,
    props: &GlobalProperties,
    ntypes: usize,
    units: Units,
    allowed: Allowed,
) -> Result<()> {
    if matches!(
        model.normal,
        NormalKind::HertzStiffness | NormalKind::HookeStiffness
    ) {
        return Ok(());
    }
    let who = model.describe();
    let y = props.per_type("youngsModulus", ntypes, &who)?;
    let (lo, hi) = bounds(units);
    let unit = match units {
        Units::Si => "si",
        Units::Cgs => "cgs",
    };
    for (i, &yi) in y.iter().enumerate() {
        let msg = if yi < lo && !allowed.soft {
            format!(
                "youngsModulus {yi:e} of type {} is below {lo:e}, LIGGGHTS' bound for units {unit} (softer particles overlap deeply): add 'soft_particles yes' to allow it",
                i + 1
            )
        } else if yi > hi && !allowed.hard {
            format!(
                "youngsModulus {yi:e} of type {} is above {hi:e}, LIGGGHTS' bound for units {unit} (stiffer particles need a much smaller time step): add 'hard_particles yes' to allow it",
                i + 1
            )
        } else {
            continue;
        };
        return Err(match props.get("youngsModulus") {
            Some(p) => InputError::at(p.value_spans.get(i).unwrap_or(&p.span).clone(), msg),
            None => InputError::new(msg),
        });
    }
    Ok(())
}
