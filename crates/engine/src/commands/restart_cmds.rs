//! Restart commands: write_restart, read_restart (the format: [`crate::output::restart`]).

use crate::error::{InputError, Result};
use crate::script::Args;
use crate::simulation::Simulation;

/// `write_restart FILE` (`*` in the name becomes the step).
pub fn write_restart(sim: &mut Simulation, args: &mut Args) -> Result<()> {
    super::require_box(sim, args, "write_restart")?;
    let fw = args.word("restart file name")?;
    args.finish()?;
    let name = fw.text.replace('*', &sim.world.step.to_string());
    let bytes =
        crate::output::restart::write(sim).map_err(|e| InputError::at(fw.span.clone(), e))?;
    std::fs::write(&name, bytes).map_err(|e| {
        InputError::at(
            fw.span.clone(),
            format!("cannot write restart file {name}: {e}"),
        )
    })?;
    sim.log.line(&format!(
        "  wrote restart file {name}: {} particles at step {}",
        sim.world.particles.nlocal, sim.world.step
    ));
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
