//! `fix ID group ave/spatial Nevery Nrepeat Nfreq dim origin delta [dim origin delta ...]
//! value1 value2 ... [keyword args]`: per-particle values averaged over 1d, 2d or 3d bins
//! of space and over time, as LIGGGHTS 3.8.0 does: a bed's temperature by height
//! (`z lower 0.005 f_Temp`), a drum's velocity field, packing density profiles.
//!
//! The bins are [`spatial_bins`](super::spatial_bins). The schedule is that of
//! [`ave/time`](super::ave_time): samples at the end of the steps
//! `k·Nfreq − (Nrepeat−1)·Nevery, …, k·Nfreq`, the first one fixed when the fix is
//! defined ([`next_sample`](super::ave_time::next_sample)), a run's first step sampled
//! in its set-up. One sample
//! (LIGGGHTS' order of operations, so the sums are the same numbers):
//!
//! * each particle of the group (and of the `region`, if given) is put in its bin and
//!   counted there (`c_b += 1`); every value adds the particle's value to its bin's sum
//!   `s_b` (`density/number` adds 1, `density/mass` the mass). The particles are taken
//!   in the order of their IDs, so the sums do not depend on the spatial sort or the
//!   threads (LIGGGHTS takes its own storage order: with `atom_modify sort 0 0` and data
//!   in ID order that is the same order, and the same bits);
//! * `norm all` (default) adds `c_b` and `s_b` over the `Nrepeat` samples; at the output
//!   each value is `Σ s_b / Σ c_b` (0 for an empty bin), a density `Σ s_b / Nrepeat`, and
//!   the count `Σ c_b / Nrepeat`;
//! * `norm sample` adds `s_b / c_b` of each sample where `c_b > 0` (a density adds `s_b`)
//!   and the counts, and divides both by `Nrepeat` at the output;
//! * densities are then divided by the bin volume (number or mass per volume);
//! * `ave one`, `running`, `window M` combine successive outputs as in ave/time (the
//!   running sum, its oldest output subtracted for a window), and the output is that
//!   total over the number of outputs in it.
//!
//! The output goes to `file F` (three header lines, then per output a line
//! `step nbins` unless `write_ts no`, and per bin `  i coord... count value...` with
//! `%g`), and is the fix's global array `f_ID[I][J]` for thermo and variables: row `I`
//! is bin `I`, the columns the bin centre's coordinates, the count and the values (0
//! past the last bin). `std N1 N2 F` writes, per output, the mean of each value over all
//! particles and the mean and standard deviation over the bins holding `N1` to `N2`
//! particles.

use super::ave_file::AveFile;
use super::ave_schedule::Schedule;
use super::ave_time::{Ave, Averager};
use super::spatial_bins::{Axis, BoxView, Layout, Origin};
use super::{Answer, Checks, Fix, FixHeader, Query};
use crate::error::{InputError, Result};
use crate::output::cformat::{Arg, Format};
use crate::output::values::parse_reference;
use crate::script::cursor::Seen;
use crate::script::{Args, Word};
use crate::world::World;

/// What one input value is.
#[derive(Clone, Debug, PartialEq)]
enum Value {
    /// `density/number`: 1 per particle, over the bin volume.
    Number,
    /// `density/mass`: the mass, over the bin volume.
    Mass,
    /// Anything read per particle (`vx`..`fz`, `c_ID`, `f_ID`, `v_name`): its index in
    /// the per-particle query.
    Read(usize),
}

impl Value {
    fn is_density(&self) -> bool {
        matches!(self, Value::Number | Value::Mass)
    }
}

/// How positions are measured (`units`).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
enum Scale {
    Box,
    Lattice,
    Reduced,
}

