//! Heat conduction against closed forms: two spheres relaxing to their
//! common temperature, the decay of the modes of a chain between two walls,
//! conservation of thermal energy in a closed bed, the stability warning.

mod common;
use common::*;
use std::fmt::Write;
use std::path::Path;

const PI: f64 = std::f64::consts::PI;

fn header(data: &str) -> String {
    format!(
        "atom_style granular\natom_modify map array\nboundary f f f\nnewton off\nunits si\nread_data {data}\n\
         neighbor 0.0005 bin\nneigh_modify delay 0\n\
         fix m1 all property/global youngsModulus peratomtype 5e6\n\
         fix m2 all property/global poissonsRatio peratomtype 0.45\n\
         fix m3 all property/global coefficientRestitution peratomtypepair 1 0.7\n\
         fix m4 all property/global coefficientFriction peratomtypepair 1 0.5\n\
         pair_style gran model hertz tangential history\npair_coeff * *\n\
         fix tk all property/global thermalConductivity peratomtype 10\n\
         fix tc all property/global thermalCapacity peratomtype 1000\n"
    )
}

fn write_data(
    dir: &Path,
    name: &str,
    atoms: &[(f64, f64, f64)],
    r: f64,
    lo: [f64; 3],
    hi: [f64; 3],
) {
    let mut s = format!("spheres\n\n{} atoms\n1 atom types\n\n", atoms.len());
    for (d, n) in ["x", "y", "z"].iter().enumerate() {
        writeln!(s, "{} {} {n}lo {n}hi", lo[d], hi[d]).unwrap();
    }
    s.push_str("\nAtoms\n\n");
    for (k, (x, y, z)) in atoms.iter().enumerate() {
        writeln!(s, "{} 1 {} 2500 {x:.17e} {y:.17e} {z:.17e}", k + 1, 2.0 * r).unwrap();
    }
    std::fs::write(dir.join(name), s).unwrap();
}

fn temps(dir: &Path, dump: &str) -> Vec<(i64, Vec<f64>)> {
    read_dump(&dir.join(dump))
        .into_iter()
        .map(|(s, snap)| (s, snap.rows.iter().map(|r| r[1]).collect()))
        .collect()
}

#[test]
fn two_spheres_relax_to_common_temperature() {
    let dir = tempfile::tempdir().unwrap();
    let r = 0.005;
    write_data(
        dir.path(),
        "data.two",
        &[(0.0, 0.0, 0.0), (0.009, 0.0, 0.0)],
        r,
        [-0.02; 3],
        [0.03; 3],
    );
    let script = header("data.two")
        + "timestep 1e-3\nfix ht all heat/gran initial_temperature 300\n\
           set atom 2 property/atom Temp 400\n\
           dump d all custom 1 dump.t id f_Temp\ndump_modify d format \"%d %.17g\" sort id\nrun 2000\n";
    std::fs::write(dir.path().join("in.t"), script).unwrap();
    granroast_ok(
        dir.path(),
        &["-in", "in.t", "-log", "none", "-screen", "none"],
    );
    let t = temps(dir.path(), "dump.t");
    // the conductance of the contact (heat-model.md): hc = 2 k sqrt(A), A = pi (r^2 - (d/2)^2)
    let hc = 2.0 * 10.0 * (PI * (r * r - 0.0045 * 0.0045)).sqrt();
    assert!((hc - 0.07726).abs() < 1e-5);
    let c = 4.0 * PI / 3.0 * r * r * r * 2500.0 * 1000.0;
    let dt = 1e-3;
    // LIGGGHTS after 100 steps (heat-model.md): 300.58678 / 399.41322
    assert!((t[100].1[0] - 300.58678).abs() < 1e-5 && (t[100].1[1] - 399.41322).abs() < 1e-5);
    let factor = 1.0 - 2.0 * dt * hc / c;
    for (n, (_, tt)) in t.iter().enumerate() {
        // energy conserved, mean stays 350
        assert!(((tt[0] + tt[1]) / 2.0 - 350.0).abs() < 1e-10);
        // discrete scheme: the difference shrinks by exactly `factor` per step
        let diff = 100.0 * factor.powi(n as i32);
        assert!(((tt[1] - tt[0]) - diff).abs() < 1e-10, "step {n}");
        // continuum: exp(-2 hc t / C) to O(dt)
        let cont = 100.0 * (-2.0 * hc * n as f64 * dt / c).exp();
        assert!(
            ((tt[1] - tt[0]) - cont).abs()
                < 100.0 * (2.0 * hc * dt / c) * (n as f64 * dt * 2.0 * hc / c) + 1e-12
        );
    }
}

