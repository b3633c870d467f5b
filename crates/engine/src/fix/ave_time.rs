//! `fix ID group ave/time Nevery Nrepeat Nfreq value1 value2 ... [keyword args]`:
//! time averages of global values (`c_ID`, `c_ID[I]`, `f_ID`, `f_ID[I]`, `v_name`),
//! given to thermo and variables as `f_ID` / `f_ID[I]` and written to a file, as
//! LIGGGHTS 3.8.0 does in `mode scalar`.
//!
//! What LIGGGHTS 3.8.0 does (measured):
//!
//! * `Nevery`, `Nrepeat`, `Nfreq` are positive, `Nfreq` is a multiple of `Nevery` and the
//!   `Nrepeat` samples of one average fit between two outputs: `Nrepeat·Nevery ≤ Nfreq`.
//! * Samples are taken at the end of the steps `k·Nfreq − (Nrepeat−1)·Nevery, …,
//!   k·Nfreq − Nevery, k·Nfreq`; at `k·Nfreq` their mean `a = (x_1 + … + x_Nrepeat) /
//!   Nrepeat` (summed in that order) is combined into the output value:
//!   `ave one` gives `a`; `ave running` keeps the sum `S += a` of all outputs so far and
//!   gives `S / n` (n outputs); `ave window M` keeps `S += a`, and once it holds `M`
//!   outputs also `S −= a_{n−M}` (the running sum, not a new sum), and gives `S / min(n, M)`.
//! * The first sampling step is fixed when the fix is defined at step `s` (the
//!   [`next_sample`] rule): the first multiple `N` of `Nfreq` after `s` that is not
//!   before `start`, less `(Nrepeat−1)·Nevery`; if that is before `s`, one `Nfreq` later.
//!   With `Nrepeat = 1` and `s` a multiple of `Nfreq`, `N − Nfreq = s` gives `s` itself,
//!   so step 0 (or the step the fix is defined at) has an output row — even with
//!   `start` equal to the next multiple (`start 5` with `Nfreq 5` at step 0 writes the
//!   step 0 row: a quirk kept here). With `start`, the samples of the first average may
//!   lie before `start`.
//! * A sampling step that is a run's first step is sampled in the run's set-up (after the
//!   fixes' own set-up, before the first thermo row), and not again when the step is
//!   finished: a run starting where the last one ended does not sample twice. Samples
//!   of one average may straddle two runs.
//! * Before the first output, `f_ID` and `f_ID[I]` give 0; between outputs, the last
//!   output. With one value the fix has a global scalar (`f_ID`) and no vector; with
//!   several a global vector (`f_ID[I]`) and no scalar. Thermo may name them only with
//!   an interval that is a multiple of `Nfreq` (checked at the run's start), but a last
//!   row of a run off that interval shows the last output.
//! * `off M` (several may be given) marks value `M` as not averaged: each output gives its
//!   latest sample; under `ave running` and `window` LIGGGHTS stores `n·x` as the sum and
//!   divides it by `n` again, which is repeated here to the last bit.
//! * `file F` creates or empties `F` when the fix is defined and writes the two header
//!   lines `# Time-averaged data for fix ID` and `# TimeStep v1 v2 ...` (the values as
//!   written), or `title1` / `title2` as given (not substituted); then one row at each
//!   output: the step, and each value with `%g`, separated by blanks.
//! * A step reset past the next sampling step (`reset_timestep`) stops the next run:
//!   "Fix ave/time missed timestep". A reset back leaves the schedule alone (the next
//!   sample is still the one planned).
//!
//! The fix does not see the computes and variables: on its sampling steps it names its
//! values through [`Fix::wants_evaluation`] and the run loop hands them over
//! ([`Fix::evaluated`]); the averaging is [`Averager`]. Before the fix is used the
//! simulation checks that each value exists and is global ([`Fix::pending_checks`]),
//! including that a fix read gives its values every `Nevery` steps
//! ([`Fix::global_freq`]), and claims the file.