/// Spatial averages of per-particle values.
pub struct AveSpatial {
    header: FixHeader,
    schedule: Schedule,
    axes: Vec<Axis>,
    /// The inputs in order, and the words read per particle.
    values: Vec<Value>,
    names: Vec<Word>,
    reads: Vec<Word>,
    scale: Scale,
    norm_sample: bool,
    region: Option<Word>,
    ave: Ave,
    /// `overwrite`, where it was given.
    overwrite: Option<crate::error::Span>,
    write_ts: bool,
    titles: [Option<String>; 3],
    file: Option<AveFile>,
    std: Option<(i64, i64, AveFile)>,
    layout: Option<Layout>,
    /// Sums over the samples of this output.
    counts: Vec<f64>,
    sums: Vec<Vec<f64>>,
    /// The outputs combined (`ave`): per bin (up to `capacity` bins) the count and the
    /// values, `1 + values` numbers a bin.
    totals: Averager,
    /// Bins the totals hold (the most there have been).
    capacity: usize,
    checked: bool,
}

const KEYWORDS: &str =
    "norm, units, region, ave, file, overwrite, title1, title2, title3, write_ts or std";

/// Parse the fix line (args after the style name).
pub fn create(w: &mut World, header: FixHeader, args: &mut Args) -> Result<Box<dyn Fix>> {
    let schedule = Schedule::parse(w, "ave/spatial", args, 0)?;
    let axes = read_axes(args)?;
    let (values, names, reads) = read_values(&header, args)?;
    let mut fix = AveSpatial {
        header,
        schedule,
        axes,
        values,
        names,
        reads,
        scale: Scale::Box,
        norm_sample: false,
        region: None,
        ave: Ave::One,
        overwrite: None,
        write_ts: true,
        titles: [None, None, None],
        file: None,
        std: None,
        layout: None,
        counts: Vec::new(),
        sums: Vec::new(),
        totals: Averager::new(1, Ave::One, Vec::new()),
        capacity: 0,
        checked: false,
    };
    read_keywords(w, &mut fix, args)?;
    if let (Some(span), false) = (&fix.overwrite, fix.ave == Ave::Running) {
        return Err(InputError::at(
            span.clone(),
            "overwrite keeps only the latest output in the file, which LIGGGHTS allows only with 'ave running'",
        ));
    }
    if fix.scale == Scale::Lattice {
        let s = w.lattice.spacing;
        for a in fix.axes.iter_mut() {
            a.delta *= s[a.dim];
            if let Origin::At(o) = a.origin {
                a.origin = Origin::At(o * s[a.dim]);
            }
        }
    }
    Ok(Box::new(fix))
}

/// The 1 to 3 `dim origin delta` triples.
fn read_axes(args: &mut Args) -> Result<Vec<Axis>> {
    let mut axes: Vec<Axis> = Vec::new();
    while axes.len() < 3 {
        let Some(d) = args.peek() else { break };
        let dim = match d.text.as_str() {
            "x" => 0,
            "y" => 1,
            "z" => 2,
            _ => break,
        };
        if args.remaining() < 3 {
            break;
        }
        args.word("dim")?;
        if axes.iter().any(|a| a.dim == dim) {
            return Err(args.error_last(format!(
                "{} is binned twice: each of x, y, z may be given once (LIGGGHTS: Same dimension twice in fix ave/spatial)",
                d.text
            )));
        }
        let o = args.word("origin")?;
        let origin = match o.text.as_str() {
            "lower" => Origin::Lower,
            "center" => Origin::Center,
            "upper" => Origin::Upper,
            t => Origin::At(t.parse::<f64>().map_err(|_| {
                InputError::at(
                    o.span.clone(),
                    format!("origin '{t}': expected lower, center, upper or a coordinate"),
                )
            })?),
        };
        let delta = args.f64_where("delta (bin thickness)", "positive", |v| v > 0.0)?;
        axes.push(Axis { dim, origin, delta });
    }
    if axes.is_empty() {
        return Err(args.error_next(
            "expected the bins: dim origin delta (e.g. z lower 0.01), up to three times",
        ));
    }
    Ok(axes)
}