#[test]
fn chain_modes_decay_at_the_eigenvalues() {
    let n = 8usize;
    let (r, d) = (0.005f64, 0.0095f64);
    let dir = tempfile::tempdir().unwrap();
    let atoms: Vec<(f64, f64, f64)> = (0..n).map(|k| (0.0, 0.0, d / 2.0 + k as f64 * d)).collect();
    write_data(
        dir.path(),
        "data.chain",
        &atoms,
        r,
        [-0.02, -0.02, -0.001],
        [0.02, 0.02, n as f64 * d + 0.001],
    );
    let hc = 2.0 * 10.0 * (PI * (r * r - (d / 2.0) * (d / 2.0))).sqrt();
    let c = 4.0 * PI / 3.0 * r * r * r * 2500.0 * 1000.0;
    let dt = 0.01;
    let (tw, amp, steps) = (300.0, 50.0, 3000);
    for mode in [1usize, 3] {
        let mut script = header("data.chain")
            + &format!(
                "timestep {dt}\nfix ht all heat/gran initial_temperature {tw}\n\
                 fix w1 all wall/gran model hertz tangential history primitive type 1 zplane 0 temperature {tw}\n\
                 fix w2 all wall/gran model hertz tangential history primitive type 1 zplane {} temperature {tw}\n",
                n as f64 * d
            );
        let shape = |k: usize| (mode as f64 * PI * (k + 1) as f64 / (n + 1) as f64).sin();
        for k in 0..n {
            writeln!(
                script,
                "set atom {} property/atom Temp {:.17e}",
                k + 1,
                tw + amp * shape(k)
            )
            .unwrap();
        }
        script += &format!("dump d all custom 500 dump.m id f_Temp\ndump_modify d format \"%d %.17g\" sort id\nrun {steps}\n");
        std::fs::write(dir.path().join("in.chain"), script).unwrap();
        granroast_ok(
            dir.path(),
            &["-in", "in.chain", "-log", "none", "-screen", "none"],
        );
        let lambda = 4.0 * hc / c * (mode as f64 * PI / (2.0 * (n + 1) as f64)).sin().powi(2);
        for (step, tt) in temps(dir.path(), "dump.m") {
            let decay = (1.0 - dt * lambda).powi(step as i32);
            for (k, t) in tt.iter().enumerate() {
                let expect = tw + amp * decay * shape(k);
                assert!(
                    (t - expect).abs() < 1e-9,
                    "mode {mode} step {step} sphere {k}: {t} vs {expect}"
                );
            }
            // and the continuum decay rate to O(dt)
            let cont = (-lambda * step as f64 * dt).exp();
            assert!((decay - cont).abs() < 0.5 * lambda * dt * lambda * step as f64 * dt + 1e-12);
        }
    }
}

