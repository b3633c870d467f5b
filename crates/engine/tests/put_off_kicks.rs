//! nve/sphere's final half kick put off to the start of the next step and done there
//! in one sweep with the initial one (see `fix::nve_sphere`) gives the same bits as the
//! two kicks done in their places: the thermo rows (kinetic energy and the wall forces,
//! on the steps with output, where the kick is done in its place) and the whole state
//! after the run, on one thread and on two, with output every few steps, and with the
//! neighbor list rebuilt every few steps or when the displacement check (done by the
//! sweep on the way) finds a particle moved too far.

mod common;

/// The benchmark bed with the neighbor settings `neighbor`, thermo every 7.
fn bench_bed(neighbor: &str) -> String {
    common::bench_bed(
        neighbor,
        "thermo_style custom step ke f_ht f_floor[1] f_floor[3] f_wx0[1]\n\
         thermo_modify format float %.17g\nthermo 7",
    )
}

/// The thermo rows, state and builds after a script and its two runs.
type Run = (Vec<String>, Vec<u64>, Vec<String>);

/// The [`Run`] of `script`, with the kick put off or not.
fn run(script: &str, threads: usize, put_off: bool) -> Run {
    common::run_twice(script, threads, |sim| sim.put_off_kicks = put_off)
}

/// The runs with the kick put off and not, on one and two threads, give the same thermo
/// rows, state and neighbor builds; returns the builds of the first run.
fn same_bits(neighbor: &str) -> Vec<String> {
    same_bits_of(&bench_bed(neighbor), neighbor).remove(0).2
}

/// [`same_bits`] for the script `script` (`what`: its settings, for the messages);
/// returns the runs with the kick put off on one and on two threads.
fn same_bits_of(script: &str, what: &str) -> Vec<Run> {
    let (script, neighbor) = (script.to_string(), what);
    let mut put_off = Vec::new();
    for threads in [1, 2] {
        let (rows, bits, builds) = run(&script, threads, true);
        let (rows0, bits0, builds0) = run(&script, threads, false);
        // steps 0, 7, ..., 35, 40 and 40, 42, ..., 63
        assert_eq!(rows.len(), 7 + 5, "thermo rows: {rows:?}");
        assert_eq!(
            rows, rows0,
            "thermo rows on {threads} thread(s), {neighbor}"
        );
        assert!(
            bits == bits0,
            "the state after the runs on {threads} thread(s), {neighbor}"
        );
        assert_eq!(builds, builds0, "builds on {threads} thread(s), {neighbor}");
        put_off.push((rows, bits, builds));
    }
    put_off
}

/// The count `N` of the lines `Neighbor list builds = N` of the runs.
fn build_counts(builds: &[String]) -> Vec<u64> {
    builds
        .iter()
        .filter_map(|l| l.strip_prefix("Neighbor list builds = "))
        .map(|n| n.trim().parse().expect("a count"))
        .collect()
}

#[test]
fn the_put_off_kick_gives_the_bits_of_the_kicks_in_their_places() {
    // rebuilt every 9 steps, no check
    let builds = same_bits("neighbor 0.0008 bin\nneigh_modify delay 0 every 9 check no");
    assert_eq!(build_counts(&builds), [5, 3], "{builds:?}");
}

#[test]
fn the_displacement_check_on_the_way_rebuilds_when_the_check_would() {
    // a skin so thin that the bed's small motion crosses half of it every few steps
    let builds = same_bits("neighbor 0.000002 bin\nneigh_modify delay 0");
    let counts = build_counts(&builds);
    assert!(
        counts.len() == 2 && counts.iter().all(|&n| n > 2 && n < 20),
        "{builds:?}"
    );
}

#[test]
fn a_periodic_bed_with_ghosts_gives_the_same_bits() {
    // periodic in x and y, the side walls removed: ghost particles, whose forces the
    // pass still clears while the sweep has set the owned particles' to zero
    let script: String = bench_bed("neighbor 0.0008 bin\nneigh_modify delay 0 every 9 check no")
        .replace("boundary f f f", "boundary p p f")
        .replace(" f_wx0[1]", "")
        .lines()
        .filter(|l| !l.starts_with("fix wx") && !l.starts_with("fix wy"))
        .map(|l| format!("{l}\n"))
        .collect();
    assert!(script.contains("boundary p p f") && !script.contains("fix wx0"));
    let builds = same_bits_of(&script, "periodic").remove(0).2;
    assert_eq!(build_counts(&builds), [5, 3], "{builds:?}");
}

