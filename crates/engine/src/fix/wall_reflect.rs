//! `fix ID group wall/reflect face arg ... [units lattice|box]`: flat walls that mirror
//! the particles of the group that crossed them, as LAMMPS' `fix wall/reflect` (whose
//! manual LIGGGHTS 3.8.0 ships; its binary does not have the style).
//!
//! A face is `xlo`, `xhi`, `ylo`, `yhi`, `zlo` or `zhi`; its argument is `EDGE` (the box's
//! face when the fix is defined), a number (times the lattice spacing with the default
//! `units lattice`) or `v_name`, an equal-style variable (times the spacing too) evaluated
//! every step. Each step, after every fix's first half of the step (the drift), before
//! the neighbor decision (LAMMPS' `post_integrate`), each particle of the group that is
//! beyond a wall at `w`, along that wall's dimension `d`, is mirrored back and its velocity
//! component reversed, wall after wall in the order given:
//!
//! ```text
//! lo face, x_d < w:   x_d = w + (w - x_d)    v_d = -v_d
//! hi face, x_d > w:   x_d = w - (x_d - w)    v_d = -v_d
//! ```
//!
//! Spins and forces are not touched (no friction, no torque: the particle's centre
//! bounces, its surface may overlap the wall). The set-up of a run does not reflect
//! (neither does LAMMPS). No global values.
//!
//! The variables are evaluated right before the first fix's first half of the step (the
//! step and time are the new step's).

use super::{Answer, Fix, FixHeader, Hooks, Query};
use crate::error::{InputError, Result};
use crate::script::cursor::Seen;
use crate::script::{Args, Word};
use crate::world::World;

/// Where a wall is.
#[derive(Clone, Debug, PartialEq)]
enum Position {
    /// A fixed coordinate (box units).
    At(f64),
    /// The variable at this index of [`WallReflect::variables`], times the scale.
    Variable(usize, f64),
}

/// One wall: its dimension, whether it is the upper face, and its position.
#[derive(Clone, Debug, PartialEq)]
struct Wall {
    dim: usize,
    hi: bool,
    position: Position,
}

/// Reflecting walls.
pub struct WallReflect {
    header: FixHeader,
    walls: Vec<Wall>,
    /// The variables' names (without `v_`) and their words on the line.
    variables: Vec<String>,
    variable_words: Vec<Word>,
    /// Their values of this step.
    values: Vec<f64>,
    /// The run's set-up calls `pre_exchange` once before its first step: not reflected.
    in_setup: bool,
}

/// The faces, in the order LAMMPS numbers them.
const FACES: [&str; 6] = ["xlo", "xhi", "ylo", "yhi", "zlo", "zhi"];