#[test]
fn closed_bed_conserves_thermal_energy() {
    let dir = copy_case("liggghts/heat_constant");
    let script = header("data.bed")
        .replace("peratomtype 10\n", "peratomtype 10 2\n")
        .replace(
            "thermalCapacity peratomtype 1000\n",
            "thermalCapacity peratomtype 1000 800\n",
        );
    let script = script
        .replace("youngsModulus peratomtype 5e6", "youngsModulus peratomtype 5e6 1e7")
        .replace("poissonsRatio peratomtype 0.45", "poissonsRatio peratomtype 0.45 0.3")
        .replace("peratomtypepair 1 0.7", "peratomtypepair 2 0.7 0.6 0.6 0.8")
        .replace("peratomtypepair 1 0.5", "peratomtypepair 2 0.5 0.3 0.3 0.4")
        + "timestep 1e-3\nfix ht all heat/gran initial_temperature 300\n\
           region hot block INF 0.01 INF INF INF INF units box\nset region hot property/atom Temp 800\n\
           thermo_style custom step f_ht\nthermo_modify format float %.17g\nthermo 10000\nrun 100000\n";
    std::fs::write(dir.path().join("in.closed"), script).unwrap();
    let out = granroast_ok(dir.path(), &["-in", "in.closed", "-log", "none"]);
    let e: Vec<f64> = out
        .lines()
        .filter_map(|l| {
            let w: Vec<&str> = l.split_whitespace().collect();
            (w.len() == 2 && w[0].parse::<i64>().is_ok()).then(|| w[1].parse().unwrap())
        })
        .collect();
    assert_eq!(e.len(), 11);
    for v in &e {
        assert!((v - e[0]).abs() <= 1e-12 * e[0], "{v} vs {}", e[0]);
    }
}

#[test]
fn unstable_timestep_is_reported() {
    let dir = tempfile::tempdir().unwrap();
    write_data(
        dir.path(),
        "data.two",
        &[(0.0, 0.0, 0.0), (0.009, 0.0, 0.0)],
        0.005,
        [-0.02; 3],
        [0.03; 3],
    );
    // m cp / hc = 1.309 / 0.07726 = 16.9 s
    let script = header("data.two")
        + "timestep 20\nfix ht all heat/gran initial_temperature 300\nset atom 2 property/atom Temp 400\nrun 3\n";
    std::fs::write(dir.path().join("in.t"), script).unwrap();
    let out = granroast_ok(dir.path(), &["-in", "in.t", "-log", "none"]);
    assert!(
        out.contains("WARNING: heat conduction is unstable: particle"),
        "{out}"
    );
    assert!(out.contains("use a timestep below 1.69"), "{out}");
}

#[test]
fn wall_contact_area_modes() {
    // one sphere (r = 5 mm, k = 10) resting 0.1 mm into a floor at 400 K; the first step's
    // wall flux is hc (Tw - T) with hc = 4 kp kw / (kp + kw) sqrt(A)
    let (r, dn) = (0.005f64, 1e-4f64);
    for (kw, area) in [
        ("", PI * (r * r - (r - dn) * (r - dn))),
        ("contact_area projection", PI * r * r),
        ("contact_area constant 2e-6", 2e-6),
    ] {
        let dir = tempfile::tempdir().unwrap();
        write_data(
            dir.path(),
            "data.one",
            &[(0.0, 0.0, r - dn)],
            r,
            [-0.02, -0.02, -0.001],
            [0.02, 0.02, 0.03],
        );
        let script = header("data.one")
            + &format!(
                "timestep 1e-3\nfix ht all heat/gran initial_temperature 300\n\
                 fix floor all wall/gran model hertz tangential history primitive type 1 zplane 0 temperature 400 {kw}\n\
                 dump d all custom 1 dump.w id f_heatFlux\ndump_modify d format \"%d %.17g\"\nrun 1\n"
            );
        std::fs::write(dir.path().join("in.w"), script).unwrap();
        granroast_ok(
            dir.path(),
            &["-in", "in.w", "-log", "none", "-screen", "none"],
        );
        let q = temps(dir.path(), "dump.w")[1].1[0];
        let expect = 2.0 * 10.0 * area.sqrt() * 100.0;
        assert!((q - expect).abs() < 1e-9 * expect, "{kw}: {q} vs {expect}");
    }
}
