//! `fix ID group ave/histo Nevery Nrepeat Nfreq lo hi Nbin value1 value2 ... [keyword args]`:
//! histograms of values, summed over samples and time, as LIGGGHTS 3.8.0 makes them:
//! the spread of the beans' temperatures in a roaster (`f_Temp mode vector`), of their
//! speeds, or of a global value over time.
//!
//! The values are either all global scalars (`mode scalar`, the default: `c_ID`,
//! `c_ID[I]`, `f_ID`, `f_ID[I]`, `v_name` of an equal-style variable; each sample adds
//! one value per input) or all per-particle (`mode vector`: `x`..`fz`, `c_ID`, `c_ID[I]`,
//! `f_ID`, `f_ID[I]`, `v_name` of an atom-style variable; each sample adds the value of
//! every particle of the group).
//!
//! The `Nbin` bins split `[lo, hi]` evenly (width `w = (hi − lo)/Nbin`); a value `v` in
//! `[lo, hi]` goes to bin `min(trunc((v − lo)·(1/w)), Nbin − 1)`. Values outside are
//! counted as missing (`beyond ignore`, the default), or in the first or last bin
//! (`beyond end`), or in two extra bins at `lo` and `hi` (`beyond extra`, `Nbin + 2`
//! bins, the others shifted by one). Each sample also keeps the number of values
//! binned, the number missing, and the smallest and largest value (±1e20 before any).
//!
//! The schedule is that of [`ave/time`](super::ave_time) (with `start`). At each output
//! the counts of its `Nrepeat` samples are combined with the earlier outputs (`ave`):
//! `one` gives this output's counts, `running` the sums of all outputs (counts are not
//! divided by the number of outputs, as in LIGGGHTS), `window M` those of the last `M`;
//! the minimum and maximum are those over the same outputs (LIGGGHTS 3.8.0 starts the
//! running ones at 0, so that a running minimum of positive values stays 0: not here).
//!
//! Output: the global vector of 4 (`f_ID[1]` values binned, `[2]` missing, `[3]` min,
//! `[4]` max), the global array `f_ID[I][3]` (row `I` = bin: its centre, its count, the
//! count over the values binned), and `file F`: three header lines, then per output a
//! line `step nbins binned missing min max` and a line `bin centre count fraction` per bin,
//! numbers with `%g`.

use super::ave_file::AveFile;
use super::ave_schedule::Schedule;
use super::ave_time::Ave;
use super::{Answer, Checks, Fix, FixHeader, Query};
use crate::error::{InputError, Result};
use crate::output::cformat::{Arg, Format};
use crate::output::values::parse_reference;
use crate::script::cursor::Seen;
use crate::script::{Args, Word};
use crate::world::World;

/// The start of the minimum and maximum, as LIGGGHTS has them.
const BIG: f64 = 1.0e20;

/// What happens to values outside `[lo, hi]` (`beyond`).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
enum Beyond {
    Ignore,
    End,
    Extra,
}

/// Counts of one output or their combination: binned, missing, min, max, and the bins.
#[derive(Clone, Debug, PartialEq)]
struct Counts {
    stats: [f64; 4],
    bins: Vec<f64>,
}

impl Counts {
    fn empty(n: usize) -> Counts {
        Counts {
            stats: [0.0, 0.0, BIG, -BIG],
            bins: vec![0.0; n],
        }
    }
}

/// The histogram layout.
#[derive(Clone, Copy, Debug)]
struct Histogram {
    lo: f64,
    hi: f64,
    /// Bins including the extra two of `beyond extra`.
    nbins: usize,
    inv_width: f64,
    width: f64,
    beyond: Beyond,
}

impl Histogram {
    /// Add `v` to `c`.
    fn add(&self, c: &mut Counts, v: f64) {
        c.stats[2] = c.stats[2].min(v);
        c.stats[3] = c.stats[3].max(v);
        let ignore = self.beyond == Beyond::Ignore;
        if v < self.lo || v > self.hi {
            if ignore {
                c.stats[1] += 1.0;
                return;
            }
            let b = if v < self.lo { 0 } else { self.nbins - 1 };
            c.bins[b] += 1.0;
        } else {
            let mut b = (((v - self.lo) * self.inv_width) as i64).max(0) as usize;
            let inner = if self.beyond == Beyond::Extra {
                self.nbins - 2
            } else {
                self.nbins
            };
            b = b.min(inner - 1);
            if self.beyond == Beyond::Extra {
                b += 1;
            }
            c.bins[b] += 1.0;
        }
        c.stats[0] += 1.0;
    }

