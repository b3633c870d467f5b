//! `variable NAME STYLE args`: index, loop, string and equal-style variables.
//!
//! Rules as in LAMMPS: defining an index or loop variable that already exists
//! does nothing (so `-var` on the command line wins over the script);
//! `string` and `equal` variables are replaced when defined again. `next`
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
    /// `equal formula`: evaluated each time it is used.
    Equal {
        /// The formula as written.
        text: String,
        /// The parsed formula.
        expr: Box<Expr>,
    },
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

    /// Define; index and loop variables that exist already are kept as they are.
    pub fn define(&mut self, name: &str, kind: VarKind) {
        let keep = matches!(kind, VarKind::Index { .. } | VarKind::Loop { .. })
            && self.vars.contains_key(name);
        if !keep {
            self.vars.insert(name.to_string(), kind);
        }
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

    /// The text of a non-equal variable (equal-style needs evaluation by the caller).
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
            VarKind::Equal { .. } => None,
        }
    }
}
