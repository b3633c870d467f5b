//! The material database: values defined by `fix ID all property/global NAME STYLE values...`.
//!
//! LIGGGHTS keeps material constants (youngsModulus, coefficientRestitution,
//! thermalConductivity, ...) as global properties that models look up by name
//! when a run starts. Here they live in one registry owned by the simulation;
//! a model asks for a property with the style it needs and gets a clear error,
//! naming the exact `fix property/global` line to add, when it is missing.

use crate::error::{InputError, Result, Span};
use std::collections::BTreeMap;

/// The value of a global property, by its style.
#[derive(Clone, Debug, PartialEq)]
pub enum GlobalValue {
    /// `scalar v`
    Scalar(f64),
    /// `vector v1 v2 ...`
    Vector(Vec<f64>),
    /// `peratomtype v1 .. vN`: one value per atom type (index 0 is type 1).
    PerType(Vec<f64>),
    /// `peratomtypepair N v11 v12 .. vNN`: row-major N x N.
    PerTypePair {
        /// Number of types N.
        n: usize,
        /// Row-major values, `values[(i-1)*n + (j-1)]` for types i, j.
        values: Vec<f64>,
    },
    /// `matrix NCOLS v...`: row-major, rows = len / cols.
    Matrix {
        /// Number of columns.
        cols: usize,
        /// Row-major values.
        values: Vec<f64>,
    },
}

impl GlobalValue {
    /// The style keyword as written in scripts.
    pub fn style(&self) -> &'static str {
        match self {
            GlobalValue::Scalar(_) => "scalar",
            GlobalValue::Vector(_) => "vector",
            GlobalValue::PerType(_) => "peratomtype",
            GlobalValue::PerTypePair { .. } => "peratomtypepair",
            GlobalValue::Matrix { .. } => "matrix",
        }
    }
}

/// One defined property and where it was defined.
#[derive(Clone, Debug)]
pub struct GlobalProperty {
    /// Property name, e.g. `youngsModulus`.
    pub name: String,
    /// ID of the fix that defined it.
    pub fix_id: String,
    /// The values.
    pub value: GlobalValue,
    /// The span of the fix line's first word, for errors about its values.
    pub span: Span,
    /// The span of each value, in order, for range errors.
    pub value_spans: Vec<Span>,
}

/// All global properties, by name.
#[derive(Clone, Debug, Default)]
pub struct GlobalProperties {
    map: BTreeMap<String, GlobalProperty>,
}

/// How a model wants to read a property.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Wanted {
    /// A single number.
    Scalar,
    /// One number per atom type.
    PerType,
    /// One number per pair of atom types.
    PerTypePair,
}

impl GlobalProperties {
    /// Define or redefine a property (a later definition replaces an earlier one, as in LIGGGHTS).
    pub fn define(&mut self, prop: GlobalProperty) {
        self.map.insert(prop.name.clone(), prop);
    }

    /// Remove the properties a fix defined (on `unfix`).
    pub fn remove_fix(&mut self, fix_id: &str) {
        self.map.retain(|_, p| p.fix_id != fix_id);
    }

    /// Look a property up by name.
    pub fn get(&self, name: &str) -> Option<&GlobalProperty> {
        self.map.get(name)
    }

    /// A scalar property; `who` names the model that needs it.
    pub fn scalar(&self, name: &str, who: &str) -> Result<f64> {
        let p = self.require(name, Wanted::Scalar, 0, who)?;
        match &p.value {
            GlobalValue::Scalar(v) => Ok(*v),
            GlobalValue::Vector(v) if v.len() == 1 => Ok(v[0]),
            _ => Err(self.wrong_style(p, Wanted::Scalar, who)),
        }
    }

    /// A per-type property with exactly `ntypes` values (index 0 is type 1).
    pub fn per_type(&self, name: &str, ntypes: usize, who: &str) -> Result<Vec<f64>> {
        let p = self.require(name, Wanted::PerType, ntypes, who)?;
        match &p.value {
            GlobalValue::PerType(v) => {
                if v.len() != ntypes {
                    // too many: point at the first value no type uses; too few: at the last one
                    let k = if v.len() > ntypes {
                        ntypes
                    } else {
                        v.len().saturating_sub(1)
                    };
                    let at = p.value_spans.get(k);
                    return Err(InputError::at(
                        at.unwrap_or(&p.span).clone(),
                        format!(
                            "{name} has {} value(s) but the simulation has {ntypes} atom type(s): give exactly one value per type ({who} needs it)",
                            v.len()
                        ),
                    ));
                }
                Ok(v.clone())
            }
            _ => Err(self.wrong_style(p, Wanted::PerType, who)),
        }
    }