use super::{Answer, Checks, Fix, FixHeader, Query};
use crate::error::{InputError, Result};
use crate::output::cformat::{Arg, Format};
use crate::output::values::parse_reference;
use crate::script::cursor::Seen;
use crate::script::{Args, Word};
use crate::world::World;
use std::io::Write;

/// How the averages of successive outputs are combined (`ave`).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Ave {
    /// `ave one`: each output on its own.
    One,
    /// `ave running`: the mean of all outputs so far.
    Running,
    /// `ave window M`: the mean of the last `M` outputs.
    Window(usize),
}

/// The averaging of one fix ave/time: samples in, output values out.
#[derive(Clone, Debug)]
pub struct Averager {
    /// Samples per output (`Nrepeat`).
    nrepeat: usize,
    /// How outputs are combined.
    ave: Ave,
    /// Per value: not averaged (`off`).
    off: Vec<bool>,
    /// Samples taken towards the next output.
    taken: usize,
    /// Sum of this output's samples (the latest sample for an `off` value).
    sum: Vec<f64>,
    /// Combined outputs (see [`Averager::value`]).
    total: Vec<f64>,
    /// Outputs in `total`: what it is divided by.
    norm: usize,
    /// `ave window`: the last `M` outputs, oldest at `next` once full.
    window: Vec<Vec<f64>>,
    /// `ave window`: where the next output goes in `window`.
    next: usize,
}

impl Averager {
    /// An averager of `nvalues` values, `off[i]` true for values not averaged.
    pub fn new(nrepeat: usize, ave: Ave, off: Vec<bool>) -> Averager {
        let n = off.len();
        Averager {
            nrepeat,
            ave,
            off,
            taken: 0,
            sum: vec![0.0; n],
            total: vec![0.0; n],
            norm: 0,
            window: Vec::new(),
            next: 0,
        }
    }

    /// Add one sample of every value; true when it completed an output (`Nrepeat` samples).
    pub fn add(&mut self, sample: &[f64]) -> bool {
        if self.taken == 0 {
            self.sum.iter_mut().for_each(|s| *s = 0.0);
        }
        for ((s, &x), &off) in self.sum.iter_mut().zip(sample).zip(&self.off) {
            if off {
                *s = x;
            } else {
                *s += x;
            }
        }
        self.taken += 1;
        if self.taken < self.nrepeat {
            return false;
        }
        self.taken = 0;
        let repeat = self.nrepeat as f64;
        let mean: Vec<f64> = (self.sum.iter().zip(&self.off))
            .map(|(&s, &off)| if off { s } else { s / repeat })
            .collect();
        self.combine(&mean);
        true
    }

    /// Combine one output's means into the totals (`ave`); fix ave/spatial hands its
    /// outputs here directly, after normalising its samples its own way.
    pub fn combine(&mut self, mean: &[f64]) {
        match self.ave {
            Ave::One => {
                self.total.copy_from_slice(mean);
                self.norm = 1;
            }
            Ave::Running => {
                self.total.iter_mut().zip(mean).for_each(|(t, m)| *t += m);
                self.norm += 1;
            }
            Ave::Window(m) => {
                let full = self.window.len() == m;
                for (i, (t, &a)) in self.total.iter_mut().zip(mean).enumerate() {
                    *t += a;
                    if full {
                        *t -= self.window[self.next][i];
                    }
                }
                if full {
                    self.window[self.next] = mean.to_vec();
                } else {
                    self.window.push(mean.to_vec());
                }
                self.next = (self.next + 1) % m;
                self.norm = self.window.len();
            }
        }
        // a value not averaged keeps its latest sample, stored as norm times it
        for ((t, &a), &off) in self.total.iter_mut().zip(mean).zip(&self.off) {
            if off {
                *t = self.norm as f64 * a;
            }
        }
    }

