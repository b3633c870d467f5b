//! The property names that models read, and the test that tells a misspelt
//! `fix property/global` name from a user's own global.
//!
//! [`KNOWN`] lists every `property/global` name that LIGGGHTS 3.8.0's contact
//! models and fixes look up, and the two only granroast reads (`roastHeat`,
//! `roastTemp` of `fix heat/gran/roasting`). They were collected from
//! LIGGGHTS 3.8.0 itself: its manual (the gran model, cohesion, rolling
//! friction, heat, mesh and SPH pages), the example scripts shipped with it,
//! the names its material-property reader (`global_properties.cpp`) holds
//! in `libliggghts.so.3`, and the
//! "Could not locate a fix/property storing value(s) for NAME" message of each
//! `pair_style gran` model combination run without properties. Names that no
//! granroast model reads stay in the table: LIGGGHTS scripts define them, and
//! that must stay silent.
//!
//! A name not in the table is a likely typo of a known name `K` when
//!
//! * it differs from `K` only in letter case (names of 4+ characters), or
//! * its case-blind Damerau-Levenshtein distance (optimal string alignment)
//!   to `K` is at most `K`'s allowance: 2 for names of 12+ characters, 1 for
//!   6 to 11, 0 below, and always less than the distance from `K` to the
//!   nearest other known name (so `gamman_abs` and `gammat_abs`, one letter
//!   apart, claim no typos, and `minSeparationDistanceRatio` claims those one
//!   edit away but never `maxSeparationDistanceRatio`),
//!
//! unless it is `K` followed by a digit, `_` or a capital letter and more
//! (`youngsModulus2`, `youngsModulus_wall`, `youngsModulusWall`): such
//! variants are the user's own globals, read in variables as `f_ID[i]`.
//! Everything else (names far from every known one) is silent. LIGGGHTS
//! itself spells one name two ways (`FluidViscosity` for `model hooke viscous
//! on`, `fluidViscosity` for the capillary cohesion models); a typo of both
//! is suggested the spelling it needs fewer changes to reach.

use std::sync::OnceLock;

/// Every property name a model or fix reads (see the module doc).
pub const KNOWN: &[&str] = &[
    // elastic, damping, friction: pair_style gran and fix wall/gran models
    "youngsModulus",
    "poissonsRatio",
    "coefficientRestitution",
    "coefficientFriction",
    "characteristicVelocity",
    // model hooke viscous on
    "FluidViscosity",
    "CriticalStokes",
    "MaximumRestitution",
    "FrictionViscosity",
    // model hooke/stiffness, hertz/stiffness
    "kn",
    "kt",
    "gamman",
    "gammat",
    "gamman_abs",
    "gammat_abs",
    // rolling friction cdt, epsd, epsd2, epsd3, luding
    "coefficientRollingFriction",
    "coefficientRollingViscousDamping",
    "rollingStiffness",
    "coeffRollingStiffness",
    "coeffFrictionStiffness",
    // cohesion sjkr, sjkr2
    "cohesionEnergyDensity",
    // cohesion easo/capillary/viscous, washino/capillary/viscous
    "surfaceLiquidContentInitial",
    "surfaceTension",
    "fluidViscosity",
    "contactAngle",
    "minSeparationDistanceRatio",
    "maxSeparationDistanceRatio",
    "maxLiquidContent",
    // model hooke/hysteresis, luding, edinburgh, thornton_ning
    "coefficientMaxElasticStiffness",
    "coefficientAdhesionStiffness",
    "coefficientPlasticityDepth",
    "coefficientYieldRatio",
    "LoadingStiffness",
    "UnloadingStiffness",
    "adhesionExponent",
    "overlapExponent",
    "pullOffForce",
    "surfaceEnergy",
    // the rest of LIGGGHTS's material-property reader
    "normalDampingCoefficient",
    "tangentialStiffness",
    "tangentialMultiplier",
    "initialCohesiveStress",
    "maxCohesiveStress",
    "cohesionStrength",
    "abrasiveWearSeverity",
    "erosiveWearSeverity",
    "velocityLimit",
    "forceLimit",
    "attritionLimit",
    "liquidVolume",
    "liquidDensity",
    "switchModel",
    "historyIndex",
    "roughnessAbsolute",
    "roughnessRelative",
    "coalescenceModelSwitches",
    "coalescenceModelSettings",
    "cohesionModelSwitches",
    "cohesionDistanceSettings",
    // fix heat/gran/conduction (and granroast's fix heat/gran)
    "thermalConductivity",
    "thermalCapacity",
    "youngsModulusOriginal",
    // fix mesh/surface/stress wear finnie
    "k_finnie",
    // pair_style sph, sph/artVisc/tensCorr
    "sl",
    "speedOfSound",
    "artViscAlpha",
    "artViscBeta",
    "artViscEta",
    "tensCorrEpsilon",
    "tensCorrDeltaP",
    // granroast's fix heat/gran/roasting
    "roastHeat",
    "roastTemp",
];

