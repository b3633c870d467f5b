//! `fix ID group ave/atom Nevery Nrepeat Nfreq value1 value2 ...`: per-particle time
//! averages, as LIGGGHTS 3.8.0 makes them: a bean's mean temperature or speed over the
//! last turns of a drum, for dumps (`f_ID`, `f_ID[I]`) and other per-particle readers.
//!
//! The values are per-particle: `x`..`fz`, `c_ID`, `c_ID[I]`, `f_ID`, `f_ID[I]`, `v_name`
//! of an atom-style variable. They are sampled on the steps of the
//! [`ave/time`](super::ave_time) schedule (`k·Nfreq − (Nrepeat−1)·Nevery, …, k·Nfreq`; a
//! run's first step in its set-up) and added, particle by particle, for the particles of
//! the group, into a column that follows the particles (sort, deletion); its first sample
//! sets the column to 0 first, and at `k·Nfreq` the sums are divided by `Nrepeat`. So, as
//! in LIGGGHTS, between the samples of one average the column holds the partial sums,
//! and particles outside the group, or inserted since, have 0.

use super::ave_schedule::Schedule;
use super::{Answer, Checks, Fix, FixHeader, PerParticle, Query};
use crate::error::{InputError, Result};
use crate::output::values::parse_reference;
use crate::particles::{PropId, PropSpec};
use crate::script::{Args, Word};
use crate::world::World;

/// Attributes a particle average can take.
const ATTRIBUTES: &[&str] = &["x", "y", "z", "vx", "vy", "vz", "fx", "fy", "fz"];

/// Per-particle time averages.
pub struct AveAtom {
    header: FixHeader,
    schedule: Schedule,
    values: Vec<Word>,
    /// The column of averages (one component per value).
    col: PropId,
    checked: bool,
}

/// Parse the fix line (args after the style name) and register the column.
pub fn create(w: &mut World, header: FixHeader, args: &mut Args) -> Result<Box<dyn Fix>> {
    let schedule = Schedule::parse(w, "ave/atom", args, 0)?;
    let mut values = Vec::new();
    while let Some(v) = args.peek() {
        if !ATTRIBUTES.contains(&v.text.as_str()) {
            let r = parse_reference(&v.text).ok_or_else(|| {
                InputError::at(
                    v.span.clone(),
                    format!(
                        "'{}' is not a per-particle value: expected x, y, z, vx, vy, vz, fx, fy, fz, c_ID, c_ID[I], f_ID, f_ID[I] or v_name (fix ave/atom has no keywords)",
                        v.text
                    ),
                )
            })?;
            let r = r.map_err(|m| InputError::at(v.span.clone(), m))?;
            if r.kind == 'f' && r.id == header.id {
                return Err(InputError::at(
                    v.span.clone(),
                    format!(
                        "'{}': fix {} cannot average its own values",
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
            "expected a value to average: x, y, z, vx, vy, vz, fx, fy, fz, c_ID, c_ID[I], f_ID, f_ID[I] or v_name",
        ));
    }
    let col = w.particles.register(PropSpec {
        name: format!("_ave_atom_{}", header.id),
        width: values.len(),
        default: 0.0,
        forward: false,
        reverse: false,
    });
    // a column a restart file kept under this name starts again, as LIGGGHTS' does
    w.particles.values_mut(col).fill(0.0);
    Ok(Box::new(AveAtom {
        header,
        schedule,
        values,
        col,
        checked: false,
    }))
}

impl Fix for AveAtom {
    end_of_step_output_fix!();
    fn init(&mut self, w: &mut World) -> Result<()> {
        self.schedule.check_not_missed(&self.header, w)
    }
    fn wants_evaluation(&self, w: &World, _setup: bool) -> Option<Query<'_>> {
        self.schedule
            .due(w.step)
            .then_some(Query::PerParticle(&self.values))
    }
    fn evaluated(&mut self, w: &mut World, answer: Answer) -> Result<()> {
        let Answer::PerParticle(columns) = answer else {
            return Ok(());
        };
        let n = w.particles.nlocal;
        let width = self.values.len();
        let group = self.header.group;
        let mask = w.particles.mask[..n].to_vec();
        let data = &mut w.particles.values_mut(self.col)[..n * width];
        if self.schedule.first_of_output() {
            data.fill(0.0);
        }
        for (m, values) in columns.iter().enumerate() {
            for (i, (&x, &bits)) in values.iter().zip(&mask).enumerate() {
                if bits & group != 0 {
                    data[i * width + m] += x;
                }
            }
        }
        if !self.schedule.sampled(w.step) {
            return Ok(());
        }
        let repeat = self.schedule.nrepeat as f64;
        data.iter_mut().for_each(|v| *v /= repeat);
        Ok(())
    }
    fn pending_checks(&self) -> Option<Checks<'_>> {
        (!self.checked).then_some(Checks {
            file: None,
            values: &[],
            per_particle: &self.values,
            every: self.schedule.nevery,
        })
    }
    fn checks_passed(&mut self) -> Result<()> {
        self.checked = true;
        Ok(())
    }
    fn global_freq(&self) -> i64 {
        self.schedule.nfreq
    }
    fn per_particle(&self) -> Option<PerParticle> {
        Some(PerParticle::Column(self.col, self.values.len()))
    }
    fn remove(&mut self, w: &mut World) {
        w.particles
            .retire(self.col, format!("_unfixed_ave_atom_{}", self.header.id));
    }
}
