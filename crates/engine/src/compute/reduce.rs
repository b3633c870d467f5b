//! `compute ID group reduce MODE input1 input2 ...`: sum, min, max or average
//! of per-particle values over the group. Inputs are particle attributes
//! (`x`, `vx`, `radius`, ...), per-particle computes (`c_ID`, `c_ID[N]`) and
//! fixes or properties (`f_ID`, `f_ID[N]`, e.g. `f_Temp`). One input gives a
//! scalar; several give a vector, `c_ID[1]` for the first.

use super::{Compute, ComputeHeader};
use crate::error::{InputError, Result};
use crate::output::values;
use crate::script::Args;
use crate::simulation::Simulation;

/// Reduction mode.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
enum Mode {
    Sum,
    Min,
    Max,
    Ave,
}

/// Reduces per-particle values.
pub struct Reduce {
    header: ComputeHeader,
    mode: Mode,
    inputs: Vec<String>,
}

/// `compute ID group reduce sum|min|max|ave inputs...`.
pub fn create(
    sim: &mut Simulation,
    header: ComputeHeader,
    args: &mut Args,
) -> Result<Box<dyn Compute>> {
    let mode = match args.choice("reduce mode", &["sum", "min", "max", "ave"])? {
        "sum" => Mode::Sum,
        "min" => Mode::Min,
        "max" => Mode::Max,
        _ => Mode::Ave,
    };
    let mut inputs = Vec::new();
    while let Some(w) = args.peek() {
        if w.text == "replace" {
            return Err(args
                .error_next("compute reduce keyword 'replace' is not supported yet by granroast"));
        }
        args.word("input")?;
        values::check_per_particle(sim, &w.text).map_err(|m| InputError::at(w.span.clone(), m))?;
        inputs.push(w.text.clone());
    }
    if inputs.is_empty() {
        return Err(args
            .error_next("missing argument: expected at least one input (x, vx, c_ID, f_ID, ...)"));
    }
    Ok(Box::new(Reduce {
        header,
        mode,
        inputs,
    }))
}

impl Reduce {
    fn reduce(&self, sim: &Simulation, input: &str) -> std::result::Result<f64, String> {
        let vals = values::per_particle(sim, input)?;
        let p = &sim.world.particles;
        let mut acc = match self.mode {
            Mode::Sum | Mode::Ave => 0.0,
            Mode::Min => f64::INFINITY,
            Mode::Max => f64::NEG_INFINITY,
        };
        let mut n = 0usize;
        for (i, v) in vals.iter().enumerate().take(p.nlocal) {
            if p.mask[i] & self.header.group == 0 {
                continue;
            }
            n += 1;
            acc = match self.mode {
                Mode::Sum | Mode::Ave => acc + v,
                Mode::Min => acc.min(*v),
                Mode::Max => acc.max(*v),
            };
        }
        Ok(match self.mode {
            Mode::Ave if n > 0 => acc / n as f64,
            Mode::Ave => 0.0,
            Mode::Min | Mode::Max if n == 0 => 0.0,
            _ => acc,
        })
    }
}

impl Compute for Reduce {
    fn header(&self) -> &ComputeHeader {
        &self.header
    }
    /// `sum` is a sum over particles: `thermo_modify norm yes` divides it (scalar and
    /// vector), as in LIGGGHTS; `min`, `max` and `ave` are not.
    fn extensive(&self, _index: Option<usize>) -> bool {
        matches!(self.mode, Mode::Sum)
    }
    fn scalar(&self, sim: &Simulation, _depth: usize) -> Option<std::result::Result<f64, String>> {
        (self.inputs.len() == 1).then(|| self.reduce(sim, &self.inputs[0]))
    }
    fn vector(
        &self,
        sim: &Simulation,
        index: usize,
        _depth: usize,
    ) -> Option<std::result::Result<f64, String>> {
        let input = self.inputs.get(index.checked_sub(1)?)?;
        Some(self.reduce(sim, input))
    }
}
