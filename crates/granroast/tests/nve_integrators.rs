//! `fix nve`, `fix nve/limit` and `fix nve/noforce` against LIGGGHTS 3.8.0
//! (tests/data/liggghts/nve_integrators, see its README row): 36 spheres of two materials
//! with Hertz contacts, gravity and five plane walls, every third sphere spinning, each
//! script split into several runs.
//!
//! * `in.nve`: nve on spheres 1-30 (31-36 in no integrator's group); omega never changes.
//! * `in.limit`: a start overlapping in pairs settled by nve/limit absolute on all (two
//!   runs), then nve/limit radius_ratio on 1-24 beside nve/sphere on 25-36; thermo prints
//!   the fix's count of capped half kicks. `in.packed`: the same on a start where every
//!   neighbour overlaps.
//! * `in.noforce`: nve/noforce moves spheres 1-4 at the velocity set for them through the
//!   others (nve/sphere); their forces are computed but not applied.
//!
//! `in.nve`, `in.noforce` and `in.limit` turn atom sorting off (`atom_modify sort 0 0`:
//! both programs keep the data file's order and add the contact forces in the same
//! order): their dumps are LIGGGHTS's to the bit over the whole run. `in.packed` keeps
//! the default sorting, and there granroast adds some particles' contact forces in
//! another order from step 0 (1 ulp): its dump agrees to 1e-9 relative over the whole
//! run (LIGGGHTS agrees with itself to 1e-9 over the whole run under a change of skin,
//! 0.001 to 0.002). The thermo counts of capped half kicks are LIGGGHTS's exactly, the
//! kinetic energy to 1e-12 relative. Every dump has the same bits on one thread and on
//! two. Also: fix nve takes part in nve/sphere's put-off kicks with the same
//! bits, two integrators on one particle warn, and bad lines are errors at their word.

mod common;
use common::*;
use granroast_engine::output::Log;
use granroast_engine::Simulation;

/// Run `script` of the nve_integrators case on `threads` threads; the dump text and the
/// screen output.
fn run_case(script: &str, threads: &str) -> (String, String) {
    let dir = copy_case("liggghts/nve_integrators");
    let out = granroast_ok(
        dir.path(),
        &[
            "-in", script, "-var", "skin", "0.001", "-threads", threads, "-log", "none",
        ],
    );
    let dump = std::fs::read_to_string(dir.path().join("dump.ref")).expect("dump.ref");
    (dump, out)
}

/// Run `script` on one and on two threads: the dump must be the reference dump `dump` to
/// `tol` relative (0: to the bit, as text too), the same bits on both. The screen output
/// of the one-thread run, and the reference snapshots.
fn matches_liggghts(script: &str, dump: &str, tol: f64) -> (String, Vec<Snapshot>) {
    let (one, out) = run_case(script, "1");
    let (two, _) = run_case(script, "2");
    let case = data_dir().join("liggghts/nve_integrators");
    let dir = tempfile::tempdir().expect("temp dir");
    let ours = dir.path().join("dump.ours");
    std::fs::write(&ours, &one).expect("write dump");
    let worst = compare_dumps(&case.join(dump), &ours, tol, None, &[], tol);
    eprintln!("{script}: worst relative difference {worst:.3e}");
    if tol == 0.0 {
        let want = std::fs::read_to_string(case.join(dump)).expect("reference dump");
        assert!(
            one == want,
            "{script}: the dump text differs from LIGGGHTS'"
        );
    }
    assert!(one == two, "{script}: two threads give other bits than one");
    let snapshots = read_dump(&case.join(dump)).into_values().collect();
    (out, snapshots)
}

/// Thermo rows (every word a number, the first an integer step) of a log or screen.
fn rows(text: &str) -> Vec<Vec<f64>> {
    text.lines()
        .filter(|l| {
            l.split_whitespace()
                .next()
                .is_some_and(|w| w.parse::<i64>().is_ok())
        })
        .filter_map(|l| l.split_whitespace().map(|w| w.parse().ok()).collect())
        .filter(|r: &Vec<f64>| r.len() == 4)
        .collect()
}

/// Column `name` of particle `i` (0-based, sorted by id) in `s`.
fn value(s: &Snapshot, i: usize, name: &str) -> f64 {
    let c = s.cols.iter().position(|c| c == name).expect("column");
    s.rows[i][c]
}

