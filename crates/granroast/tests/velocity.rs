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

#[test]
fn zero_angular_removes_the_angular_momentum() {
    let dir = copy_case("liggghts/settle");
    let script = "atom_style granular\nboundary f f f\nunits si\nread_data data.settle\n\
         velocity all create 1e18 77 mom yes\nvelocity all zero angular\n\
         write_dump all custom dump.v id mass x y z vx vy vz modify format \"%d %.17g %.17g %.17g %.17g %.17g %.17g %.17g\"\n";
    std::fs::write(dir.path().join("in.v"), script).unwrap();
    granroast_ok(
        dir.path(),
        &["-in", "in.v", "-log", "none", "-screen", "none"],
    );
    let d = read_dump(&dir.path().join("dump.v"));
    let rows = &d.values().next().unwrap().rows;
    let m: f64 = rows.iter().map(|r| r[1]).sum();
    let cm: Vec<f64> = (0..3)
        .map(|k| rows.iter().map(|r| r[1] * r[2 + k]).sum::<f64>() / m)
        .collect();
    let (mut l, mut scale) = ([0.0f64; 3], 0.0f64);
    for r in rows {
        let (x, v) = (
            [r[2] - cm[0], r[3] - cm[1], r[4] - cm[2]],
            [r[5], r[6], r[7]],
        );
        let c = [
            x[1] * v[2] - x[2] * v[1],
            x[2] * v[0] - x[0] * v[2],
            x[0] * v[1] - x[1] * v[0],
        ];
        for (lk, ck) in l.iter_mut().zip(c) {
            *lk += r[1] * ck;
        }
        scale += r[1]
            * (x[0] * x[0] + x[1] * x[1] + x[2] * x[2]).sqrt()
            * (v[0] * v[0] + v[1] * v[1] + v[2] * v[2]).sqrt();
    }
    for (k, lk) in l.iter().enumerate() {
        assert!(lk.abs() < 1e-12 * scale, "L[{k}] = {lk} (scale {scale})");
    }
}