    /// The output value `i` (0-based): the combined total over the outputs in it, 0
    /// before the first output.
    pub fn value(&self, i: usize) -> f64 {
        if self.norm == 0 {
            0.0
        } else {
            self.total[i] / self.norm as f64
        }
    }
}

/// The first step to sample, for a fix defined at `step` (LIGGGHTS' rule, see the module
/// documentation): the first multiple of `nfreq` after `step` not before `start`, less
/// the `nrepeat − 1` samples before it; `step` itself when `nrepeat` is 1 and `step` is
/// a multiple of `nfreq` (whatever `start`); one `nfreq` later if that is before `step`.
pub fn next_sample(step: i64, nevery: i64, nrepeat: i64, nfreq: i64, start: i64) -> i64 {
    let mut n = (step / nfreq) * nfreq + nfreq;
    while n < start {
        n += nfreq;
    }
    if n - nfreq == step && nrepeat == 1 {
        n = step;
    } else {
        n -= (nrepeat - 1) * nevery;
    }
    if n < step {
        n += nfreq;
    }
    n
}

/// Time-averages global values.
pub struct AveTime {
    header: FixHeader,
    /// Sample every this many steps.
    nevery: i64,
    /// Samples per output.
    nrepeat: i64,
    /// Output at the multiples of this.
    nfreq: i64,
    /// The values as written.
    values: Vec<Word>,
    /// The averaging.
    averager: Averager,
    /// The next step to sample.
    next: i64,
    /// The output file, if any.
    file: Option<AveFile>,
    /// The values were checked and the file opened ([`Fix::checks_passed`]).
    checked: bool,
}

/// The file of `file F`.
struct AveFile {
    /// The name as written.
    name: Word,
    /// The two header lines.
    titles: [String; 2],
    /// Open once the simulation has claimed the name ([`Fix::checks_passed`]).
    handle: Option<std::fs::File>,
}

/// The keywords of the fix, for the error on an unknown one.
const KEYWORDS: &str = "file, ave, start, off, title1, title2 or mode";

