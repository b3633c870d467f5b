//! The time step and the `run` command.
//!
//! Setup (once per run): check the settings, build materials, apply the
//! boundaries, build ghosts and the neighbor list, compute the forces, call
//! each fix's `setup`, write thermo and dumps for the current step.
//!
//! Each step (the order of LAMMPS/LIGGGHTS `Verlet`):
//!
//! 1. `step += 1`, fixes `initial_integrate` (nve/sphere: half kick, drift)
//! 2. neighbor decision: rebuild (wrap, lost particles, ghosts, bins, list)
//!    or refresh the ghosts from their owners
//! 3. clear forces and torques; the contact pass (forces, torques, heat) over
//!    the pair list; ghost contributions added back to their owners (the
//!    directional heat flux only on the steps something may read it, see
//!    `sum_dirflux`)
//! 4. fixes `post_force` (gravity, walls, freeze), in definition order, each right after
//!    the variables it reads were evaluated for it
//!    ([`Simulation::post_force_variables_for_fix`]: fix setforce's and addforce's
//!    `v_name` components; an error stops the run at this step)
//! 5. fixes `final_integrate` (second half kick, temperatures)
//! 6. fixes `end_of_step`, each right after what it asked the simulation to evaluate
//!    for it ([`Simulation::evaluate_for_fix`]: fix print's text, fix ave/time's
//!    values); such a step counts as an output step ([`output_due`])
//! 7. thermo and dumps when due (a thermo row first checks that the state is finite:
//!    [`crate::finite_check`]); a write that failed in the step (a dump, the screen,
//!    the log file: see [`crate::output::log`]) stops the run with an error at this step

use crate::contact::MaterialTable;
use crate::error::{InputError, Result, Span};
use crate::fix::range_forces::RangeForces;
use crate::fix::Hooks;
use crate::parallel::governor::Governor;
use crate::simulation::Simulation;
use crate::timing::Part;
use crate::world::LostPolicy;
use std::time::Instant;

/// Options of the `run` command.
#[derive(Clone, Debug)]
pub struct RunOptions {
    /// Number of steps to take.
    pub steps: i64,
    /// Run setup (`pre yes`).
    pub pre: bool,
    /// Print the statistics after the run (`post yes`).
    pub post: bool,
    /// The begin and end step of the ramp functions (`run start/stop`: `ramp()`,
    /// `vdisplace()`, `swiggle()`, `cwiggle()`); None: this run's first and last step.
    pub ramp_steps: Option<(i64, i64)>,
}

/// Check the settings and prepare a run.
fn init(sim: &mut Simulation, span: &Span) -> Result<()> {
    let w = &mut sim.world;
    if w.domain.bounds.is_none() {
        return Err(InputError::at(
            span.clone(),
            "run before the simulation box exists: use create_box or read_data first",
        ));
    }
    if let Some(pair) = w.pair.as_mut() {
        if !pair.coeff_set {
            return Err(InputError::at(
                span.clone(),
                "pair_style gran is set but pair_coeff * * is missing",
            ));
        }
        let ntypes = w.domain.ntypes;
        pair.material =
            Some(MaterialTable::build(&pair.model, &w.props, ntypes).map_err(|e| e.or_at(span))?);
        crate::contact::youngs_limits::check(
            &pair.model,
            &w.props,
            ntypes,
            w.units,
            w.youngs_allowed,
        )
        .map_err(|e| e.or_at(span))?;
    }
    let s = &w.neighbor.settings;
    if let Some(msg) = crate::neighbor::limit::page_error(s.one, s.page) {
        return Err(InputError::at(span.clone(), msg));
    }
    if let Some(msg) = s.delay_error() {
        return Err(InputError::at(span.clone(), msg));
    }
    let delay_warning = w.pair.as_ref().and(s.delay_warning());
    sim.world.gravities = sim
        .fixes
        .iter()
        .filter_map(|f| f.as_gravity().map(|g| g.group_and_acceleration().1))
        .collect();
    for f in sim.fixes.iter_mut() {
        f.init(&mut sim.world).map_err(|e| e.or_at(span))?;
    }
    warn_integrated_twice(sim);
    check_thermo_fix_steps(sim, span)?;
    check_dump_fix_steps(sim, span)?;
    if let Some(msg) = delay_warning {
        sim.log.warn(&msg);
    }
    for (i, t) in sim.world.particles.kind.iter().enumerate() {
        if *t == 0 || *t > sim.world.domain.ntypes {
            return Err(InputError::at(
                span.clone(),
                format!(
                    "particle {} has type {t}, but the box has {} atom type(s)",
                    sim.world.particles.tag[i], sim.world.domain.ntypes
                ),
            ));
        }
    }
    Ok(())
}

