//! Input that runs but cannot mean what it says gets a warning: a wall
//! temperature with nothing to conduct it, particles integrated twice.

mod common;
use common::{granroast_ok, DATA_TWO};

/// Two spheres in a box with materials, Hertz contacts and a floor (`{FLOOR}` is replaced
/// by the floor's extra keywords, `{MORE}` by more commands before `run`).
const SCRIPT: &str = "atom_style granular
atom_modify map array
boundary f f f
newton off
communicate single vel yes
units si
read_data data.two
neighbor 0.002 bin
neigh_modify delay 0
fix m1 all property/global youngsModulus peratomtype 5e6 2e7
fix m2 all property/global poissonsRatio peratomtype 0.45 0.3
fix m3 all property/global coefficientRestitution peratomtypepair 2 0.7 0.6 0.6 0.8
fix m4 all property/global coefficientFriction peratomtypepair 2 0.5 0.3 0.3 0.4
pair_style gran model hertz tangential history
pair_coeff * *
timestep 1e-6
fix floor all wall/gran model hertz tangential history primitive type 1 zplane -0.05 {FLOOR}
fix integr all nve/sphere
{MORE}
run 10
";

fn run(floor: &str, more: &str) -> String {
    let dir = tempfile::tempdir().unwrap();
    std::fs::write(dir.path().join("data.two"), DATA_TWO).unwrap();
    let script = SCRIPT.replace("{FLOOR}", floor).replace("{MORE}", more);
    std::fs::write(dir.path().join("in.t"), script).unwrap();
    granroast_ok(dir.path(), &["-in", "in.t", "-log", "none"])
}

#[test]
fn a_wall_temperature_without_heat_conduction_is_warned_about_once() {
    let out = run("temperature 600", "");
    let warning = "WARNING: fix floor wall/gran: the wall's temperature 600 has no effect";
    assert_eq!(out.matches(warning).count(), 1, "{out}");
    let heat = "fix k all property/global thermalConductivity peratomtype 10 2
fix c all property/global thermalCapacity peratomtype 10 8
fix ht all heat/gran/conduction initial_temperature 300";
    let out = run("temperature 600", heat);
    assert!(!out.contains("WARNING"), "{out}");
}

#[test]
fn particles_integrated_by_two_fixes_are_warned_about() {
    let out = run("", "fix again all nve/sphere");
    assert!(
        out.contains("WARNING: 2 particle(s) are integrated by more than one fix (integr, again)"),
        "{out}"
    );
    assert!(!run("", "").contains("WARNING"));
}