/// The values after the bins, up to the first word that is not one.
fn read_values(header: &FixHeader, args: &mut Args) -> Result<(Vec<Value>, Vec<Word>, Vec<Word>)> {
    let (mut values, mut names, mut reads) = (Vec::new(), Vec::new(), Vec::new());
    while let Some(v) = args.peek() {
        let value = match v.text.as_str() {
            "density/number" => Value::Number,
            "density/mass" => Value::Mass,
            "vx" | "vy" | "vz" | "fx" | "fy" | "fz" => Value::Read(reads.len()),
            t => match parse_reference(t) {
                None => break,
                Some(r) => {
                    let r = r.map_err(|m| InputError::at(v.span.clone(), m))?;
                    if r.kind == 'f' && r.id == header.id {
                        return Err(InputError::at(
                            v.span.clone(),
                            format!("'{t}': fix {} cannot average its own values", header.id),
                        ));
                    }
                    Value::Read(reads.len())
                }
            },
        };
        if let Value::Read(_) = value {
            reads.push(v.clone());
        }
        values.push(value);
        names.push(v.clone());
        args.word("value")?;
    }
    if values.is_empty() {
        return Err(args.error_next(
            "expected a value to average: vx, vy, vz, fx, fy, fz, density/number, density/mass, c_ID, c_ID[I], f_ID, f_ID[I] or v_name",
        ));
    }
    Ok((values, names, reads))
}

fn read_keywords(w: &mut World, fix: &mut AveSpatial, args: &mut Args) -> Result<()> {
    let mut seen = Seen::new();
    while let Some(k) = args.peek() {
        let at = args.position();
        args.word("keyword")?;
        match k.text.as_str() {
            "norm" => fix.norm_sample = args.choice("norm", &["all", "sample"])? == "sample",
            "units" => {
                fix.scale = match args.choice("units", &["box", "lattice", "reduced"])? {
                    "box" => Scale::Box,
                    "lattice" => Scale::Lattice,
                    _ => Scale::Reduced,
                }
            }
            "region" => {
                let r = args.word("region ID")?;
                if w.region(&r.text).is_none() {
                    return Err(InputError::at(
                        r.span.clone(),
                        format!("unknown region ID '{}' (LIGGGHTS: Region ID for fix ave/spatial does not exist)", r.text),
                    ));
                }
                fix.region = Some(r.clone());
            }
            "file" => {
                let name = args.word("file name")?;
                fix.file = Some(AveFile::new(name));
            }
            "write_ts" => fix.write_ts = args.yes_no("write_ts")?,
            "ave" => {
                fix.ave = match args.choice("ave setting", &["one", "running", "window"])? {
                    "one" => Ave::One,
                    "running" => Ave::Running,
                    _ => Ave::Window(args.positive("window M (outputs in the average)")?),
                };
            }
            "overwrite" => fix.overwrite = Some(k.span.clone()),
            "title1" | "title2" | "title3" => {
                let t = args.word("title text")?;
                let i = (k.text.as_bytes()[5] - b'1') as usize;
                fix.titles[i] = Some(t.text.clone());
            }
            "std" => {
                let lower = args.i64("N1 (fewest particles in a sampled bin)")?;
                let upper = args.i64("N2 (most particles in a sampled bin)")?;
                let name = args.word("file name")?;
                fix.std = Some((lower, upper, AveFile::new(name)));
            }
            other => {
                return Err(InputError::at(
                    k.span.clone(),
                    format!(
                        "unknown fix ave/spatial keyword '{other}': expected {KEYWORDS} (the values vx ... c_ID, f_ID, v_name come before the keywords)"
                    ),
                ))
            }
        }
        seen.given(args, at);
    }
    w.warnings.extend(seen.take_warnings());
    Ok(())
}

impl AveSpatial {
    /// The box in the fix's units.
    fn view(&self, w: &World) -> Option<BoxView> {
        let b = w.domain.bounds.as_ref()?;
        let periodic = [0, 1, 2].map(|d| w.domain.periodic(d));
        let lengths = b.size();
        Some(match self.scale {
            Scale::Reduced => BoxView {
                lo: [0.0; 3],
                hi: [1.0; 3],
                periodic,
                lengths,
            },
            _ => BoxView {
                lo: b.lo,
                hi: b.hi,
                periodic,
                lengths,
            },
        })
    }

