//! `compute ID group reduce MODE input1 input2 ...`: sum, min, max or average
//! of per-particle values over the group; `compute ID group reduce/region R MODE input1 ...`
//! takes only the particles of the group whose centre lies in region `R` (looked up at each
//! evaluation, so a region deleted meanwhile is an error there). Inputs are particle attributes
//! (`x`, `vx`, `radius`, ...), per-particle computes (`c_ID`, `c_ID[N]`) and
//! fixes or properties (`f_ID`, `f_ID[N]`, e.g. `f_Temp`). One input gives a
//! scalar; several give a vector, `c_ID[1]` for the first.
//!
//! `min` and `max` start from LIGGGHTS's `BIG`, so a group (or region) without particles
//! gives 1e20 and -1e20, as in LIGGGHTS 3.8.0 (measured); `sum` and `ave` give 0.
//!
//! A column `c_ID[N]` of a local compute (`pair/gran/local`, `wall/gran/local`) is reduced
//! over its rows, whatever the group (as in LIGGGHTS: the group selects particles, not
//! rows): `ave` divides by the number of rows (0 without rows), and without rows `min`
//! and `max` give 1e20 and -1e20 (LIGGGHTS's `BIG`; measured).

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

/// Where `min` and `max` start (LIGGGHTS's `BIG`): what they give without particles or rows.
const BIG: f64 = 1e20;

/// One input: a per-particle name, or a column (from 1) of a local compute.
#[derive(Clone, Debug)]
enum Input {
    PerParticle(String),
    Local(String, usize),
}

/// Reduces per-particle values.
pub struct Reduce {
    header: ComputeHeader,
    /// `reduce/region`: the region's ID.
    region: Option<String>,
    mode: Mode,
    inputs: Vec<Input>,
}

/// The local compute and column `name` refers to, if it names a local compute (`c_ID[N]`);
/// an error for `c_ID` or a column out of range.
fn local_input(sim: &Simulation, name: &str) -> Option<std::result::Result<Input, String>> {
    let r = values::parse_reference(name)?.ok()?;
    if r.kind != 'c' {
        return None;
    }
    let c = sim.computes.iter().find(|c| c.header().id == r.id)?;
    let ncols = c.local_columns()?;
    Some(match (r.index, r.index2) {
        (Some(n), None) if (1..=ncols).contains(&n) => Ok(Input::Local(r.id.to_string(), n)),
        _ => Err(format!(
            "compute {} gives local values in {ncols} columns: reduce one of them, c_{}[1] to c_{}[{ncols}]",
            r.id, r.id, r.id
        )),
    })
}

/// `compute ID group reduce sum|min|max|ave inputs...` and
/// `compute ID group reduce/region R sum|min|max|ave inputs...`.
pub fn create(
    sim: &mut Simulation,
    header: ComputeHeader,
    args: &mut Args,
) -> Result<Box<dyn Compute>> {
    let region = if header.style == "reduce/region" {
        let w = crate::domain::region::region_word(args, &sim.world.regions, None)?;
        Some(w.text.clone())
    } else {
        None
    };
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
        if let Some(local) = local_input(sim, &w.text) {
            inputs.push(local.map_err(|m| InputError::at(w.span.clone(), m))?);
            continue;
        }
        values::check_per_particle(sim, &w.text).map_err(|m| InputError::at(w.span.clone(), m))?;
        inputs.push(Input::PerParticle(w.text.clone()));
    }
    if inputs.is_empty() {
        return Err(args
            .error_next("missing argument: expected at least one input (x, vx, c_ID, f_ID, ...)"));
    }
    Ok(Box::new(Reduce {
        header,
        region,
        mode,
        inputs,
    }))
}

impl Reduce {
    fn reduce(&self, sim: &Simulation, input: &Input) -> std::result::Result<f64, String> {
        let input = match input {
            Input::PerParticle(name) => name,
            Input::Local(id, col) => return self.reduce_local(sim, id, *col),
        };
        let vals = values::per_particle(sim, input)?;
        let p = &sim.world.particles;
        let region = match &self.region {
            None => None,
            Some(id) => Some(sim.world.region(id).ok_or_else(|| {
                format!("compute {}: region {id} no longer exists", self.header.id)
            })?),
        };
        let mut acc = match self.mode {
            Mode::Sum | Mode::Ave => 0.0,
            // from LIGGGHTS's BIG: an empty selection gives 1e20 and -1e20 (measured)
            Mode::Min => BIG,
            Mode::Max => -BIG,
        };
        let mut n = 0usize;
        for (i, v) in vals.iter().enumerate().take(p.nlocal) {
            if p.mask[i] & self.header.group == 0 || region.is_some_and(|r| !r.contains(p.x[i])) {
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
            _ => acc,
        })
    }
}

impl Reduce {
    /// Column `col` of local compute `id` reduced over its rows.
    fn reduce_local(
        &self,
        sim: &Simulation,
        id: &str,
        col: usize,
    ) -> std::result::Result<f64, String> {
        let Some(c) = sim.computes.iter().find(|c| c.header().id == id) else {
            return Err(format!(
                "compute {}: compute {id} no longer exists",
                self.header.id
            ));
        };
        let Some(data) = c.local(sim) else {
            return Err(format!(
                "compute {}: compute {id} has no local values",
                self.header.id
            ));
        };
        let data = data?;
        let rows = data.rows();
        let mut column = (0..rows).map(|r| data.get(r, col));
        // summed from +0 in row order, as LIGGGHTS
        let sum = |c: &mut dyn Iterator<Item = f64>| c.fold(0.0, |a, v| a + v);
        Ok(match self.mode {
            Mode::Sum => sum(&mut column),
            Mode::Ave if rows == 0 => 0.0,
            Mode::Ave => sum(&mut column) / rows as f64,
            Mode::Min => column.fold(BIG, f64::min),
            Mode::Max => column.fold(-BIG, f64::max),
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
