//! `fix ID group ave/correlate Nevery Nrepeat Nfreq value1 value2 ... [keyword args]`:
//! time correlations of global values (`c_ID`, `c_ID[I]`, `f_ID`, `f_ID[I]`, `v_name`),
//! given as a global array `f_ID[I][J]` and written to a file, as LIGGGHTS 3.8.0 does.
//!
//! The values `V_1 .. V_N` are sampled at the end of every `Nevery`-th step (the first
//! sample: the step the fix is defined at, or `start` if later, rounded up to a multiple
//! of `Nevery`; a run's first step in its set-up, once); the last `Nrepeat` samples are
//! kept. Each sample `t` adds, for every lag `k = 0 .. n−1` (`n` the samples kept so far),
//!
//! ```text
//! corr[k][p] += V_i(t − k·Nevery) · V_j(t)        count[k] += 1
//! ```
//!
//! for each pair `p = (i, j)` of `type` (the later sample is always the second factor):
//! `auto` `(i, i)`; `upper` `i < j`; `lower` `i > j`; `auto/upper` `i ≤ j`; `auto/lower`
//! `i ≥ j`; `full` all, each in the order `for i { for j }`. At a sampling step that is a
//! multiple of `Nfreq` the output is `C[k][p] = prefactor · corr[k][p] / count[k]` (0 where
//! `count[k]` is 0); with `ave one` the sums then start again from the latest sample
//! alone (its lag-0 product counts in the next output too), with `ave running` they go on.
//!
//! The global array has `Nrepeat` rows and `Npair + 2` columns: `k·Nevery`, `count[k]`, and
//! `C[k][p]` (0 before the first output; the first column is given at once).
//!
//! `file F` writes, as LIGGGHTS does, three header lines (`title1` .. `title3` as written,
//! or `# Time-correlated data for fix ID`, `# Timestep Number-of-time-windows`, `# Index
//! TimeDelta Ncount` and the pairs as `Vi*Vj`) and at each output the line `step Nrepeat`,
//! then per lag `k+1 k·Nevery count` and each `C` with `%g` (`0.0` where the count is 0);
//! `overwrite` (only with `ave running`) keeps only the latest output after the header.
//! LIGGGHTS' default third header line names, for `lower`, only the pairs `(i, j)` with
//! `j < i − 1`, and for `auto/lower` only `j < i` (no `Vi*Vi`): kept here to the letter.
//!
//! The fix does not see the computes and variables: on its sampling steps it names its
//! values through [`Fix::wants_evaluation`] and the run loop hands them over
//! ([`Fix::evaluated`]). The values are parsed as fix ave/time's
//! ([`super::ave_time::read_values`]) and checked to exist and be global before the fix
//! is used ([`Fix::pending_checks`]); the file is an [`AveFile`].

use super::ave_file::AveFile;
use super::{Answer, Checks, Fix, FixHeader, Query};
use crate::error::{InputError, Result, Span};
use crate::output::cformat::{Arg, Format};
use crate::script::cursor::Seen;
use crate::script::{Args, Word};
use crate::world::World;

/// Which pairs of values are correlated (`type`).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
enum PairType {
    Auto,
    Upper,
    Lower,
    AutoUpper,
    AutoLower,
    Full,
}

impl PairType {
    /// The pairs `(i, j)` (earlier sample of `i`, later of `j`) of `n` values, in the
    /// order of the array's columns.
    fn pairs(self, n: usize) -> Vec<(usize, usize)> {
        let mut out = Vec::new();
        for i in 0..n {
            let js = match self {
                PairType::Auto => i..i + 1,
                PairType::Upper => i + 1..n,
                PairType::Lower => 0..i,
                PairType::AutoUpper => i..n,
                PairType::AutoLower => 0..i + 1,
                PairType::Full => 0..n,
            };
            out.extend(js.map(|j| (i, j)));
        }
        out
    }

    /// The pairs LIGGGHTS 3.8.0 names in the file's default third header line: the
    /// columns, except for `lower` (`j < i − 1` only) and `auto/lower` (`j < i` only).
    fn header_pairs(self, n: usize) -> Vec<(usize, usize)> {
        match self {
            PairType::Lower => (0..n)
                .flat_map(|i| (0..i.saturating_sub(1)).map(move |j| (i, j)))
                .collect(),
            PairType::AutoLower => PairType::Lower.pairs(n),
            _ => self.pairs(n),
        }
    }
}