    /// Lay the bins out for the current box; the totals start again when their
    /// number grows (as LIGGGHTS reallocates them).
    fn set_up_bins(&mut self, w: &World) {
        let Some(view) = self.view(w) else { return };
        let layout = Layout::new(&self.axes, &view);
        let n = layout.len();
        let nv = self.values.len();
        if n > self.capacity {
            self.totals = Averager::new(1, self.ave, vec![false; n * (1 + nv)]);
            self.capacity = n;
        }
        self.counts.resize(n, 0.0);
        self.sums.resize(n, vec![0.0; nv]);
        self.layout = Some(layout);
    }

    /// Sums of one sample: per bin, the particles and each value.
    fn sample(&self, w: &World, read: &[Vec<f64>]) -> Result<(Vec<f64>, Vec<Vec<f64>>)> {
        let layout = self.layout.as_ref().expect("bins set up before a sample");
        let view = self.view(w).expect("a box exists during a run");
        let p = &w.particles;
        let region = match &self.region {
            None => None,
            Some(r) => Some(w.region(&r.text).ok_or_else(|| {
                InputError::at(
                    r.span.clone(),
                    format!(
                        "fix {} (ave/spatial): region {} no longer exists",
                        self.header.id, r.text
                    ),
                )
            })?),
        };
        let n = p.nlocal;
        let mut order: Vec<usize> = (0..n)
            .filter(|&i| p.mask[i] & self.header.group != 0)
            .filter(|&i| region.is_none_or(|r| r.contains(p.x[i])))
            .collect();
        order.sort_unstable_by_key(|&i| p.tag[i]);
        let inv = [0, 1, 2].map(|d| 1.0 / view.lengths[d]);
        let lo = w.domain.bounds.as_ref().map_or([0.0; 3], |b| b.lo);
        let bins: Vec<usize> = order
            .iter()
            .map(|&i| {
                let x = match self.scale {
                    Scale::Reduced => [0, 1, 2].map(|d| inv[d] * (p.x[i][d] - lo[d])),
                    _ => p.x[i],
                };
                layout.bin_of(x, &view)
            })
            .collect();
        let nbins = layout.len();
        let mut counts = vec![0.0; nbins];
        for &b in &bins {
            counts[b] += 1.0;
        }
        let mut sums = vec![vec![0.0; self.values.len()]; nbins];
        for (m, v) in self.values.iter().enumerate() {
            for (&i, &b) in order.iter().zip(&bins) {
                sums[b][m] += match v {
                    Value::Number => 1.0,
                    Value::Mass => p.rmass[i],
                    Value::Read(k) => read[*k][i],
                };
            }
        }
        Ok((counts, sums))
    }

    /// Add one sample to this output's sums (`norm`).
    fn accumulate(&mut self, counts: &[f64], sums: &[Vec<f64>]) {
        for (b, (&c, s)) in counts.iter().zip(sums).enumerate() {
            if !self.norm_sample {
                self.counts[b] += c;
                for (acc, x) in self.sums[b].iter_mut().zip(s) {
                    *acc += x;
                }
                continue;
            }
            if c > 0.0 {
                for ((acc, x), v) in self.sums[b].iter_mut().zip(s).zip(&self.values) {
                    *acc += if v.is_density() { *x } else { x / c };
                }
            }
            self.counts[b] += c;
        }
    }

    /// This output's means, then combined into the totals (`ave`).
    fn finish_output(&mut self) {
        let layout = self.layout.as_ref().expect("bins set up");
        let repeat = self.schedule.nrepeat as f64;
        let volume = layout.volume;
        let nbins = layout.len();
        let width = 1 + self.values.len();
        // the bins past this layout's (a box that shrank) keep 0, never output
        let mut output = vec![0.0; self.capacity * width];
        for b in 0..nbins {
            let c = self.counts[b];
            let row = &mut output[b * width..(b + 1) * width];
            for (j, v) in self.values.iter().enumerate() {
                let s = self.sums[b][j];
                let mut m = if self.norm_sample {
                    s / repeat
                } else if c > 0.0 {
                    match v {
                        // LIGGGHTS multiplies a mass by mv2d / Nrepeat (mv2d = 1 here)
                        Value::Mass => s * (1.0 / repeat),
                        Value::Number => s / repeat,
                        Value::Read(_) => s / c,
                    }
                } else {
                    s
                };
                if v.is_density() {
                    m /= volume;
                }
                row[1 + j] = m;
            }
            row[0] = c / repeat;
        }
        self.totals.combine(&output);
    }

