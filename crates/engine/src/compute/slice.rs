//! `compute ID group slice Nstart Nstop Nskip input`: every `Nskip`-th element of a
//! global vector (or column of a global array), a global vector.
//!
//! As LIGGGHTS 3.8.0 (`ComputeSlice`, measured with the 3.8.0 binary): `input` is `c_ID`
//! (a compute's global vector), `f_ID` (a fix's global vector) or `f_ID[N]` (column `N`
//! of a fix's global array). Element `k` (1-based) of the slice is element
//!
//! ```text
//! Nstart + (k - 1) Nskip       of the input,   k = 1 .. (Nstop - Nstart) / Nskip
//! ```
//!
//! (integer division: `Nstop` itself is never read, so `slice 2 6 1 c_p` gives elements
//! 2 to 5 of `c_p`, and `slice 1 6 2` gives two elements, 1 and 3). `Nstart >= 1`,
//! `Nstop >= Nstart` and `Nskip >= 1`; `Nstop` may not exceed the input's length (the
//! number of rows of an array). Each element is extensive when the input element it reads
//! is (`thermo_modify norm yes` divides it then). A fix is read only on the steps its
//! values are computed on (multiples of its `Nfreq` for fix ave/time). The group is
//! ignored, as in LIGGGHTS.
//!
//! Several inputs (LIGGGHTS's global array of one column per input) are not supported
//! yet: granroast has no global arrays of computes (and LIGGGHTS 3.8.0 fills that array
//! wrongly, from the first input only). Nor are compute global arrays as inputs
//! (`c_ID[N]`): no granroast compute has one.

use super::{Compute, ComputeHeader};
use crate::error::{InputError, Result};
use crate::output::values::parse_reference;
use crate::script::lexer::Word;
use crate::script::Args;
use crate::simulation::Simulation;

/// What the slice reads.
#[derive(Clone, Debug)]
enum Input {
    /// A compute's global vector.
    ComputeVector(String),
    /// A fix's global vector.
    FixVector(String),
    /// Column of a fix's global array.
    FixColumn(String, usize),
}

/// The slice.
pub struct Slice {
    header: ComputeHeader,
    input: Input,
    start: usize,
    skip: usize,
    /// Whether each element of the slice is extensive (taken from the input at the
    /// definition).
    extensive: Vec<bool>,
}

/// `compute ID group slice Nstart Nstop Nskip input`.
pub fn create(
    sim: &mut Simulation,
    header: ComputeHeader,
    args: &mut Args,
) -> Result<Box<dyn Compute>> {
    let start = args.positive("Nstart")?;
    let stop = args.usize("Nstop")?;
    if stop < start {
        return Err(args.error_last(format!(
            "Nstop {stop} is below Nstart {start}: compute slice needs Nstop >= Nstart"
        )));
    }
    let skip = args.positive("Nskip")?;
    let w = args.word("the input (c_ID, f_ID or f_ID[N])")?;
    if let Some(more) = args.peek() {
        return Err(InputError::at(
            more.span.clone(),
            format!(
                "compute slice of more than one input ('{}'; LIGGGHTS's global array of one column per input) is not supported yet by granroast: define one slice per input",
                more.text
            ),
        ));
    }
    let input = parse_input(sim, w, stop)?;
    let size = (stop - start) / skip;
    let extensive = (0..size)
        .map(|k| {
            let element = start + k * skip;
            match &input {
                Input::ComputeVector(id) => sim
                    .computes
                    .iter()
                    .find(|c| c.header().id == *id)
                    .is_some_and(|c| c.extensive(Some(element))),
                Input::FixVector(id) => sim
                    .fixes
                    .iter()
                    .find(|f| f.header().id == *id)
                    .is_some_and(|f| f.extensive(Some(element))),
                Input::FixColumn(..) => false,
            }
        })
        .collect();
    Ok(Box::new(Slice {
        header,
        input,
        start,
        skip,
        extensive,
    }))
}

