//! The tracer styles against LIGGGHTS 3.8.0 (tests/data/liggghts/tracers): fix
//! property/atom/tracer (heaviside and dirac), property/atom/tracer/stream (two tracers on
//! one insert/stream, once and every), property/atom/regiontracer/time (two regions) and
//! compute nparticles/tracer/region (reset_marker yes and no), their dumps and thermo
//! columns to the bit, on 1 and 2 threads; a restart in the middle; errors at their words.

mod common;
use common::*;
use std::path::Path;

/// The thermo blocks of `ours` (a screen output) must equal those of LIGGGHTS's log
/// `reference` (in `dir`), number for number.
fn same_thermo(dir: &Path, reference: &str, ours: &str) {
    let a = thermo_blocks(&read_text(dir, reference));
    let b = thermo_blocks(ours);
    assert!(!a.is_empty() && a.iter().all(|blk| !blk.is_empty()));
    assert_eq!(a, b, "thermo differs from {reference}");
}

/// Run `script` in `dir` on `threads` threads; its screen output.
fn run(dir: &Path, script: &str, threads: &str) -> String {
    granroast_ok(dir, &["-in", script, "-log", "none", "-threads", threads])
}

#[test]
fn region_tracers_counts_and_residence_times_match_liggghts() {
    let case = copy_case("liggghts/tracers");
    let dir = case.path();
    for threads in ["1", "2"] {
        let out = run(dir, "in.region", threads);
        compare_dumps(
            &dir.join("dump.region"),
            &dir.join("dump.ref"),
            0.0,
            None,
            &[],
            0.0,
        );
        same_thermo(dir, "log.region", &out);
    }
}

#[test]
fn a_restart_keeps_markers_residence_times_and_region_bits() {
    let case = copy_case("liggghts/tracers");
    let dir = case.path();
    run(dir, "in.restart1", "1");
    let out = run(dir, "in.restart2", "2");
    compare_dumps(
        &dir.join("dump.restart"),
        &dir.join("dump.part2"),
        0.0,
        None,
        &[],
        0.0,
    );
    same_thermo(dir, "log.restart2", &out);
}

#[test]
fn stream_tracers_mark_the_packets_liggghts_marks() {
    let case = copy_case("liggghts/tracers");
    let dir = case.path();
    for threads in ["1", "2"] {
        let out = run(dir, "in.stream", threads);
        compare_dumps(
            &dir.join("dump.stream"),
            &dir.join("dump.ref"),
            0.0,
            None,
            &[],
            0.0,
        );
        same_thermo(dir, "log.stream", &out);
        // the packets of ts2 left incomplete, at the same insertions as LIGGGHTS
        let warned = |text: &str| {
            text.lines()
                .filter(|l| {
                    l.contains("not all requested tracers could be marked")
                        || l.contains("Not all requested tracers could be marked")
                })
                .count()
        };
        assert_eq!(warned(&out), 3);
        assert_eq!(warned(&read_text(dir, "log.stream")), 3);
    }
}

/// Packet steps near the end of the step numbers (a `mark_step` or `every` as large as
/// a script can give) neither overflow nor loop: the run ends; ts1 marks its first
/// packet (at its mark_step 0) and no other, ts2 nothing.
#[test]
fn stream_tracers_far_in_the_future_mark_nothing() {
    let case = copy_case("liggghts/tracers");
    let dir = case.path();
    let script = read_text(dir, "in.stream")
        .replace(
            "ts1 all property/atom/tracer/stream mark_step 300 n_tracer 3 insert_stream ins every once",
            "ts1 all property/atom/tracer/stream mark_step 0 n_tracer 3 insert_stream ins every 9223372036854775807",
        )
        .replace(
            "mark_step 200 n_tracer 7 insert_stream ins every 400",
            "mark_step 9223372036854775800 n_tracer 7 insert_stream ins every 400",
        );
    assert!(script.contains("every 9223372036854775807") && script.contains("9223372036854775800"));
    std::fs::write(dir.join("in.far"), script).expect("in.far");
    let out = run(dir, "in.far", "1");
    let rows = thermo_rows(&out, 5);
    assert!(rows.len() > 5, "{out}");
    // f_ts1 counts the marks since the last row: the 3 of its first packet only
    assert_eq!(rows.iter().map(|r| r[3]).sum::<f64>(), 3.0, "{rows:?}");
    assert!(rows.iter().all(|r| r[4] == 0.0), "{rows:?}");
}

/// A tracer fix given up with `unfix` takes its marker with it; defined again, it starts
/// from 0.
#[test]
fn unfix_takes_the_marker_away() {
    let dir = tempfile::tempdir().expect("temp dir");
    std::fs::write(dir.path().join("data.two"), DATA_TWO).expect("data");
    let script = format!(
        "{TWO_SPHERES}{MATERIALS_TWO}
region all block INF INF INF INF INF INF units box
fix t all property/atom/tracer region_mark all mark_step 0 check_mark_every 1
thermo_style custom step f_t
run 2
unfix t
dump d all custom 1 dump.t id f_t
run 1
"
    );
    std::fs::write(dir.path().join("in.x"), script).expect("script");
    let out = granroast(dir.path(), &["-in", "in.x", "-log", "none"]);
    let err = String::from_utf8_lossy(&out.stderr);
    assert_eq!(out.status.code(), Some(1), "{err}");
    assert!(err.contains("f_t"), "{err}");
}

