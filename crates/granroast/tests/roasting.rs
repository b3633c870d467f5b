//! `fix heat/gran/roasting` against its closed forms (shared/spec: the user's
//! documentation and the decisions on how to read it).

mod common;
use common::*;
use std::path::Path;

const PI: f64 = std::f64::consts::PI;

/// One particle (d = 6.4 mm, rho = 1170) alone in a box; `extra` goes before `run`.
fn one_particle(
    roast_heat: f64,
    roast_temp: f64,
    fix_tail: &str,
    extra: &str,
    steps: usize,
) -> String {
    format!(
        "atom_style granular\natom_modify map array\nboundary f f f\nnewton off\nunits si\n\
         region box block -0.01 0.01 -0.01 0.01 -0.01 0.01 units box\ncreate_box 1 box\n\
         read_data_placeholder\n\
         fix tc all property/global thermalCapacity peratomtype 2000\n\
         fix tk all property/global thermalConductivity peratomtype 0.2\n\
         fix rh all property/global roastHeat peratomtype {roast_heat}\n\
         fix rt all property/global roastTemp peratomtype {roast_temp}\n\
         timestep 0.01\n\
         fix roast all heat/gran/roasting initial_temperature 300 {fix_tail}\n\
         {extra}\n\
         thermo_style custom step f_roast f_roast[1] f_roast[2] f_roast[3] f_roast[4] f_roast[5]\n\
         thermo_modify format float %.17g\nthermo 1000000\n\
         dump d all custom 1 dump.one id f_Temp f_roastDegree f_heatFlux\n\
         dump_modify d format \"%d %.17g %.17g %.17g\"\n\
         run {steps}\n"
    )
}

/// Place the particle: granroast has no create_atoms, so the script reads a tiny data file.
fn write_case(dir: &Path, script: &str) {
    let data = "one particle\n\n1 atoms\n1 atom types\n\n-0.01 0.01 xlo xhi\n-0.01 0.01 ylo yhi\n-0.01 0.01 zlo zhi\n\nAtoms\n\n1 1 0.0064 1170 0 0 0\n";
    std::fs::write(dir.join("data.one"), data).unwrap();
    let script = script
        .replace(
            "region box block -0.01 0.01 -0.01 0.01 -0.01 0.01 units box\ncreate_box 1 box\n",
            "",
        )
        .replace("read_data_placeholder", "read_data data.one");
    std::fs::write(dir.join("in.x"), script).unwrap();
}

/// (T, RD, heatFlux) per step from the one-particle dump.
fn series(dir: &Path) -> Vec<(f64, f64, f64)> {
    read_dump(&dir.join("dump.one"))
        .values()
        .map(|s| (s.rows[0][1], s.rows[0][2], s.rows[0][3]))
        .collect()
}

fn mass() -> f64 {
    4.0 * PI / 3.0 * 0.0032f64.powi(3) * 1170.0
}

#[test]
fn endothermic_plateau_under_constant_source() {
    let dir = tempfile::tempdir().unwrap();
    let (q, lh, tr, cp, dt): (f64, f64, f64, f64, f64) = (0.5, -2.0e5, 400.0, 2000.0, 0.01);
    let m = mass();
    let plateau = m * lh.abs() / q; // seconds
    let heat_to_tr = m * cp * (tr - 300.0) / q;
    let steps = ((heat_to_tr + plateau) / dt) as usize + 2000;
    let script = one_particle(
        lh,
        tr,
        "conduction no",
        "set atom 1 property/atom heatSource 0.5",
        steps,
    );
    write_case(dir.path(), &script);
    let out = granroast_ok(dir.path(), &["-in", "in.x", "-log", "none"]);
    let s = series(dir.path());
    assert_eq!(s.len(), steps + 1);
    let rise = dt * q / (m * cp);
    let mut first_plateau = None;
    let mut last_plateau = None;
    for (n, &(t, rd, _)) in s.iter().enumerate() {
        // energy: heat in = thermal energy gained + heat taken by the reaction
        let input = q * dt * n as f64;
        let stored = m * cp * (t - 300.0) + m * lh.abs() * rd;
        assert!(
            (stored - input).abs() <= 1e-10 * input.max(1e-30),
            "step {n}: {stored} vs {input}"
        );
        assert!(
            t <= tr + rise * (1.0 + 1e-9) || rd >= 1.0,
            "step {n}: T = {t} more than one step above Tr"
        );
        if n > 0 {
            assert!(rd >= s[n - 1].1, "roastDegree decreased at step {n}");
        }
        if rd > 0.0 && rd < 1.0 {
            first_plateau.get_or_insert(n);
            last_plateau = Some(n);
        }
        if rd == 0.0 {
            // linear rise before the reaction
            let expect = 300.0 + rise * n as f64;
            assert!(
                (t - expect).abs() < 1e-9 * expect,
                "step {n}: {t} vs {expect}"
            );
        }
    }
    let (a, b) = (first_plateau.unwrap(), last_plateau.unwrap());
    let duration = (b - a + 1) as f64 * dt;
    assert!(
        (duration - plateau).abs() <= 2.0 * dt,
        "plateau lasted {duration} s, expected {plateau} s"
    );
    // after the reaction the temperature rises again at the same rate
    let (t_end, rd_end, _) = s[steps];
    assert_eq!(rd_end, 1.0);
    assert!(t_end > tr + 100.0 * rise);
    assert!(((s[steps].0 - s[steps - 1].0) - rise).abs() < 1e-9);
    assert!(out.contains("Loop time"));
}

