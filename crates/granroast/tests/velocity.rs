//! `velocity create`: the kinetic energy matches the temperature with 3N-3
//! degrees of freedom, the momentum is zero, and the same seed gives the same
//! velocities.

mod common;
use common::*;

fn run(seed: &str) -> (String, String) {
    let dir = copy_case("liggghts/settle");
    let script = format!(
        "atom_style granular\nboundary f f f\nunits si\nread_data data.settle\n\
         velocity all create 1e18 {seed} dist gaussian\n\
         variable px equal vcm(all,x)*mass(all)\n\
         thermo_style custom step atoms ke v_px\nthermo_modify format float %.17g\nrun 0\n\
         write_dump all custom dump.v id vx vy vz modify format \"%d %.17g %.17g %.17g\"\n"
    );
    std::fs::write(dir.path().join("in.v"), script).unwrap();
    let out = granroast_ok(dir.path(), &["-in", "in.v", "-log", "none"]);
    let dump = std::fs::read_to_string(dir.path().join("dump.v")).unwrap();
    (out, dump)
}

#[test]
fn create_gives_the_temperature() {
    let (out, dump) = run("4928459");
    let row: Vec<f64> = out
        .lines()
        .find(|l| l.trim_start().starts_with("0 "))
        .expect("thermo row")
        .split_whitespace()
        .map(|v| v.parse().unwrap())
        .collect();
    let n = row[1];
    let expect = 0.5 * (3.0 * n - 3.0) * 1.3806504e-23 * 1e18;
    assert!(
        (row[2] - expect).abs() < 1e-12 * expect,
        "ke {} vs {expect}",
        row[2]
    );
    assert!(
        row[3].abs() < 1e-12 * (2.0 * row[2]).sqrt(),
        "momentum {}",
        row[3]
    );
    let (_, again) = run("4928459");
    assert_eq!(dump, again);
    let (_, other) = run("12345");
    assert_ne!(dump, other);
}