/// A thermo column `f_ID` or `f_ID[I]` of a fix whose values are up to date only every
/// [`Fix::global_freq`](crate::fix::Fix::global_freq) steps (fix ave/time) needs a thermo
/// interval that is a multiple of it, as LIGGGHTS checks at the start of a run ("Thermo
/// and fix not computed at compatible times"); `thermo 0` prints the first and last step
/// only and is not checked (nor by LIGGGHTS).
fn check_thermo_fix_steps(sim: &Simulation, span: &Span) -> Result<()> {
    let every = sim.thermo.every;
    if every <= 0 {
        return Ok(());
    }
    for k in &sim.thermo.keywords {
        if let Some((fix, freq)) = sim.unready_fix(k, every) {
            return Err(InputError::at(
                span.clone(),
                format!(
                    "thermo prints {k} every {every} steps, but fix {} ({}) has its values ready every {freq} steps only: make the thermo interval a multiple of {freq} (LIGGGHTS: Thermo and fix not computed at compatible times)",
                    fix.header().id,
                    fix.header().style
                ),
            ));
        }
    }
    Ok(())
}

/// A dump column `f_ID` or `f_ID[I]` of a fix whose per-particle values are complete only
/// every [`Fix::global_freq`](crate::fix::Fix::global_freq) steps (fix ave/atom: between
/// its outputs it holds partial sums) needs a dump interval that is a multiple of it, as
/// LIGGGHTS checks at the start of a run ("Dump custom and fix not computed at compatible
/// times").
fn check_dump_fix_steps(sim: &Simulation, span: &Span) -> Result<()> {
    for d in &sim.dumps {
        for k in &d.fields {
            if let Some((fix, freq)) = sim.unready_fix(k, d.every) {
                return Err(InputError::at(
                    span.clone(),
                    format!(
                        "dump {} writes {k} every {} steps, but fix {} ({}) has its values ready every {freq} steps only: make the dump interval a multiple of {freq} (LIGGGHTS: Dump custom and fix not computed at compatible times)",
                        d.id,
                        d.every,
                        fix.header().id,
                        fix.header().style
                    ),
                ));
            }
        }
    }
    Ok(())
}

/// Warn (as LAMMPS does) when particles are in the groups of more than one integrator
/// (nve, nve/limit, nve/noforce, nve/sphere; LIGGGHTS: "One or more atoms are time
/// integrated more than once"): each moves them, so they move twice as far a step.
fn warn_integrated_twice(sim: &mut Simulation) {
    let integrators: Vec<(u32, &str)> = sim
        .fixes
        .iter()
        .filter(|f| f.header().style.starts_with("nve"))
        .map(|f| (f.header().group, f.header().id.as_str()))
        .collect();
    if integrators.len() < 2 {
        return;
    }
    let p = &sim.world.particles;
    let twice = p.mask[..p.nlocal]
        .iter()
        .filter(|&&m| integrators.iter().filter(|(g, _)| m & g != 0).count() > 1)
        .count();
    if twice > 0 {
        let ids: Vec<&str> = integrators.iter().map(|(_, id)| *id).collect();
        let msg = format!(
            "{twice} particle(s) are integrated by more than one fix ({}): they are moved once by each",
            ids.join(", ")
        );
        sim.log.warn(&msg);
    }
}

