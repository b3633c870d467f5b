//! Per type-pair contact coefficients, computed once from the material
//! database (`fix property/global`) when a run starts.
//!
//! The effective material constants are those of LIGGGHTS 3.8.0
//! (`global_properties.cpp`, the `MODEL_PARAMS` creators), evaluated in the
//! same order of operations:
//!
//! ```text
//! Y*_ij    = 1 / ((1 - nu_i^2)/Y_i + (1 - nu_j^2)/Y_j)
//! G*_ij    = 1 / (2 (2 - nu_i)(1 + nu_i)/Y_i + 2 (2 - nu_j)(1 + nu_j)/Y_j)
//! beta_ij  = ln(e_ij) / sqrt(ln(e_ij)^2 + pi^2)
//! ```
//!
//! with `Y` = youngsModulus, `nu` = poissonsRatio (per type) and `e` =
//! coefficientRestitution (per type pair). Every factor of a model formula
//! that depends on the type pair only, and whose rounding does not depend on
//! where in the product it is taken, is folded here (e.g. `2 Y*`, `8 G*`,
//! `4/3 Y*`, `-2 sqrt(5/6) beta`), so the force routines only do the
//! per-contact arithmetic.
//!
//! Properties each model reads:
//!
//! | model | properties |
//! |---|---|
//! | hertz | youngsModulus, poissonsRatio, coefficientRestitution |
//! | hooke | youngsModulus, poissonsRatio, characteristicVelocity, coefficientRestitution (or, with `viscous on`, FluidViscosity, CriticalStokes, MaximumRestitution) |
//! | hooke/hysteresis | those of hooke, and coefficientMaxElasticStiffness, coefficientAdhesionStiffness, coefficientPlasticityDepth |
//! | hertz/stiffness | kn, kt, gamman, gammat |
//! | hooke/stiffness | kn, kt, gamman, gammat (with `absolute_damping on`: gamman_abs, gammat_abs instead of gamman, gammat) |
//! | tangential history / no_history | coefficientFriction |
//! | rolling_friction cdt / epsd2 | coefficientRollingFriction |
//! | cohesion sjkr | cohesionEnergyDensity |

use super::model::{CohesionKind, ContactModel, NormalKind, RollingKind, TangentialKind};
use crate::error::{InputError, Result};
use crate::properties::{GlobalProperties, GlobalValue};

/// `sqrt(5/6)` to the digits LIGGGHTS uses.
pub(crate) const SQRT_FIVE_OVER_SIX: f64 = 0.912_870_929_175_276_9;

/// The coefficients of one (type i, type j) pair.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct PairCoeffs {
    /// `Y*` (effective Young's modulus).
    pub y_eff: f64,
    /// `G*` (effective shear modulus).
    pub g_eff: f64,
    /// `2 Y*` (Hertz `S_n = 2 Y* sqrt(R* delta_n)`).
    pub two_y: f64,
    /// `8 G*` (Hertz `S_t = 8 G* sqrt(R* delta_n)`).
    pub eight_g: f64,
    /// `4/3 Y*` (Hertz `k_n = 4/3 Y* sqrt(R* delta_n)`).
    pub four_thirds_y: f64,
    /// `-2 sqrt(5/6) beta` (Hertz damping prefactor).
    pub hertz_damp: f64,
    /// `ln e`.
    pub ln_e: f64,
    /// `(ln e)^2`.
    pub ln_e_sq: f64,
    /// `(ln e)^2 + pi^2` (Hooke damping denominator).
    pub hooke_damp_den: f64,
    /// `ln e_max` (hooke viscous: MaximumRestitution).
    pub ln_e_max: f64,
    /// Critical Stokes number (hooke viscous).
    pub stokes_crit: f64,
    /// Fluid viscosity (hooke viscous).
    pub fluid_mu: f64,
    /// Sliding friction coefficient.
    pub friction: f64,
    /// Rolling friction coefficient.
    pub rolling_friction: f64,
    /// Cohesion energy density (sjkr).
    pub cohesion_energy: f64,
    /// `kn` (hertz/stiffness, hooke/stiffness).
    pub kn: f64,
    /// `kt` (hertz/stiffness, hooke/stiffness).
    pub kt: f64,
    /// `gamman`, or `gamman_abs` with `absolute_damping on` (hertz/stiffness, hooke/stiffness).
    pub gamman: f64,
    /// `gammat`, or `gammat_abs` with `absolute_damping on` (hertz/stiffness, hooke/stiffness).
    pub gammat: f64,
    /// coefficientMaxElasticStiffness: the largest unloading stiffness over `k_n` (hooke/hysteresis).
    pub k2_max_ratio: f64,
    /// coefficientAdhesionStiffness: the adhesion stiffness over `k_n` (hooke/hysteresis).
    pub kc_ratio: f64,
    /// coefficientPlasticityDepth (hooke/hysteresis).
    pub plasticity_depth: f64,
}