#[test]
fn bad_tracer_lines_stop_at_their_words() {
    let defs = "region r block -0.05 0 INF INF INF INF units box
fix p all property/atom myp scalar no no no 0
";
    check_error_cases(
        defs,
        &[
            error_case(
                "fix t all property/atom/tracer region_mark r ⟦⟧",
                "needs keyword 'mark_step S'",
            ),
            error_case(
                "fix t all property/atom/tracer mark_step 5 ⟦⟧",
                "needs keyword 'region_mark R'",
            ),
            error_case(
                "fix t all property/atom/tracer region_mark ⟦nope⟧ mark_step 5",
                "unknown region ID 'nope'",
            ),
            error_case(
                "fix t all property/atom/tracer region_mark r mark_step ⟦-1⟧",
                "must not be negative",
            ),
            error_case(
                "fix t all property/atom/tracer region_mark r mark_step ⟦soon⟧",
                "mark_step",
            ),
            error_case(
                "fix t all property/atom/tracer region_mark r mark_step 5 marker_style ⟦square⟧",
                "unknown marker_style 'square'",
            ),
            error_case(
                "fix t all property/atom/tracer region_mark r mark_step 5 check_mark_every ⟦0⟧",
                "must be positive",
            ),
            error_case(
                "fix t all property/atom/tracer region_mark r mark_step 5 check_mark_every ⟦⟧",
                "missing argument",
            ),
            error_case(
                "fix t all property/atom/tracer region_mark r mark_step 5 ⟦n_tracer⟧ 3",
                "unknown keyword 'n_tracer'",
            ),
            error_case(
                "fix ⟦myp⟧ all property/atom/tracer region_mark r mark_step 5",
                "already exists",
            ),
            error_case(
                "fix t all property/atom/tracer/stream mark_step 5 n_tracer 3 insert_stream ⟦ins⟧ every once",
                "not the ID of a fix insert/stream",
            ),
            error_case(
                "fix t all property/atom/tracer/stream mark_step 5 n_tracer 3 every once ⟦⟧",
                "needs keyword 'insert_stream INS'",
            ),
            error_case(
                "fix t all property/atom/tracer/stream ⟦region_mark⟧ r mark_step 5",
                "must not use keyword 'region_mark'",
            ),
            error_case(
                "fix t all property/atom/tracer/stream mark_step 5 ⟦marker_style⟧ heaviside",
                "must not use marker_style heaviside",
            ),
            error_case(
                "fix t all property/atom/tracer/stream mark_step 5 n_tracer ⟦-1⟧",
                "must not be negative",
            ),
            error_case(
                "fix t all property/atom/tracer/stream mark_step 5 every ⟦-3⟧",
                "every must be 'once' or a positive number",
            ),
            error_case(
                "fix t all property/atom/tracer/stream mark_step 5 ⟦n_tracers⟧ 3",
                "unknown keyword 'n_tracers'",
            ),
            error_case(
                "fix rt all property/atom/regiontracer/time add_region ⟦nope⟧",
                "unknown region ID 'nope'",
            ),
            error_case(
                "fix rt all property/atom/regiontracer/time check_region_every ⟦0⟧",
                "must be positive",
            ),
            error_case(
                "fix rt all property/atom/regiontracer/time add_region r ⟦region⟧ r",
                "unknown keyword 'region'",
            ),
            error_case(
                "compute c all nparticles/tracer/region region_count r ⟦⟧",
                "needs keyword 'tracer T'",
            ),
            error_case(
                "compute c all nparticles/tracer/region tracer t ⟦⟧",
                "needs keyword 'region_count R'",
            ),
            error_case(
                "compute c all nparticles/tracer/region region_count ⟦nope⟧ tracer t",
                "unknown region ID 'nope'",
            ),
            error_case(
                "compute c all nparticles/tracer/region region_count r tracer ⟦integr⟧",
                "is a fix nve/sphere",
            ),
            error_case(
                "compute c all nparticles/tracer/region region_count r tracer t reset_marker ⟦maybe⟧",
                "unknown reset_marker 'maybe'",
            ),
            error_case(
                "compute c all nparticles/tracer/region region_count r tracer t periodic ⟦x⟧ 1",
                "not periodic in x",
            ),
            error_case(
                "compute c all nparticles/tracer/region region_count r tracer t periodic ⟦w⟧ 1",
                "unknown periodic dimension 'w'",
            ),
            error_case(
                "compute c all nparticles/tracer/region region_count r tracer t ⟦count⟧ r",
                "unknown keyword 'count'",
            ),
            error_case(
                "compute c all nparticles/tracer/region region_count r tracer t\nthermo_style custom step c_c[2]\n⟦run⟧ 1",
                "tracer fix t does not exist",
            ),
            error_case(
                "fix rt all property/atom/regiontracer/time add_region r\nthermo_style custom step f_rt[2]\nthermo 3\n⟦run⟧ 3",
                "has its values ready every 10 steps",
            ),
        ],
    );
}