/// Time-correlates global values.
pub struct AveCorrelate {
    header: FixHeader,
    nevery: i64,
    nrepeat: usize,
    nfreq: i64,
    /// The values as written.
    values: Vec<Word>,
    /// The correlated pairs of value indices.
    pairs: Vec<(usize, usize)>,
    /// `ave running`.
    running: bool,
    prefactor: f64,
    /// The next step to sample.
    next: i64,
    /// The last `nrepeat` samples (a ring, `nvalues` each); `last` the newest.
    samples: Vec<f64>,
    last: usize,
    /// Samples in the ring (at most `nrepeat`).
    nsample: usize,
    /// Per lag: products summed, and their sums per pair (`nrepeat × npair`).
    count: Vec<u64>,
    corr: Vec<f64>,
    /// The last output (the global array).
    saved_count: Vec<u64>,
    saved_corr: Vec<f64>,
    /// The file and its header (`overwrite`: only the latest output).
    file: Option<AveFile>,
    file_header: String,
    overwrite: bool,
    checked: bool,
}

const KEYWORDS: &str = "type, ave, start, prefactor, file, overwrite, title1, title2 or title3";

/// The keywords read from the line.
struct Keywords {
    pair_type: PairType,
    running: bool,
    start: i64,
    prefactor: f64,
    file: Option<Word>,
    overwrite: Option<Span>,
    titles: [Option<Word>; 3],
}

/// The most values the fix's tables may hold together (samples, correlations and their
/// saved copies: `Nrepeat × (values + 2 pairs)`), 2^27 doubles (1 GiB).
const MAX_TABLE_VALUES: usize = 1 << 27;

/// A positive count that LIGGGHTS reads as a 32-bit int (`Nevery`, `Nrepeat`, `Nfreq`).
fn count(args: &mut Args, what: &str) -> Result<usize> {
    let v = args.positive(what)?;
    if v > i32::MAX as usize {
        return Err(args.error_last(format!(
            "{what} must be at most {} (a 32-bit integer, as LIGGGHTS reads it: Illegal fix ave/correlate command), found {v}",
            i32::MAX
        )));
    }
    Ok(v)
}

/// Parse the fix line (args after the style name).
pub fn create(w: &mut World, header: FixHeader, args: &mut Args) -> Result<Box<dyn Fix>> {
    let nevery = count(args, "Nevery (use the values every this many steps)")? as i64;
    let nrepeat = count(args, "Nrepeat (time lags: samples kept)")?;
    let words = &args.line().words;
    let nrepeat_at = args.position() - 1;
    let nfreq = count(args, "Nfreq (output every this many steps)")? as i64;
    if nfreq % nevery != 0 {
        return Err(args.error_last(format!(
            "Nfreq {nfreq} must be a multiple of Nevery {nevery} (LIGGGHTS: Illegal fix ave/correlate command)"
        )));
    }
    let values = super::ave_time::read_values(&header, args)?;
    let k = read_keywords(w, args)?;
    let span_ok = (nrepeat as i64 - 1).saturating_mul(nevery) <= nfreq;
    if !k.running && !span_ok {
        return Err(InputError::at(
            words[nrepeat_at].span.clone(),
            format!(
                "Nrepeat {nrepeat} lags of {nevery} steps span {} steps, more than Nfreq {nfreq}: with 'ave one' the longest lag must fit between two outputs ((Nrepeat-1)*Nevery <= Nfreq; LIGGGHTS: Illegal fix ave/correlate command), or use 'ave running'",
                (nrepeat as i64 - 1).saturating_mul(nevery)
            ),
        ));
    }
    if let (Some(span), false) = (&k.overwrite, k.running) {
        return Err(InputError::at(
            span.clone(),
            "overwrite keeps only the latest output in the file, which LIGGGHTS allows only with 'ave running' (LIGGGHTS: Illegal fix ave/correlate command)",
        ));
    }
    let n = values.len();
    let pairs = k.pair_type.pairs(n);
    let npair = pairs.len();
    let table = nrepeat
        .checked_mul(n + 2 * npair)
        .filter(|&t| t <= MAX_TABLE_VALUES);
    if table.is_none() {
        return Err(InputError::at(
            words[nrepeat_at].span.clone(),
            format!(
                "Nrepeat {nrepeat} lags of {n} values ({npair} pairs) need tables of {} values, more than granroast allows ({MAX_TABLE_VALUES}, 1 GiB): use a smaller Nrepeat",
                (nrepeat as u128) * (n + 2 * npair) as u128
            ),
        ));
    }
    let defaults = [
        format!("# Time-correlated data for fix {}", header.id),
        "# Timestep Number-of-time-windows".to_string(),
        {
            let mut t = "# Index TimeDelta Ncount".to_string();
            for (i, j) in k.pair_type.header_pairs(n) {
                t.push_str(&format!(" {}*{}", values[i].text, values[j].text));
            }
            t
        },
    ];
    let mut file_header = String::new();
    for (t, d) in k.titles.iter().zip(defaults) {
        file_header.push_str(t.as_ref().map_or(d.as_str(), |t| t.text.as_str()));
        file_header.push('\n');
    }
    let mut next = w.step.max(k.start);
    if next % nevery != 0 {
        next = (next / nevery) * nevery + nevery;
    }
    Ok(Box::new(AveCorrelate {
        header,
        nevery,
        nrepeat,
        nfreq,
        pairs,
        running: k.running,
        prefactor: k.prefactor,
        next,
        samples: vec![0.0; nrepeat * n],
        last: nrepeat - 1,
        nsample: 0,
        count: vec![0; nrepeat],
        corr: vec![0.0; nrepeat * npair],
        saved_count: vec![0; nrepeat],
        saved_corr: vec![0.0; nrepeat * npair],
        file: k.file.as_ref().map(AveFile::new),
        file_header,
        overwrite: k.overwrite.is_some(),
        values,
        checked: false,
    }))
}

