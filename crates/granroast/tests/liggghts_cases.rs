//! LIGGGHTS 3.8.0 runs made for granroast (tests/data/liggghts, see its README):
//! each unchanged script runs through granroast and every dumped column
//! matches the LIGGGHTS dump to 1e-9 relative to the column's largest
//! magnitude (1e-8 for heat fluxes), up to the step where LIGGGHTS agrees
//! with itself under a change of neighbor skin (the case's horizon).

mod common;
use common::*;

/// Heat-flux columns, compared to 1e-8.
const FLUXES: &[&str] = &[
    "f_heatFlux",
    "f_directionalHeatFlux[1]",
    "f_directionalHeatFlux[2]",
    "f_directionalHeatFlux[3]",
    "f_contactAreaConduction",
    "f_wallHeattransferCoeff",
];

/// Run `case` with `vars` and compare `dump.ref` with `reference` up to `horizon`.
fn case(case: &str, vars: &[(&str, &str)], reference: &str, horizon: Option<i64>) {
    let dir = copy_case(&format!("liggghts/{case}"));
    let mut args = vec!["-in", "in.liggghts", "-log", "none", "-screen", "none"];
    for (k, v) in vars {
        args.extend(["-var", k, v]);
    }
    granroast_ok(dir.path(), &args);
    let worst = compare_dumps(
        &dir.path().join(reference),
        &dir.path().join("dump.ref"),
        1e-9,
        horizon,
        FLUXES,
        1e-8,
    );
    eprintln!("{case}: worst relative difference {worst:.3e}");
}

#[test]
fn hooke_walls() {
    case("hooke_walls", &[], "dump.hooke_walls", None);
}

#[test]
fn multi_type() {
    case("multi_type", &[], "dump.multi_type", None);
}

#[test]
fn periodic() {
    case("periodic", &[("skin", "0.001")], "dump.periodic", Some(500));
}

#[test]
fn rolling_cdt() {
    case("rolling_cdt", &[], "dump.rolling_cdt", None);
}

#[test]
fn rolling_epsd2() {
    case("rolling_epsd2", &[], "dump.rolling_epsd2", None);
}

#[test]
fn cohesion_sjkr() {
    case("cohesion_sjkr", &[], "dump.cohesion_sjkr", None);
}

#[test]
fn no_history() {
    case("no_history", &[], "dump.no_history", None);
}

#[test]
fn freeze() {
    case("freeze", &[], "dump.freeze", None);
}

#[test]
fn shear_wall() {
    case("shear_wall", &[], "dump.shear_wall", None);
}

#[test]
fn settle() {
    case("settle", &[("skin", "0.001")], "dump.settle", Some(600));
}

#[test]
fn stale_history_small_skin() {
    case(
        "stale_history",
        &[("skin", "0.0002")],
        "dump.skin0.0002",
        None,
    );
}

#[test]
fn stale_history_large_skin() {
    case("stale_history", &[("skin", "0.01")], "dump.skin0.01", None);
}

#[test]
fn heat_lattice_reference() {
    let dir = copy_case("reference/heat_lattice");
    granroast_ok(
        dir.path(),
        &[
            "-in",
            "in.liggghts",
            "-var",
            "areakw",
            "",
            "-log",
            "none",
            "-screen",
            "none",
        ],
    );
    compare_dumps(
        &dir.path().join("dump.overlap"),
        &dir.path().join("dump.ref"),
        1e-9,
        None,
        FLUXES,
        1e-8,
    );
}

#[test]
fn heat_constant() {
    case("heat_constant", &[], "dump.heat_constant", None);
}

#[test]
fn heat_projection() {
    case("heat_projection", &[], "dump.heat_projection", None);
}

#[test]
fn heat_areacorr() {
    case("heat_areacorr", &[], "dump.heat_areacorr", None);
}

#[test]
fn heat_group() {
    case("heat_group", &[], "dump.heat_group", None);
}

#[test]
fn heat_zcyl() {
    case("heat_zcyl", &[], "dump.heat_zcyl", None);
}

#[test]
fn heat_two_walls() {
    // f_wallHeattransferCoeff is the last wall's hc (not the sum): the loose 1e-8 of the
    // flux columns is far below the difference (1e-1 relative)
    case("heat_two_walls", &[], "dump.heat_two_walls", None);
}

#[test]
fn heat_collide() {
    case("heat_collide", &[], "dump.heat_collide", None);
}

#[test]
fn heat_bed() {
    case("heat_bed", &[("skin", "0.001")], "dump.heat_bed", Some(0));
}