    /// A per-type-pair property as a row-major `ntypes x ntypes` table.
    pub fn per_type_pair(&self, name: &str, ntypes: usize, who: &str) -> Result<Vec<f64>> {
        let p = self.require(name, Wanted::PerTypePair, ntypes, who)?;
        match &p.value {
            GlobalValue::PerTypePair { n, values } => {
                if *n != ntypes {
                    return Err(InputError::at(
                        p.span.clone(),
                        format!(
                            "{name} is given for {n} atom type(s) but the simulation has {ntypes}: give 'peratomtypepair {ntypes}' and a {ntypes} x {ntypes} table ({who} needs it)"
                        ),
                    ));
                }
                let mut out = Vec::with_capacity(ntypes * ntypes);
                for i in 0..ntypes {
                    for j in 0..ntypes {
                        let (a, b) = (values[i * n + j], values[j * n + i]);
                        if a != b {
                            // as LIGGGHTS: a pair's value cannot depend on which particle is which
                            let k = j * n + i;
                            let span = p
                                .value_spans
                                .get(k)
                                .cloned()
                                .unwrap_or_else(|| p.span.clone());
                            return Err(InputError::at(
                                span,
                                format!(
                                    "{name} must be symmetric: the value for types {} and {} is {a} but for types {} and {} it is {b}",
                                    i + 1,
                                    j + 1,
                                    j + 1,
                                    i + 1
                                ),
                            ));
                        }
                        out.push(a);
                    }
                }
                Ok(out)
            }
            _ => Err(self.wrong_style(p, Wanted::PerTypePair, who)),
        }
    }

    fn require(
        &self,
        name: &str,
        wanted: Wanted,
        ntypes: usize,
        who: &str,
    ) -> Result<&GlobalProperty> {
        self.map.get(name).ok_or_else(|| {
            InputError::new(format!(
                "{who} needs the material property {name}, which is not defined: add the line '{}' before this command",
                example_line(name, wanted, ntypes)
            ))
        })
    }

    fn wrong_style(&self, p: &GlobalProperty, wanted: Wanted, who: &str) -> InputError {
        InputError::at(
            p.span.clone(),
            format!(
                "{who} needs {} as {}, but it is defined as {}",
                p.name,
                match wanted {
                    Wanted::Scalar => "scalar",
                    Wanted::PerType => "peratomtype",
                    Wanted::PerTypePair => "peratomtypepair",
                },
                p.value.style()
            ),
        )
    }
}

/// Most atom types for which [`example_line`] spells every value out.
const EXAMPLE_TYPES: usize = 4;

/// The `fix property/global` line a user should add for a missing property.
/// With more than a few atom types the values are abbreviated (`V1 ... V12 (12 values)`).
pub fn example_line(name: &str, wanted: Wanted, ntypes: usize) -> String {
    let n = ntypes.max(1);
    let id = format!("m_{name}");
    match wanted {
        Wanted::Scalar => format!("fix {id} all property/global {name} scalar VALUE"),
        Wanted::PerType => {
            let vals = if n <= EXAMPLE_TYPES {
                let v: Vec<String> = (1..=n).map(|t| format!("VALUE_TYPE{t}")).collect();
                v.join(" ")
            } else {
                format!("VALUE_TYPE1 ... VALUE_TYPE{n} ({n} values)")
            };
            format!("fix {id} all property/global {name} peratomtype {vals}")
        }
        Wanted::PerTypePair => {
            let vals = if n <= EXAMPLE_TYPES {
                let mut v = Vec::new();
                for i in 1..=n {
                    for j in 1..=n {
                        v.push(format!("V{i}{j}"));
                    }
                }
                v.join(" ")
            } else {
                format!("V1_1 V1_2 ... V{n}_{n} ({} values, row by row)", n * n)
            };
            format!("fix {id} all property/global {name} peratomtypepair {n} {vals}")
        }
    }
}