/// Coefficients for every type pair, row-major `ntypes x ntypes`.
#[derive(Clone, Debug, PartialEq)]
pub struct MaterialTable {
    ntypes: usize,
    pairs: Vec<PairCoeffs>,
    char_vel: f64,
}

/// A property read for a model, remembering where it was defined.
struct Reader<'a> {
    props: &'a GlobalProperties,
    who: String,
    ntypes: usize,
}

impl Reader<'_> {
    /// Per-type values, each checked with `ok` (`rule` says the range).
    fn per_type(&self, name: &str, rule: &str, ok: impl Fn(f64) -> bool) -> Result<Vec<f64>> {
        let v = self.props.per_type(name, self.ntypes, &self.who)?;
        for (i, x) in v.iter().enumerate() {
            if !ok(*x) {
                return Err(self.range_error(name, i, *x, rule, &format!("type {}", i + 1)));
            }
        }
        Ok(v)
    }

    /// Per-type-pair values (row-major, ntypes x ntypes), each checked.
    fn per_pair(&self, name: &str, rule: &str, ok: impl Fn(f64) -> bool) -> Result<Vec<f64>> {
        let v = self.props.per_type_pair(name, self.ntypes, &self.who)?;
        let n_def = match self.props.get(name).map(|p| &p.value) {
            Some(GlobalValue::PerTypePair { n, .. }) => *n,
            _ => self.ntypes,
        };
        for i in 0..self.ntypes {
            for j in 0..self.ntypes {
                let x = v[i * self.ntypes + j];
                if !ok(x) {
                    return Err(self.range_error(
                        name,
                        i * n_def + j,
                        x,
                        rule,
                        &format!("types {} {}", i + 1, j + 1),
                    ));
                }
            }
        }
        Ok(v)
    }

    fn scalar(&self, name: &str, rule: &str, ok: impl Fn(f64) -> bool) -> Result<f64> {
        let x = self.props.scalar(name, &self.who)?;
        if !ok(x) {
            return Err(self.range_error(name, 0, x, rule, "the value"));
        }
        Ok(x)
    }

    fn range_error(&self, name: &str, idx: usize, x: f64, rule: &str, which: &str) -> InputError {
        let msg = format!(
            "{name} must be {rule} ({} needs it), found {x} for {which}",
            self.who
        );
        match self.props.get(name) {
            Some(p) => InputError::at(p.value_spans.get(idx).unwrap_or(&p.span).clone(), msg),
            None => InputError::new(msg),
        }
    }
}

