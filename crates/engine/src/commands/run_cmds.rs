//! Run commands: neighbor, neigh_modify, timestep, reset_timestep, run (with its
//! `start`, `stop` and `every`), fix, unfix, compute, uncompute, pair_style, pair_coeff.

use super::control_cmds::{run_commands, Flow, Host};
use crate::compute::{self, ComputeHeader};
use crate::contact::ContactModel;
use crate::error::{InputError, Result, Span};
use crate::fix::{self, FixHeader};
use crate::run::RunOptions;
use crate::script::cursor::Seen;
use crate::script::{Args, Word};
use crate::simulation::Simulation;
use crate::world::PairStyle;

/// `neighbor SKIN bin`.
pub fn neighbor(sim: &mut Simulation, args: &mut Args) -> Result<()> {
    let skin = args.f64_where("neighbor skin", ">= 0", |v| v >= 0.0)?;
    let style = args.word("neighbor style (bin)")?;
    match style.text.as_str() {
        "bin" => {}
        "nsq" | "multi" => {
            return Err(InputError::at(
                style.span.clone(),
                format!(
                    "neighbor style {} is not supported yet by granroast: use bin",
                    style.text
                ),
            ))
        }
        o => {
            return Err(InputError::at(
                style.span.clone(),
                format!("unknown neighbor style '{o}': expected bin"),
            ))
        }
    }
    args.finish()?;
    sim.world.neighbor.settings.skin = skin;
    sim.world.neighbor.force_rebuild = true;
    Ok(())
}

/// `neigh_modify delay D every E check yes|no [once no] [one N] [page N]`.
pub fn neigh_modify(sim: &mut Simulation, args: &mut Args) -> Result<()> {
    if args.is_done() {
        return Err(args.error_next("missing argument: expected a keyword (delay, every, check)"));
    }
    let s = &mut sim.world.neighbor.settings;
    let mut seen = Seen::new();
    while !args.is_done() {
        let at = args.position();
        match args.choice(
            "neigh_modify keyword",
            &[
                "delay", "every", "check", "once", "one", "page", "exclude", "binsize",
            ],
        )? {
            "delay" => s.delay = args.usize("delay")? as i64,
            "every" => s.every = args.positive("every")? as i64,
            "check" => s.check = args.yes_no("check")?,
            "once" => {
                if args.yes_no("once")? {
                    return Err(
                        args.error_last("neigh_modify once yes is not supported by granroast")
                    );
                }
            }
            // checked against each other when a run starts, as LIGGGHTS does (a script may
            // set them in either order): see run::init
            "one" => s.one = args.positive("one (neighbors of one particle)")?,
            "page" => s.page = args.positive("page (pairs of a page)")?,
            kw => {
                return Err(args.error_last(format!(
                    "neigh_modify {kw} is not supported yet by granroast"
                )))
            }
        }
        seen.given(args, at);
    }
    for text in seen.take_warnings() {
        sim.log.warn(&text);
    }
    Ok(())
}

/// `timestep DT`: the steps from now on are `DT` long; the time counts on from the
/// current step's ([`crate::world::TimeOrigin`]).
pub fn timestep(sim: &mut Simulation, args: &mut Args) -> Result<()> {
    let dt = args.f64_where("timestep", "positive", |v| v > 0.0)?;
    args.finish()?;
    sim.world.move_time_origin();
    sim.world.dt = dt;
    Ok(())
}

/// `reset_timestep N`. As in LIGGGHTS 3.8.0, the time is counted from the same origin
/// ([`crate::world::TimeOrigin`]), so it jumps with the step, except where that would
/// make it negative: then the time starts again at 0 at step `N`.
pub fn reset_timestep(sim: &mut Simulation, args: &mut Args) -> Result<()> {
    let n = args.i64("step")?;
    if n < 0 {
        return Err(args.error_last("the step must not be negative"));
    }
    args.finish()?;
    let old = sim.world.step;
    sim.world.step = n;
    for f in sim.fixes.iter_mut() {
        f.timestep_reset(&mut sim.world, old, n);
    }
    if sim.world.time() < 0.0 {
        sim.world.time_origin = crate::world::TimeOrigin { time: 0.0, step: n };
    }
    for d in &mut sim.dumps {
        d.last_step = None;
    }
    Ok(())
}