/// The keywords after the values.
fn read_keywords(w: &mut World, args: &mut Args) -> Result<Keywords> {
    let mut k = Keywords {
        pair_type: PairType::Auto,
        running: false,
        start: 0,
        prefactor: 1.0,
        file: None,
        overwrite: None,
        titles: [None, None, None],
    };
    let mut seen = Seen::new();
    while let Some(word) = args.peek() {
        let at = args.position();
        args.word("keyword")?;
        match word.text.as_str() {
            "type" => {
                let choices = ["auto", "upper", "lower", "auto/upper", "auto/lower", "full"];
                k.pair_type = match args.choice("type", &choices)? {
                    "auto" => PairType::Auto,
                    "upper" => PairType::Upper,
                    "lower" => PairType::Lower,
                    "auto/upper" => PairType::AutoUpper,
                    "auto/lower" => PairType::AutoLower,
                    _ => PairType::Full,
                };
            }
            "ave" => k.running = args.choice("ave setting", &["one", "running"])? == "running",
            "start" => k.start = args.i64("start step")?,
            "prefactor" => k.prefactor = args.f64("prefactor (scales the correlations)")?,
            "file" => k.file = Some(args.word("file name")?.clone()),
            "overwrite" => k.overwrite = Some(word.span.clone()),
            "title1" | "title2" | "title3" => {
                let t = args.word("title text")?;
                let i = (word.text.as_bytes()[5] - b'1') as usize;
                k.titles[i] = Some(t.clone());
            }
            other => {
                return Err(InputError::at(
                    word.span.clone(),
                    format!(
                        "unknown fix ave/correlate keyword '{other}': expected {KEYWORDS} (the values c_ID, c_ID[I], f_ID, f_ID[I], v_name come before the keywords)"
                    ),
                ))
            }
        }
        seen.given(args, at);
    }
    if k.file.is_none() {
        if let Some(t) = k.titles.iter().flatten().next() {
            seen.warn(
                &t.span,
                "a title is written only with 'file F': without a file it has no effect",
            );
        }
    }
    w.warnings.extend(seen.take_warnings());
    Ok(k)
}