/// The elastic constants and the restitution-based damping of hertz, hooke and
/// hooke/hysteresis.
fn read_elastic(rd: &Reader<'_>, model: &ContactModel, pairs: &mut [PairCoeffs]) -> Result<()> {
    let n = rd.ntypes;
    let y = rd.per_type("youngsModulus", "> 0", |x| x > 0.0)?;
    let nu = rd.per_type("poissonsRatio", "in (-1, 0.5]", |x| x > -1.0 && x <= 0.5)?;
    for i in 0..n {
        for j in 0..n {
            let p = &mut pairs[i * n + j];
            let (yi, yj, vi, vj) = (y[i], y[j], nu[i], nu[j]);
            p.y_eff = 1. / ((1. - vi * vi) / yi + (1. - vj * vj) / yj);
            p.g_eff = 1. / (2. * (2. - vi) * (1. + vi) / yi + 2. * (2. - vj) * (1. + vj) / yj);
            p.two_y = 2. * p.y_eff;
            p.eight_g = 8. * p.g_eff;
            p.four_thirds_y = 4. / 3. * p.y_eff;
        }
    }

    // damping
    let viscous = model.normal != NormalKind::Hertz && model.options.viscous;
    if viscous {
        let mu = rd.per_pair("FluidViscosity", "> 0", |x| x > 0.0)?;
        let stc = rd.per_pair("CriticalStokes", "> 0", |x| x > 0.0)?;
        let emax = rd.per_pair("MaximumRestitution", "in (0, 1]", |x| x > 0.0 && x <= 1.0)?;
        for (k, p) in pairs.iter_mut().enumerate() {
            p.fluid_mu = mu[k];
            p.stokes_crit = stc[k];
            p.ln_e_max = emax[k].ln();
        }
    } else {
        let e = rd.per_pair("coefficientRestitution", "in (0, 1]", |x| {
            x > 0.0 && x <= 1.0
        })?;
        for (k, p) in pairs.iter_mut().enumerate() {
            let ln = e[k].ln();
            p.ln_e = ln;
            p.ln_e_sq = ln * ln;
            p.hooke_damp_den = ln * ln + std::f64::consts::PI * std::f64::consts::PI;
            let beta = ln / (ln * ln + std::f64::consts::PI * std::f64::consts::PI).sqrt();
            p.hertz_damp = -2. * SQRT_FIVE_OVER_SIX * beta;
        }
    }
    Ok(())
}

/// The stiffness and damping tables of hertz/stiffness and hooke/stiffness, in the order
/// LIGGGHTS 3.8.0 asks for them (kn, kt, gamman, gammat: its first missing one is named).
fn read_stiffness(rd: &Reader<'_>, model: &ContactModel, pairs: &mut [PairCoeffs]) -> Result<()> {
    let absolute = model.options.absolute_damping;
    let (gn, gt) = if absolute {
        ("gamman_abs", "gammat_abs")
    } else {
        ("gamman", "gammat")
    };
    let kn = rd.per_pair("kn", ">= 0", |x| x >= 0.0)?;
    let kt = rd.per_pair("kt", ">= 0", |x| x >= 0.0)?;
    let gamman = rd.per_pair(gn, ">= 0", |x| x >= 0.0)?;
    let gammat = rd.per_pair(gt, ">= 0", |x| x >= 0.0)?;
    for (k, p) in pairs.iter_mut().enumerate() {
        p.kn = kn[k];
        p.kt = kt[k];
        p.gamman = gamman[k];
        p.gammat = gammat[k];
    }
    Ok(())
}

