//! `variable NAME STYLE args`: index, loop, string, equal- and atom-style variables.
//!
//! Rules as in LAMMPS: defining an index or loop variable that already exists
//! does nothing (so `-var` on the command line wins over the script);
//! `string`, `equal` and `atom` variables are replaced when defined again.
//! Equal- and atom-style formulas are parsed once and evaluated each time
//! they are used (by [`crate::Simulation`]: an equal-style formula gives one
//! number, an atom-style formula one number per particle). `next`
//! advances index and loop variables; when one runs out it is deleted and the
//! next `jump` is skipped, which ends a loop.

use super::expr::Expr;
use std::collections::BTreeMap;

/// The values a variable holds.
#[derive(Debug)]
pub enum VarKind {
    /// `index v1 v2 ...`: one value at a time, `next` advances.
    Index {
        /// All values.
        values: Vec<String>,
        /// The current one.
        pos: usize,
    },
    /// `loop N` or `loop N1 N2 [pad]`: the integers N1..=N2.
    Loop {
        /// First value.
        first: i64,
        /// Last value.
        last: i64,
        /// Current value.
        current: i64,
        /// Zero-pad to the width of `last`.
        pad: bool,
    },
    /// `string text`.
    Str(String),
    /// `getenv NAME`: the value of the environment variable NAME when it is used (empty
    /// when it is not set).
    GetEnv(String),
    /// `equal formula`: evaluated each time it is used.
    Equal {
        /// The formula as written.
        text: String,
        /// The parsed formula.
        expr: Box<Expr>,
    },
    /// `atom formula`: one value per particle, evaluated each time it is used.
    Atom {
        /// The formula as written.
        text: String,
        /// The parsed formula.
        expr: Box<Expr>,
    },
}

impl VarKind {
    /// The style name as written in scripts (`index`, `loop`, `string`, `getenv`, `equal`,
    /// `atom`).
    pub fn style(&self) -> &'static str {
        match self {
            VarKind::Index { .. } => "index",
            VarKind::Loop { .. } => "loop",
            VarKind::Str(_) => "string",
            VarKind::GetEnv(_) => "getenv",
            VarKind::Equal { .. } => "equal",
            VarKind::Atom { .. } => "atom",
        }
    }
}

/// All variables by name.
#[derive(Debug, Default)]
pub struct Variables {
    vars: BTreeMap<String, VarKind>,
    /// A variable ran out at `next`: skip the next `jump`.
    pub skip_next_jump: bool,
}

impl Variables {
    /// Look a variable up.
    pub fn get(&self, name: &str) -> Option<&VarKind> {
        self.vars.get(name)
    }

    /// Whether it exists.
    pub fn contains(&self, name: &str) -> bool {
        self.vars.contains_key(name)
    }

    /// Define, as LAMMPS does: an index or loop definition of a name that exists is ignored
    /// (the variable is kept as it is), and a string, equal or atom variable may be defined
    /// again only in its own style (a getenv one too); the error says so when `kind` would
    /// change the style.
    pub fn define(&mut self, name: &str, kind: VarKind) -> Result<(), String> {
        let Some(old) = self.vars.get(name) else {
            self.vars.insert(name.to_string(), kind);
            return Ok(());
        };
        if matches!(kind, VarKind::Index { .. } | VarKind::Loop { .. }) {
            return Ok(());
        }
        if old.style() != kind.style() {
            return Err(format!(
                "variable {name} is already {}-style: it cannot be defined again as {}-style (variable {name} delete first)",
                old.style(),
                kind.style()
            ));
        }
        self.vars.insert(name.to_string(), kind);
        Ok(())
    }

    /// Remove a variable.
    pub fn delete(&mut self, name: &str) {
        self.vars.remove(name);
    }

    /// Advance an index or loop variable; false if it is not one of those.
    pub fn next(&mut self, name: &str) -> Option<bool> {
        let exhausted = match self.vars.get_mut(name)? {
            VarKind::Index { values, pos } => {
                *pos += 1;
                *pos >= values.len()
            }
            VarKind::Loop { last, current, .. } => {
                *current += 1;
                *current > *last
            }
            _ => return Some(false),
        };
        if exhausted {
            self.vars.remove(name);
            self.skip_next_jump = true;
        }
        Some(true)
    }

    /// The text of an index, loop, string or getenv variable (equal- and atom-style ones
    /// need evaluation by the caller).
    pub fn text(&self, name: &str) -> Option<String> {
        match self.vars.get(name)? {
            VarKind::Index { values, pos } => values.get(*pos).cloned(),
            VarKind::Loop {
                last, current, pad, ..
            } => Some(if *pad {
                let w = last.to_string().len();
                format!("{current:0w$}")
            } else {
                current.to_string()
            }),
            VarKind::Str(s) => Some(s.clone()),
            VarKind::GetEnv(n) => Some(std::env::var(n).unwrap_or_default()),
            VarKind::Equal { .. } | VarKind::Atom { .. } => None,
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn formula(text: &str) -> Box<Expr> {
        Box::new(Expr::parse(text).unwrap())
    }

    #[test]
    fn atom_variables_are_redefined_and_have_no_text() {
        let mut v = Variables::default();
        let atom = |t: &str| VarKind::Atom {
            text: t.into(),
            expr: formula(t),
        };
        v.define("a", atom("2*mass")).unwrap();
        v.define("a", atom("3*mass")).unwrap();
        match v.get("a") {
            Some(VarKind::Atom { text, .. }) => assert_eq!(text, "3*mass"),
            other => panic!("{other:?}"),
        }
        assert_eq!(v.get("a").unwrap().style(), "atom");
        assert_eq!(v.text("a"), None);
        // next cannot advance it (and does not delete it)
        assert_eq!(v.next("a"), Some(false));
        assert!(v.contains("a") && !v.skip_next_jump);
        // an atom variable is not replaced by an equal one (LIGGGHTS 3.8.0 refuses it too)
        let equal = || VarKind::Equal {
            text: "1".into(),
            expr: formula("1"),
        };
        let err = v.define("a", equal()).unwrap_err();
        assert!(err.contains("already atom-style"), "{err}");
        assert_eq!(v.get("a").unwrap().style(), "atom");
        v.delete("a");
        assert!(!v.contains("a"));
        // once deleted, the name takes any style
        v.define("a", equal()).unwrap();
        assert_eq!(v.get("a").unwrap().style(), "equal");
    }

    #[test]
    fn index_and_loop_are_kept_when_defined_again() {
        let mut v = Variables::default();
        v.define(
            "i",
            VarKind::Index {
                values: vec!["x".into(), "y".into()],
                pos: 0,
            },
        )
        .unwrap();
        v.define(
            "i",
            VarKind::Index {
                values: vec!["z".into()],
                pos: 0,
            },
        )
        .unwrap();
        assert_eq!(v.text("i").as_deref(), Some("x"));
        assert_eq!(v.get("i").unwrap().style(), "index");
        assert_eq!(v.next("i"), Some(true));
        assert_eq!(v.text("i").as_deref(), Some("y"));
        assert_eq!(v.next("i"), Some(true));
        assert!(!v.contains("i") && v.skip_next_jump);
    }
}