/// Parse the fix line (args after the style name).
pub fn create(w: &mut World, header: FixHeader, args: &mut Args) -> Result<Box<dyn Fix>> {
    let nevery = args.positive("Nevery (use the values every this many steps)")? as i64;
    let nrepeat = args.positive("Nrepeat (values in one average)")? as i64;
    let nfreq = args.positive("Nfreq (average every this many steps)")? as i64;
    let freq_word = args.last();
    if nfreq % nevery != 0 {
        return Err(InputError::at(
            freq_word.span.clone(),
            format!("Nfreq {nfreq} must be a multiple of Nevery {nevery} (LIGGGHTS: Illegal fix ave/time command)"),
        ));
    }
    if nrepeat.saturating_mul(nevery) > nfreq {
        let words = &args.line().words;
        let at = args.position() - 2;
        return Err(InputError::at(
            words[at].span.clone(),
            format!(
                "Nrepeat {nrepeat} samples every {nevery} steps span {} steps, more than Nfreq {nfreq}: the samples of one average must not overlap the next (Nrepeat*Nevery <= Nfreq; LIGGGHTS: Illegal fix ave/time command)",
                nrepeat.saturating_mul(nevery)
            ),
        ));
    }
    let values = read_values(&header, args)?;
    let mut ave = Ave::One;
    let mut start = 0;
    let mut off = vec![false; values.len()];
    let mut file: Option<&Word> = None;
    let mut titles: [Option<&Word>; 2] = [None, None];
    let mut seen = Seen::new();
    while let Some(k) = args.peek() {
        let at = args.position();
        args.word("keyword")?;
        match k.text.as_str() {
            "file" => {
                let name = args.word("file name")?;
                if let Some((first, _)) = seen.repeat("file", &k.span) {
                    let msg = format!(
                        "file names a second output file (the first at column {}): the fix writes to {} only, as in LIGGGHTS (which also creates or empties the first file; granroast leaves it alone)",
                        first.col, name.text
                    );
                    seen.warn(&k.span, &msg);
                }
                file = Some(name);
                continue;
            }
            "ave" => {
                ave = match args.choice("ave setting", &["one", "running", "window"])? {
                    "one" => Ave::One,
                    "running" => Ave::Running,
                    _ => Ave::Window(args.positive("window M (outputs in the average)")?),
                };
            }
            "start" => start = args.i64("start step")?,
            "off" => {
                let m = args.i64("off M (the number of a value not to average)")?;
                let n = values.len();
                if m < 1 || m as usize > n {
                    return Err(args.error_last(format!(
                        "off {m}: the fix has {n} value(s): expected a value number from 1 to {n}"
                    )));
                }
                off[m as usize - 1] = true;
                continue;
            }
            "title1" => titles[0] = Some(args.word("title1 text")?),
            "title2" => titles[1] = Some(args.word("title2 text")?),
            "title3" => {
                return Err(InputError::at(
                    k.span.clone(),
                    "title3 is the third header line of mode vector files, which granroast does not support yet; mode scalar files have two header lines (title1, title2)",
                ))
            }
            "mode" => {
                if args.choice("mode", &["scalar", "vector"])? == "vector" {
                    return Err(args.error_last(
                        "fix ave/time mode vector is not supported yet by granroast: only mode scalar (global scalars c_ID, f_ID, v_name and vector elements c_ID[I], f_ID[I])",
                    ));
                }
            }
            "overwrite" => {
                return Err(InputError::at(
                    k.span.clone(),
                    "fix ave/time overwrite is not supported yet by granroast: the file keeps every output",
                ))
            }
            other => {
                return Err(InputError::at(
                    k.span.clone(),
                    format!(
                        "unknown fix ave/time keyword '{other}': expected {KEYWORDS} (the values c_ID, c_ID[I], f_ID, f_ID[I], v_name come before the keywords)"
                    ),
                ))
            }
        }
        seen.given(args, at);
    }
    if file.is_none() {
        if let Some(t) = titles.iter().flatten().next() {
            seen.warn(
                &t.span,
                "a title is written only with 'file F': without a file it has no effect",
            );
        }
    }
    w.warnings.extend(seen.take_warnings());
    let file = file.map(|name| AveFile {
        name: name.clone(),
        titles: [
            titles[0].map_or_else(
                || format!("# Time-averaged data for fix {}", header.id),
                |t| t.text.clone(),
            ),
            titles[1].map_or_else(
                || {
                    let names: Vec<&str> = values.iter().map(|v| v.text.as_str()).collect();
                    format!("# TimeStep {}", names.join(" "))
                },
                |t| t.text.clone(),
            ),
        ],
        handle: None,
    });
    let next = next_sample(w.step, nevery, nrepeat, nfreq, start);
    Ok(Box::new(AveTime {
        header,
        nevery,
        nrepeat,
        nfreq,
        averager: Averager::new(nrepeat as usize, ave, off),
        values,
        next,
        file,
        checked: false,
    }))
}