/// `run N [upto] [start S] [stop S] [pre yes|no] [post yes|no] [every M "cmd" ... | NULL]`.
///
/// As LAMMPS's `Run::command`: `every M` (the last keyword: every word after M is a
/// command) makes the run chunks of M steps (the last one shorter), each a run of its own
/// (`pre` as given after the first, the statistics with `post` as given before the last),
/// and runs the commands after each chunk, the last one included ([`run_commands`]).
/// `start` and `stop` are the begin and end step of the ramp functions (`ramp()`,
/// `vdisplace()`, `swiggle()`, `cwiggle()`), else each run (each chunk) is its own.
pub fn run(sim: &mut Simulation, args: &mut Args) -> Result<()> {
    let span = args.line().words[0].span.clone();
    let n = args.i64("number of steps")?;
    if n < 0 {
        return Err(args.error_last("the number of steps must not be negative"));
    }
    let nword = args.last().span.clone();
    let mut opts = RunOptions {
        steps: n,
        pre: true,
        post: true,
        ramp_steps: None,
    };
    let mut start: Option<(i64, Span)> = None;
    let mut stop: Option<(i64, Span)> = None;
    let mut every: Option<(i64, Vec<Word>)> = None;
    let mut seen = Seen::new();
    while !args.is_done() {
        let at = args.position();
        match args.choice(
            "run keyword",
            &["upto", "pre", "post", "start", "stop", "every"],
        )? {
            "upto" => {
                if n < sim.world.step {
                    return Err(args.error_last(format!(
                        "run {n} upto: the current step {} is already past it",
                        sim.world.step
                    )));
                }
                opts.steps = n - sim.world.step;
            }
            "pre" => opts.pre = args.yes_no("pre")?,
            "post" => opts.post = args.yes_no("post")?,
            kw @ ("start" | "stop") => {
                let v = args.i64(&format!("{kw} step"))?;
                if v < 0 {
                    return Err(args.error_last(format!("the {kw} step must not be negative")));
                }
                let bound = Some((v, args.last().span.clone()));
                if kw == "start" {
                    start = bound;
                } else {
                    stop = bound;
                }
            }
            _ => {
                let m = args.i64("every (steps of a chunk)")?;
                if m <= 0 {
                    return Err(args
                        .error_last(format!("every needs a positive number of steps, found {m}")));
                }
                let mut commands = Vec::new();
                while !args.is_done() {
                    commands.push(args.word("command")?.clone());
                }
                if commands.is_empty() {
                    return Err(args.error_next(
                        "missing argument: every M needs one or more commands in quotes, or NULL (every must be the last keyword of run)",
                    ));
                }
                if commands.len() == 1 && commands[0].text == "NULL" {
                    commands.clear();
                }
                every = Some((m, commands));
            }
        }
        seen.given(args, at);
    }
    for text in seen.take_warnings() {
        sim.log.warn(&text);
    }
    if sim.world.step.checked_add(opts.steps).is_none() {
        return Err(InputError::at(
            nword,
            format!(
                "{} steps from step {} would take the step counter past its largest value {}: run fewer steps or reset_timestep first",
                opts.steps,
                sim.world.step,
                i64::MAX
            ),
        ));
    }
    let end = sim.world.step + opts.steps;
    if let Some((s, at)) = &start {
        if *s > sim.world.step {
            return Err(InputError::at(
                at.clone(),
                format!(
                    "run start {s} is after the first step of this run ({}): start names the step where a series of runs began (LIGGGHTS: Run command start value is after start of run)",
                    sim.world.step
                ),
            ));
        }
    }
    if let Some((s, at)) = &stop {
        if *s < end {
            return Err(InputError::at(
                at.clone(),
                format!(
                    "run stop {s} is before the last step of this run ({end}): stop names the step where a series of runs ends (LIGGGHTS: Run command stop value is before end of run)"
                ),
            ));
        }
    }
    let bounds = RunBounds {
        start: start.map(|(s, _)| s),
        stop: stop.map(|(s, _)| s),
        at: span.clone(),
    };
    let Some((m, commands)) = every else {
        return run_chunk(sim, &opts, &bounds);
    };
    // the chunks, as LAMMPS: one at least (run 0 every M runs its commands once)
    let mut left = opts.steps;
    let mut first = true;
    let mut jumped = false;
    while left > 0 || first {
        let steps = left.min(m);
        let chunk = RunOptions {
            steps,
            pre: opts.pre || first,
            post: opts.post || left <= steps,
            ramp_steps: None,
        };
        let chunk_start = sim.world.step;
        run_chunk(sim, &chunk, &bounds)?;
        // after a jump to a label, LIGGGHTS skips the commands while it looks for the label
        if !commands.is_empty() && !jumped {
            // the commands see the chunk's begin and end steps (ramp() of LAMMPS's
            // update->beginstep, endstep, which stay set until the whole run is done)
            let steps_of_ramp = (
                bounds.start.unwrap_or(chunk_start),
                bounds.stop.unwrap_or(sim.world.step),
            );
            sim.thermo.run_steps = Some(steps_of_ramp);
            let flow = run_commands(sim, &commands, Host::RunEvery);
            sim.thermo.run_steps = None;
            match flow? {
                Flow::Quit => return Ok(()),
                Flow::JumpedToLabel => jumped = true,
                Flow::Done => {}
            }
        }
        left -= steps;
        first = false;
    }
    Ok(())
}