/// Warn when the neighbor cutoff reaches across a periodic box (see
/// [`crate::neighbor::reach`]).
fn warn_cutoff_beyond_box(sim: &mut Simulation) {
    let w = &sim.world;
    let (skin, max_radius) = (w.neighbor.settings.skin, w.particles.max_radius());
    let cutoff = w.neighbor.cutoff(&w.particles);
    if let Some(msg) = crate::neighbor::reach::beyond_box(&w.domain, cutoff, max_radius, skin) {
        sim.log.warn(&msg);
    }
}

/// History values per pair needed by the current pair style.
fn hist_len(sim: &Simulation) -> usize {
    sim.world
        .pair
        .as_ref()
        .map(|p| p.model.history_len())
        .unwrap_or(0)
}

/// Rebuild: boundaries, lost particles, ghosts, neighbor list.
fn rebuild(sim: &mut Simulation) -> Result<()> {
    let t = Instant::now();
    let hl = hist_len(sim);
    let w = &mut sim.world;
    w.particles.clear_ghosts();
    let lost = w.domain.apply_boundaries(&mut w.particles);
    if lost.count > 0 {
        w.lost_total += lost.count;
        match w.lost_policy {
            LostPolicy::Error => {
                return Err(InputError::new(format!(
                    "{} particle(s) left the box through a fixed boundary at step {} (thermo_modify lost ignore or warn to go on)",
                    lost.count, w.step
                )))
            }
            LostPolicy::Warn => sim.log.warn(&format!("{} particle(s) lost at step {}", lost.count, w.step)),
            LostPolicy::Ignore => {}
        }
        for f in sim.fixes.iter_mut() {
            f.particles_changed(&mut sim.world);
        }
    }
    let w = &mut sim.world;
    let cutoff = w.neighbor.cutoff(&w.particles);
    if let Some(msg) = crate::neighbor::reach::ghosts_error(&w.domain, cutoff, w.particles.nlocal) {
        return Err(InputError::new(format!("at step {}: {msg}", w.step)));
    }
    let (sort, domain) = (w.spatial_sort, &w.domain);
    let order = |p: &mut crate::particles::Particles| {
        if sort {
            crate::neighbor::sort::spatial_sort(p, cutoff);
        }
        domain.make_ghosts(p, cutoff);
    };
    let step = w.step;
    // moving meshes: surface properties from the moved nodes, and the nodes noted
    w.meshes.rebuilt();
    if let Some(b) = w.domain.bounds.as_ref() {
        let checked = [0, 1, 2].map(|d| {
            w.domain.faces[d].iter().all(|f| {
                matches!(
                    f,
                    crate::domain::Face::Fixed | crate::domain::Face::Periodic
                )
            })
        });
        let left = w.meshes.left_the_box(b.lo, b.hi, checked, w.step);
        w.warnings.extend(left);
    }
    let built = w
        .neighbor
        .build_after(step, &mut w.particles, hl, &w.workers, order);
    w.timers.add(Part::Neighbor, t);
    built.map_err(|overflow| InputError::new(overflow.to_string()))
}

/// Clear forces, compute contacts, add ghost forces back. With `post_force`, the step's
/// `post_force` fixes too, in the pass's tasks when they can run there (see
/// [`crate::fix::range_forces`]), else one by one after it ([`post_force_fixes`]: only
/// its variables can fail).
fn forces(sim: &mut Simulation, update_history: bool, post_force: bool) -> Result<()> {
    let t = Instant::now();
    let w = &mut sim.world;
    // the contact pass clears the forces, torques and the heat columns it adds to; the
    // walls' heat transfer coefficient column is added to later, by the walls
    if let Some(col) = w.conduction.as_ref().and_then(|c| c.wall_data) {
        w.particles.values_mut(col).fill(0.0);
    }
    w.meshes.zero_loads();
    let plan = if post_force && sim.fuse_post_force {
        RangeForces::plan(&mut sim.fixes, w)
    } else {
        None
    };
    let fused = plan.map(|mut plan| {
        let walls =
            crate::contact_pass::compute_then(w, &mut sim.scratch, update_history, &mut plan);
        plan.put_back(w);
        walls
    });
    if fused.is_none() {
        crate::contact_pass::compute(&mut sim.world, &mut sim.scratch, update_history);
    }
    finish_forces(&mut sim.world, t);
    match fused {
        // the calling thread's share of the fixes counts as the walls' time
        Some(walls) => sim.world.timers.shift(Part::Pair, Part::Walls, walls),
        None if post_force => return post_force_fixes(sim),
        None => {}
    }
    Ok(())
}