#[test]
fn a_sphere_of_another_size_or_mass_keeps_the_pass_off_the_equal_spheres_path() {
    // the sweep tells the pass whether every radius and mass is the first particle's: one
    // particle slightly larger (its mass follows), or only heavier, must be seen (with
    // the answer wrong, the pass would take every sphere for the first and the bits would
    // differ from those of the kicks in their places, where the pass looks itself)
    for set in [
        "set atom 5000 diameter 0.00401",
        "set atom 9000 mass 8.4e-5",
    ] {
        let script = format!(
            "{}{set}\n",
            bench_bed("neighbor 0.0008 bin\nneigh_modify delay 0 every 9 check no")
        );
        let builds = same_bits_of(&script, set).remove(0).2;
        assert_eq!(build_counts(&builds), [5, 3], "{builds:?}");
    }
}

/// The benchmark bed with `fix heat/gran/roasting` (endothermic, roasting above the initial
/// 290 K, the floor at 900 K) in place of the conduction fix, on the group of the particles
/// east of x = 0.02 m, with a heat source, another temperature and another density in parts
/// of the bed (so that a range that read another range's particles would be seen), the
/// fix's vector in the thermo rows; `extra`: more keywords of the fix.
fn roasting_bed(extra: &str) -> String {
    bench_bed("neighbor 0.0008 bin\nneigh_modify delay 0 every 9 check no")
        .replace(
            "fix ht all heat/gran/conduction initial_temperature 290",
            &format!(
                "fix rh all property/global roastHeat peratomtype -2.0e5\n\
                 fix rt all property/global roastTemp peratomtype 290\n\
                 region east block 0.02 INF INF INF INF INF units box\n\
                 region west block INF 0.05 INF INF INF INF units box\n\
                 region low block INF INF INF INF INF 0.03 units box\n\
                 group roasted region east\n\
                 fix ht roasted heat/gran/roasting initial_temperature 290{extra}\n\
                 set region west property/atom heatSource 0.02\n\
                 set region low property/atom Temp 291\n\
                 set region west density 2600"
            ),
        )
        .replace("temperature 600", "temperature 900")
        .replace(
            "thermo_style custom step ke f_ht",
            "thermo_style custom step ke f_ht f_ht[2] f_ht[4] f_ht[5]",
        )
}

/// Whether a run of `script` would put the kick off.
fn puts_off(script: &str) -> bool {
    let mut sim = granroast_engine::Simulation::new(1, granroast_engine::output::Log::capture());
    sim.run_script("in.test", script).expect("the script runs");
    granroast_engine::run::puts_off_kicks(&mut sim)
}

/// The roasting bed `script` puts the kick off, with the same bits as the kicks in their
/// places, and the same bits on one, two and three threads; its particles reacted, with
/// the reaction heat of the sign `released` (the fix's sums by blocks).
fn roasting_same_bits(script: &str, released: f64) {
    assert!(script.contains("heat/gran/roasting") && script.contains("f_ht[5]"));
    assert!(
        puts_off(script),
        "heat/gran/roasting leaves the motion alone"
    );
    // the put-off runs on one and two threads, and one on three
    let mut runs = same_bits_of(script, "roasting");
    runs.push(run(script, 3, true));
    let (rows, bits, builds) = &runs[0];
    assert_eq!(build_counts(builds), [5, 3], "{builds:?}");
    let last: Vec<f64> = rows[rows.len() - 1]
        .split_whitespace()
        .map(|w| w.parse().expect("a number"))
        .collect();
    // roasted mass, reaction heat
    assert!(last[3] > 0.0 && last[4] * released > 0.0, "{last:?}");
    for (threads, (rows_t, bits_t, _)) in [2, 3].into_iter().zip(&runs[1..]) {
        assert_eq!(rows, rows_t, "thermo rows on {threads} threads");
        assert!(bits == bits_t, "the state on {threads} threads");
    }
}

