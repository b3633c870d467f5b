//! The reference runs of LIGGGHTS 3.8.0 (tests/data/reference, made from
//! shared/reference): the unchanged input scripts run through granroast and
//! every dumped position, velocity, angular velocity and force matches the
//! LIGGGHTS dump to 1e-9 relative to the column's largest magnitude.

mod common;
use common::*;

fn reference_case(case: &str, model: &str, reference_dump: &str) {
    let dir = copy_case(&format!("reference/{case}"));
    granroast_ok(
        dir.path(),
        &[
            "-in",
            "in.liggghts",
            "-var",
            "model",
            model,
            "-log",
            "none",
            "-screen",
            "none",
        ],
    );
    let worst = compare_dumps(
        &dir.path().join(reference_dump),
        &dir.path().join("dump.ref"),
        1e-9,
        None,
        &[],
        0.0,
    );
    eprintln!("{case} {model}: worst relative difference {worst:.3e}");
}

#[test]
fn two_spheres_hertz_matches_liggghts() {
    reference_case("two_spheres", "hertz", "dump.hertz");
}

#[test]
fn two_spheres_hooke_matches_liggghts() {
    reference_case("two_spheres", "hooke", "dump.hooke");
}

#[test]
fn walls_hertz_matches_liggghts() {
    reference_case("walls", "hertz", "dump.hertz");
}

#[test]
fn thermo_matches_liggghts_log() {
    // the thermo lines of the two-sphere run are those of the LIGGGHTS log, digit for digit
    let dir = copy_case("reference/two_spheres");
    let out = granroast_ok(
        dir.path(),
        &[
            "-in",
            "in.liggghts",
            "-var",
            "model",
            "hertz",
            "-log",
            "none",
        ],
    );
    let log = std::fs::read_to_string(dir.path().join("log.hertz")).unwrap();
    let rows = |t: &str| -> Vec<String> {
        t.lines()
            .filter(|l| {
                l.split_whitespace().count() == 4
                    && l.trim_start()
                        .chars()
                        .next()
                        .is_some_and(|c| c.is_ascii_digit())
            })
            .map(|l| l.to_string())
            .collect()
    };
    let (ours, theirs) = (rows(&out), rows(&log));
    assert_eq!(theirs.len(), 13);
    assert_eq!(ours, theirs);
    assert!(out.contains("    Step    Atoms         KinEng            rke "));
    assert!(out.contains("Loop time of "));
}
