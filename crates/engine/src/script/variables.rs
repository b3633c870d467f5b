//! `variable NAME STYLE args`: index, loop, world, universe, uloop, string, getenv, file,
//! atomfile, equal- and atom-style variables.
//!
//! Rules as in LAMMPS: defining an index or loop variable that already exists
//! does nothing (so `-var` on the command line wins over the script);
//! `string`, `equal` and `atom` variables are replaced when defined again.
//! Equal- and atom-style formulas are parsed once and evaluated each time
//! they are used (by [`crate::Simulation`]: an equal-style formula gives one
//! number, an atom-style formula one number per particle). `next`
//! advances index and loop variables; when one runs out it is deleted and the
//! next `jump` is skipped, which ends a loop.
//!
//! granroast runs one partition (LIGGGHTS' `-partition` is not there), so a `world`
//! variable holds exactly one value, and `universe`/`uloop` variables step through their
//! values as LIGGGHTS does with one partition: they share one counter, which starts at 1
//! (the second value) whenever such a variable is defined, and each `next` of them takes
//! the counter's value and moves it on, printing `Increment via next: value N on partition
//! 0`. LIGGGHTS keeps that counter in a file `tmp.lammps.variable` in the working
//! directory, so that partitions can share it; granroast keeps it in the process and writes
//! no file. `file` and `atomfile` variables read their files as [`super::var_file`] says.

use super::expr::Expr;
use super::var_file::ValueFile;
use std::collections::{BTreeMap, HashMap};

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
    /// `world value`: one value per partition, so one here.
    World(String),
    /// `universe v1 v2 ...`: one value at a time, stepped by the shared counter.
    Universe {
        /// All values.
        values: Vec<String>,
        /// The current one.
        pos: usize,
    },
    /// `uloop N [pad]`: the integers 1..=N, stepped by the shared counter.
    ULoop {
        /// N.
        count: usize,
        /// The current value less 1.
        pos: usize,
        /// Zero-pad to the width of N.
        pad: bool,
    },
    /// `file FILE`: the current value read from the file; `next` reads the next one.
    File {
        /// The value read last.
        value: String,
        /// The open file.
        file: ValueFile,
    },
    /// `atomfile FILE`: per-particle values, read by particle ID (0 for a particle not
    /// listed) into a particle column, so that they stay with their particles (through
    /// replicate, delete_atoms compress, sorting) as LIGGGHTS's do; `next` reads the next
    /// set.
    AtomFile {
        /// The values of the set read last, by ID (the caller puts them into `col`).
        values: HashMap<i64, f64>,
        /// The open file.
        file: ValueFile,
        /// The particle column that holds the values.
        col: crate::particles::PropId,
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
    /// The style name as written in scripts (`index`, `loop`, `world`, `universe`, `uloop`,
    /// `file`, `atomfile`, `string`, `getenv`, `equal`, `atom`).
    pub fn style(&self) -> &'static str {
        match self {
            VarKind::Index { .. } => "index",
            VarKind::Loop { .. } => "loop",
            VarKind::World(_) => "world",
            VarKind::Universe { .. } => "universe",
            VarKind::ULoop { .. } => "uloop",
            VarKind::File { .. } => "file",
            VarKind::AtomFile { .. } => "atomfile",
            VarKind::Str(_) => "string",
            VarKind::GetEnv(_) => "getenv",
            VarKind::Equal { .. } => "equal",
            VarKind::Atom { .. } => "atom",
        }
    }

    /// Whether a second definition of the name leaves the variable as it is (LIGGGHTS: index,
    /// loop, world, universe, uloop, file and atomfile; the others are replaced).
    pub fn kept_when_defined_again(&self) -> bool {
        matches!(
            self,
            VarKind::Index { .. }
                | VarKind::Loop { .. }
                | VarKind::World(_)
                | VarKind::Universe { .. }
                | VarKind::ULoop { .. }
                | VarKind::File { .. }
                | VarKind::AtomFile { .. }
        )
    }

    /// Whether `next` steps it.
    pub fn steps_with_next(&self) -> bool {
        self.kept_when_defined_again() && !matches!(self, VarKind::World(_))
    }

    /// Whether it gives one value per particle (atom and atomfile).
    pub fn per_particle(&self) -> bool {
        matches!(self, VarKind::Atom { .. } | VarKind::AtomFile { .. })
    }
}