/// The values: the words after `Nfreq` that start with `c_`, `f_` or `v_` (at least one).
/// Whether each exists and is global is checked once the fix is defined
/// ([`Fix::pending_checks`]); here only its form.
pub(crate) fn read_values(header: &FixHeader, args: &mut Args) -> Result<Vec<Word>> {
    let mut values = Vec::new();
    while let Some(v) = args.peek() {
        let Some(r) = parse_reference(&v.text) else {
            break;
        };
        let r = r.map_err(|m| InputError::at(v.span.clone(), m))?;
        if r.kind == 'v' && r.index.is_some() {
            return Err(InputError::at(
                v.span.clone(),
                format!(
                    "'{}': an equal-style variable gives one value: write v_{} without an index",
                    v.text, r.id
                ),
            ));
        }
        if r.index2.is_some() {
            return Err(InputError::at(
                v.span.clone(),
                format!(
                    "'{}': fix {} takes global scalars and vector elements (c_ID, c_ID[I], f_ID, f_ID[I], v_name), not an element of a global array (LIGGGHTS: Fix {} fix does not calculate a vector)",
                    v.text, header.style, header.style
                ),
            ));
        }
        if r.kind == 'f' && r.id == header.id {
            return Err(InputError::at(
                v.span.clone(),
                format!(
                    "'{}': fix {} cannot average its own values",
                    v.text, header.id
                ),
            ));
        }
        values.push(v.clone());
        args.word("value")?;
    }
    if values.is_empty() {
        return Err(
            args.error_next("expected a value to average: c_ID, c_ID[I], f_ID, f_ID[I] or v_name")
        );
    }
    Ok(values)
}

impl AveTime {
    /// A write error of the file, located at its name.
    fn write_error(&self, name: &Word, when: &str, e: std::io::Error) -> InputError {
        InputError::at(
            name.span.clone(),
            format!(
                "fix {} (ave/time){when}: cannot write {}: {e}",
                self.header.id, name.text
            ),
        )
    }

    /// The file row of an output at `step`: the step, then each value with `%g`.
    fn row(&self, step: i64) -> String {
        let g = Format::parse(" %g").expect("a valid format");
        let mut line = step.to_string();
        for i in 0..self.values.len() {
            let v = self.averager.value(i);
            g.write(&mut line, &[Arg::Float(v)])
                .expect("one float for one conversion");
        }
        line.push('\n');
        line
    }
}

/// The error at a run's start for a time-averaging fix whose next sample step `next` lies
/// before the run's first step (a `reset_timestep` past it), as LIGGGHTS' "missed
/// timestep".
pub(crate) fn missed_sample(id: &str, style: &str, next: i64, step: i64) -> Result<()> {
    if step > next {
        return Err(InputError::new(format!(
            "fix {id} ({style}) was to sample step {next}, but the run starts at step {step}: the step was reset past it (LIGGGHTS: Fix {style} missed timestep); define the fix again after reset_timestep"
        )));
    }
    Ok(())
}