/// What follows the contact pass in [`forces`]: the ghosts' contributions added to their
/// owners, the mean contact area (`store_contact_data`); the pass's time (since `t`).
fn finish_forces(w: &mut crate::world::World, t: Instant) {
    w.particles.reverse();
    // store_contact_data: contactAreaConduction is the mean area of the particle's contacts
    if let Some((count, area)) = w.conduction.as_ref().and_then(|c| c.contact_data) {
        let n = w.particles.nlocal;
        for i in 0..n {
            let c = w.particles.extra[count.0].data[i];
            if c > 0.0 {
                w.particles.extra[area.0].data[i] /= c;
            }
        }
    }
    w.timers.add(Part::Pair, t);
}

/// Whether this step's contact pass sums the directional heat flux: on the last step of a
/// run (and in the setup), and on every step when a command has named the column or
/// restart files are written during the run (they store it). Only commands given before
/// the run can read it during the run, so the other steps skip it: six additions per
/// conducting contact that nobody would see.
fn sum_dirflux(sim: &mut Simulation, last: bool) {
    let always = sim.names_dirflux || sim.restart.is_some();
    if let Some(c) = sim.world.conduction.as_mut() {
        c.sum_dirflux = always || last;
    }
}

/// The output of the step: the thermo row, dumps and restart files when due. An output
/// that fails, and a write to the screen or the log that failed during the step (see
/// [`Log::check`](crate::output::Log::check)), stop the run with an error naming the step.
fn output(sim: &mut Simulation, last: bool, first: bool) -> Result<()> {
    let t = Instant::now();
    let step = sim.world.step;
    let mut result = Ok(());
    if first || last || thermo_due(sim, step) {
        result = thermo_row(sim, step);
    }
    if result.is_ok() {
        result = write_dumps(sim, step);
    }
    if result.is_ok() && !first {
        result = crate::commands::periodic_restart(sim);
    }
    if result.is_ok() {
        result = sim.log.check().map_err(|e| at_step(step, e));
    }
    sim.world.timers.add(Part::Output, t);
    result
}

/// Print the thermo row of `step`, once the state is known to be made of numbers (see
/// [`crate::finite_check`]).
fn thermo_row(sim: &mut Simulation, step: i64) -> Result<()> {
    if let Some(msg) = crate::finite_check::first_bad_value(&sim.world) {
        return Err(at_step(step, msg));
    }
    let row = sim.thermo.row(sim).map_err(|e| at_step(step, e))?;
    sim.log.line(&row);
    if let Some(t) = sim.thermo_log.as_mut() {
        t.line(&row).map_err(|e| at_step(step, e))?;
    }
    Ok(())
}

/// Write the dumps due at `step`.
fn write_dumps(sim: &mut Simulation, step: i64) -> Result<()> {
    let mut dumps = std::mem::take(&mut sim.dumps);
    let result = dumps
        .iter_mut()
        .filter(|d| d.due(step))
        .try_for_each(|d| d.write(sim))
        .map_err(|e| at_step(step, e));
    sim.dumps = dumps;
    result
}

/// An error of the output at `step`.
fn at_step(step: i64, msg: impl std::fmt::Display) -> InputError {
    InputError::new(format!("step {step}: {msg}"))
}