/// The known names `name` is probably a misspelling of, closest first (empty when
/// `name` is known, a deliberate variant, or far from every known name).
pub fn typo_of(name: &str) -> Vec<&'static str> {
    if KNOWN.contains(&name) {
        return Vec::new();
    }
    let lower = name.to_lowercase();
    let mut hits: Vec<(usize, usize, &'static str)> = KNOWN
        .iter()
        .filter(|k| is_typo_of(name, k))
        .map(|k| (distance(&lower, &k.to_lowercase()), distance(name, k), *k))
        .collect();
    hits.sort();
    let Some(&(best, best_exact, _)) = hits.first() else {
        return Vec::new();
    };
    hits.into_iter()
        .filter(|&(d, e, _)| d == best && e == best_exact)
        .map(|(_, _, k)| k)
        .collect()
}

/// Whether `name` (not itself known) reads as a misspelling of the known `known`.
pub fn is_typo_of(name: &str, known: &str) -> bool {
    if name == known || is_variant_of(name, known) {
        return false;
    }
    let (a, b) = (name.to_lowercase(), known.to_lowercase());
    if a == b {
        return known.chars().count() >= 4;
    }
    let allowance = allowance(known);
    allowance > 0 && distance(&a, &b) <= allowance
}

/// `known` followed by a digit, `_` or a capital letter and more: a user's own name.
fn is_variant_of(name: &str, known: &str) -> bool {
    name.strip_prefix(known)
        .and_then(|rest| rest.chars().next())
        .is_some_and(|c| c.is_ascii_digit() || c == '_' || c.is_ascii_uppercase())
}

/// How many edits a typo of `known` may have (see the module doc; 0 for a name
/// not in the table).
fn allowance(known: &str) -> usize {
    static ALLOWANCES: OnceLock<Vec<usize>> = OnceLock::new();
    let all = ALLOWANCES.get_or_init(|| KNOWN.iter().map(|k| allowance_of(k)).collect());
    KNOWN.iter().position(|k| *k == known).map_or(0, |i| all[i])
}

/// [`allowance`], computed: by length, and less than the distance to the nearest
/// other known name (case variants aside).
fn allowance_of(known: &str) -> usize {
    let by_length = match known.chars().count() {
        0..=5 => 0,
        6..=11 => 1,
        _ => 2,
    };
    let lower = known.to_lowercase();
    let nearest = KNOWN
        .iter()
        .map(|k| k.to_lowercase())
        .filter(|k| *k != lower)
        .map(|k| distance(&lower, &k))
        .min()
        .unwrap_or(usize::MAX);
    by_length.min(nearest.saturating_sub(1))
}