impl AveCorrelate {
    /// Add the products that the newest sample completes (LIGGGHTS' `accumulate`).
    fn accumulate(&mut self) {
        let n = self.values.len();
        let npair = self.pairs.len();
        let newest = &self.samples[self.last * n..(self.last + 1) * n];
        for k in 0..self.nsample {
            self.count[k] += 1;
            let m = (self.last + self.nrepeat - k) % self.nrepeat;
            let earlier = &self.samples[m * n..(m + 1) * n];
            let row = &mut self.corr[k * npair..(k + 1) * npair];
            for (c, &(i, j)) in row.iter_mut().zip(&self.pairs) {
                *c += earlier[i] * newest[j];
            }
        }
    }

    /// Keep this output as the global array and write it to the file.
    fn output(&mut self, step: i64) -> Result<()> {
        let npair = self.pairs.len();
        let g = Format::parse(" %g").expect("a valid format");
        let mut text = format!("{step} {}\n", self.nrepeat);
        for k in 0..self.nrepeat {
            let count = self.count[k];
            self.saved_count[k] = count;
            text.push_str(&format!("{} {} {count}", k + 1, k as i64 * self.nevery));
            for p in 0..npair {
                let c = if count > 0 {
                    self.prefactor * self.corr[k * npair + p] / count as f64
                } else {
                    0.0
                };
                self.saved_corr[k * npair + p] = c;
                if count > 0 {
                    g.write(&mut text, &[Arg::Float(c)])
                        .expect("one float for one conversion");
                } else {
                    text.push_str(" 0.0");
                }
            }
            text.push('\n');
        }
        match &self.file {
            Some(f) => f.write(&self.header, step, &text, self.overwrite),
            None => Ok(()),
        }
    }
}

impl Fix for AveCorrelate {
    end_of_step_output_fix!();
    fn init(&mut self, w: &mut World) -> Result<()> {
        super::ave_time::missed_sample(&self.header.id, "ave/correlate", self.next, w.step)
    }
    fn wants_evaluation(&self, w: &World, _setup: bool) -> Option<Query<'_>> {
        (w.step == self.next).then_some(Query::Values(&self.values))
    }
    fn evaluated(&mut self, w: &mut World, answer: Answer) -> Result<()> {
        let Answer::Values(sample) = answer else {
            return Ok(());
        };
        let n = self.values.len();
        self.last = (self.last + 1) % self.nrepeat;
        self.samples[self.last * n..(self.last + 1) * n].copy_from_slice(&sample);
        self.nsample = (self.nsample + 1).min(self.nrepeat);
        self.next += self.nevery;
        self.accumulate();
        if w.step % self.nfreq != 0 {
            return Ok(());
        }
        self.output(w.step)?;
        if !self.running {
            self.count.fill(0);
            self.corr.fill(0.0);
            self.nsample = 1;
            self.accumulate();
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
        match self.file.as_mut() {
            Some(f) => f.open(&self.header, &self.file_header),
            None => Ok(()),
        }
    }
    fn output_file(&self) -> Option<&Word> {
        self.file.as_ref().map(|f| &f.name)
    }
    fn global_freq(&self) -> i64 {
        self.nfreq
    }
    fn array(&self, _w: &World, row: usize, col: usize) -> Option<f64> {
        let npair = self.pairs.len();
        if row == 0 || row > self.nrepeat || col == 0 || col > npair + 2 {
            return None;
        }
        let k = row - 1;
        Some(match col {
            1 => (k as i64 * self.nevery) as f64,
            2 => self.saved_count[k] as f64,
            _ if self.saved_count[k] == 0 => 0.0,
            c => self.saved_corr[k * npair + c - 3],
        })
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn pair_orders() {
        assert_eq!(PairType::Auto.pairs(3), [(0, 0), (1, 1), (2, 2)]);
        assert_eq!(PairType::Upper.pairs(3), [(0, 1), (0, 2), (1, 2)]);
        assert_eq!(PairType::Lower.pairs(3), [(1, 0), (2, 0), (2, 1)]);
        assert_eq!(PairType::AutoLower.pairs(2), [(0, 0), (1, 0), (1, 1)]);
        assert_eq!(PairType::Full.pairs(2), [(0, 0), (0, 1), (1, 0), (1, 1)]);
        // LIGGGHTS' header names fewer pairs for lower and auto/lower
        assert_eq!(PairType::Lower.header_pairs(3), [(2, 0)]);
        assert_eq!(
            PairType::AutoLower.header_pairs(3),
            [(1, 0), (2, 0), (2, 1)]
        );
    }
}