#[test]
fn nve_moves_without_turning_as_liggghts() {
    let (_, snaps) = matches_liggghts("in.nve", "dump.nve", 0.0);
    assert_eq!(snaps.len(), 11);
    let (first, last) = (&snaps[0], &snaps[10]);
    for i in 0..36 {
        // no rotation update: the spinning spheres keep their omega through every contact
        for w in ["omegax", "omegay", "omegaz"] {
            assert_eq!(value(first, i, w), value(last, i, w));
        }
        // spheres 31-36 are in no integrator's group: they stay where they are
        let moved = value(first, i, "z") != value(last, i, "z");
        assert_eq!(moved, i < 30, "sphere {}", i + 1);
    }
    assert!((0..36).any(|i| value(first, i, "omegaz") != 0.0));
}

#[test]
fn nve_limit_caps_and_counts_as_liggghts() {
    limit_case("limit", 0.0);
}

#[test]
fn nve_limit_settles_a_pack_as_liggghts() {
    limit_case("packed", 1e-9);
}

/// The nve/limit case `in.<case>`: its dump (to `tol`) and thermo counts against
/// LIGGGHTS's.
fn limit_case(case: &str, tol: f64) {
    let (out, _) = matches_liggghts(&format!("in.{case}"), &format!("dump.{case}"), tol);
    let log = data_dir().join(format!("liggghts/nve_integrators/log.{case}"));
    let log = std::fs::read_to_string(log).expect("log");
    let (want, got) = (rows(&log), rows(&out));
    // runs of 300, 200 and 500 steps, thermo every 20
    assert_eq!(want.len(), 16 + 11 + 26, "{want:?}");
    assert_eq!(want.len(), got.len(), "{out}");
    for (a, b) in want.iter().zip(&got) {
        assert_eq!(a[..2], b[..2], "step and atoms");
        assert!((a[2] - b[2]).abs() <= 1e-12 * a[2].abs(), "ke at {}", a[0]);
        assert_eq!(
            a[3], b[3],
            "the count of capped half kicks at step {}",
            a[0]
        );
    }
    // each run starts counting from zero; the cap bit in both styles
    for start in [0, 16, 27] {
        assert_eq!(want[start][3], 0.0);
        assert!(want[start + 1][3] > 0.0);
    }
}

#[test]
fn nve_noforce_drifts_as_liggghts() {
    let (_, snaps) = matches_liggghts("in.noforce", "dump.noforce", 0.0);
    // the pushers keep the velocity set for them while they push (forces not applied)
    let last = &snaps[snaps.len() - 1];
    let pushed = (0..4).any(|i| value(last, i, "fx") != 0.0);
    assert!(pushed);
    for s in &snaps {
        for i in 0..4 {
            assert_eq!([value(s, i, "vx"), value(s, i, "vy")], [0.0, 0.12]);
        }
    }
}

/// `script` of the case, for an in-process run: the data file by its full path, the skin
/// given, without dumps.
fn in_process_script(script: &str) -> String {
    let case = data_dir().join("liggghts/nve_integrators");
    let text = std::fs::read_to_string(case.join(script)).expect("script");
    text.lines()
        .filter(|l| !l.starts_with("dump"))
        .map(|l| match l.strip_prefix("read_data ") {
            Some(file) => format!("read_data {}", case.join(file).display()),
            None => l.replace("${skin}", "0.001"),
        })
        .collect::<Vec<_>>()
        .join("\n")
}

/// Position, velocity, angular velocity and force of every particle after `script`, as
/// bits, on `threads` threads with nve/sphere's put-off kicks allowed or not; and whether
/// the last run could put them off.
fn state_after(script: &str, threads: usize, put_off: bool) -> (Vec<u64>, bool) {
    let mut sim = Simulation::new(threads, Log::capture());
    sim.put_off_kicks = put_off;
    sim.run_script("in.test", &in_process_script(script))
        .expect("the script runs");
    let p = &sim.world.particles;
    let n = p.nlocal;
    let bits = [&p.x, &p.v, &p.omega, &p.f]
        .iter()
        .flat_map(|col| col[..n].iter().flatten().map(|x| x.to_bits()))
        .collect();
    let puts_off = granroast_engine::run::puts_off_kicks(&mut sim);
    (bits, puts_off)
}