#[test]
fn exothermic_held_above_roast_temperature() {
    let dir = tempfile::tempdir().unwrap();
    let (lh, tr, ts, cp, dt, d) = (1.0e5, 400.0, 2.0e3, 2000.0, 0.01, 0.0064);
    let script = one_particle(
        lh,
        tr,
        &format!("conduction no time_scale {ts}"),
        "set atom 1 property/atom Temp 500",
        2000,
    );
    write_case(dir.path(), &script);
    granroast_ok(
        dir.path(),
        &["-in", "in.x", "-log", "none", "-screen", "none"],
    );
    let s = series(dir.path());
    for (n, &(t, rd, _)) in s.iter().enumerate() {
        let exact = 1.0 - (-(n as f64) * dt / (ts * d)).exp();
        assert!(
            (rd - exact).abs() < 1e-12,
            "step {n}: roastDegree {rd} vs {exact}"
        );
        let t_expect = 500.0 + lh * rd / cp;
        assert!((t - t_expect).abs() < 1e-9, "step {n}: T {t} vs {t_expect}");
    }
}

#[test]
fn endothermic_set_above_roast_temperature_returns_in_one_step() {
    let dir = tempfile::tempdir().unwrap();
    let script = one_particle(
        -2.0e5,
        400.0,
        "conduction no",
        "set atom 1 property/atom Temp 450",
        3,
    );
    write_case(dir.path(), &script);
    granroast_ok(
        dir.path(),
        &["-in", "in.x", "-log", "none", "-screen", "none"],
    );
    let s = series(dir.path());
    assert_eq!(s[0].0, 450.0);
    assert!(
        (s[1].0 - 400.0).abs() < 1e-10,
        "T after one step: {}",
        s[1].0
    );
    let m = mass();
    let expect_rd = m * 2000.0 * 50.0 / (2.0e5 * m);
    assert!((s[1].1 - expect_rd).abs() < 1e-12);
    assert_eq!(s[2], s[1], "nothing happens at T = Tr (strict comparison)");
}

#[test]
fn documented_example_line_runs() {
    let dir = tempfile::tempdir().unwrap();
    let script = one_particle(-1.0e5, 350.0, "", "", 10).replace(
        "fix roast all heat/gran/roasting initial_temperature 300 ",
        "fix roast all heat/gran/roasting initial_temperature 273.15 parameters 1.e4 0 0 0",
    );
    write_case(dir.path(), &script);
    granroast_ok(
        dir.path(),
        &["-in", "in.x", "-log", "none", "-screen", "none"],
    );
    assert_eq!(series(dir.path())[10].0, 273.15);
}

