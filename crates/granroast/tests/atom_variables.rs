//! Atom-style variables (`variable NAME atom FORMULA`) as a script sees them:
//! values written by `dump custom` against closed forms of the particles' own
//! attributes, `compute reduce` of them, one particle's value (`x[ID]`,
//! `v_NAME[ID]`, `c_ID[ID]`), and the errors for using them where one number
//! is needed, for LIGGGHTS-incompatible names and for formulas that refer to
//! themselves.

mod common;

use common::{granroast, read_dump};

/// Four spheres of two types, apart from each other, with velocities and spins.
const DATA: &str = "four spheres

4 atoms
2 atom types

-0.1 0.1 xlo xhi
-0.1 0.1 ylo yhi
-0.1 0.1 zlo zhi

Atoms

1 1 0.010 2500 0.01 0.02 0.03
2 2 0.008 7800 -0.05 0.04 0.06
3 1 0.012 1000 0.05 -0.04 -0.02
4 2 0.006 4000 -0.02 -0.06 0.08

Velocities

1 1.0 0.2 0.0 0.0 0.0 10.0
2 -0.5 0.0 0.1 5.0 0.0 0.0
3 0.0 -0.3 0.4 0.0 -2.0 1.0
4 0.25 0.5 -1.0 3.0 4.0 0.0
";

const SETUP: &str = concat!(
    common::settings!(),
    "read_data data.four
neighbor 0.002 bin
neigh_modify delay 0
fix m1 all property/global youngsModulus peratomtype 5e6 5e6
fix m2 all property/global poissonsRatio peratomtype 0.45 0.45
fix m3 all property/global coefficientRestitution peratomtypepair 2 0.5 0.5 0.5 0.5
fix m4 all property/global coefficientFriction peratomtypepair 2 0.5 0.5 0.5 0.5
fix ftco all property/global thermalConductivity peratomtype 5 5
fix ftca all property/global thermalCapacity peratomtype 10 10
pair_style gran model hertz tangential history
pair_coeff * *
timestep 1e-6
fix integr all nve/sphere
fix grav all gravity 9.81 vector 0 0 -1
fix heat all heat/gran initial_temperature 300
group light type 1
region upper block INF INF INF INF 0.05 INF units box
compute rad all property/atom radius
"
);

/// Run `SETUP` + `script`; (success, stdout + stderr, folder).
fn run(script: &str) -> (bool, String, tempfile::TempDir) {
    let dir = tempfile::tempdir().unwrap();
    std::fs::write(dir.path().join("data.four"), DATA).unwrap();
    std::fs::write(dir.path().join("in.t"), format!("{SETUP}{script}")).unwrap();
    let out = granroast(dir.path(), &["-in", "in.t", "-log", "none"]);
    let text = format!(
        "{}{}",
        String::from_utf8_lossy(&out.stdout),
        String::from_utf8_lossy(&out.stderr)
    );
    (out.status.success(), text, dir)
}

fn run_ok(script: &str) -> (String, tempfile::TempDir) {
    let (ok, text, dir) = run(script);
    assert!(ok, "{text}");
    (text, dir)
}

fn run_err(script: &str) -> String {
    let (ok, text, _) = run(script);
    assert!(!ok, "expected an error:\n{text}");
    assert!(text.contains("ERROR"), "{text}");
    text
}

fn close(a: f64, b: f64) -> bool {
    (a - b).abs() <= 1e-12 * a.abs().max(b.abs()).max(1e-300)
}

/// The last value of thermo column `name`.
fn thermo_last(out: &str, name: &str) -> f64 {
    let mut col = None;
    let mut last = f64::NAN;
    for l in out.lines() {
        let w: Vec<&str> = l.split_whitespace().collect();
        if w.first() == Some(&"Step") {
            col = w.iter().position(|c| *c == name);
            continue;
        }
        let is_row = w.first().is_some_and(|s| s.parse::<i64>().is_ok());
        if let (Some(c), true) = (col, is_row) {
            if let Some(v) = w.get(c).and_then(|v| v.parse::<f64>().ok()) {
                last = v;
            }
        }
    }
    last
}