/// The `start` and `stop` of a run (None: those of each run or chunk itself).
struct RunBounds {
    start: Option<i64>,
    stop: Option<i64>,
    /// The `run` word, for errors.
    at: Span,
}

/// One run (or chunk of `run every`) with the begin and end steps of `bounds`.
fn run_chunk(sim: &mut Simulation, opts: &RunOptions, bounds: &RunBounds) -> Result<()> {
    let (first, last) = (sim.world.step, sim.world.step + opts.steps);
    let ramp_steps = (bounds.start.unwrap_or(first), bounds.stop.unwrap_or(last));
    let opts = RunOptions {
        ramp_steps: Some(ramp_steps),
        ..opts.clone()
    };
    crate::run::run(sim, &opts, &bounds.at)
}

/// `fix ID GROUP STYLE args...`.
pub fn fix(sim: &mut Simulation, args: &mut Args) -> Result<()> {
    super::require_box(sim, args, "fix")?;
    let idw = args.word("fix ID")?;
    super::check_id(idw, "fix ID")?;
    let gw = args.word("group ID")?;
    let sw = args.word("fix style")?;
    let group = sim.world.groups.require(&gw.text, &gw.span)?;
    let Some(create) = fix::find(&sw.text) else {
        let msg = if fix::NOT_YET.contains(&sw.text.as_str()) {
            format!(
                "fix style '{}' (LIGGGHTS) is not supported yet by granroast",
                sw.text
            )
        } else {
            let names: Vec<&str> = fix::STYLES.iter().map(|(n, _)| *n).collect();
            format!(
                "unknown fix style '{}': granroast has {}",
                sw.text,
                names.join(", ")
            )
        };
        return Err(InputError::at(sw.span.clone(), msg));
    };
    let header = FixHeader {
        id: idw.text.clone(),
        group_name: gw.text.clone(),
        group,
        style: sw.text.clone(),
    };
    // a fix with an existing ID replaces it (as LAMMPS) if the style is the same
    if let Some(k) = sim.fixes.iter().position(|f| f.header().id == idw.text) {
        if sim.fixes[k].header().style != sw.text {
            return Err(InputError::at(
                sw.span.clone(),
                format!(
                    "fix {} already exists with style {}: unfix it first or use another ID",
                    idw.text,
                    sim.fixes[k].header().style
                ),
            ));
        }
        let mut old = sim.fixes.remove(k);
        old.remove(&mut sim.world);
        let new = create(&mut sim.world, header, args)?;
        sim.fixes.insert(k, new);
    } else {
        let new = create(&mut sim.world, header, args)?;
        sim.fixes.push(new);
    }
    // a fix defined again after read_restart takes back its saved state
    let f = sim
        .fixes
        .iter_mut()
        .find(|f| f.header().id == idw.text)
        .expect("just added");
    let key = (f.header().id.clone(), f.header().style.clone());
    if let Some(state) = sim.world.restart_states.remove(&key) {
        f.restore_state(&mut sim.world, &state);
    }
    // what the fix reported when created (e.g. a distribution's table)
    for msg in std::mem::take(&mut sim.world.notes) {
        sim.log.line(&msg);
    }
    for msg in std::mem::take(&mut sim.world.warnings) {
        sim.log.warn(&msg);
    }
    Ok(())
}

/// `unfix ID`.
pub fn unfix(sim: &mut Simulation, args: &mut Args) -> Result<()> {
    let idw = args.word("fix ID")?;
    args.finish()?;
    let k = sim
        .fixes
        .iter()
        .position(|f| f.header().id == idw.text)
        .ok_or_else(|| {
            InputError::at(idw.span.clone(), format!("unknown fix ID '{}'", idw.text))
        })?;
    // the hidden helper fixes of compute pressure and stress/atom (which keep the contact
    // virial) go with their compute, not alone
    let helper = [
        ("pressure/virial", "_pressure_virial", "pressure"),
        ("stress/atom/virial", "_stress_atom_virial", "stress/atom"),
    ];
    let f = &sim.fixes[k];
    for (style, suffix, owner) in helper {
        let Some(cid) = idw.text.strip_suffix(suffix) else {
            continue;
        };
        if f.header().style == style
            && sim
                .computes
                .iter()
                .any(|c| c.header().id == cid && c.header().style == owner)
        {
            return Err(InputError::at(
                idw.span.clone(),
                format!(
                    "fix {} is the helper of compute {cid} ({owner}) that keeps its contact virial: it cannot be unfixed while the compute exists (uncompute {cid} instead)",
                    idw.text
                ),
            ));
        }
    }
    let mut f = sim.fixes.remove(k);
    f.remove(&mut sim.world);
    Ok(())
}

