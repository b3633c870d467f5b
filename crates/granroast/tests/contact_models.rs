//! The normal models `hooke/stiffness`, `hertz/stiffness` and `hooke/hysteresis`
//! (pair_style gran and fix wall/gran): LIGGGHTS 3.8.0 runs made for them
//! (tests/data/liggghts/hooke_stiffness, hertz_stiffness, hooke_hysteresis) run
//! unchanged through granroast and match every dumped column to 1e-12 over the
//! whole run; the hysteresis tutorial runs; and their bad inputs stop at the
//! word to blame.

mod common;
use common::*;

/// Run a reference case and compare its dump with LIGGGHTS' over the whole run.
fn case(case: &str) {
    let dir = copy_case(&format!("liggghts/{case}"));
    granroast_ok(
        dir.path(),
        &["-in", "in.liggghts", "-log", "none", "-screen", "none"],
    );
    let worst = compare_dumps(
        &dir.path().join(format!("dump.{case}")),
        &dir.path().join("dump.ref"),
        1e-12,
        None,
        &[],
        1e-12,
    );
    eprintln!("{case}: worst relative difference {worst:.3e}");
}

#[test]
fn hooke_stiffness_matches_liggghts() {
    case("hooke_stiffness");
}

#[test]
fn hertz_stiffness_matches_liggghts() {
    case("hertz_stiffness");
}

#[test]
fn hooke_hysteresis_matches_liggghts() {
    case("hooke_hysteresis");
}

/// The installed tutorial `hysteresis/in.hysteresis` (insert/pack of 250 spheres every
/// 3000 steps into a zcylinder, hooke/hysteresis between them, hooke walls) runs
/// unchanged. Its insertion draws other random positions than LIGGGHTS', so only the
/// count and the order of magnitude of the final kinetic energy are compared
/// (LIGGGHTS 3.8.0: 1000 spheres, KinEng 2.370e-5 at step 50000; granroast 2.21e-5).
#[test]
fn hysteresis_tutorial_runs() {
    let script = std::path::Path::new(
        "/usr/share/doc/liggghts/examples/LIGGGHTS/Tutorials_public/hysteresis/in.hysteresis",
    );
    if !script.is_file() {
        eprintln!("skipped: {} is not installed", script.display());
        return;
    }
    let dir = tempfile::tempdir().expect("temp dir");
    std::fs::copy(script, dir.path().join("in.hysteresis")).expect("copy");
    let out = granroast_ok(dir.path(), &["-in", "in.hysteresis", "-log", "none"]);
    let last = out
        .lines()
        .rfind(|l| l.trim_start().starts_with("50000 "))
        .unwrap_or_else(|| panic!("no thermo row for step 50000:\n{out}"));
    let cols: Vec<f64> = last
        .split_whitespace()
        .map(|v| v.parse().expect("number"))
        .collect();
    assert_eq!(cols[1], 1000.0, "{last}");
    assert!(
        cols[2] > 0.5 * 2.370e-5 && cols[2] < 2.0 * 2.370e-5,
        "{last}"
    );
}

/// The first six lines, a data file of two spheres and the neighbor settings (9 lines).
const PRE: &str = concat!(
    common::settings!(),
    "read_data data.two
neighbor 0.002 bin
neigh_modify delay 0
"
);

/// The stiffness tables of hooke/stiffness and hertz/stiffness (lines 10 to 14).
const STIFF: &str = "fix k1 all property/global kn peratomtypepair 2 2e3 3e3 3e3 5e3
fix k2 all property/global kt peratomtypepair 2 1e3 1.5e3 1.5e3 2.5e3
fix k3 all property/global gamman peratomtypepair 2 300 250 250 200
fix k4 all property/global gammat peratomtypepair 2 150 120 120 100
fix m4 all property/global coefficientFriction peratomtypepair 2 0.5 0.3 0.3 0.4
";

/// The hooke/hysteresis materials (lines 10 to 17).
const HYST: &str = "fix m1 all property/global youngsModulus peratomtype 5e6 2e7
fix m2 all property/global poissonsRatio peratomtype 0.45 0.3
fix m3 all property/global coefficientRestitution peratomtypepair 2 0.7 0.6 0.6 0.8
fix m4 all property/global coefficientFriction peratomtypepair 2 0.5 0.3 0.3 0.4
fix m5 all property/global characteristicVelocity scalar 1.2
fix m6 all property/global coefficientMaxElasticStiffness peratomtypepair 2 2 2 2 2
fix m7 all property/global coefficientAdhesionStiffness peratomtypepair 2 0.2 0.2 0.2 0.2
fix m8 all property/global coefficientPlasticityDepth peratomtypepair 2 0.05 0.05 0.05 0.05
";

/// The end of every script.
const RUN: &str = "pair_coeff * *
timestep 1e-6
fix integr all nve/sphere
run 10
";

