//! `compute ID group property/local value1 value2 ...`: per-pair and per-bond properties
//! (`patom1 patom2 ptype1 ptype2` of the pairs within the force cutoff, `natom1 natom2
//! ntype1 ntype2` of the neighbor-list pairs, `batom1 ... itype` of bonds, angles,
//! dihedrals and impropers).
//!
//! In LIGGGHTS 3.8.0 (`ComputePropertyLocal`) no granular script can use it, and granroast
//! refuses it as LIGGGHTS does, with the reason:
//!
//! - the pair and neighbor values need a pair style with a `single()` function, and the
//!   granular pair styles (`pair_style gran ...`, the only ones of granroast) have none:
//!   LIGGGHTS stops at the next run with "Pair style does not support compute
//!   property/local", or "No pair style is defined for compute property/local" without a
//!   pair style (measured with the 3.8.0 binary). granroast stops at the definition, as
//!   every granroast pair style is granular. The contact pairs are given by `compute
//!   pair/gran/local` (`id` gives the two atom IDs);
//! - the bond, angle, dihedral and improper values need an atom style with bonds, which
//!   the granular atom styles are not ("Compute property/local for property that isn't
//!   allocated", at the definition).
//!
//! Before those, the words are checked as LIGGGHTS checks them: at least one value, every
//! value a known one, and all values of one kind (pairs, neighbors, bonds, ...).

use super::{Compute, ComputeHeader};
use crate::error::{InputError, Result};
use crate::script::Args;
use crate::simulation::Simulation;

/// The kinds of values; all values of one compute are of one kind.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
enum Kind {
    Neighbor,
    Pair,
    Bond,
    Angle,
    Dihedral,
    Improper,
}

impl Kind {
    /// The kind of a value name, None for an unknown name.
    fn of(name: &str) -> Option<Kind> {
        Some(match name {
            "natom1" | "natom2" | "ntype1" | "ntype2" => Kind::Neighbor,
            "patom1" | "patom2" | "ptype1" | "ptype2" => Kind::Pair,
            "batom1" | "batom2" | "btype" => Kind::Bond,
            "aatom1" | "aatom2" | "aatom3" | "atype" => Kind::Angle,
            "datom1" | "datom2" | "datom3" | "datom4" | "dtype" => Kind::Dihedral,
            "iatom1" | "iatom2" | "iatom3" | "iatom4" | "itype" => Kind::Improper,
            _ => return None,
        })
    }

    fn name(self) -> &'static str {
        match self {
            Kind::Neighbor => "neighbor-pair",
            Kind::Pair => "pair",
            Kind::Bond => "bond",
            Kind::Angle => "angle",
            Kind::Dihedral => "dihedral",
            Kind::Improper => "improper",
        }
    }
}

/// `compute ID group property/local values`: checked, then refused (see the module docs).
pub fn create(
    _sim: &mut Simulation,
    _header: ComputeHeader,
    args: &mut Args,
) -> Result<Box<dyn Compute>> {
    if args.is_done() {
        return Err(args.error_next(
            "missing argument: expected a property/local value (patom1, patom2, ptype1, ptype2, natom1, ...)",
        ));
    }
    let mut kind: Option<Kind> = None;
    while !args.is_done() {
        let w = args.word("property/local value")?;
        let Some(k) = Kind::of(&w.text) else {
            return Err(InputError::at(
                w.span.clone(),
                format!(
                    "unknown compute property/local value '{}': expected patom1 patom2 ptype1 ptype2, natom1 natom2 ntype1 ntype2, or a bond, angle, dihedral or improper value",
                    w.text
                ),
            ));
        };
        if let Some(first) = kind.filter(|&f| f != k) {
            return Err(InputError::at(
                w.span.clone(),
                format!(
                    "compute property/local cannot mix {} values with {} values (as in LIGGGHTS)",
                    k.name(),
                    first.name()
                ),
            ));
        }
        kind = Some(k);
    }
    let whole = args.line().words[3].span.clone();
    Err(InputError::at(
        whole,
        match kind {
            Some(Kind::Pair | Kind::Neighbor) => "compute property/local of pairs needs a pair style with a single() function, and LIGGGHTS 3.8.0's granular pair styles have none (it stops with 'Pair style does not support compute property/local'): use compute pair/gran/local for the contact pairs".to_string(),
            Some(k) => format!(
                "compute property/local {} values need an atom style with {}s, and atom style granular has none (LIGGGHTS: 'Compute property/local for property that isn't allocated')",
                k.name(),
                k.name()
            ),
            None => "compute property/local needs values".to_string(),
        },
    ))
}
