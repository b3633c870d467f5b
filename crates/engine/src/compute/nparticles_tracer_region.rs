//! `compute ID group nparticles/tracer/region region_count R tracer T [periodic x|y|z
//! IMAGE|all] [reset_marker yes|no]`: how many particles, and how many tracers, are in a
//! region, and their masses: the outlet count of a residence-time distribution.
//!
//! As LIGGGHTS 3.8.0's `ComputeNparticlesTracerRegion` (read off the source and measured
//! on the reference runs in tests/data/liggghts/tracers):
//!
//! * Global vector of 4: `[1]` the particles of the group whose centre lies in region
//!   `R`, `[2]` those of them marked by tracer fix `T` (`fix property/atom/tracer` or
//!   `property/atom/tracer/stream`, marker within 1e-5 of 1), `[3]` the mass of the
//!   first, `[4]` of the second. Extensive (`thermo_modify norm yes` divides them).
//! * `reset_marker yes` (the default): the tracers counted are un-marked (marker 0), so
//!   that a tracer is counted once as it leaves; a second such compute of the same
//!   tracer no longer counts them. LIGGGHTS un-marks them after both sums, so `[4]` is
//!   the mass of the tracers `[2]` counts.
//! * `periodic d IMAGE`: only particles in periodic image `IMAGE` along `d` (which must be
//!   periodic) count; `all` any image (the default). Given twice, the last one holds.
//!
//! Each evaluation counts again, as each of LIGGGHTS's outputs (a thermo row, a fix
//! ave/time) invokes the compute anew: here one evaluation serves the elements an output
//! reads, and one element read a second time at the same step (by the next output, or
//! in the next run's first thermo row) starts a new evaluation; so do a new step and a
//! new run.

use super::{Compute, ComputeHeader};
use crate::domain::region::region_word;
use crate::error::{InputError, Result};
use crate::fix::tracer::{self, is_marked};
use crate::fix::PerParticle;
use crate::script::Args;
use crate::simulation::Simulation;
use std::sync::Mutex;

/// The last evaluation.
#[derive(Clone, Copy, Debug, Default)]
struct Evaluation {
    step: i64,
    run: u64,
    /// Elements (bit `index`) read from it so far.
    served: u8,
    values: [f64; 4],
    valid: bool,
}

/// Counts particles and tracers in a region.
pub struct NparticlesTracerRegion {
    header: ComputeHeader,
    region: String,
    tracer: String,
    /// `periodic`: the dimension and the image a particle must be in.
    image: Option<(usize, Option<i32>)>,
    reset: bool,
    /// Runs started (a new run evaluates again).
    runs: u64,
    last: Mutex<Evaluation>,
}

/// Parse the compute line.
pub fn create(
    sim: &mut Simulation,
    header: ComputeHeader,
    args: &mut Args,
) -> Result<Box<dyn Compute>> {
    let end = args.end_span();
    let mut region = None;
    let mut tracer_id = None;
    let mut image = None;
    let mut reset = true;
    while let Some(k) = args.peek() {
        args.word("keyword")?;
        match k.text.as_str() {
            "region_count" => {
                let r = region_word(args, &sim.world.regions, Some("region_count"))?;
                region = Some(r.text.clone());
            }
            "tracer" => {
                let t = args.word("fix ID of a tracer after tracer")?;
                if let Some(f) = sim.fixes.iter().find(|f| f.header().id == t.text) {
                    check_tracer_style(f.header())
                        .map_err(|m| InputError::at(t.span.clone(), m))?;
                }
                tracer_id = Some(t.text.clone());
            }
            "reset_marker" => {
                reset = args.choice("reset_marker", &["yes", "no"])? == "yes";
            }
            "periodic" => {
                let d = args.choice("periodic dimension", &["x", "y", "z"])?;
                let dim = (d.as_bytes()[0] - b'x') as usize;
                if !sim.world.domain.periodic(dim) {
                    return Err(args.error_last(format!(
                        "periodic {d}: the box is not periodic in {d}"
                    )));
                }
                let w = args.word("image number or 'all' after the periodic dimension")?;
                let n = if w.text == "all" {
                    None
                } else {
                    let v = crate::script::cursor::parse_i64(w, "periodic image")?;
                    Some(i32::try_from(v).map_err(|_| {
                        InputError::at(w.span.clone(), format!("periodic image {v} is out of range"))
                    })?)
                };
                image = Some((dim, n));
            }
            other => {
                return Err(InputError::at(
                    k.span.clone(),
                    format!("unknown keyword '{other}' of compute nparticles/tracer/region: expected region_count, tracer, periodic, reset_marker"),
                ))
            }
        }
    }
    let Some(tracer) = tracer_id else {
        return Err(InputError::at(
            end,
            "compute nparticles/tracer/region needs keyword 'tracer T' (the fix property/atom/tracer whose marks it counts)",
        ));
    };
    let Some(region) = region else {
        return Err(InputError::at(
            end,
            "compute nparticles/tracer/region needs keyword 'region_count R' (the region where it counts)",
        ));
    };
    Ok(Box::new(NparticlesTracerRegion {
        header,
        region,
        tracer,
        image: image.filter(|(_, n)| n.is_some()),
        reset,
        runs: 0,
        last: Mutex::new(Evaluation::default()),
    }))
}

