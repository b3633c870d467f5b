//! Restart commands: write_restart, read_restart (the format: [`crate::output::restart`]).

use crate::error::{InputError, Result};
use crate::output::files as output_files;
use crate::script::Args;
use crate::simulation::Simulation;

/// Write the current state to `pattern` (`*` becomes the step); returns the file name.
fn write_file(sim: &mut Simulation, pattern: &str) -> std::result::Result<String, String> {
    let name = pattern.replace('*', &sim.world.step.to_string());
    let bytes = crate::output::restart::write(sim)?;
    std::fs::write(&name, bytes).map_err(|e| format!("cannot write restart file {name}: {e}"))?;
    sim.log.line(&format!(
        "  wrote restart file {name}: {} particles at step {}",
        sim.world.particles.nlocal, sim.world.step
    ));
    Ok(name)
}

/// `write_restart FILE` (`*` in the name becomes the step).
pub fn write_restart(sim: &mut Simulation, args: &mut Args) -> Result<()> {
    super::require_box(sim, args, "write_restart")?;
    let fw = args.word("restart file name")?;
    args.finish()?;
    write_file(sim, &fw.text).map_err(|e| InputError::at(fw.span.clone(), e))?;
    Ok(())
}

/// The `restart` setting: every `every` steps, to `files[next]` (two files alternate).
#[derive(Clone, Debug)]
pub struct PeriodicRestart {
    /// Steps between files.
    pub every: i64,
    /// One file name (with `*` for the step) or two that alternate.
    pub files: Vec<String>,
    /// Which of two files comes next.
    pub next: usize,
}

impl PeriodicRestart {
    /// Whether a file is written at the end of `step`.
    pub fn due(&self, step: i64) -> bool {
        step % self.every == 0
    }
}

/// `restart 0` | `restart N FILE` | `restart N FILE1 FILE2` (the two files alternate).
pub fn restart(sim: &mut Simulation, args: &mut Args) -> Result<()> {
    let n = args.usize("restart interval N (0 = off)")?;
    if n == 0 {
        args.finish()?;
        sim.restart = None;
        return Ok(());
    }
    let mut files = vec![args.str("restart file name")?.to_string()];
    let mut words = vec![args.last()];
    if !args.is_done() {
        files.push(args.str("second restart file name")?.to_string());
        words.push(args.last());
    }
    if let Some(k) = args.peek() {
        return Err(InputError::at(
            k.span.clone(),
            format!(
                "restart keyword '{}' is not supported yet by granroast",
                k.text
            ),
        ));
    }
    let patterns = output_files::restart_files(&files);
    for (word, pattern) in words.iter().zip(&patterns) {
        output_files::claim(
            sim,
            output_files::Output::Restart,
            word,
            std::slice::from_ref(pattern),
        )?;
    }
    sim.restart = Some(PeriodicRestart {
        every: n as i64,
        files,
        next: 0,
    });
    Ok(())
}

/// Called at the end of each step: write the periodic restart file when due.
pub fn periodic_restart(sim: &mut Simulation) -> Result<()> {
    let Some(r) = sim.restart.clone() else {
        return Ok(());
    };
    if !r.due(sim.world.step) {
        return Ok(());
    }
    let mut file = r.files[r.next % r.files.len()].clone();
    if r.files.len() == 1 && !file.contains('*') {
        // as LAMMPS: a single name without '*' gets the step appended
        file = format!("{file}.*");
    }
    write_file(sim, &file).map_err(InputError::new)?;
    if let Some(r) = sim.restart.as_mut() {
        r.next = (r.next + 1) % r.files.len();
    }
    Ok(())
}

/// `read_restart FILE`: creates the box, the particles and the groups as they were.
pub fn read_restart(sim: &mut Simulation, args: &mut Args) -> Result<()> {
    let fw = args.word("restart file name")?;
    args.finish()?;
    if sim.world.domain.bounds.is_some() {
        return Err(InputError::at(
            args.line().words[0].span.clone(),
            "read_restart creates the simulation box, which already exists (use clear first)",
        ));
    }
    let data = std::fs::read(&fw.text).map_err(|e| {
        InputError::at(
            fw.span.clone(),
            format!("cannot read restart file {}: {e}", fw.text),
        )
    })?;
    let n = crate::output::restart::read(sim, &data)
        .map_err(|e| InputError::at(fw.span.clone(), format!("restart file {}: {e}", fw.text)))?;
    sim.log.line(&format!(
        "  read restart file {}: {n} particles at step {}",
        fw.text, sim.world.step
    ));
    Ok(())
}
