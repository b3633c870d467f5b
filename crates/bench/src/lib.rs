//! Set-up shared by the criterion benchmarks in `benches/kernels.rs`:
//! the settled 10648-sphere bed of `tests/data/bench/data.bed10k` with the
//! benchmark script `bench/in.bench_bed` (Hertz, tangential history,
//! gravity, five walls, heat conduction), read through the engine and made
//! ready by `run 0`.
//!
//! ```text
//! cargo bench -p granroast-bench                 # all kernels
//! cargo bench -p granroast-bench -- contact_pass # one group
//! ```

use granroast_engine::output::Log;
use granroast_engine::Simulation;

/// The benchmark input script (LIGGGHTS syntax), as in `bench/in.bench_bed`.
pub const SCRIPT: &str = include_str!("../../../bench/in.bench_bed");

/// Path of the 10k settled bed.
pub const BED10K: &str = concat!(
    env!("CARGO_MANIFEST_DIR"),
    "/../../tests/data/bench/data.bed10k"
);

/// The 10k bed set up with `threads` worker threads: materials built, the
/// neighbor list and contact history present, forces of the setup computed
/// (the state after `run 0`). Panics on an input error.
pub fn bed10k(threads: usize) -> Simulation {
    let mut sim = Simulation::new(threads, Log::capture());
    for v in [
        format!("variable datafile index {BED10K}"),
        "variable L index 0.0924".to_string(),
        "variable nsteps index 0".to_string(),
    ] {
        sim.command(&v).expect("variable");
    }
    sim.run_script("in.bench_bed", SCRIPT)
        .unwrap_or_else(|e| panic!("benchmark set-up failed: {e}"));
    // drop what run 0 printed; the log keeps capturing (a few lines per run)
    if let Some(c) = sim.log.captured.as_mut() {
        c.clear();
    }
    sim
}

/// Number of values of contact history per pair for the current pair style.
pub fn history_len(sim: &Simulation) -> usize {
    sim.world
        .pair
        .as_ref()
        .map(|p| p.model.history_len())
        .unwrap_or(0)
}

/// Rebuild the neighbor list of `sim` in place, as the run loop does
/// (ghosts are not touched: the bench bed has fixed boundaries and none).
pub fn rebuild_neighbor_list(sim: &mut Simulation) {
    let hl = history_len(sim);
    let w = &mut sim.world;
    w.neighbor.build(w.step, &w.particles, hl, &w.workers);
}

/// Clear forces and torques, then one contact pass (forces, torques, heat)
/// over the current pair list, with history updates as in a time step.
pub fn contact_pass(sim: &mut Simulation) {
    let w = &mut sim.world;
    for f in w.particles.f.iter_mut() {
        *f = [0.0; 3];
    }
    for t in w.particles.torque.iter_mut() {
        *t = [0.0; 3];
    }
    granroast_engine::contact_pass::compute(w, &mut sim.scratch, true);
}

/// Index of the first fix of style `style`.
pub fn fix_index(sim: &Simulation, style: &str) -> Option<usize> {
    sim.fixes.iter().position(|f| f.header().style == style)
}

/// Both halves of the nve/sphere step (initial and final integrate) of fix `k`.
pub fn nve_step(sim: &mut Simulation, k: usize) {
    let fix = &mut sim.fixes[k];
    fix.initial_integrate(&mut sim.world);
    fix.final_integrate(&mut sim.world);
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn bed_is_set_up() {
        let mut sim = bed10k(1);
        assert_eq!(sim.world.particles.nlocal, 10648);
        let pairs = sim.world.neighbor.list.pairs.len();
        assert!(pairs > 10000, "pair list has {pairs} pairs");
        rebuild_neighbor_list(&mut sim);
        assert_eq!(sim.world.neighbor.list.pairs.len(), pairs);
        contact_pass(&mut sim);
        let k = fix_index(&sim, "nve/sphere").expect("nve/sphere");
        nve_step(&mut sim, k);
        sim.command("run 2 pre no post no").unwrap();
        assert_eq!(sim.world.step, 2);
    }
}