/// `compute ID GROUP STYLE args...`.
pub fn compute(sim: &mut Simulation, args: &mut Args) -> Result<()> {
    super::require_box(sim, args, "compute")?;
    let idw = args.word("compute ID")?;
    super::check_id(idw, "compute ID")?;
    let gw = args.word("group ID")?;
    let sw = args.word("compute style")?;
    let group = sim.world.groups.require(&gw.text, &gw.span)?;
    if sim.computes.iter().any(|c| c.header().id == idw.text) {
        return Err(InputError::at(
            idw.span.clone(),
            format!("compute {} already exists: uncompute it first", idw.text),
        ));
    }
    let Some(create) = compute::find(&sw.text) else {
        let msg = if compute::NOT_YET.contains(&sw.text.as_str()) {
            format!(
                "compute style '{}' (LIGGGHTS) is not supported yet by granroast",
                sw.text
            )
        } else {
            let names: Vec<&str> = compute::STYLES.iter().map(|(n, _)| *n).collect();
            format!(
                "unknown compute style '{}': granroast has {}",
                sw.text,
                names.join(", ")
            )
        };
        return Err(InputError::at(sw.span.clone(), msg));
    };
    let header = ComputeHeader {
        id: idw.text.clone(),
        group,
        style: sw.text.clone(),
    };
    let c = create(sim, header, args)?;
    sim.computes.push(c);
    Ok(())
}

/// `uncompute ID`.
pub fn uncompute(sim: &mut Simulation, args: &mut Args) -> Result<()> {
    let idw = args.word("compute ID")?;
    args.finish()?;
    let k = sim
        .computes
        .iter()
        .position(|c| c.header().id == idw.text)
        .ok_or_else(|| {
            InputError::at(
                idw.span.clone(),
                format!("unknown compute ID '{}'", idw.text),
            )
        })?;
    let mut c = sim.computes.remove(k);
    c.remove(&mut sim.world);
    Ok(())
}

/// `pair_style gran model ... tangential ... [rolling_friction ...] [cohesion ...]`.
pub fn pair_style(sim: &mut Simulation, args: &mut Args) -> Result<()> {
    let sw = args.word("pair style (gran)")?;
    match sw.text.as_str() {
        "gran" => {}
        "gran/hooke" | "gran/hooke/history" | "gran/hertz/history" => {
            return Err(InputError::at(
                sw.span.clone(),
                format!("pair style {} is the old LAMMPS syntax: use pair_style gran model hertz|hooke tangential history", sw.text),
            ))
        }
        "none" => {
            args.finish()?;
            sim.world.pair = None;
            return Ok(());
        }
        o => return Err(InputError::at(sw.span.clone(), format!("unknown pair style '{o}': expected gran"))),
    }
    let mut seen = Seen::new();
    let model = ContactModel::parse_with(args, &mut seen)?;
    args.finish()?;
    for text in seen.take_warnings() {
        sim.log.warn(&text);
    }
    sim.world.pair = Some(PairStyle {
        model,
        coeff_set: false,
        material: None,
    });
    sim.world.neighbor.force_rebuild = true;
    Ok(())
}

/// `pair_coeff * *` (materials come from fix property/global).
pub fn pair_coeff(sim: &mut Simulation, args: &mut Args) -> Result<()> {
    let name = args.line().words[0].span.clone();
    if sim.world.domain.bounds.is_none() {
        return Err(InputError::at(
            name,
            "pair_coeff before the simulation box exists: use create_box or read_data first",
        ));
    }
    let ntypes = sim.world.domain.ntypes;
    let Some(pair) = sim.world.pair.as_mut() else {
        return Err(InputError::at(
            name,
            "pair_coeff before pair_style: set pair_style gran model ... first",
        ));
    };
    for what in ["first atom type (*)", "second atom type (*)"] {
        let w = args.word(what)?;
        if w.text == "*" {
            continue;
        }
        match w.text.parse::<usize>() {
            Ok(t) if (1..=ntypes).contains(&t) => {}
            Ok(t) => {
                return Err(InputError::at(
                    w.span.clone(),
                    format!("atom type {t} is out of range: the box has {ntypes} atom type(s)"),
                ))
            }
            Err(_) => {
                return Err(InputError::at(
                    w.span.clone(),
                    format!("expected an atom type or * for {what}, found '{}'", w.text),
                ))
            }
        }
    }
    if let Some(w) = args.peek() {
        return Err(InputError::at(
            w.span.clone(),
            format!("unexpected extra argument '{}': pair gran takes its coefficients from fix property/global, so pair_coeff is just * *", w.text),
        ));
    }
    pair.coeff_set = true;
    Ok(())
}