impl MaterialTable {
    /// Read and check the properties `model` needs and precompute the
    /// coefficients of every type pair (`ntypes` atom types; wall types are
    /// atom types too).
    ///
    /// Ranges checked: youngsModulus > 0, poissonsRatio in (-1, 0.5],
    /// coefficientRestitution and MaximumRestitution in (0, 1],
    /// coefficientFriction, coefficientRollingFriction and
    /// cohesionEnergyDensity >= 0, characteristicVelocity, FluidViscosity and
    /// CriticalStokes > 0; kn, kt, gamman, gammat (and the `_abs` ones) >= 0,
    /// coefficientMaxElasticStiffness > 1, coefficientAdhesionStiffness and
    /// coefficientPlasticityDepth >= 0 (LIGGGHTS 3.8.0 checks none of these seven). A
    /// violation points at the offending value.
    pub fn build(
        model: &ContactModel,
        props: &GlobalProperties,
        ntypes: usize,
    ) -> Result<MaterialTable> {
        let rd = Reader {
            props,
            who: model.describe(),
            ntypes,
        };
        let mut pairs = vec![PairCoeffs::default(); ntypes * ntypes];

        let stiffness = matches!(
            model.normal,
            NormalKind::HertzStiffness | NormalKind::HookeStiffness
        );
        if stiffness {
            read_stiffness(&rd, model, &mut pairs)?;
        } else {
            read_elastic(&rd, model, &mut pairs)?;
        }
        let hooke_like = matches!(
            model.normal,
            NormalKind::Hooke | NormalKind::HookeHysteresis
        );
        let char_vel = if hooke_like {
            rd.scalar("characteristicVelocity", "> 0", |x| x > 0.0)?
        } else {
            0.0
        };
        if model.normal == NormalKind::HookeHysteresis {
            let k2 = rd.per_pair("coefficientMaxElasticStiffness", "> 1", |x| x > 1.0)?;
            let kc = rd.per_pair("coefficientAdhesionStiffness", ">= 0", |x| x >= 0.0)?;
            let phi = rd.per_pair("coefficientPlasticityDepth", ">= 0", |x| x >= 0.0)?;
            for (k, p) in pairs.iter_mut().enumerate() {
                p.k2_max_ratio = k2[k];
                p.kc_ratio = kc[k];
                p.plasticity_depth = phi[k];
            }
        }

        if model.tangential != TangentialKind::Off {
            let mu = rd.per_pair("coefficientFriction", ">= 0", |x| x >= 0.0)?;
            for (k, p) in pairs.iter_mut().enumerate() {
                p.friction = mu[k];
            }
        }
        if model.rolling != RollingKind::Off {
            let mu = rd.per_pair("coefficientRollingFriction", ">= 0", |x| x >= 0.0)?;
            for (k, p) in pairs.iter_mut().enumerate() {
                p.rolling_friction = mu[k];
            }
        }
        if model.cohesion == CohesionKind::Sjkr {
            let c = rd.per_pair("cohesionEnergyDensity", ">= 0", |x| x >= 0.0)?;
            for (k, p) in pairs.iter_mut().enumerate() {
                p.cohesion_energy = c[k];
            }
        }
        Ok(MaterialTable {
            ntypes,
            pairs,
            char_vel,
        })
    }

    /// Number of types the table covers.
    #[inline(always)]
    pub fn ntypes(&self) -> usize {
        self.ntypes
    }

    /// Coefficients for 0-based types `i`, `j`.
    #[inline(always)]
    pub fn get(&self, i: usize, j: usize) -> &PairCoeffs {
        &self.pairs[i * self.ntypes + j]
    }

    /// Coefficients by flat index `i * ntypes + j`.
    #[inline(always)]
    pub(crate) fn pair(&self, index: usize) -> &PairCoeffs {
        &self.pairs[index]
    }

    /// characteristicVelocity (hooke; 0 otherwise).
    #[inline(always)]
    pub fn characteristic_velocity(&self) -> f64 {
        self.char_vel
    }
}

#[cfg(test)]
pub(crate) mod tests {
    use super::*;
    use crate::error::Span;
    use crate::properties::GlobalProperty;
    use std::sync::Arc;

    fn span(col: usize) -> Span {
        Span {
            file: Arc::from("in.t"),
            line: 1,
            col,
            len: 1,
            text: Arc::from("fix"),
        }
    }