/// The fixes' `initial_integrate` in definition order (passing over the fix at index
/// `skip`), each right after the equal-style variables it reads were evaluated for it
/// ([`Fix::initial_integrate_variables`](crate::fix::Fix::initial_integrate_variables):
/// fix move/mesh's variable styles; an error stops the run at this step).
fn initial_integrate_fixes(sim: &mut Simulation, skip: Option<usize>) -> Result<()> {
    for k in 0..sim.fixes.len() {
        if !sim.fixes[k].hooks().has(Hooks::INITIAL_INTEGRATE) || skip == Some(k) {
            continue;
        }
        let names = sim.fixes[k].initial_integrate_variables();
        if !names.is_empty() {
            let values = names
                .iter()
                .map(|name| {
                    sim.equal_value(name, 0).map_err(|e| {
                        let h = sim.fixes[k].header();
                        InputError::new(format!(
                            "fix {} {} at step {}: {}",
                            h.id, h.style, sim.world.step, e.message
                        ))
                    })
                })
                .collect::<Result<Vec<f64>>>()?;
            sim.fixes[k].initial_integrate_values(values);
        }
        let t = Instant::now();
        let fix = &mut sim.fixes[k];
        fix.initial_integrate(&mut sim.world);
        sim.world.timers.add(fix.part(), t);
    }
    Ok(())
}

/// Run the fixes' hook `f` (named `which`) in definition order, timing each under its
/// part, passing over the fix at index `skip`; fixes that do not use the hook are passed
/// over (and not timed: reading the clock for every fix and hook cost 2 % of a small
/// system's step).
fn hook_but(
    sim: &mut Simulation,
    which: Hooks,
    skip: Option<usize>,
    f: fn(&mut dyn crate::fix::Fix, &mut crate::world::World),
) {
    for (k, fix) in sim.fixes.iter_mut().enumerate() {
        if !fix.hooks().has(which) || skip == Some(k) {
            continue;
        }
        let t = Instant::now();
        f(fix.as_mut(), &mut sim.world);
        let part = fix.part();
        sim.world.timers.add(part, t);
    }
}

/// The fixes' `post_force` in definition order, primitive walls that follow each other
/// (fixes without the hook between them left aside) in one call: the same additions to
/// every particle in the same order, one call on the workers for all of them. A fix that
/// reads variables has them evaluated right before its call
/// ([`Simulation::post_force_variables_for_fix`]); their error stops here.
fn post_force_fixes(sim: &mut Simulation) -> Result<()> {
    let mut k = 0;
    while k < sim.fixes.len() {
        sim.post_force_variables_for_fix(k)?;
        let fixes = &mut sim.fixes;
        if !fixes[k].hooks().has(Hooks::POST_FORCE) {
            k += 1;
            continue;
        }
        let t = Instant::now();
        let mut end = k;
        while end < fixes.len()
            && (fixes[end].as_wall_gran().is_some() || !fixes[end].hooks().has(Hooks::POST_FORCE))
        {
            end += 1;
        }
        if end > k {
            let mut walls: crate::fix::wall_gran::PerWall<_> = fixes[k..end]
                .iter_mut()
                .filter_map(|f| f.as_wall_gran())
                .collect();
            crate::fix::wall_gran::apply_walls(&mut walls, &mut sim.world, true);
            sim.world.timers.add(Part::Walls, t);
            k = end;
        } else {
            let fix = &mut fixes[k];
            fix.post_force(&mut sim.world);
            sim.world.timers.add(fix.part(), t);
            k += 1;
        }
    }
    Ok(())
}

/// [`post_force_fixes`] for the unit tests, whose fixes read no variables (an error
/// there is a failed test).
#[cfg(test)]
pub(crate) fn post_force(sim: &mut Simulation) {
    post_force_fixes(sim).expect("the post_force fixes' variables");
}