    /// The centre of bin `b` (`lo` and `hi` for the extra bins).
    fn centre(&self, b: usize) -> f64 {
        match self.beyond {
            Beyond::Extra if b == 0 => self.lo,
            Beyond::Extra if b == self.nbins - 1 => self.hi,
            Beyond::Extra => self.lo + (b as f64 - 1.0 + 0.5) * self.width,
            _ => self.lo + (b as f64 + 0.5) * self.width,
        }
    }
}

/// Histograms of values over samples and time.
pub struct AveHisto {
    header: FixHeader,
    schedule: Schedule,
    histogram: Histogram,
    values: Vec<Word>,
    per_particle: bool,
    ave: Ave,
    overwrite: Option<crate::error::Span>,
    titles: [Option<String>; 3],
    file: Option<AveFile>,
    current: Counts,
    total: Counts,
    /// `ave window`: the last outputs, oldest at `next`.
    window: Vec<Counts>,
    next_slot: usize,
    /// Outputs so far.
    outputs: usize,
    checked: bool,
}

const KEYWORDS: &str = "mode, file, ave, start, beyond, overwrite, title1, title2 or title3";

/// Per-particle attributes a histogram can take.
const ATTRIBUTES: &[&str] = &["x", "y", "z", "vx", "vy", "vz", "fx", "fy", "fz"];

/// Parse the fix line (args after the style name).
pub fn create(w: &mut World, header: FixHeader, args: &mut Args) -> Result<Box<dyn Fix>> {
    let schedule = Schedule::parse(w, "ave/histo", args, 0)?;
    let lo = args.f64("lo (lower end of the histogram)")?;
    let hi = args.f64("hi (upper end of the histogram)")?;
    if lo >= hi {
        return Err(args.error_last(format!(
            "hi {hi} must be above lo {lo} (LIGGGHTS: Illegal fix ave/histo command)"
        )));
    }
    let nbin = args.positive("Nbin (number of bins)")?;
    let values = read_values(&header, args)?;
    let mut fix = AveHisto {
        header,
        schedule,
        histogram: Histogram {
            lo,
            hi,
            nbins: nbin,
            inv_width: 0.0,
            width: 0.0,
            beyond: Beyond::Ignore,
        },
        values,
        per_particle: false,
        ave: Ave::One,
        overwrite: None,
        titles: [None, None, None],
        file: None,
        current: Counts::empty(0),
        total: Counts::empty(0),
        window: Vec::new(),
        next_slot: 0,
        outputs: 0,
        checked: false,
    };
    let start = read_keywords(w, &mut fix, args)?;
    if let (Some(span), false) = (&fix.overwrite, fix.ave == Ave::Running) {
        return Err(InputError::at(
            span.clone(),
            "overwrite keeps only the latest histogram in the file, which LIGGGHTS allows only with 'ave running'",
        ));
    }
    if !fix.per_particle {
        if let Some(a) = fix
            .values
            .iter()
            .find(|v| ATTRIBUTES.contains(&v.text.as_str()))
        {
            return Err(InputError::at(
                a.span.clone(),
                format!(
                    "{} is a per-particle value: histograms of per-particle values need 'mode vector' (LIGGGHTS: Fix ave/histo cannot input per-atom values in scalar mode)",
                    a.text
                ),
            ));
        }
    }
    let h = &mut fix.histogram;
    let inner = h.nbins;
    if h.beyond == Beyond::Extra {
        h.nbins += 2;
    }
    h.width = (hi - lo) / inner as f64;
    h.inv_width = 1.0 / h.width;
    fix.current = Counts::empty(h.nbins);
    fix.total = Counts::empty(h.nbins);
    fix.schedule.start_at(w, start);
    Ok(Box::new(fix))
}

/// The values after `Nbin`, up to the first word that is not one.
fn read_values(header: &FixHeader, args: &mut Args) -> Result<Vec<Word>> {
    let mut values = Vec::new();
    while let Some(v) = args.peek() {
        if !ATTRIBUTES.contains(&v.text.as_str()) {
            let Some(r) = parse_reference(&v.text) else {
                break;
            };
            let r = r.map_err(|m| InputError::at(v.span.clone(), m))?;
            if r.kind == 'f' && r.id == header.id {
                return Err(InputError::at(
                    v.span.clone(),
                    format!(
                        "'{}': fix {} cannot histogram its own values",
                        v.text, header.id
                    ),
                ));
            }
        }
        values.push(v.clone());
        args.word("value")?;
    }
    if values.is_empty() {
        return Err(args.error_next(
            "expected a value to histogram: x, y, z, vx, vy, vz, fx, fy, fz, c_ID, c_ID[I], f_ID, f_ID[I] or v_name",
        ));
    }
    Ok(values)
}

