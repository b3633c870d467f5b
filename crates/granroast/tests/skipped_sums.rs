//! The contact pass leaves out the directional heat flux on the steps nothing can read it
//! (no command before the run names `directionalHeatFlux`): what a run leaves behind is
//! still the same. The restart file written after a run stores every per-particle column,
//! the directional flux included; it is the same to the byte whether a dump named the
//! column during the run (every step summed it) or nothing did (only the last step did),
//! and a command after the run reads the last step's values.

mod common;
use common::*;

fn run_bed(dir: &std::path::Path, script: &str, name: &str) -> Vec<u8> {
    std::fs::write(dir.join(name), script).unwrap();
    run_bench_bed(dir, name, "30", &["-screen", "none"]);
    std::fs::read(dir.join(format!("{name}.restart"))).unwrap()
}

#[test]
fn restart_after_a_run_is_the_same_whether_or_not_the_directional_flux_was_read() {
    let dir = copy_case("bench");
    let bench = std::fs::read_to_string(dir.path().join("in.bench_bed")).unwrap();
    assert!(!bench.contains("directionalHeatFlux"));
    // after the run (even with the step count reset) the last step's flux can be read
    let unread = bench.replace(
        "run ${nsteps}",
        "run ${nsteps}\nwrite_restart in.unread.restart\nreset_timestep 0\n\
         write_dump all custom dump.after id f_directionalHeatFlux[1] f_directionalHeatFlux[3]",
    );
    let read = bench.replace(
        "run ${nsteps}",
        "dump d all custom 7 dump.read id f_directionalHeatFlux[1] f_directionalHeatFlux[3]\n\
         run ${nsteps}\nwrite_restart in.read.restart",
    );
    let a = run_bed(dir.path(), &unread, "in.unread");
    let b = run_bed(dir.path(), &read, "in.read");
    assert!(a.len() > 100_000, "restart of {} bytes", a.len());
    assert!(a == b, "the restart files differ");
    // the dump saw non-zero directional flux on its steps (7, 14, ...): the column was summed
    let dump = read_dump(&dir.path().join("dump.read"));
    let snap = &dump[&28];
    let nonzero = snap
        .rows
        .iter()
        .filter(|r| r[1] != 0.0 || r[2] != 0.0)
        .count();
    assert!(nonzero > 1000, "{nonzero} particles with directional flux");
    let after = read_dump(&dir.path().join("dump.after"));
    let nonzero = after[&0]
        .rows
        .iter()
        .filter(|r| r[1] != 0.0 || r[2] != 0.0)
        .count();
    assert!(
        nonzero > 1000,
        "after the run: {nonzero} particles with directional flux"
    );
}