/// The nve/sphere fix (its index; or fix nve, the same integrator without the rotation)
/// whose final half kick may be put off to the start of
/// the next step, to be done there in one sweep with the initial one
/// ([`NveSphere::both_kicks`](crate::fix::nve_sphere::NveSphere::both_kicks)), if the
/// run's fixes allow it: that fix is the only one with an initial_integrate hook besides
/// fixes that leave the motion alone (mesh movers: they run after the kicks), and
/// every fix with a final_integrate or end_of_step hook besides it leaves the motion
/// alone ([`Fix::leaves_motion_alone`](crate::fix::Fix::leaves_motion_alone)). Steps with
/// output due still do the final kick in its place (see [`output_due`]).
fn plan_kicks(sim: &mut Simulation) -> Option<usize> {
    if !sim.put_off_kicks {
        return None;
    }
    // (a mesh mover's initial_integrate touches no particle)
    let starts: Vec<usize> = (0..sim.fixes.len())
        .filter(|&k| {
            let f = &sim.fixes[k];
            f.hooks().has(Hooks::INITIAL_INTEGRATE) && !f.leaves_motion_alone()
        })
        .collect();
    let [nve] = starts[..] else {
        return None;
    };
    let fix = &mut sim.fixes[nve];
    if fix.as_nve_sphere().is_none() || !fix.hooks().has(Hooks::FINAL_INTEGRATE) {
        return None;
    }
    let late = |h: Hooks| h.has(Hooks::FINAL_INTEGRATE) || h.has(Hooks::END_OF_STEP);
    sim.fixes
        .iter()
        .enumerate()
        .filter(|&(k, f)| k != nve && late(f.hooks()))
        .all(|(_, f)| f.leaves_motion_alone())
        .then_some(nve)
}

/// Whether a run started now would put nve/sphere's final half kick off to the start of
/// the next step ([`plan_kicks`]; tests use it to know that they compare the two paths).
pub fn puts_off_kicks(sim: &mut Simulation) -> bool {
    plan_kicks(sim).is_some()
}

/// Whether the end of this step (the last of the run when `last`) writes or reads
/// anything: a thermo row, a dump or a restart file ([`output`] writes exactly these), or
/// a fix that asks to have something evaluated (fix print, fix ave/time: see
/// [`Fix::wants_evaluation`](crate::fix::Fix::wants_evaluation)) or reads the velocities
/// ([`Fix::reads_motion_at_end_of_step`](crate::fix::Fix::reads_motion_at_end_of_step)).
fn output_due(sim: &Simulation, last: bool) -> bool {
    let step = sim.world.step;
    last || thermo_due(sim, step)
        || sim.dumps.iter().any(|d| d.due(step))
        || sim.restart.as_ref().is_some_and(|r| r.due(step))
        || sim.fixes.iter().any(|f| {
            f.wants_evaluation(&sim.world, false).is_some()
                || f.reads_motion_at_end_of_step(&sim.world)
        })
}

/// Whether this step has a thermo row (besides the first and the last of a run).
fn thermo_due(sim: &Simulation, step: i64) -> bool {
    let every = sim.thermo.every;
    every > 0 && step % every == 0
}

/// The fixes' `end_of_step` in definition order, each after what it asked to have
/// evaluated ([`Simulation::evaluate_for_fix`]), timed under its part.
fn end_of_step(sim: &mut Simulation) -> Result<()> {
    for k in 0..sim.fixes.len() {
        if !sim.fixes[k].hooks().has(Hooks::END_OF_STEP) {
            continue;
        }
        let t = Instant::now();
        sim.evaluate_for_fix(k, false)?;
        let fix = &mut sim.fixes[k];
        fix.end_of_step(&mut sim.world);
        sim.world.timers.add(fix.part(), t);
    }
    Ok(())
}

/// Each fix's `setup`, then what it asks to have evaluated in the set-up (fix
/// ave/time's samples at the first step), in definition order.
fn setup_fixes(sim: &mut Simulation) -> Result<()> {
    for k in 0..sim.fixes.len() {
        // the setup of a post_force fix calls its post_force
        if sim.fixes[k].hooks().has(Hooks::POST_FORCE) {
            sim.post_force_variables_for_fix(k)?;
        }
        sim.fixes[k].setup(&mut sim.world);
        sim.evaluate_for_fix(k, true)?;
    }
    report(sim);
    Ok(())
}

/// What the fixes noted or warned about, on the screen and in the log.
fn report(sim: &mut Simulation) {
    for msg in std::mem::take(&mut sim.world.warnings) {
        sim.log.warn(&msg);
    }
    for msg in std::mem::take(&mut sim.world.notes) {
        sim.log.line(&msg);
    }
}