/// The keywords; returns `start`.
fn read_keywords(w: &mut World, fix: &mut AveHisto, args: &mut Args) -> Result<i64> {
    let mut seen = Seen::new();
    let mut start = 0;
    while let Some(k) = args.peek() {
        let at = args.position();
        args.word("keyword")?;
        match k.text.as_str() {
            "mode" => fix.per_particle = args.choice("mode", &["scalar", "vector"])? == "vector",
            "file" => {
                let name = args.word("file name")?;
                fix.file = Some(AveFile::new(name));
            }
            "ave" => {
                fix.ave = match args.choice("ave setting", &["one", "running", "window"])? {
                    "one" => Ave::One,
                    "running" => Ave::Running,
                    _ => Ave::Window(args.positive("window M (outputs in the sum)")?),
                };
            }
            "start" => start = args.i64("start step")?,
            "beyond" => {
                fix.histogram.beyond = match args.choice("beyond", &["ignore", "end", "extra"])? {
                    "ignore" => Beyond::Ignore,
                    "end" => Beyond::End,
                    _ => Beyond::Extra,
                }
            }
            "overwrite" => fix.overwrite = Some(k.span.clone()),
            "title1" | "title2" | "title3" => {
                let t = args.word("title text")?;
                let i = (k.text.as_bytes()[5] - b'1') as usize;
                fix.titles[i] = Some(t.text.clone());
            }
            other => {
                return Err(InputError::at(
                    k.span.clone(),
                    format!(
                        "unknown fix ave/histo keyword '{other}': expected {KEYWORDS} (the values x ... c_ID, f_ID, v_name come before the keywords)"
                    ),
                ))
            }
        }
        seen.given(args, at);
    }
    w.warnings.extend(seen.take_warnings());
    Ok(start)
}

impl AveHisto {
    /// Combine this output's counts with the earlier ones (`ave`).
    fn combine(&mut self) {
        let c = std::mem::replace(&mut self.current, Counts::empty(self.histogram.nbins));
        let t = &mut self.total;
        match self.ave {
            Ave::One => *t = c,
            Ave::Running => {
                t.stats[0] += c.stats[0];
                t.stats[1] += c.stats[1];
                t.stats[2] = t.stats[2].min(c.stats[2]);
                t.stats[3] = t.stats[3].max(c.stats[3]);
                t.bins.iter_mut().zip(&c.bins).for_each(|(a, b)| *a += b);
            }
            Ave::Window(m) => {
                let full = self.window.len() == m;
                t.stats[0] += c.stats[0];
                t.stats[1] += c.stats[1];
                for (a, b) in t.bins.iter_mut().zip(&c.bins) {
                    *a += b;
                }
                if full {
                    let old = &self.window[self.next_slot];
                    t.stats[0] -= old.stats[0];
                    t.stats[1] -= old.stats[1];
                    for (a, b) in t.bins.iter_mut().zip(&old.bins) {
                        *a -= b;
                    }
                    self.window[self.next_slot] = c;
                } else {
                    self.window.push(c);
                }
                self.next_slot = (self.next_slot + 1) % m;
                t.stats[2] = self
                    .window
                    .iter()
                    .map(|w| w.stats[2])
                    .fold(f64::MAX, f64::min);
                t.stats[3] = self
                    .window
                    .iter()
                    .map(|w| w.stats[3])
                    .fold(f64::MIN, f64::max);
            }
        }
    }

    /// The file's section of an output at `step`.
    fn section(&self, step: i64) -> String {
        let g = Format::parse(" %g").expect("a valid format");
        let t = &self.total;
        let mut out = format!("{step} {}", self.histogram.nbins);
        for v in t.stats {
            g.write(&mut out, &[Arg::Float(v)]).expect("one float");
        }
        out.push('\n');
        for (b, &count) in t.bins.iter().enumerate() {
            let (count, fraction) = if t.stats[0] != 0.0 {
                (count, count / t.stats[0])
            } else {
                (0.0, 0.0)
            };
            out.push_str(&(b + 1).to_string());
            for v in [self.histogram.centre(b), count, fraction] {
                g.write(&mut out, &[Arg::Float(v)]).expect("one float");
            }
            out.push('\n');
        }
        out
    }

    fn write_section(&self, step: i64) -> Result<()> {
        match &self.file {
            Some(f) => f.write(
                &self.header,
                step,
                &self.section(step),
                self.overwrite.is_some(),
            ),
            None => Ok(()),
        }
    }

