//! `fix ID group property/atom/tracer region_mark R mark_step S [marker_style dirac|heaviside|none]
//! [check_mark_every N]` and `fix ID group property/atom/tracer/stream mark_step S n_tracer N
//! insert_stream INS every E|once`: a per-particle marker, 1 for a tracer, 0 otherwise,
//! for residence-time distributions (with `compute nparticles/tracer/region`).
//!
//! As LIGGGHTS 3.8.0 does it (`FixPropertyAtomTracer`, `FixPropertyAtomTracerStream`;
//! read off the source and measured on reference runs, tests/data/liggghts/tracers):
//!
//! * **The marker** is a per-particle property whose name is the fix ID (`f_ID` in
//!   dumps, atom-style variables, `compute reduce`), 0 for every particle at first and for
//!   new ones, kept in restart files.
//! * **Region marking** (`property/atom/tracer`): at the end of every step that is a
//!   multiple of `check_mark_every` (default 10) and not before `mark_step`, every owned
//!   particle (whatever the fix group) whose marker is not 1 (|m − 1| ≥ 1e-5) and whose
//!   centre lies in region `R` gets marker 1. With `dirac` (default) this happens once,
//!   at the first such step (never, when `mark_step` lay before the current step when the
//!   fix was defined); with `heaviside` at each such step; `none` never marks.
//! * **Stream marking** (`property/atom/tracer/stream`, [`stream`]): see there.
//! * **Global scalar** `f_ID`: the number of particles marked since the last time the
//!   scalar was read (reading it starts the count again, as in LIGGGHTS).
//! * A `compute nparticles/tracer/region ... reset_marker yes` sets the markers of the
//!   tracers it counts back to 0 ([`resets`]).

mod resets;
pub mod stream;

pub use resets::SharedResets;

use super::{Fix, FixHeader, Hooks, PerParticle};
use crate::domain::region::region_word;
use crate::error::{InputError, Result};
use crate::particles::{PropId, PropSpec};
use crate::script::Args;
use crate::world::World;
use std::cell::Cell;
use std::sync::{Arc, Mutex};

/// The style of the region tracer.
pub const STYLE: &str = "property/atom/tracer";
/// The style of the stream tracer.
pub const STREAM_STYLE: &str = "property/atom/tracer/stream";
/// How close to 1 a marker must be to count as marked (LIGGGHTS's `compDouble` with
/// 1e-5).
pub const MARKED_TOLERANCE: f64 = 1e-5;

/// Whether marker value `m` counts as marked.
pub fn is_marked(m: f64) -> bool {
    (m - 1.0).abs() < MARKED_TOLERANCE
}

/// How a region tracer marks.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
enum MarkerStyle {
    /// Once, at the first check at or after `mark_step`.
    Dirac,
    /// At every check from `mark_step` on.
    Heaviside,
    /// Never.
    None,
}

/// What marks the particles.
enum Marking {
    /// `property/atom/tracer`: the particles in a region.
    Region {
        region: String,
        region_span: crate::error::Span,
        style: MarkerStyle,
        check_every: i64,
        first_mark: bool,
    },
    /// `property/atom/tracer/stream`: particles of an insert/stream fix.
    Stream(stream::Stream),
}

/// A tracer fix.
pub struct Tracer {
    header: FixHeader,
    col: PropId,
    mark_step: i64,
    marking: Marking,
    /// Particles marked so far, and the count when the scalar was last read.
    nmarked: i64,
    nmarked_read: Cell<i64>,
    resets: SharedResets,
}

/// The marker column of fix `header.id` (named by the fix ID, as LIGGGHTS names the
/// property): a column of that name read from a restart file for this fix keeps its
/// values; any other column of that name is an error.
pub(crate) fn marker_column(
    w: &mut World,
    header: &FixHeader,
    width: usize,
    at: &crate::error::Span,
) -> Result<PropId> {
    let id = &header.id;
    let restarted = header.restarted(w);
    let taken = w.particles.find(id).is_some() && !restarted;
    if taken || w.atom_properties.contains_key(id) || id.starts_with('_') {
        return Err(InputError::at(
            at.clone(),
            format!(
                "fix {id} ({}) keeps its values in a per-particle property named {id}, which already exists (defined by another fix or model): choose another fix ID",
                header.style
            ),
        ));
    }
    Ok(w.particles.register(PropSpec {
        name: id.clone(),
        width,
        default: 0.0,
        forward: true,
        reverse: false,
    }))
}