/// Fixes that add or delete particles, before the neighbor decision.
fn pre_exchange(sim: &mut Simulation) -> Result<()> {
    for k in 0..sim.fixes.len() {
        if sim.fixes[k].hooks().has(Hooks::PRE_EXCHANGE) {
            // particles may be added or changed: the displacement check is done again,
            // the pass clears every force and compares the radii and masses itself
            if !sim.fixes[k].pre_exchange_keeps_particles(&sim.world) {
                sim.world.neighbor.forget_check();
                sim.world.swept = None;
            }
            let t = Instant::now();
            sim.variable_for_fix(k)?;
            let fix = &mut sim.fixes[k];
            fix.pre_exchange(&mut sim.world)?;
            sim.world.timers.add(fix.part(), t);
        }
    }
    // what insertion reported, before the thermo line of this step
    for msg in std::mem::take(&mut sim.world.notes) {
        sim.log.line(&msg);
    }
    for msg in std::mem::take(&mut sim.world.warnings) {
        sim.log.warn(&msg);
    }
    Ok(())
}

/// The `run` command.
pub fn run(sim: &mut Simulation, opts: &RunOptions, span: &Span) -> Result<()> {
    let result = run_steps(sim, opts, span);
    sim.thermo.run_steps = None;
    // the commands between runs (and the next run's set-up) have all threads again
    let workers = &sim.world.workers;
    workers.set_active(workers.configured_threads());
    result
}

fn run_steps(sim: &mut Simulation, opts: &RunOptions, span: &Span) -> Result<()> {
    init(sim, span)?;
    // before the set-up inserts anything, as LIGGGHTS initialises its computes (which
    // `pre no` skips after the first run)
    if opts.pre || !sim.has_run {
        crate::compute::runs_start(sim);
    }
    // as LIGGGHTS: each run counts the time on from its first step, and the next
    // command from its last (this sets the rounding of `time`, and where
    // `reset_timestep N` makes it jump from)
    sim.world.move_time_origin();
    sim.world.timers.reset();
    let builds_before = sim.world.neighbor.builds;
    sim.world.neighbor.dangerous = 0;
    sim.thermo.run_start = Some(Instant::now());
    sim.thermo.run_first_step = sim.world.step;
    let own = (sim.world.step, sim.world.step + opts.steps);
    sim.thermo.run_steps = Some(opts.ramp_steps.unwrap_or(own));
    sim.log.line("Setting up run ...");
    // setup
    pre_exchange(sim).map_err(|e| e.or_at(span))?;
    warn_cutoff_beyond_box(sim);
    sim.world.neighbor.force_rebuild = true;
    rebuild(sim).map_err(|e| e.or_at(span))?;
    sum_dirflux(sim, true);
    forces(sim, false, false).map_err(|e| e.or_at(span))?;
    setup_fixes(sim).map_err(|e| e.or_at(span))?;
    let header = sim.thermo.header();
    sim.log.line(&header);
    if let Some(t) = sim.thermo_log.as_mut() {
        let step = sim.world.step;
        t.line(&header).map_err(|e| at_step(step, e).or_at(span))?;
    }
    output(sim, opts.steps == 0, true).map_err(|e| e.or_at(span))?;
    // the breakdown covers the loop only, like the loop time
    sim.world.timers.reset();
    let start = Instant::now();
    let natoms0 = sim.world.particles.nlocal;
    let kicks = plan_kicks(sim);
    // the fix `kicks` still owes the last step's final half kick
    let mut owed = false;
    let mut governor = Governor::new(sim.thread_policy, &sim.world.workers);
    for n in 0..opts.steps {
        governor.before_step(&sim.world.workers);
        let w = &mut sim.world;
        w.step += 1;
        match kicks {
            Some(k) if owed => {
                let t = Instant::now();
                let fix = &mut sim.fixes[k];
                if let Some(nve) = fix.as_nve_sphere() {
                    nve.both_kicks(&mut sim.world);
                }
                sim.world.timers.add(fix.part(), t);
                initial_integrate_fixes(sim, Some(k)).map_err(|e| e.or_at(span))?;
            }
            _ => initial_integrate_fixes(sim, None).map_err(|e| e.or_at(span))?,
        }
        pre_exchange(sim).map_err(|e| e.or_at(span))?;
        let step = sim.world.step;
        let p = &sim.world.particles;
        let (workers, ranges) = (&sim.world.workers, &sim.world.ranges);
        if sim.world.neighbor.decide(step, p, workers, ranges) {
            rebuild(sim).map_err(|e| e.or_at(span))?;
        } else {
            let t = Instant::now();
            sim.world.particles.forward();
            // a mesh that moved more than half the skin since the build: the next step
            // rebuilds (as LIGGGHTS's fix mesh asks for one)
            let w = &mut sim.world;
            if w.meshes.moved_too_far(w.neighbor.settings.skin) {
                w.neighbor.force_rebuild = true;
            }
            sim.world.timers.add(Part::Neighbor, t);
        }
        sum_dirflux(sim, n + 1 == opts.steps);
        forces(sim, true, true).map_err(|e| e.or_at(span))?;
        let last = n + 1 == opts.steps;
        owed = kicks.is_some() && !output_due(sim, last);
        let skip = kicks.filter(|_| owed);
        hook_but(sim, Hooks::FINAL_INTEGRATE, skip, |f, w| {
            f.final_integrate(w)
        });
        end_of_step(sim).map_err(|e| e.or_at(span))?;
        report(sim);
        output(sim, n + 1 == opts.steps, false).map_err(|e| e.or_at(span))?;
    }
    let loop_time = start.elapsed().as_secs_f64();
    sim.world.move_time_origin();

    sim.has_run = true;
    if opts.post {
        print_stats(sim, loop_time, opts.steps, natoms0, builds_before);
    }
    if let Some(warning) = governor.report(&sim.world.workers) {
        sim.log.warn(&warning);
    }
    sim.world.particles.clear_ghosts();
    sim.world.neighbor.force_rebuild = true;
    // what the log file still buffers (the statistics) is written, its errors reported
    let step = sim.world.step;
    sim.log.flush().map_err(|e| at_step(step, e).or_at(span))
}