/// A static bed of two types: endothermic type 1, exothermic type 2, a hot region,
/// part of the bed outside the fix group.
fn bed_script(conduction: &str) -> String {
    format!(
        "atom_style granular\natom_modify map array\nboundary f f f\nnewton off\nunits si\n\
         read_data data.lattice\nneighbor 0.0005 bin\nneigh_modify delay 0\n\
         fix m1 all property/global youngsModulus peratomtype 5e6 1e7\n\
         fix m2 all property/global poissonsRatio peratomtype 0.45 0.3\n\
         fix m3 all property/global coefficientRestitution peratomtypepair 2 0.7 0.6 0.6 0.8\n\
         fix m4 all property/global coefficientFriction peratomtypepair 2 0.5 0.3 0.3 0.4\n\
         pair_style gran model hertz tangential history\npair_coeff * *\ntimestep 1e-3\n\
         fix ftco all property/global thermalConductivity peratomtype 10 2\n\
         fix ftca all property/global thermalCapacity peratomtype 1000 800\n\
         fix rh all property/global roastHeat peratomtype -5e4 2e4\n\
         fix rt all property/global roastTemp peratomtype 450 420\n\
         region inner block INF 0.03 INF INF INF INF units box\n\
         group inner region inner\n\
         fix roast inner heat/gran/roasting initial_temperature 300 time_scale 50 conduction {conduction}\n\
         fix floor all wall/gran model hertz tangential history primitive type 2 zplane 0.0 temperature 500\n\
         region hot block INF 0.012 INF INF INF INF units box\n\
         set region hot property/atom Temp 800\n\
         group outside subtract all inner\n\
         set group outside property/atom Temp 650 property/atom roastDegree 0.3\n\
         set group inner property/atom heatSource 0.01\n\
         thermo_style custom step f_roast[1] f_roast[4] f_roast[5]\n\
         thermo_modify format float %.17g\nthermo 1\n\
         dump d all custom 100 dump.bed id type f_Temp f_roastDegree\n\
         dump_modify d format \"%d %d %.17g %.17g\" sort id\n\
         run 2000\n"
    )
}

fn run_bed(conduction: &str) -> (tempfile::TempDir, String) {
    let dir = copy_case("reference/heat_lattice");
    std::fs::write(dir.path().join("in.bed"), bed_script(conduction)).unwrap();
    let out = granroast_ok(dir.path(), &["-in", "in.bed", "-log", "none"]);
    (dir, out)
}

#[test]
fn bed_energy_bookkeeping_and_group_semantics() {
    let (dir, out) = run_bed("yes");
    let rows: Vec<Vec<f64>> = out
        .lines()
        .filter(|l| {
            l.split_whitespace().count() == 4
                && l.trim_start().starts_with(|c: char| c.is_ascii_digit())
        })
        .map(|l| l.split_whitespace().map(|v| v.parse().unwrap()).collect())
        .collect();
    assert_eq!(rows.len(), 2001);
    let e0 = rows[0][1];
    for r in &rows {
        let closed = e0 + r[2] + r[3];
        assert!(
            (r[1] - closed).abs() <= 1e-10 * r[1].abs(),
            "step {}: {} vs {}",
            r[0],
            r[1],
            closed
        );
    }
    assert!(rows[2000][2] != 0.0, "some reaction must have happened");
    let dump = read_dump(&dir.path().join("dump.bed"));
    let mut prev: Option<&Snapshot> = None;
    for snap in dump.values() {
        for (k, row) in snap.rows.iter().enumerate() {
            let in_group = row.len() == 4 && row[0] > 0.0;
            let _ = in_group;
            if let Some(p) = prev {
                assert!(
                    row[3] >= p.rows[k][3],
                    "roastDegree of particle {} decreased",
                    row[0]
                );
            }
        }
        prev = Some(snap);
    }
    // particles outside the group keep T and roastDegree
    let last = dump.values().last().unwrap();
    let first = dump.values().next().unwrap();
    let mut outside = 0;
    for (a, b) in first.rows.iter().zip(&last.rows) {
        if a[2] == 650.0 && a[3] == 0.3 {
            outside += 1;
            assert_eq!(b[2], 650.0);
            assert_eq!(b[3], 0.3);
        }
    }
    assert!(
        outside > 100,
        "expected particles outside the group, found {outside}"
    );
}