/// Run `script` (the ⟦marked⟧ word is where the error must point); what is wrong, if anything.
fn check(name: &str, script: &str, msg: &str) -> Option<String> {
    marked_error(script, msg).map(|what| format!("{name}: {what}"))
}

#[test]
fn bad_inputs_name_their_word() {
    let hs = "pair_style gran model hooke/stiffness tangential history";
    let cases: Vec<(&str, String, &str)> = vec![
        (
            "kn missing",
            format!("{PRE}{}{hs}\n{}", &STIFF[STIFF.find("fix k2").unwrap()..], RUN)
                .replace("run 10", "⟦run⟧ 10"),
            "model hooke/stiffness tangential history needs the material property kn, which is not defined",
        ),
        (
            "gamman_abs missing for a wall",
            format!(
                "{PRE}{STIFF}{hs}\nfix w all wall/gran model hooke/stiffness primitive type 1 zplane -0.04 absolute_damping on\n{RUN}"
            )
            .replace("run 10", "⟦run⟧ 10"),
            "fix w wall/gran: model hooke/stiffness needs the material property gamman_abs, which is not defined",
        ),
        (
            "absolute damping reads gamman_abs",
            format!("{PRE}{STIFF}{hs} absolute_damping on\n{RUN}").replace("run 10", "⟦run⟧ 10"),
            "model hooke/stiffness tangential history needs the material property gamman_abs",
        ),
        (
            "kn negative",
            format!("{PRE}{STIFF}{hs}\n{RUN}").replace("2 2e3 3e3 3e3 5e3", "2 2e3 3e3 3e3 ⟦-5e3⟧"),
            "kn must be >= 0 (model hooke/stiffness tangential history needs it), found -5000 for types 2 2",
        ),
        (
            "ktToKnUser belongs to hooke",
            format!("{PRE}{STIFF}{hs} ⟦ktToKnUser⟧ on\n{RUN}"),
            "option 'ktToKnUser' belongs to model hooke, which is not selected",
        ),
        (
            "absolute_damping belongs to hooke/stiffness",
            format!("{PRE}{STIFF}pair_style gran model hertz/stiffness ⟦absolute_damping⟧ on\n{RUN}"),
            "option 'absolute_damping' belongs to model hooke/stiffness, which is not selected",
        ),
        (
            "absolute_damping takes on or off",
            format!("{PRE}{STIFF}{hs} absolute_damping ⟦yes⟧\n{RUN}"),
            "expected 'on' or 'off' after 'absolute_damping', found 'yes'",
        ),
        (
            "viscous on a stiffness wall",
            format!(
                "{PRE}{STIFF}{hs}\nfix w all wall/gran model hooke/stiffness primitive type 1 zplane -0.04 ⟦viscous⟧ on\n{RUN}"
            ),
            "option 'viscous' belongs to model hooke or hooke/hysteresis, which is not selected",
        ),
        (
            "limitForce is ignored by hysteresis",
            format!("{PRE}{HYST}pair_style gran model hooke/hysteresis ⟦limitForce⟧ on\n{RUN}"),
            "option 'limitForce' has no effect with model hooke/hysteresis",
        ),
        (
            "ktToKnUser is ignored by hysteresis on a wall",
            format!(
                "{PRE}{HYST}pair_style gran model hooke/hysteresis\nfix w all wall/gran model hooke/hysteresis primitive type 1 zplane -0.04 ⟦ktToKnUser⟧ off\n{RUN}"
            ),
            "option 'ktToKnUser' has no effect with model hooke/hysteresis",
        ),
        (
            "plasticity depth missing",
            format!(
                "{PRE}{}pair_style gran model hooke/hysteresis tangential history\n{RUN}",
                &HYST[..HYST.find("fix m8").unwrap()]
            )
            .replace("run 10", "⟦run⟧ 10"),
            "model hooke/hysteresis tangential history needs the material property coefficientPlasticityDepth",
        ),
        (
            "unloading stiffness not above kn",
            format!("{PRE}{HYST}pair_style gran model hooke/hysteresis\n{RUN}")
                .replace("peratomtypepair 2 2 2 2 2", "peratomtypepair 2 2 ⟦1⟧ 1 2"),
            "coefficientMaxElasticStiffness must be > 1 (model hooke/hysteresis needs it), found 1 for types 1 2",
        ),
        (
            "the model name",
            format!("{PRE}{STIFF}pair_style gran model ⟦hooke/stifness⟧\n{RUN}"),
            "unknown model 'hooke/stifness': expected one of hertz, hooke, hertz/stiffness, hooke/stiffness, hooke/hysteresis",
        ),
    ];
    common::check_all_at_once(&cases, |(name, script, msg)| check(name, script, msg));
}