impl Fix for AveTime {
    end_of_step_output_fix!();
    fn init(&mut self, w: &mut World) -> Result<()> {
        missed_sample(&self.header.id, "ave/time", self.next, w.step)
    }
    fn wants_evaluation(&self, w: &World, _setup: bool) -> Option<Query<'_>> {
        (w.step == self.next).then_some(Query::Values(&self.values))
    }
    fn evaluated(&mut self, w: &mut World, answer: Answer) -> Result<()> {
        let Answer::Values(sample) = answer else {
            return Ok(());
        };
        if !self.averager.add(&sample) {
            self.next += self.nevery;
            return Ok(());
        }
        self.next = w.step + self.nfreq - (self.nrepeat - 1) * self.nevery;
        if let Some(f) = &self.file {
            if let Some(mut h) = f.handle.as_ref() {
                let when = format!(" at step {}", w.step);
                h.write_all(self.row(w.step).as_bytes())
                    .map_err(|e| self.write_error(&f.name, &when, e))?;
            }
        }
        Ok(())
    }
    fn pending_checks(&self) -> Option<Checks<'_>> {
        (!self.checked).then_some(Checks {
            file: self.file.as_ref().map(|f| &f.name),
            values: &self.values,
            per_particle: &[],
            every: self.nevery,
        })
    }
    fn checks_passed(&mut self) -> Result<()> {
        self.checked = true;
        let Some(f) = self.file.as_ref() else {
            return Ok(());
        };
        let name = &f.name;
        let mut h = std::fs::File::create(&name.text).map_err(|e| {
            InputError::at(
                name.span.clone(),
                format!(
                    "fix {} (ave/time): cannot open {}: {e}",
                    self.header.id, name.text
                ),
            )
        })?;
        let head = format!("{}\n{}\n", f.titles[0], f.titles[1]);
        h.write_all(head.as_bytes())
            .map_err(|e| self.write_error(name, "", e))?;
        if let Some(f) = self.file.as_mut() {
            f.handle = Some(h);
        }
        Ok(())
    }
    fn output_file(&self) -> Option<&Word> {
        self.file.as_ref().map(|f| &f.name)
    }
    fn global_freq(&self) -> i64 {
        self.nfreq
    }
    fn scalar(&self, _w: &World) -> Option<f64> {
        (self.values.len() == 1).then(|| self.averager.value(0))
    }
    fn vector(&self, _w: &World, index: usize) -> Option<f64> {
        let n = self.values.len();
        (n > 1 && (1..=n).contains(&index)).then(|| self.averager.value(index - 1))
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The outputs of an averager fed the samples 1, 2, 3, ... of two values, the
    /// second not averaged (`off 2`).
    fn outputs(nrepeat: usize, ave: Ave, n: usize) -> Vec<[f64; 2]> {
        let mut a = Averager::new(nrepeat, ave, vec![false, true]);
        let mut out = Vec::new();
        for k in 1..=n * nrepeat {
            if a.add(&[k as f64, k as f64]) {
                out.push([a.value(0), a.value(1)]);
            }
        }
        out
    }

    #[test]
    fn averages_one_running_and_window() {
        // means of (1,2), (3,4), (5,6), (7,8): 1.5, 3.5, 5.5, 7.5
        let one = outputs(2, Ave::One, 4);
        assert_eq!(one, [[1.5, 2.0], [3.5, 4.0], [5.5, 6.0], [7.5, 8.0]]);
        let running = outputs(2, Ave::Running, 4);
        assert_eq!(running, [[1.5, 2.0], [2.5, 4.0], [3.5, 6.0], [4.5, 8.0]]);
        let window = outputs(2, Ave::Window(2), 4);
        assert_eq!(window, [[1.5, 2.0], [2.5, 4.0], [4.5, 6.0], [6.5, 8.0]]);
        assert_eq!(Averager::new(3, Ave::One, vec![false]).value(0), 0.0);
    }

    #[test]
    fn window_keeps_a_running_sum() {
        // LIGGGHTS subtracts the oldest output from the running sum: 0.1 + 0.2 + 0.3
        // - 0.1 is not 0.2 + 0.3 in floating point
        let mut a = Averager::new(1, Ave::Window(2), vec![false]);
        for x in [0.1, 0.2, 0.3] {
            a.add(&[x]);
        }
        assert_eq!(a.value(0), (0.1 + 0.2 + 0.3 - 0.1) / 2.0);
        assert_ne!(a.value(0), (0.2 + 0.3) / 2.0);
    }

    #[test]
    fn first_sample_steps() {
        // at step 0: Nrepeat 1 samples step 0 itself, even with start at the next output
        assert_eq!(next_sample(0, 1, 1, 5, 0), 0);
        assert_eq!(next_sample(0, 1, 1, 5, 5), 0);
        assert_eq!(next_sample(0, 1, 1, 5, 7), 10);
        // the samples before an output: 6, 8, 10
        assert_eq!(next_sample(0, 2, 3, 10, 0), 6);
        // start 9 with 3 samples: 8, 9, 10 (before start)
        assert_eq!(next_sample(0, 1, 3, 10, 9), 8);
        // defined between runs: at 10 (Nrepeat 1: now), at 10 with 2 samples (19, 20), at 29
        assert_eq!(next_sample(10, 1, 1, 10, 0), 10);
        assert_eq!(next_sample(10, 1, 2, 10, 0), 19);
        assert_eq!(next_sample(29, 1, 2, 10, 0), 29);
        assert_eq!(next_sample(12, 1, 1, 5, 0), 15);
    }
}