/// Parse `face arg ... [units lattice|box]`.
pub fn create(w: &mut World, header: FixHeader, args: &mut Args) -> Result<Box<dyn Fix>> {
    // (face index, its word's argument) as given; positions scaled after `units`
    let mut given: Vec<(usize, &Word)> = Vec::new();
    let mut lattice = true;
    let mut seen = Seen::new();
    while let Some(k) = args.peek() {
        let at = args.position();
        let expected = "one of xlo, xhi, ylo, yhi, zlo, zhi, units";
        let word = args.word("wall face")?;
        if let Some(face) = FACES.iter().position(|f| *f == word.text) {
            if given.iter().any(|(g, _)| *g == face) {
                return Err(InputError::at(
                    k.span.clone(),
                    format!("fix wall/reflect: wall {} is given twice", word.text),
                ));
            }
            let dim = face / 2;
            if w.domain.periodic(dim) {
                return Err(InputError::at(
                    k.span.clone(),
                    format!(
                        "fix wall/reflect: wall {} in a periodic dimension (boundary p in {})",
                        word.text,
                        ["x", "y", "z"][dim]
                    ),
                ));
            }
            let arg = args.word(&format!(
                "position of wall {} (EDGE, a number or v_name)",
                word.text
            ))?;
            given.push((face, arg));
        } else if word.text == "units" {
            lattice = args.choice("units", &["lattice", "box"])? == "lattice";
            seen.given(args, at);
        } else {
            return Err(InputError::at(
                k.span.clone(),
                format!(
                    "unknown fix wall/reflect keyword '{}': expected {expected}",
                    word.text
                ),
            ));
        }
    }
    w.warnings.extend(seen.take_warnings());
    if given.is_empty() {
        return Err(args.error_next(
            "fix wall/reflect: expected at least one wall (xlo, xhi, ylo, yhi, zlo or zhi and its position)",
        ));
    }
    let spacing = if lattice { w.lattice.spacing } else { [1.0; 3] };
    let (mut variables, mut variable_words) = (Vec::new(), Vec::new());
    let mut walls = Vec::new();
    for (face, arg) in given {
        let (dim, hi) = (face / 2, face % 2 == 1);
        let position = if arg.text == "EDGE" {
            let b = w.domain.bounds.as_ref().ok_or_else(|| {
                InputError::at(arg.span.clone(), "EDGE before the simulation box exists")
            })?;
            Position::At(if hi { b.hi[dim] } else { b.lo[dim] })
        } else if let Some(name) = arg.text.strip_prefix("v_") {
            if name.is_empty() {
                return Err(InputError::at(
                    arg.span.clone(),
                    "fix wall/reflect: expected a variable name after 'v_'",
                ));
            }
            variables.push(name.to_string());
            variable_words.push(arg.clone());
            Position::Variable(variables.len() - 1, spacing[dim])
        } else {
            let v = arg.text.parse::<f64>().ok().filter(|v| v.is_finite());
            let v = v.ok_or_else(|| {
                InputError::at(
                    arg.span.clone(),
                    format!(
                        "fix wall/reflect: expected EDGE, a number or v_name for the position of wall {}, found '{}'",
                        FACES[face], arg.text
                    ),
                )
            })?;
            Position::At(v * spacing[dim])
        };
        walls.push(Wall { dim, hi, position });
    }
    let values = vec![0.0; variables.len()];
    Ok(Box::new(WallReflect {
        header,
        walls,
        variables,
        variable_words,
        values,
        in_setup: false,
    }))
}

impl Fix for WallReflect {
    fn header(&self) -> &FixHeader {
        &self.header
    }
    fn hooks(&self) -> Hooks {
        if self.variables.is_empty() {
            Hooks::PRE_EXCHANGE
        } else {
            // (initial_integrate only takes the variables' values)
            Hooks::PRE_EXCHANGE | Hooks::INITIAL_INTEGRATE
        }
    }
    fn leaves_motion_alone(&self) -> bool {
        // its initial_integrate reads and changes nothing; it has no later hooks
        true
    }
    fn init(&mut self, _w: &mut World) -> Result<()> {
        self.in_setup = true;
        Ok(())
    }
    fn initial_integrate_variables(&self) -> &[String] {
        &self.variables
    }
    fn initial_integrate_values(&mut self, values: Vec<f64>) {
        self.values = values;
    }
    fn wants_evaluation(&self, _w: &World, setup: bool) -> Option<Query<'_>> {
        // in the set-up: each variable must give one number (equal-style)
        (setup && !self.variable_words.is_empty()).then_some(Query::Values(&self.variable_words))
    }
    fn evaluated(&mut self, _w: &mut World, _answer: Answer) -> Result<()> {
        Ok(())
    }
    fn pre_exchange(&mut self, w: &mut World) -> Result<()> {
        if std::mem::take(&mut self.in_setup) {
            return Ok(());
        }
        let group = self.header.group;
        let p = &mut w.particles;
        for wall in &self.walls {
            let at = match wall.position {
                Position::At(x) => x,
                Position::Variable(k, scale) => self.values[k] * scale,
            };
            let d = wall.dim;
            for i in 0..p.nlocal {
                if p.mask[i] & group == 0 {
                    continue;
                }
                let x = p.x[i][d];
                let beyond = if wall.hi { x > at } else { x < at };
                if beyond {
                    p.x[i][d] = if wall.hi {
                        at - (x - at)
                    } else {
                        at + (at - x)
                    };
                    p.v[i][d] = -p.v[i][d];
                }
            }
        }
        // the displacement check of the drift did not see the mirrored positions
        w.neighbor.forget_check();
        Ok(())
    }
}