#[test]
fn a_roasting_bed_puts_the_kick_off_with_the_same_bits_on_any_thread_count() {
    // endothermic: the block update without branches
    roasting_same_bits(&roasting_bed(""), -1.0);
    // exothermic, with a time scale: roast_step particle by particle
    let exothermic = roasting_bed(" time_scale 0.05").replace(
        "roastHeat peratomtype -2.0e5",
        "roastHeat peratomtype 1.2e5",
    );
    roasting_same_bits(&exothermic, 1.0);
}

#[test]
fn a_roasting_fix_that_deletes_particles_keeps_the_kicks_in_their_places() {
    assert!(!puts_off(&roasting_bed(" delete_below 0.0001")));
}

/// The massflow/mesh deletion case of tests/data/liggghts/massflow_mesh (`in.delete`:
/// particles falling through a plate, three counters, one deleting what it counts) for
/// `steps` steps, from the repository's data, without its dump and file, with heat
/// conduction (the state compared holds the temperatures).
fn massflow_delete(steps: u32) -> String {
    let dir = common::data("tests/data/liggghts/massflow_mesh");
    let script = std::fs::read_to_string(format!("{dir}/in.delete")).expect("in.delete");
    let script: String = script
        .lines()
        .filter(|l| !l.starts_with("dump") && !l.starts_with("run"))
        .map(|l| format!("{l}\n"))
        .collect();
    let script = script
        .replace(
            "read_data data.plate",
            &format!("read_data {dir}/data.plate"),
        )
        .replace("file plate.stl", &format!("file {dir}/plate.stl"))
        .replace(" file flow.md", "")
        .replace("thermo 250", "thermo 7")
        .replace(
            "fix integr all nve/sphere",
            "fix ftco all property/global thermalConductivity peratomtype 20 20\n\
             fix ftca all property/global thermalCapacity peratomtype 900 900\n\
             fix ht all heat/gran/conduction initial_temperature 290\n\
             fix integr all nve/sphere",
        );
    format!("{script}run {steps}\n")
}

#[test]
fn massflow_mesh_puts_the_kick_off_with_the_same_bits_through_its_deletions() {
    // the counters read positions only: the kick is put off past them
    let script = massflow_delete(4700);
    assert!(puts_off(&script), "massflow/mesh leaves the motion alone");
    // the two deletions in the first run (LIGGGHTS' log: at steps 4251-4500 and
    // 4501-4750), the lists and sweeps kept on the other steps, then two more runs
    for threads in [1, 2] {
        let (rows, bits, builds) = run(&script, threads, true);
        let (rows0, bits0, builds0) = run(&script, threads, false);
        assert_eq!(rows, rows0, "thermo rows on {threads} thread(s)");
        assert!(bits == bits0, "the state on {threads} thread(s)");
        assert_eq!(builds, builds0, "builds on {threads} thread(s)");
        let atoms = |row: &String| -> u64 {
            let w: Vec<&str> = row.split_whitespace().collect();
            w[1].parse().expect("the atoms column")
        };
        let (start, end) = (&rows[0], rows.last().expect("rows"));
        assert!(atoms(start) > atoms(end), "deletions: {start} .. {end}");
    }
}

#[test]
fn check_timestep_gran_puts_the_kick_off_and_has_it_in_place_at_its_checks() {
    // checks every 5 steps, thermo every 7: the checks of steps 5, 10, ... read the
    // velocities of steps without output, so the kick must be in its place there (with
    // it put off the velocities would lack half a kick, and the Hertz ratio in the
    // thermo rows after would differ)
    let script = bench_bed("neighbor 0.0008 bin\nneigh_modify delay 0 every 9 check no")
        .replace(
            "fix integr all nve/sphere",
            "fix integr all nve/sphere\nfix ts all check/timestep/gran 5 0.9 0.9",
        )
        .replace("f_wx0[1]", "f_wx0[1] f_ts[2] f_ts[3]");
    assert!(script.contains("f_ts[2]"), "{script}");
    assert!(
        puts_off(&script),
        "check/timestep/gran leaves the motion alone"
    );
    let builds = same_bits_of(&script, "check/timestep/gran").remove(0).2;
    assert_eq!(build_counts(&builds), [5, 3], "{builds:?}");
}