/// The input word: a compute's or fix's global vector of at least `stop` elements, or
/// column of a fix's global array of at least `stop` rows.
fn parse_input(sim: &Simulation, w: &Word, stop: usize) -> Result<Input> {
    let at = |msg: String| InputError::at(w.span.clone(), msg);
    let r = match parse_reference(&w.text) {
        Some(Ok(r)) if r.kind == 'c' || r.kind == 'f' => r,
        Some(Err(e)) => return Err(at(e)),
        _ => {
            return Err(at(format!(
                "expected c_ID, f_ID or f_ID[N] as the input of compute slice, found '{}'",
                w.text
            )))
        }
    };
    if r.index2.is_some() {
        return Err(at(format!(
            "'{}': compute slice reads a whole vector or array column: give c_ID, f_ID or f_ID[N]",
            w.text
        )));
    }
    let out_of_range = |what: &str| {
        at(format!(
            "compute slice reads up to element {stop} of {what}, which is shorter (Nstop may not exceed its length)"
        ))
    };
    if r.kind == 'c' {
        let c = sim
            .computes
            .iter()
            .find(|c| c.header().id == r.id)
            .ok_or_else(|| at(format!("unknown compute ID '{}' in {}", r.id, w.text)))?;
        let style = &c.header().style;
        let has_vector = c.vector(sim, 1, 0).is_some();
        return match (r.index, has_vector) {
            (Some(_), true) => Err(at(format!(
                "compute {} ({style}) gives a global vector, not an array: write c_{} without an index",
                r.id, r.id
            ))),
            (Some(_), false) | (None, false) => Err(at(format!(
                "compute {} ({style}) has no global vector{}",
                r.id,
                if r.index.is_some() { " or array" } else { "" }
            ))),
            (None, true) if c.vector(sim, stop, 0).is_none() => {
                Err(out_of_range(&format!("compute {} ({style})", r.id)))
            }
            (None, true) => Ok(Input::ComputeVector(r.id.to_string())),
        };
    }
    let f = sim
        .fixes
        .iter()
        .find(|f| f.header().id == r.id)
        .ok_or_else(|| at(format!("unknown fix ID '{}' in {}", r.id, w.text)))?;
    let style = &f.header().style;
    let wd = &sim.world;
    match r.index {
        None if f.vector(wd, 1).is_none() => {
            Err(at(format!("fix {} ({style}) has no global vector", r.id)))
        }
        None if f.vector(wd, stop).is_none() => {
            Err(out_of_range(&format!("fix {} ({style})", r.id)))
        }
        None => Ok(Input::FixVector(r.id.to_string())),
        Some(_) if f.vector(wd, 1).is_some() => Err(at(format!(
            "fix {} ({style}) gives a global vector, not an array: write f_{} without an index",
            r.id, r.id
        ))),
        Some(col) if f.array(wd, 1, col).is_none() => Err(at(format!(
            "fix {} ({style}) has no global array column {col}",
            r.id
        ))),
        Some(col) if f.array(wd, stop, col).is_none() => {
            Err(out_of_range(&format!("fix {} ({style})'s array", r.id)))
        }
        Some(col) => Ok(Input::FixColumn(r.id.to_string(), col)),
    }
}

impl Slice {
    /// Element `element` of the input.
    fn read(
        &self,
        sim: &Simulation,
        element: usize,
        depth: usize,
    ) -> std::result::Result<f64, String> {
        let who = || format!("compute {} (slice)", self.header.id);
        match &self.input {
            Input::ComputeVector(id) => {
                let c = sim
                    .computes
                    .iter()
                    .find(|c| c.header().id == *id)
                    .ok_or_else(|| format!("{}: compute {id} no longer exists", who()))?;
                c.vector(sim, element, depth + 1).unwrap_or_else(|| {
                    Err(format!(
                        "{}: compute {id} has no global vector element {element}",
                        who()
                    ))
                })
            }
            Input::FixVector(id) | Input::FixColumn(id, _) => {
                let f = sim
                    .fixes
                    .iter()
                    .find(|f| f.header().id == *id)
                    .ok_or_else(|| format!("{}: fix {id} no longer exists", who()))?;
                let w = &sim.world;
                let every = f.global_freq().max(1);
                if w.step % every != 0 {
                    return Err(format!(
                        "{}: fix {id} is read on step {}, but its values are computed every {every} steps (as LIGGGHTS, a slice of a fix is read only on those steps)",
                        who(),
                        w.step
                    ));
                }
                let v = match &self.input {
                    Input::FixColumn(_, col) => f.array(w, element, *col),
                    _ => f.vector(w, element),
                };
                v.ok_or_else(|| {
                    format!(
                        "{}: fix {id} has no global value at element {element}",
                        who()
                    )
                })
            }
        }
    }
}

impl Compute for Slice {
    fn header(&self) -> &ComputeHeader {
        &self.header
    }
    fn vector(
        &self,
        sim: &Simulation,
        index: usize,
        depth: usize,
    ) -> Option<std::result::Result<f64, String>> {
        if index == 0 || index > self.extensive.len() {
            return None;
        }
        Some(self.read(sim, self.start + (index - 1) * self.skip, depth))
    }
    fn extensive(&self, index: Option<usize>) -> bool {
        index
            .and_then(|i| i.checked_sub(1))
            .and_then(|k| self.extensive.get(k).copied())
            .unwrap_or(false)
    }
}