/// Parse the fix line (both styles).
pub fn create(w: &mut World, header: FixHeader, args: &mut Args) -> Result<Box<dyn Fix>> {
    let line_end = args.end_span();
    let stream_style = header.style == STREAM_STYLE;
    let mut region: Option<(String, crate::error::Span)> = None;
    let mut mark_step: Option<i64> = None;
    let mut style = MarkerStyle::Dirac;
    let mut style_given = None;
    let mut check_every = 10;
    let mut stream_args = stream::Keywords::default();
    while let Some(k) = args.peek() {
        args.word("keyword")?;
        match k.text.as_str() {
            "region_mark" => {
                if stream_style {
                    return Err(InputError::at(
                        k.span.clone(),
                        "fix property/atom/tracer/stream must not use keyword 'region_mark': it marks the particles of its insert_stream",
                    ));
                }
                let r = region_word(args, &w.regions, Some("region_mark"))?;
                region = Some((r.text.clone(), r.span.clone()));
            }
            "mark_step" => {
                let s = args.i64("step after mark_step")?;
                if s < 0 {
                    return Err(
                        args.error_last(format!("mark_step must not be negative, found {s}"))
                    );
                }
                mark_step = Some(s);
            }
            "marker_style" => {
                let s = args.choice("marker_style", &["dirac", "heaviside", "none"])?;
                style = match s {
                    "dirac" => MarkerStyle::Dirac,
                    "heaviside" => MarkerStyle::Heaviside,
                    _ => MarkerStyle::None,
                };
                style_given = Some(k.span.clone());
            }
            "check_mark_every" => {
                check_every = args.positive("number of steps after check_mark_every")? as i64;
                if stream_style {
                    w.warnings.push(format!(
                        "fix {} (property/atom/tracer/stream): check_mark_every has no effect (it marks at each insertion), as in LIGGGHTS",
                        header.id
                    ));
                }
            }
            _ if stream_style && stream_args.parse(w, k, args)? => {}
            other => {
                let expected = if stream_style {
                    "mark_step, n_tracer, insert_stream, every"
                } else {
                    "region_mark, mark_step, marker_style, check_mark_every"
                };
                return Err(InputError::at(
                    k.span.clone(),
                    format!(
                        "unknown keyword '{other}' of fix {}: expected {expected}",
                        header.style
                    ),
                ));
            }
        }
    }
    let Some(mark_step) = mark_step else {
        return Err(InputError::at(
            line_end,
            format!(
                "fix {} needs keyword 'mark_step S' (the step from which particles are marked)",
                header.style
            ),
        ));
    };
    let marking = if stream_style {
        if style == MarkerStyle::Heaviside {
            return Err(InputError::at(
                style_given.expect("given"),
                "fix property/atom/tracer/stream must not use marker_style heaviside: it marks n_tracer particles per packet",
            ));
        }
        if style == MarkerStyle::None {
            w.warnings.push(format!(
                "fix {} (property/atom/tracer/stream): marker_style none has no effect (it marks at each insertion), as in LIGGGHTS",
                header.id
            ));
        }
        Marking::Stream(stream_args.finish(&header, mark_step, line_end.clone())?)
    } else {
        let Some((region, region_span)) = region else {
            return Err(InputError::at(
                line_end,
                "fix property/atom/tracer needs keyword 'region_mark R' (the region where particles are marked)",
            ));
        };
        Marking::Region {
            region,
            region_span,
            style,
            check_every,
            // as LIGGGHTS: a mark step already past never marks with dirac
            first_mark: mark_step >= w.step,
        }
    };
    let col = marker_column(w, &header, 1, &header_span(args))?;
    let resets: SharedResets = Arc::new(Mutex::new(resets::Resets::default()));
    Ok(Box::new(Tracer {
        header,
        col,
        mark_step,
        marking,
        nmarked: 0,
        nmarked_read: Cell::new(0),
        resets,
    }))
}