/// What one `next` did.
#[derive(Debug, Default)]
pub struct Stepped {
    /// For universe/uloop variables: the counter's value `n` as LIGGGHTS prints it
    /// (`Increment via next: value n on partition 0`).
    pub universe: Option<usize>,
    /// The variables that ran out and were deleted.
    pub removed: Vec<VarKind>,
}

/// All variables by name.
#[derive(Debug, Default)]
pub struct Variables {
    vars: BTreeMap<String, VarKind>,
    /// A variable ran out at `next`: skip the next `jump`.
    pub skip_next_jump: bool,
    /// The counter `universe` and `uloop` variables share (LIGGGHTS' `tmp.lammps.variable`).
    universe_counter: usize,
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
            if let VarKind::Universe { values, .. } = &kind {
                self.check_universe_count(values.len())?;
            }
            if let VarKind::ULoop { count, .. } = &kind {
                self.check_universe_count(*count)?;
            }
            if matches!(kind, VarKind::Universe { .. } | VarKind::ULoop { .. }) {
                self.universe_counter = 1;
            }
            self.vars.insert(name.to_string(), kind);
            return Ok(());
        };
        if kind.kept_when_defined_again() {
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

    /// LIGGGHTS: "All universe/uloop variables must have same # of values".
    fn check_universe_count(&self, n: usize) -> Result<(), String> {
        let other = self.vars.iter().find_map(|(k, v)| match v {
            VarKind::Universe { values, .. } if values.len() != n => Some((k, values.len())),
            VarKind::ULoop { count, .. } if *count != n => Some((k, *count)),
            _ => None,
        });
        match other {
            Some((k, m)) => Err(format!(
                "all universe and uloop variables must have the same number of values: {k} has {m}, this one {n}"
            )),
            None => Ok(()),
        }
    }

    /// Remove a variable; what it was.
    pub fn delete(&mut self, name: &str) -> Option<VarKind> {
        self.vars.remove(name)
    }

    /// Advance the variables of one `next` command, as LIGGGHTS does: all must exist and be
    /// of one style (`universe` and `uloop` mix) that `next` steps (index, loop, universe,
    /// uloop, file, atomfile); a variable that runs out is deleted and the next `jump` is
    /// skipped. Checked before any is advanced; the error gives the position in `names` of
    /// the name at fault and the message. An atomfile set may hold IDs up to `max_id`.
    pub fn next(&mut self, names: &[&str], max_id: i64) -> Result<Stepped, (usize, String)> {
        let family = |v: &VarKind| match v {
            VarKind::ULoop { .. } => "universe",
            v => v.style(),
        };
        let mut first: Option<&str> = None;
        for (k, name) in names.iter().enumerate() {
            let Some(v) = self.vars.get(*name) else {
                return Err((k, format!("unknown variable '{name}'")));
            };
            if !v.steps_with_next() {
                return Err((
                    k,
                    format!(
                        "variable {name} is {}-style: next steps index, loop, universe, uloop, file and atomfile variables",
                        v.style()
                    ),
                ));
            }
            match first {
                None => first = Some(family(v)),
                Some(f) if f != family(v) => {
                    return Err((
                        k,
                        format!(
                            "variable {name} is {}-style while {} is {}-style: the variables of one next must be of one style (universe and uloop mix)",
                            v.style(),
                            names[0],
                            self.vars[names[0]].style()
                        ),
                    ))
                }
                Some(_) => {}
            }
        }
        let universe = first == Some("universe");
        let mut stepped = Stepped::default();
        let counter = self.universe_counter;
        if universe {
            self.universe_counter += 1;
        }
        for (k, name) in names.iter().enumerate() {
            let Some(v) = self.vars.get_mut(*name) else {
                continue; // named twice and already run out
            };
            let exhausted = match v {
                VarKind::Index { values, pos } => {
                    *pos += 1;
                    *pos >= values.len()
                }
                VarKind::Loop { last, current, .. } => {
                    *current += 1;
                    *current > *last
                }
                VarKind::Universe { values, pos } => {
                    *pos = counter;
                    *pos >= values.len()
                }
                VarKind::ULoop { count, pos, .. } => {
                    *pos = counter;
                    *pos >= *count
                }
                VarKind::File { value, file } => match file.next_value().map_err(|e| (k, e))? {
                    Some(next) => {
                        *value = next;
                        false
                    }
                    None => true,
                },
                VarKind::AtomFile { values, file, .. } => {
                    match file.next_set(max_id).map_err(|e| (k, e))? {
                        Some(next) => {
                            *values = next;
                            false
                        }
                        None => true,
                    }
                }
                _ => false,
            };
            if exhausted {
                stepped.removed.extend(self.vars.remove(*name));
                self.skip_next_jump = true;
            }
        }
        stepped.universe = universe.then_some(counter + 1);
        Ok(stepped)
    }

    /// The text of a variable that holds text (equal-style ones need evaluation by the
    /// caller; atom and atomfile ones have none).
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
            VarKind::World(s) => Some(s.clone()),
            VarKind::Universe { values, pos } => values.get(*pos).cloned(),
            VarKind::ULoop { count, pos, pad } => Some(if *pad {
                let w = count.to_string().len();
                format!("{:0w$}", pos + 1)
            } else {
                (pos + 1).to_string()
            }),
            VarKind::File { value, .. } => Some(value.clone()),
            VarKind::Str(s) => Some(s.clone()),
            VarKind::GetEnv(n) => Some(std::env::var(n).unwrap_or_default()),
            VarKind::Equal { .. } | VarKind::Atom { .. } | VarKind::AtomFile { .. } => None,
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
        let (at, msg) = v.next(&["a"], 0).unwrap_err();
        assert!(at == 0 && msg.contains("atom-style: next steps"), "{msg}");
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
        assert_eq!(v.next(&["i"], 0).unwrap().universe, None);
        assert_eq!(v.text("i").as_deref(), Some("y"));
        assert_eq!(v.next(&["i"], 0).unwrap().universe, None);
        assert!(!v.contains("i") && v.skip_next_jump);
    }

    #[test]
    fn universe_and_uloop_share_one_counter() {
        let mut v = Variables::default();
        let universe = |vals: &[&str]| VarKind::Universe {
            values: vals.iter().map(|s| s.to_string()).collect(),
            pos: 0,
        };
        v.define("u", universe(&["a", "b", "c"])).unwrap();
        let uloop = |count| VarKind::ULoop {
            count,
            pos: 0,
            pad: true,
        };
        let e = v.define("l", uloop(4)).unwrap_err();
        assert!(
            e.contains("same number of values: u has 3, this one 4"),
            "{e}"
        );
        v.define("l", uloop(3)).unwrap();
        assert_eq!(
            (v.text("u").unwrap(), v.text("l").unwrap()),
            ("a".into(), "1".into())
        );
        // both in one next: one step of the counter
        assert_eq!(v.next(&["u", "l"], 0).unwrap().universe, Some(2));
        assert_eq!(
            (v.text("u").unwrap(), v.text("l").unwrap()),
            ("b".into(), "2".into())
        );
        // one at a time: each next steps the counter
        assert_eq!(v.next(&["u"], 0).unwrap().universe, Some(3));
        assert_eq!(v.text("u").unwrap(), "c");
        assert_eq!(v.next(&["l"], 0).unwrap().universe, Some(4));
        assert!(!v.contains("l") && v.skip_next_jump);
        // an index mixed in is refused before anything moves
        v.define(
            "i",
            VarKind::Index {
                values: vec!["x".into(), "y".into()],
                pos: 0,
            },
        )
        .unwrap();
        let (at, msg) = v.next(&["u", "i"], 0).unwrap_err();
        assert!(at == 1 && msg.contains("must be of one style"), "{msg}");
        assert_eq!(
            (v.text("u").unwrap(), v.text("i").unwrap()),
            ("c".into(), "x".into())
        );
        let (at, msg) = v.next(&["i", "nope"], 0).unwrap_err();
        assert!(at == 1 && msg == "unknown variable 'nope'", "{msg}");
        assert_eq!(v.text("i").unwrap(), "x");
    }
}