/// Whether fix `h` is a tracer fix.
fn check_tracer_style(h: &crate::fix::FixHeader) -> std::result::Result<(), String> {
    if h.style == tracer::STYLE || h.style == tracer::STREAM_STYLE {
        Ok(())
    } else {
        Err(format!(
            "fix {} is a fix {}: compute nparticles/tracer/region needs a fix property/atom/tracer or property/atom/tracer/stream",
            h.id, h.style
        ))
    }
}

impl NparticlesTracerRegion {
    /// Count now: the four values; un-marks the tracers counted (`reset_marker yes`).
    fn evaluate(&self, sim: &Simulation) -> std::result::Result<[f64; 4], String> {
        let fix = sim
            .fixes
            .iter()
            .find(|f| f.header().id == self.tracer)
            .ok_or_else(|| {
                format!(
                    "compute {}: tracer fix {} does not exist",
                    self.header.id, self.tracer
                )
            })?;
        check_tracer_style(fix.header())?;
        let (Some(PerParticle::Column(col, _)), Some(resets)) =
            (fix.per_particle(), fix.tracer_resets())
        else {
            return Err(format!(
                "compute {}: fix {} is not a tracer",
                self.header.id, self.tracer
            ));
        };
        let w = &sim.world;
        let region = w.region(&self.region).ok_or_else(|| {
            format!(
                "compute {}: region {} no longer exists",
                self.header.id, self.region
            )
        })?;
        let mut resets = resets.lock().unwrap_or_else(|e| e.into_inner());
        let p = &w.particles;
        let marker = p.values(col);
        let mut v = [0.0; 4];
        let mut counted = Vec::new();
        for i in 0..p.nlocal {
            if p.mask[i] & self.header.group == 0 {
                continue;
            }
            if let Some((d, Some(n))) = self.image {
                if p.image[i][d] != n {
                    continue;
                }
            }
            if !region.contains(p.x[i]) {
                continue;
            }
            v[0] += 1.0;
            v[2] += p.rmass[i];
            if is_marked(marker[i]) && !resets.is_reset(p.tag[i]) {
                v[1] += 1.0;
                v[3] += p.rmass[i];
                counted.push(p.tag[i]);
            }
        }
        if self.reset {
            for t in counted {
                resets.reset(t);
            }
        }
        Ok(v)
    }
}

impl Compute for NparticlesTracerRegion {
    fn header(&self) -> &ComputeHeader {
        &self.header
    }
    fn extensive(&self, index: Option<usize>) -> bool {
        index.is_some()
    }
    fn run_starts(&mut self, _w: &crate::world::World) {
        self.runs += 1;
    }
    fn vector(
        &self,
        sim: &Simulation,
        index: usize,
        _depth: usize,
    ) -> Option<std::result::Result<f64, String>> {
        if !(1..=4).contains(&index) {
            return None;
        }
        let mut last = self.last.lock().unwrap_or_else(|e| e.into_inner());
        let bit = 1u8 << index;
        let step = sim.world.step;
        let fresh = last.valid && last.step == step && last.run == self.runs;
        if !fresh || last.served & bit != 0 {
            match self.evaluate(sim) {
                Ok(values) => {
                    *last = Evaluation {
                        step,
                        run: self.runs,
                        served: 0,
                        values,
                        valid: true,
                    }
                }
                Err(e) => return Some(Err(e)),
            }
        }
        last.served |= bit;
        Some(Ok(last.values[index - 1]))
    }
}