    /// The output's value of bin `b`: column 0 the count, then the values (0 before the
    /// first output).
    fn output(&self, b: usize, col: usize) -> f64 {
        self.totals.value(b * (1 + self.values.len()) + col)
    }

    /// The file's section of an output at `step`.
    fn section(&self, step: i64) -> String {
        let g = Format::parse(" %g").expect("a valid format");
        let layout = self.layout.as_ref().expect("bins set up");
        let mut out = String::new();
        if self.write_ts {
            out.push_str(&format!("{step} {}\n", layout.len()));
        }
        for (b, centre) in layout.centres.iter().enumerate() {
            out.push_str(&format!("  {}", b + 1));
            let cols = centre
                .iter()
                .copied()
                .chain((0..=self.values.len()).map(|c| self.output(b, c)));
            for v in cols {
                g.write(&mut out, &[Arg::Float(v)])
                    .expect("one float for one conversion");
            }
            out.push('\n');
        }
        out
    }

    /// The `std` line of an output at `step`.
    fn std_line(&self, step: i64, lower: i64, upper: i64) -> String {
        let layout = self.layout.as_ref().expect("bins set up");
        let nbins = layout.len();
        let nv = self.values.len();
        let count = |b: usize| self.output(b, 0);
        let total: f64 = (0..nbins).map(count).sum();
        let mut true_mean = vec![0.0; nv];
        for (i, tm) in true_mean.iter_mut().enumerate() {
            *tm = (0..nbins).map(|b| self.output(b, i + 1) * count(b)).sum();
            if total != 0.0 {
                *tm /= total;
            }
        }
        let (mut empty, mut below, mut above, mut samples) = (0, 0, 0, 0);
        let (mut max, mut in_samples) = (0.0f64, 0.0);
        let mut mean = vec![0.0; nv];
        let mut var = vec![0.0; nv];
        for b in 0..nbins {
            let c = count(b);
            max = max.max(c);
            if c == 0.0 {
                empty += 1;
            } else if c < lower as f64 {
                below += 1;
            } else if c > upper as f64 {
                above += 1;
            } else {
                samples += 1;
                in_samples += c;
                for i in 0..nv {
                    let v = self.output(b, i + 1);
                    mean[i] += v;
                    var[i] += (v - true_mean[i]) * (v - true_mean[i]);
                }
            }
        }
        let per_sample = if samples > 0 {
            in_samples / samples as f64
        } else {
            0.0
        };
        if samples > 0 {
            for i in 0..nv {
                mean[i] /= samples as f64;
                var[i] = (var[i] / samples as f64).sqrt();
            }
        }
        let g = |v: f64| {
            let mut s = String::new();
            Format::parse("%g")
                .expect("a valid format")
                .write(&mut s, &[Arg::Float(v)])
                .expect("one float");
            s
        };
        let mut line = format!(
            "{step} {} {nbins} {} {empty} {below} {above} {samples} {}",
            g(total),
            g(max),
            g(per_sample)
        );
        for i in 0..nv {
            line.push_str(&format!(
                " {} {} {}",
                g(true_mean[i]),
                g(mean[i]),
                g(var[i])
            ));
        }
        line.push('\n');
        line
    }

    fn write_outputs(&mut self, step: i64) -> Result<()> {
        if let Some(f) = &self.file {
            f.write(
                &self.header,
                step,
                &self.section(step),
                self.overwrite.is_some(),
            )?;
        }
        if let Some((lo, hi, f)) = &self.std {
            f.write(&self.header, step, &self.std_line(step, *lo, *hi), false)?;
        }
        Ok(())
    }