#[test]
fn dumped_values_match_closed_forms() {
    let (_, dir) = run_ok(
        "variable ke atom 0.5*mass*(vx^2+vy^2+vz^2)
variable d atom 2*r
variable dc atom 1.5*c_rad
variable g atom fz/mass
variable t atom f_Temp+1
variable w atom omegax+2*omegay+3*omegaz
variable nest atom v_ke/mass+step+atoms
variable masks atom gmask(light)+10*rmask(upper)+100*grmask(light,upper)
variable cmp atom (z>0.05)+(type==2)*2+id*1000
variable glob atom count(all)+x[2]+v_ke[3]+c_rad[4]
variable rho atom density*PI
dump d all custom 1 out.dump id type mass radius x y z vx vy vz fz v_ke v_d v_dc v_g v_t v_w v_nest v_masks v_cmp v_glob v_rho
dump_modify d format \"%d %d %.17g %.17g %.17g %.17g %.17g %.17g %.17g %.17g %.17g %.17g %.17g %.17g %.17g %.17g %.17g %.17g %.17g %.17g %.17g %.17g\"
run 0
",
    );
    let snaps = read_dump(&dir.path().join("out.dump"));
    let s = snaps.values().next().unwrap();
    assert_eq!(s.rows.len(), 4);
    let c = |n: &str| s.cols.iter().position(|x| x == n).unwrap();
    // the particles by ID, as read_data gave them
    let by_id = |id: f64| s.rows.iter().find(|r| r[c("id")] == id).unwrap();
    let ke = |r: &Vec<f64>| {
        0.5 * r[c("mass")] * (r[c("vx")].powi(2) + r[c("vy")].powi(2) + r[c("vz")].powi(2))
    };
    let omega = [
        [0.0, 0.0, 10.0],
        [5.0, 0.0, 0.0],
        [0.0, -2.0, 1.0],
        [3.0, 4.0, 0.0],
    ];
    let density = [2500.0, 7800.0, 1000.0, 4000.0];
    let glob = 4.0 + (-0.05) + ke(by_id(3.0)) + 0.003;
    for r in &s.rows {
        let id = r[c("id")];
        let k = id as usize - 1;
        let (z, ty, rad, m) = (r[c("z")], r[c("type")], r[c("radius")], r[c("mass")]);
        let checks = [
            ("v_ke", ke(r)),
            ("v_d", 2.0 * rad),
            ("v_dc", 1.5 * rad),
            ("v_g", -9.81),
            ("v_t", 301.0),
            ("v_w", omega[k][0] + 2.0 * omega[k][1] + 3.0 * omega[k][2]),
            ("v_nest", ke(r) / m + 0.0 + 4.0),
            (
                "v_masks",
                f64::from(u8::from(ty == 1.0))
                    + 10.0 * f64::from(u8::from(z > 0.05))
                    + 100.0 * f64::from(u8::from(ty == 1.0 && z > 0.05)),
            ),
            (
                "v_cmp",
                f64::from(u8::from(z > 0.05)) + 2.0 * f64::from(u8::from(ty == 2.0)) + 1000.0 * id,
            ),
            ("v_glob", glob),
            ("v_rho", density[k] * std::f64::consts::PI),
        ];
        for (name, want) in checks {
            let got = r[c(name)];
            assert!(
                (got - want).abs() <= 1e-9 * want.abs().max(1e-12),
                "particle {id}: {name} = {got}, expected {want}"
            );
        }
        assert!(close(r[c("fz")] / m, -9.81));
    }
}

#[test]
fn reduce_and_one_particle_values() {
    let (out, _) = run_ok(
        "variable ke atom 0.5*mass*(vx^2+vy^2+vz^2)
variable big atom r>0.0045
compute s all reduce sum v_ke
compute n all reduce sum v_big
compute mx light reduce max v_ke
variable k3 equal v_ke[3]
variable r2 equal c_rad[2]
variable x4 equal x[4]+vz[4]
thermo_style custom step ke c_s c_n c_mx v_k3 v_r2 v_x4
run 0
print \"X4 $(x[4]) R1 ${r2}\"
",
    );
    let ke = thermo_last(&out, "KinEng");
    let ke_col = if ke.is_nan() {
        thermo_last(&out, "ke")
    } else {
        ke
    };
    assert!(ke_col > 0.0, "{out}");
    assert!(
        (thermo_last(&out, "s") / ke_col - 1.0).abs() < 1e-6,
        "{out}"
    );
    assert_eq!(thermo_last(&out, "n"), 2.0, "{out}");
    // particle 3: mass 4/3 pi 0.006^3 1000, speed^2 0.25
    let m3 = 4.0 / 3.0 * std::f64::consts::PI * 0.006f64.powi(3) * 1000.0;
    assert!(
        (thermo_last(&out, "k3") / (0.125 * m3) - 1.0).abs() < 1e-6,
        "{out}"
    );
    // the largest of the light particles (1 and 3)
    let m1 = 4.0 / 3.0 * std::f64::consts::PI * 0.005f64.powi(3) * 2500.0;
    let mx = (0.5 * m1 * 1.04f64).max(0.125 * m3);
    assert!((thermo_last(&out, "mx") / mx - 1.0).abs() < 1e-6, "{out}");
    assert!((thermo_last(&out, "r2") - 0.004).abs() < 1e-12, "{out}");
    assert!((thermo_last(&out, "x4") - (-1.02)).abs() < 1e-9, "{out}");
    assert!(out.contains("X4 -0.02"), "{out}");
    assert!(out.contains("R1 0.004"), "{out}");
}