#[test]
fn fix_nve_puts_its_kick_off_with_the_same_bits() {
    for threads in [1, 2] {
        let (put_off, planned) = state_after("in.nve", threads, true);
        let (in_place, _) = state_after("in.nve", threads, false);
        assert!(planned, "fix nve alone takes part in the put-off kicks");
        assert!(put_off == in_place, "{threads} thread(s)");
    }
    // nve/limit (with nve/sphere) and nve/noforce (with nve/sphere): the plain order
    assert!(!state_after("in.limit", 1, true).1);
    assert!(!state_after("in.noforce", 1, true).1);
}

#[test]
fn two_integrators_on_one_particle_warn() {
    let dir = tempfile::tempdir().expect("temp dir");
    std::fs::write(dir.path().join("data.two"), DATA_TWO).expect("write data");
    let script = format!(
        "{}read_data data.two\nneighbor 0.002 bin\n{}\ngroup one id 1\n\
         fix lim one nve/limit absolute 1e-4\nfix push all nve/noforce\nrun 5\n",
        settings!(),
        MATERIALS_TWO
    );
    std::fs::write(dir.path().join("in.x"), script).expect("write script");
    let out = granroast_ok(dir.path(), &["-in", "in.x", "-log", "none"]);
    assert!(
        out.contains(
            "WARNING: 2 particle(s) are integrated by more than one fix (integr, lim, push)"
        ),
        "{out}"
    );
}

#[test]
fn bad_lines_are_errors_at_their_word() {
    let head = format!(
        "{}read_data data.two\n{}\n",
        settings!(),
        MATERIALS_TWO.replace("fix integr all nve/sphere", "")
    );
    let cases: Vec<(String, &str)> = [
        ("fix a all nve ⟦extra⟧", "unexpected extra argument 'extra'"),
        ("fix a all nve/noforce ⟦1⟧", "unexpected extra argument '1'"),
        (
            "fix a all nve/limit ⟦⟧",
            "missing argument: expected limit style",
        ),
        (
            "fix a all nve/limit ⟦0.001⟧",
            "takes the limit style before xmax",
        ),
        (
            "fix a all nve/limit ⟦relative⟧ 0.1",
            "unknown limit style 'relative'",
        ),
        (
            "fix a all nve/limit absolute ⟦⟧",
            "missing argument: expected xmax",
        ),
        (
            "fix a all nve/limit absolute ⟦-0.1⟧",
            "xmax must be 0 or positive",
        ),
        ("fix a all nve/limit radius_ratio ⟦abc⟧", "xmax"),
        (
            "fix a all nve/limit absolute 0.1 ⟦2⟧",
            "unexpected extra argument '2'",
        ),
    ]
    .into_iter()
    .map(|(line, msg)| (format!("{head}{line}\nrun 1\n"), msg))
    .collect();
    check_all_at_once(&cases, |(script, msg)| {
        marked_error(script, msg).map(|e| format!("{script}\n{e}"))
    });
}

/// `thermo_modify norm yes` divides the count (a sum over particles, extensive in
/// LIGGGHTS) and the kinetic energy by the number of particles, 36 here.
#[test]
fn nve_limit_count_is_divided_by_the_particles_under_norm_yes() {
    let dir = copy_case("liggghts/nve_integrators");
    let script = std::fs::read_to_string(dir.path().join("in.limit")).expect("in.limit");
    std::fs::write(
        dir.path().join("in.norm"),
        script.replace("norm no", "norm yes"),
    )
    .expect("write in.norm");
    let out = granroast_ok(
        dir.path(),
        &["-in", "in.norm", "-var", "skin", "0.001", "-log", "none"],
    );
    let log = data_dir().join("liggghts/nve_integrators/log.limit");
    let want = rows(&std::fs::read_to_string(log).expect("log"));
    let got = rows(&out);
    assert_eq!(want.len(), got.len(), "{out}");
    for (a, b) in want.iter().zip(&got) {
        // printed with %.16g: to its last digit
        let want = a[3] / 36.0;
        assert!(
            (b[3] - want).abs() <= 1e-15 * want.abs(),
            "the count at step {}: {} {want}",
            a[0],
            b[3]
        );
    }
    assert!(got.iter().any(|r| r[3].fract() != 0.0));
}