    /// A database with the given properties (value spans at columns 1, 2, ...).
    pub(crate) fn props(list: &[(&str, GlobalValue)]) -> GlobalProperties {
        let mut p = GlobalProperties::default();
        for (name, value) in list {
            let nvals = match value {
                GlobalValue::Scalar(_) => 1,
                GlobalValue::Vector(v) | GlobalValue::PerType(v) => v.len(),
                GlobalValue::PerTypePair { values, .. } | GlobalValue::Matrix { values, .. } => {
                    values.len()
                }
            };
            p.define(GlobalProperty {
                name: name.to_string(),
                fix_id: format!("m_{name}"),
                value: value.clone(),
                span: span(100),
                value_spans: (0..nvals).map(|k| span(k + 1)).collect(),
            });
        }
        p
    }

    /// The materials of the two_spheres / walls reference cases, plus the
    /// properties the optional models need.
    pub(crate) fn reference_props() -> GlobalProperties {
        let pair = |v: [f64; 4]| GlobalValue::PerTypePair {
            n: 2,
            values: v.to_vec(),
        };
        props(&[
            ("youngsModulus", GlobalValue::PerType(vec![5e6, 2e7])),
            ("poissonsRatio", GlobalValue::PerType(vec![0.45, 0.3])),
            ("coefficientRestitution", pair([0.7, 0.6, 0.6, 0.8])),
            ("coefficientFriction", pair([0.5, 0.3, 0.3, 0.4])),
            ("characteristicVelocity", GlobalValue::Scalar(1.5)),
            ("coefficientRollingFriction", pair([0.1, 0.05, 0.05, 0.2])),
            ("cohesionEnergyDensity", pair([3e4, 2e4, 2e4, 1e4])),
        ])
    }

    #[test]
    fn effective_moduli() {
        let m = ContactModel {
            normal: NormalKind::Hertz,
            tangential: TangentialKind::History,
            cohesion: CohesionKind::Off,
            rolling: RollingKind::Off,
            options: Default::default(),
        };
        let t = MaterialTable::build(&m, &reference_props(), 2).unwrap();
        let p = t.get(0, 1);
        let y = 1.0 / ((1.0 - 0.45 * 0.45) / 5e6 + (1.0 - 0.09) / 2e7);
        assert!((p.y_eff - y).abs() <= 1e-15 * y);
        let g = 1.0 / (2.0 * 1.55 * 1.45 / 5e6 + 2.0 * 1.7 * 1.3 / 2e7);
        assert!((p.g_eff - g).abs() <= 1e-15 * g);
        assert_eq!(p.friction, 0.3);
        assert!(
            p.hertz_damp > 0.0,
            "beta < 0 so the damping prefactor is positive"
        );
    }

    #[test]
    fn range_errors_point_at_the_value() {
        let m = ContactModel {
            normal: NormalKind::Hooke,
            tangential: TangentialKind::Off,
            cohesion: CohesionKind::Off,
            rolling: RollingKind::Off,
            options: Default::default(),
        };
        let mut p = reference_props();
        p.define(GlobalProperty {
            name: "poissonsRatio".into(),
            fix_id: "m2".into(),
            value: GlobalValue::PerType(vec![0.3, 0.7]),
            span: span(100),
            value_spans: vec![span(40), span(44)],
        });
        let e = MaterialTable::build(&m, &p, 2).unwrap_err();
        assert!(
            e.message.contains("poissonsRatio must be in (-1, 0.5]"),
            "{}",
            e.message
        );
        assert_eq!(e.span.unwrap().col, 44);

        let mut p = reference_props();
        p.define(GlobalProperty {
            name: "coefficientRestitution".into(),
            fix_id: "m3".into(),
            value: GlobalValue::PerTypePair {
                n: 2,
                values: vec![0.7, 0.0, 0.0, 0.8],
            },
            span: span(100),
            value_spans: (0..4).map(|k| span(10 + k)).collect(),
        });
        let e = MaterialTable::build(&m, &p, 2).unwrap_err();
        assert_eq!(e.span.unwrap().col, 11);

        let e = MaterialTable::build(&m, &props(&[]), 2).unwrap_err();
        assert!(e.message.contains("youngsModulus"), "{}", e.message);
    }
}