#[test]
fn conduction_no_gives_the_closed_forms() {
    let (dir, _) = run_bed("no");
    let dump = read_dump(&dir.path().join("dump.bed"));
    let (step, last) = dump.iter().last().unwrap();
    let t = *step as f64 * 1e-3;
    let data = std::fs::read_to_string(dir.path().join("data.lattice")).unwrap();
    let particle: std::collections::HashMap<i64, (f64, f64)> = data
        .lines()
        .filter_map(|l| {
            let w: Vec<f64> = l
                .split_whitespace()
                .filter_map(|v| v.parse().ok())
                .collect();
            (w.len() == 7).then(|| (w[0] as i64, (w[2] / 2.0, w[3])))
        })
        .collect();
    let first = dump.values().next().unwrap();
    let mut exo_hot = 0;
    for (a, b) in first.rows.iter().zip(&last.rows) {
        let (id, ty, t0) = (a[0] as i64, a[1] as i64, a[2]);
        if t0 == 650.0 {
            continue; // outside the group
        }
        let (r, rho) = particle[&id];
        let m = 4.0 * PI / 3.0 * r * r * r * rho;
        if ty == 2 && t0 > 420.0 {
            // exothermic above Tr from the start: RD = 1 - exp(-t / (ts d))
            let exact = 1.0 - (-t / (50.0 * 2.0 * r)).exp();
            assert!(
                (b[3] - exact).abs() < 1e-12,
                "particle {id}: {} vs {exact}",
                b[3]
            );
            exo_hot += 1;
        }
        if ty == 1 && t0 > 450.0 {
            // endothermic: the reaction takes cp (T0 - Tr) per kg but at most |lh| (then RD = 1)
            let heated = 0.01 * t / (m * 1000.0);
            if 1000.0 * (t0 - 450.0) >= 5e4 {
                assert_eq!(b[3], 1.0);
                let expect = t0 - 5e4 / 1000.0 + heated;
                assert!(
                    (b[2] - expect).abs() < 1e-9 * expect,
                    "particle {id}: {} vs {expect}",
                    b[2]
                );
            } else {
                assert!(
                    b[2] <= 450.0 + 0.01 * 1e-3 / (m * 1000.0) * 1.000001,
                    "particle {id} at {}",
                    b[2]
                );
            }
        }
    }
    assert!(exo_hot > 10);
}

#[test]
fn roasting_errors() {
    let cases: &[(&str, &str, &str)] = &[
        (
            "time_scale 10 parameters 1e4 0 0 0",
            "both time_scale and parameters",
            "parameters",
        ),
        ("parameters 1e4 0 2 0", "p3 = 2", "2"),
        ("", "needs a time scale", "fix"),
        ("time_scale 10 bogus 1", "unknown keyword 'bogus'", "bogus"),
    ];
    for (tail, msg, word) in cases {
        let dir = tempfile::tempdir().unwrap();
        let script = one_particle(1.0e5, 400.0, tail, "", 1);
        write_case(dir.path(), &script);
        let out = granroast(
            dir.path(),
            &["-in", "in.x", "-log", "none", "-screen", "none"],
        );
        let err = String::from_utf8_lossy(&out.stderr);
        assert_eq!(out.status.code(), Some(1), "{tail}: {err}");
        assert!(err.starts_with("ERROR: in.x:"), "{err}");
        assert!(err.contains(msg), "{tail}: expected '{msg}' in {err}");
        let caret_line = err.lines().nth(2).unwrap_or("");
        let line = err.lines().nth(1).unwrap_or("");
        let col = caret_line.find('^').unwrap();
        assert!(
            line[col..].starts_with(word),
            "{tail}: caret under '{}'",
            &line[col..]
        );
    }
    // missing property: names the line to add
    let dir = tempfile::tempdir().unwrap();
    let script = one_particle(1.0e5, 400.0, "time_scale 10", "", 1)
        .replace("fix rt all property/global roastTemp peratomtype 400\n", "");
    write_case(dir.path(), &script);
    let out = granroast(
        dir.path(),
        &["-in", "in.x", "-log", "none", "-screen", "none"],
    );
    let err = String::from_utf8_lossy(&out.stderr);
    assert!(
        err.contains("fix m_roastTemp all property/global roastTemp peratomtype"),
        "{err}"
    );
    // heat counted twice
    let dir = tempfile::tempdir().unwrap();
    let script = one_particle(
        1.0e5,
        400.0,
        "time_scale 10",
        "fix ht all heat/gran initial_temperature 300",
        1,
    );
    write_case(dir.path(), &script);
    let out = granroast(
        dir.path(),
        &["-in", "in.x", "-log", "none", "-screen", "none"],
    );
    let err = String::from_utf8_lossy(&out.stderr);
    assert_eq!(out.status.code(), Some(1));
    assert!(err.contains("counted twice"), "{err}");
    // roastDegree outside [0, 1]
    let dir = tempfile::tempdir().unwrap();
    let script = one_particle(
        1.0e5,
        400.0,
        "time_scale 10",
        "set atom 1 property/atom roastDegree 1.5",
        1,
    );
    write_case(dir.path(), &script);
    let out = granroast(
        dir.path(),
        &["-in", "in.x", "-log", "none", "-screen", "none"],
    );
    assert!(String::from_utf8_lossy(&out.stderr).contains("between 0 and 1"));
}