    fn file_header(&self) -> String {
        let defaults = [
            format!("# Histogrammed data for fix {}", self.header.id),
            "# TimeStep Number-of-bins Total-counts Missing-counts Min-value Max-value".to_string(),
            "# Bin Coord Count Count/Total".to_string(),
        ];
        let mut out = String::new();
        for (t, d) in self.titles.iter().zip(defaults) {
            out.push_str(t.as_deref().unwrap_or(&d));
            out.push('\n');
        }
        out
    }
}

impl Fix for AveHisto {
    end_of_step_output_fix!();
    fn init(&mut self, w: &mut World) -> Result<()> {
        self.schedule.check_not_missed(&self.header, w)
    }
    fn wants_evaluation(&self, w: &World, _setup: bool) -> Option<Query<'_>> {
        self.schedule.due(w.step).then_some(if self.per_particle {
            Query::PerParticle(&self.values)
        } else {
            Query::Values(&self.values)
        })
    }
    fn evaluated(&mut self, w: &mut World, answer: Answer) -> Result<()> {
        let h = self.histogram;
        match answer {
            Answer::Values(v) => v.iter().for_each(|&x| h.add(&mut self.current, x)),
            Answer::PerParticle(columns) => {
                let mask = &w.particles.mask;
                for col in &columns {
                    for (&x, &m) in col.iter().zip(mask) {
                        if m & self.header.group != 0 {
                            h.add(&mut self.current, x);
                        }
                    }
                }
            }
            Answer::Text(_) => return Ok(()),
        }
        if !self.schedule.sampled(w.step) {
            return Ok(());
        }
        self.combine();
        self.outputs += 1;
        self.write_section(w.step)
    }
    fn pending_checks(&self) -> Option<Checks<'_>> {
        let (values, per_particle): (&[Word], &[Word]) = if self.per_particle {
            (&[], &self.values)
        } else {
            (&self.values, &[])
        };
        (!self.checked).then_some(Checks {
            file: self.file.as_ref().map(|f| &f.name),
            values,
            per_particle,
            every: self.schedule.nevery,
        })
    }
    fn checks_passed(&mut self) -> Result<()> {
        self.checked = true;
        let header = self.file_header();
        match self.file.as_mut() {
            Some(f) => f.open(&self.header, &header),
            None => Ok(()),
        }
    }
    fn output_file(&self) -> Option<&Word> {
        self.file.as_ref().map(|f| &f.name)
    }
    fn global_freq(&self) -> i64 {
        self.schedule.nfreq
    }
    fn vector(&self, _w: &World, index: usize) -> Option<f64> {
        if !(1..=4).contains(&index) {
            return None;
        }
        // the minimum and maximum are 0 before the first output, as in LIGGGHTS
        Some(if self.outputs == 0 {
            0.0
        } else {
            self.total.stats[index - 1]
        })
    }
    fn array(&self, _w: &World, row: usize, col: usize) -> Option<f64> {
        if row == 0 || row > self.histogram.nbins || !(1..=3).contains(&col) {
            return None;
        }
        let t = &self.total;
        let b = row - 1;
        Some(match col {
            1 => self.histogram.centre(b),
            2 => t.bins[b],
            _ if t.stats[0] != 0.0 => t.bins[b] / t.stats[0],
            _ => 0.0,
        })
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn hist(beyond: Beyond) -> Histogram {
        let nbins = if beyond == Beyond::Extra { 6 } else { 4 };
        Histogram {
            lo: 0.0,
            hi: 1.0,
            nbins,
            inv_width: 4.0,
            width: 0.25,
            beyond,
        }
    }

    #[test]
    fn values_go_to_their_bins_and_beyond() {
        for (beyond, want, missing) in [
            (Beyond::Ignore, vec![1.0, 1.0, 0.0, 2.0], 2.0),
            (Beyond::End, vec![2.0, 1.0, 0.0, 3.0], 0.0),
            (Beyond::Extra, vec![1.0, 1.0, 1.0, 0.0, 2.0, 1.0], 0.0),
        ] {
            let h = hist(beyond);
            let mut c = Counts::empty(h.nbins);
            for v in [-0.5, 0.0, 0.3, 0.8, 1.0, 2.0] {
                h.add(&mut c, v);
            }
            assert_eq!(c.bins, want, "{beyond:?}");
            assert_eq!(c.stats, [6.0 - missing, missing, -0.5, 2.0]);
        }
        let h = hist(Beyond::Extra);
        assert_eq!([h.centre(0), h.centre(1), h.centre(5)], [0.0, 0.125, 1.0]);
    }
}