/// Damerau-Levenshtein distance in its optimal-string-alignment form: insertions,
/// deletions, substitutions and transpositions of adjacent characters cost 1.
fn distance(a: &str, b: &str) -> usize {
    let a: Vec<char> = a.chars().collect();
    let b: Vec<char> = b.chars().collect();
    let w = b.len() + 1;
    // rows i-2, i-1 and i of the (a.len()+1) x (b.len()+1) table
    let mut rows = vec![vec![0usize; w]; 3];
    for (j, cell) in rows[0].iter_mut().enumerate() {
        *cell = j;
    }
    for i in 1..=a.len() {
        let (cur, prev, prev2) = (i % 3, (i + 2) % 3, (i + 1) % 3);
        rows[cur][0] = i;
        for j in 1..w {
            let cost = usize::from(a[i - 1] != b[j - 1]);
            let mut d = (rows[prev][j] + 1)
                .min(rows[cur][j - 1] + 1)
                .min(rows[prev][j - 1] + cost);
            if i > 1 && j > 1 && a[i - 1] == b[j - 2] && a[i - 2] == b[j - 1] {
                d = d.min(rows[prev2][j - 2] + 1);
            }
            rows[cur][j] = d;
        }
    }
    rows[a.len() % 3][b.len()]
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn distance_counts_each_kind_of_edit_once() {
        assert_eq!(distance("friction", "friction"), 0);
        assert_eq!(distance("frictoin", "friction"), 1); // transposition
        assert_eq!(distance("fricton", "friction"), 1); // deletion
        assert_eq!(distance("frictionn", "friction"), 1); // insertion
        assert_eq!(distance("frixtion", "friction"), 1); // substitution
        assert_eq!(distance("", "abc"), 3);
        assert_eq!(distance("abc", ""), 3);
        assert_eq!(distance("max", "min"), 2);
    }

    #[test]
    fn close_known_names_lower_each_others_allowance() {
        assert_eq!(allowance("coefficientRollingFriction"), 2);
        assert_eq!(allowance("roastTemp"), 1);
        assert_eq!(allowance("minSeparationDistanceRatio"), 1);
        assert_eq!(allowance("LoadingStiffness"), 1);
        assert_eq!(allowance("gamman_abs"), 0);
        assert_eq!(allowance("artViscEta"), 0);
        assert_eq!(allowance("kn"), 0);
        assert_eq!(allowance("notAProperty"), 0);
    }

    #[test]
    fn the_table_has_no_duplicates() {
        for (i, a) in KNOWN.iter().enumerate() {
            assert!(!KNOWN[i + 1..].contains(a), "{a} listed twice");
        }
    }

    #[test]
    fn no_known_name_is_a_typo() {
        for k in KNOWN {
            assert!(typo_of(k).is_empty(), "{k}: {:?}", typo_of(k));
        }
    }

    #[test]
    fn no_two_known_names_are_each_others_typo() {
        // LIGGGHTS itself spells one property two ways: FluidViscosity (model hooke
        // viscous) and fluidViscosity (the capillary cohesion models); those two
        // differ only in case, and are the only such pair
        let mut case_pairs = Vec::new();
        for a in KNOWN {
            for b in KNOWN {
                if a == b {
                    continue;
                }
                if a.to_lowercase() == b.to_lowercase() {
                    case_pairs.push((*a, *b));
                } else {
                    assert!(!is_typo_of(a, b), "{a} reads as a typo of {b}");
                }
            }
        }
        assert_eq!(
            case_pairs,
            [
                ("FluidViscosity", "fluidViscosity"),
                ("fluidViscosity", "FluidViscosity")
            ]
        );
    }

    #[test]
    fn typos_find_their_name() {
        for (typo, name) in [
            ("coefficientRollingFrictoin", "coefficientRollingFriction"),
            ("youngsmodulus", "youngsModulus"),
            ("YoungsModulus", "youngsModulus"),
            ("youngModulus", "youngsModulus"),
            ("youngsModule", "youngsModulus"),
            ("poissionsRatio", "poissonsRatio"),
            ("poisonsRatio", "poissonsRatio"),
            ("coeficientRestitution", "coefficientRestitution"),
            ("coefficientFrictionn", "coefficientFriction"),
            ("characteristicVelocty", "characteristicVelocity"),
            ("cohesionEnergyDensty", "cohesionEnergyDensity"),
            ("thermalConductivty", "thermalConductivity"),
            ("thermalCapacty", "thermalCapacity"),
            ("roastTmp", "roastTemp"),
            ("roastHeta", "roastHeat"),
            ("maxSeperationDistanceRatio", "maxSeparationDistanceRatio"),
            ("fluidViscosty", "fluidViscosity"),
            ("FluidViscosty", "FluidViscosity"),
            ("speedOfSund", "speedOfSound"),
        ] {
            assert_eq!(typo_of(typo), [name], "{typo}");
        }
        // both spellings differ only in case: the one with fewer changes
        assert_eq!(typo_of("fluidviscosity"), ["fluidViscosity"]);
        assert_eq!(typo_of("FLUIDVISCOSITY"), ["FluidViscosity"]);
    }

    #[test]
    fn own_names_stay_silent() {
        for own in [
            "foo",
            "Kn",
            "KN",
            "SL",
            "ks",
            "gammaz",
            "gamman_ab",
            "youngsModulus2",
            "youngsModulus_wall",
            "youngsModulusWall",
            "roastTime",
            "roastRate",
            "particleDensity",
            "inletTemperature",
            "coefficientDrag",
            "wallFriction",
            "thermalDiffusivity",
            "myVelocity",
            "radius",
            "density",
        ] {
            assert!(typo_of(own).is_empty(), "{own}: {:?}", typo_of(own));
        }
    }
}