/// Where to point at the fix line as a whole: its ID.
fn header_span(args: &Args) -> crate::error::Span {
    args.line()
        .words
        .get(1)
        .map(|w| w.span.clone())
        .unwrap_or_else(|| args.end_span())
}

impl Tracer {
    /// Write what computes un-marked since the last hook to the column.
    fn apply_resets(&mut self, w: &mut World) {
        let mut r = self.resets.lock().unwrap_or_else(|e| e.into_inner());
        r.apply(w, self.col);
    }
}

impl Fix for Tracer {
    fn header(&self) -> &FixHeader {
        &self.header
    }
    fn hooks(&self) -> Hooks {
        match self.marking {
            Marking::Region { .. } => Hooks::INITIAL_INTEGRATE | Hooks::END_OF_STEP,
            Marking::Stream(_) => Hooks::INITIAL_INTEGRATE | Hooks::PRE_EXCHANGE,
        }
    }
    fn part(&self) -> crate::timing::Part {
        crate::timing::Part::Output
    }
    /// It reads positions only (final by then) and writes its own column.
    fn leaves_motion_alone(&self) -> bool {
        true
    }
    fn pre_exchange_keeps_particles(&self, _w: &World) -> bool {
        true
    }
    fn tracer_resets(&self) -> Option<SharedResets> {
        Some(self.resets.clone())
    }
    fn init(&mut self, w: &mut World) -> Result<()> {
        match &mut self.marking {
            Marking::Region {
                region,
                region_span,
                ..
            } => {
                if w.region(region).is_none() {
                    return Err(InputError::at(
                        region_span.clone(),
                        format!("fix {}: region {region} no longer exists", self.header.id),
                    ));
                }
                Ok(())
            }
            Marking::Stream(s) => s.init(w),
        }
    }
    fn setup(&mut self, w: &mut World) {
        self.apply_resets(w);
    }
    fn initial_integrate(&mut self, w: &mut World) {
        self.apply_resets(w);
    }
    fn pre_exchange(&mut self, w: &mut World) -> Result<()> {
        self.apply_resets(w);
        if let Marking::Stream(s) = &mut self.marking {
            let group = self.header.group;
            self.nmarked += s.mark_new(w, self.col, group, &self.header.id);
        }
        Ok(())
    }
    fn end_of_step(&mut self, w: &mut World) {
        self.apply_resets(w);
        let Marking::Region {
            region,
            style,
            check_every,
            first_mark,
            ..
        } = &mut self.marking
        else {
            return;
        };
        if w.step % *check_every != 0
            || w.step < self.mark_step
            || *style == MarkerStyle::None
            || (*style == MarkerStyle::Dirac && !*first_mark)
        {
            return;
        }
        *first_mark = false;
        let Some(r) = w.regions.iter().find(|r| r.id == *region) else {
            return;
        };
        let p = &mut w.particles;
        let n = p.nlocal;
        let x = &p.x;
        let marker = &mut p.extra[self.col.0].data;
        let mut count = 0;
        for i in 0..n {
            if !is_marked(marker[i]) && r.contains(x[i]) {
                marker[i] = 1.0;
                count += 1;
            }
        }
        self.nmarked += count;
    }
    /// The particles marked since the scalar was last read; reading it starts again.
    fn scalar(&self, _w: &World) -> Option<f64> {
        let new = self.nmarked - self.nmarked_read.get();
        self.nmarked_read.set(self.nmarked);
        Some(new as f64)
    }
    fn per_particle(&self) -> Option<PerParticle> {
        Some(PerParticle::Column(self.col, 1))
    }
    /// The marker column goes into restart files by its name (the fix ID): a tracer
    /// defined again with this ID after `read_restart` takes it back.
    fn restart_state(&self, _w: &World) -> Option<Vec<f64>> {
        Some(vec![self.col.0 as f64])
    }
    fn remove(&mut self, w: &mut World) {
        w.particles
            .retire(self.col, format!("_unfixed_{}", self.header.id));
    }
}
