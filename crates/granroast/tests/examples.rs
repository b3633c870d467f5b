//! The examples of examples/roasting run as the README says, and show what their
//! comments promise: the bed heats from its floor, the drum lifts its charge up the side
//! its bottom moves to and heats it from its wall.

mod common;
use common::*;
use std::path::Path;

/// A copy of examples/roasting in a temporary directory.
fn examples() -> tempfile::TempDir {
    let tmp = tempfile::tempdir().expect("temp dir");
    let src = Path::new(env!("CARGO_MANIFEST_DIR")).join("../../examples/roasting");
    for e in std::fs::read_dir(&src).expect("examples/roasting") {
        let e = e.expect("dir entry");
        let name = e.file_name();
        let name = name.to_string_lossy();
        if e.path().is_file() && !name.starts_with("dump.") && !name.starts_with("log.") {
            std::fs::copy(e.path(), tmp.path().join(e.file_name())).expect("copy");
        }
    }
    tmp
}

/// The thermo rows (all-numeric lines) of `out`.
fn rows(out: &str) -> Vec<Vec<f64>> {
    out.lines()
        .filter_map(|l| {
            let v: Option<Vec<f64>> = l.split_whitespace().map(|w| w.parse().ok()).collect();
            v.filter(|v| v.len() > 3)
        })
        .collect()
}

#[test]
fn the_packed_bed_heats_from_its_floor() {
    let dir = examples();
    let out = granroast_ok(dir.path(), &["-in", "in.roasting_bed", "-log", "none"]);
    // step minutes Tmean Tmax fraction roast
    let r = rows(&out);
    let (first, last) = (&r[0], &r[r.len() - 1]);
    assert_eq!(last[0], 7200.0, "{out}");
    assert!(
        last[2] > first[2] + 20.0,
        "the mean temperature rose: {out}"
    );
    assert!(last[3] <= 500.0, "no bean hotter than the floor: {out}");
    assert!(out.contains("after two hours"), "{out}");
    // the profile by height: the layer on the floor hotter than the one above it, every
    // layer of 64 beans; the histogram holds all 512 beans
    let profile = std::fs::read_to_string(dir.path().join("profile.roast")).expect("profile");
    let last: Vec<Vec<f64>> = profile
        .lines()
        .rev()
        .take_while(|l| l.starts_with("  "))
        .map(|l| l.split_whitespace().map(|w| w.parse().unwrap()).collect())
        .collect();
    let (bottom, second) = (&last[last.len() - 1], &last[last.len() - 2]);
    assert_eq!((bottom[2], second[2]), (64.0, 64.0), "{profile}");
    assert!(bottom[3] > second[3] + 10.0, "{profile}");
    let spread = std::fs::read_to_string(dir.path().join("spread.roast")).expect("spread");
    let head = spread
        .lines()
        .rev()
        .find(|l| l.starts_with("7200 "))
        .expect("last histogram");
    assert!(head.starts_with("7200 21 512 0 "), "{spread}");
}

#[test]
fn the_bed_with_heat_sources_runs() {
    let dir = examples();
    let out = granroast_ok(dir.path(), &["-in", "in.roasting_source", "-log", "none"]);
    assert!(out.contains("Loop time"), "{out}");
}

#[test]
fn the_turning_drum_lifts_its_beans_and_heats_them_from_its_wall() {
    let dir = examples();
    let out = granroast_ok(
        dir.path(),
        &[
            "-in",
            "in.roasting_drum",
            "-log",
            "none",
            "-var",
            "steps",
            "50000",
        ],
    );
    // step time atoms ke xmean power Tmin Tmean Tmax fraction (row 0: step 0, no beans yet)
    let r = rows(&out);
    let (first, last) = (&r[1], &r[r.len() - 1]);
    assert_eq!((first[0], last[0]), (10000.0, 50000.0), "{out}");
    assert!(last[2] > 200.0, "the beans were poured in: {out}");
    // the drum turns about +y: its bottom moves towards -x and carries the charge up there
    assert!(
        last[4] < -0.01,
        "the charge is lifted up the -x side: {out}"
    );
    // the drive holds the lifted charge: a power of about m g |x| omega (the beans' weight
    // acting off the axis), from the torque the beans exert on the drum mesh
    let mass = last[2] * 1170.0 * 4.0 / 3.0 * std::f64::consts::PI * 0.0032f64.powi(3);
    let lift = mass * 9.81 * last[4].abs() * 2.0 * std::f64::consts::PI;
    let power = last[5];
    assert!(
        power > 0.5 * lift && power < 2.0 * lift,
        "power {power} against {lift}: {out}"
    );
    assert!(last[7] > first[7] + 10.0, "the wall heats the beans: {out}");
    assert!(last[8] < 500.0, "no bean hotter than the drum: {out}");
    // the drum written at step 25000 has turned by half a turn (0.5 s at 1 s a turn): its
    // first node, (0.05, -0.02, 0) in drum.stl, is at (-0.05, -0.02, 0)
    let half = std::fs::read_to_string(dir.path().join("drum_25000.stl")).unwrap();
    let first: Vec<f64> = half
        .lines()
        .find(|l| l.trim_start().starts_with("vertex"))
        .expect("a vertex")
        .split_whitespace()
        .skip(1)
        .map(|w| w.parse().unwrap())
        .collect();
    let want = [-0.05, -0.02, 0.0];
    for d in 0..3 {
        assert!((first[d] - want[d]).abs() < 1e-6, "{first:?}");
    }
}