fn print_stats(
    sim: &mut Simulation,
    loop_time: f64,
    steps: i64,
    natoms0: usize,
    builds_before: u64,
) {
    let w = &sim.world;
    let n = w.particles.nlocal;
    let mut lines = vec![format!(
        "Loop time of {} on 1 procs for {steps} steps with {n} atoms",
        crate::simulation::fmt_g6(loop_time)
    )];
    let rate = if loop_time > 0.0 {
        natoms0.max(n) as f64 * steps as f64 / loop_time
    } else {
        0.0
    };
    lines.push(format!(
        "Performance: {} particle-steps/s with {} thread(s)",
        crate::simulation::fmt_g6(rate),
        w.workers.configured_threads()
    ));
    lines.push(String::new());
    let parts = [
        ("Pair  ", Part::Pair),
        ("Neigh ", Part::Neighbor),
        ("Walls ", Part::Walls),
        ("Outpt ", Part::Output),
        ("Other ", Part::Other),
    ];
    let measured: f64 = parts[..4]
        .iter()
        .map(|(_, part)| w.timers.seconds(*part))
        .sum();
    for (name, part) in parts {
        // as LAMMPS, "Other" is what the named parts leave of the loop time
        let s = if part == Part::Other {
            (loop_time - measured).max(0.0)
        } else {
            w.timers.seconds(part)
        };
        let pct = if loop_time > 0.0 {
            100.0 * s / loop_time
        } else {
            0.0
        };
        lines.push(format!(
            "{name}time (%) = {} ({})",
            crate::simulation::fmt_g6(s),
            crate::simulation::fmt_g6(pct)
        ));
    }
    lines.push(String::new());
    lines.push(format!(
        "Neighbor list builds = {}",
        w.neighbor.builds - builds_before
    ));
    lines.push(format!("Dangerous builds = {}", w.neighbor.dangerous));
    lines.push(format!(
        "Pairs in the neighbor list = {}",
        w.neighbor.list.pairs.len()
    ));
    for l in lines {
        sim.log.line(&l);
    }
}