    /// The three header lines of `file` (a title of one character or none is left out).
    fn file_header(&self) -> String {
        let names: Vec<&str> = self.names.iter().map(|w| w.text.as_str()).collect();
        let coords = match self.axes.len() {
            1 => "Coord",
            2 => "Coord1 Coord2",
            _ => "Coord1 Coord2 Coord3",
        };
        let defaults = [
            format!(
                "# Spatial-averaged data for fix {} and group {}",
                self.header.id, self.header.group_name
            ),
            "# Timestep Number-of-bins".to_string(),
            format!("# Bin {coords} Ncount {}", names.join(" ")),
        ];
        let mut out = String::new();
        for (title, default) in self.titles.iter().zip(defaults) {
            match title {
                None => out.push_str(&default),
                Some(t) if t.len() > 1 => out.push_str(t),
                Some(_) => continue,
            }
            out.push('\n');
        }
        out
    }

    fn std_header(&self, lower: i64, upper: i64) -> String {
        let mut out = format!(
            "# Spatial-averaged data for fix {} and group {}\n# Mean and standard deviation for all bins including between N1={lower} and N2={upper} particles\n# Timestep  Natoms  Nbins  MaxAtomsPerBin  NbinsEmpty  Nbins<N1  Nbins>N2  Nsamples  NatomsPerSample  ",
            self.header.id, self.header.group_name
        );
        for n in &self.names {
            out.push_str(&format!("{{{}: trueMean samplesMean Std}}   ", n.text));
        }
        out.push('\n');
        out
    }
}

impl Fix for AveSpatial {
    end_of_step_output_fix!();
    fn init(&mut self, w: &mut World) -> Result<()> {
        self.schedule.check_not_missed(&self.header, w)?;
        // the bins of the run's box (LIGGGHTS lays them out in the fix's setup)
        self.set_up_bins(w);
        Ok(())
    }
    fn wants_evaluation(&self, w: &World, _setup: bool) -> Option<Query<'_>> {
        self.schedule
            .due(w.step)
            .then_some(Query::PerParticle(&self.reads))
    }
    fn evaluated(&mut self, w: &mut World, answer: Answer) -> Result<()> {
        let Answer::PerParticle(read) = answer else {
            return Ok(());
        };
        if self.schedule.first_of_output() {
            // a shrink-wrapped box moves its faces: the bins follow at each output's
            // first sample, as LIGGGHTS lays them out again when its box changed
            self.set_up_bins(w);
            self.counts.iter_mut().for_each(|c| *c = 0.0);
            self.sums.iter_mut().flatten().for_each(|s| *s = 0.0);
        }
        let (counts, sums) = self.sample(w, &read)?;
        self.accumulate(&counts, &sums);
        if !self.schedule.sampled(w.step) {
            return Ok(());
        }
        self.finish_output();
        self.write_outputs(w.step)
    }
    fn pending_checks(&self) -> Option<Checks<'_>> {
        (!self.checked).then_some(Checks {
            file: self.file.as_ref().map(|f| &f.name),
            values: &[],
            per_particle: &self.reads,
            every: self.schedule.nevery,
        })
    }
    fn checks_passed(&mut self) -> Result<()> {
        self.checked = true;
        let header = self.file_header();
        let std_header = self
            .std
            .as_ref()
            .map(|(lo, hi, _)| self.std_header(*lo, *hi));
        if let Some(f) = self.file.as_mut() {
            f.open(&self.header, &header)?;
        }
        if let (Some((_, _, f)), Some(h)) = (self.std.as_mut(), std_header) {
            f.open(&self.header, &h)?;
        }
        Ok(())
    }
    fn output_file(&self) -> Option<&Word> {
        self.file.as_ref().map(|f| &f.name)
    }
    fn global_freq(&self) -> i64 {
        self.schedule.nfreq
    }
    fn array(&self, _w: &World, row: usize, col: usize) -> Option<f64> {
        let ndim = self.axes.len();
        let ncols = ndim + 1 + self.values.len();
        if row == 0 || col == 0 || col > ncols {
            return None;
        }
        let Some(layout) = self.layout.as_ref() else {
            return Some(0.0);
        };
        if row > layout.len() {
            return Some(0.0);
        }
        let (b, c) = (row - 1, col - 1);
        if c < ndim {
            return Some(layout.centres[b][c]);
        }
        Some(self.output(b, c - ndim))
    }
}