#[test]
fn redefined_between_runs_and_with_fix_adapt() {
    // an atom variable is evaluated afresh at each use; fix adapt (N = 0: when
    // a run starts) grows type 1 by 2 r (no change), then by 2.2 r
    let (_, dir) = run_ok(
        "variable a atom 2*r
dump d all custom 1 out.dump id radius mass v_a
fix grow light adapt 0 atom diameter v_a
run 0
variable a atom 2.2*r
run 1
",
    );
    let snaps = read_dump(&dir.path().join("out.dump"));
    let s = snaps.values().last().unwrap();
    let c = |n: &str| s.cols.iter().position(|x| x == n).unwrap();
    for r in &s.rows {
        let id = r[c("id")] as usize;
        let r0 = [0.005, 0.004, 0.006, 0.003][id - 1];
        let rho = [2500.0, 7800.0, 1000.0, 4000.0][id - 1];
        let grown = if id == 1 || id == 3 { 1.1 * r0 } else { r0 };
        assert!((r[c("radius")] / grown - 1.0).abs() < 1e-6, "{r:?}");
        let m = 4.0 / 3.0 * std::f64::consts::PI * grown.powi(3) * rho;
        assert!((r[c("mass")] / m - 1.0).abs() < 1e-5, "{r:?}");
        // the dump of step 1 comes after the growth: v_a is 2.2 r of the new radius
        assert!((r[c("v_a")] / (2.2 * grown) - 1.0).abs() < 1e-6, "{r:?}");
    }
}

#[test]
fn atom_variable_where_a_number_is_needed() {
    let e = run_err("variable a atom mass\nthermo_style custom step v_a\nrun 0\n");
    assert!(e.contains("variable a is atom-style"), "{e}");
    let e = run_err("variable a atom mass\nprint \"${a}\"\n");
    assert!(e.contains("variable a is atom-style"), "{e}");
    assert!(e.contains("cannot be used as a single number"), "{e}");
    let e = run_err("variable a atom mass\nprint \"$(v_a*2)\"\n");
    assert!(e.contains("variable a is atom-style"), "{e}");
    let e = run_err("variable a atom mass\nvariable e equal v_a+1\nprint \"$e\"\n");
    assert!(e.contains("variable a is atom-style"), "{e}");
}

#[test]
fn per_particle_outputs_need_atom_style() {
    let e = run_err("variable e equal 1\ndump d all custom 1 o.dump id v_e\n");
    assert!(e.contains("needs an atom-style variable"), "{e}");
    let e = run_err("dump d all custom 1 o.dump id v_nope\n");
    assert!(e.contains("unknown variable 'nope'"), "{e}");
    let e = run_err("variable a atom 1\ndump d all custom 1 o.dump id v_a[1]\n");
    assert!(e.contains("without an index"), "{e}");
    let e = run_err("variable e string abc\ncompute s all reduce sum v_e\n");
    assert!(e.contains("string-style"), "{e}");
}

#[test]
fn formula_errors_name_the_particle_or_the_problem() {
    let dump = "dump d all custom 1 o.dump id v_a\nrun 0\n";
    let e = run_err(&format!("variable a atom radius*2\n{dump}"));
    assert!(e.contains("'radius' is not an atom value"), "{e}");
    assert!(e.contains("use r"), "{e}");
    let e = run_err(&format!("variable a atom xu\n{dump}"));
    assert!(e.contains("property/atom"), "{e}");
    let e = run_err(&format!("variable a atom 1/(id-3)\n{dump}"));
    assert!(e.contains("Divide by 0"), "{e}");
    assert!(e.contains("particle ID 3"), "{e}");
    let e = run_err(&format!("variable a atom x[12]\n{dump}"));
    assert!(e.contains("no particle with ID 12"), "{e}");
    let e = run_err(&format!("variable a atom c_nope\n{dump}"));
    assert!(e.contains("unknown compute ID 'nope'"), "{e}");
    let e = run_err(&format!("variable a atom gmask(nope)\n{dump}"));
    assert!(e.contains("unknown group 'nope'"), "{e}");
    let e = run_err(&format!("variable a atom v_b\n{dump}"));
    assert!(e.contains("undefined variable 'b'"), "{e}");
    let e = run_err("variable a atom 2*(mass\n");
    assert!(e.contains("Missing ')'"), "{e}");
}

#[test]
fn self_reference_stops_with_a_message() {
    let e = run_err("variable a atom v_a+1\ndump d all custom 1 o.dump id v_a\nrun 0\n");
    assert!(e.contains("circular reference"), "{e}");
    // through another variable and a compute reduce of itself
    let e = run_err(
        "variable a atom 1\ncompute s all reduce sum v_a\nvariable b atom c_s+v_a\nvariable a atom v_b\ndump d all custom 1 o.dump id v_a\nrun 0\n",
    );
    assert!(e.contains("circular reference"), "{e}");
}
