//! fix insert/stream against LIGGGHTS 3.8.0: the reference runs of
//! tests/data/liggghts/insert_stream (what is deterministic: the insertion steps and
//! counts, the masses, the motion with the normal velocity until the release step, the
//! velocities after it; the positions on the face are random and compared as
//! statistics), errors at their words, and the installed tutorials insert_stream,
//! conveyor and meshGran (skipped where they are not installed).

mod common;
use common::*;
use std::path::Path;

/// Thermo rows (the lines between a `Step` header and `Loop time`) of a log or screen text.
fn thermo_rows(text: &str) -> Vec<Vec<f64>> {
    let mut on = false;
    let mut rows = Vec::new();
    for l in text.lines() {
        let w: Vec<&str> = l.split_whitespace().collect();
        if w.first() == Some(&"Step") {
            on = true;
            continue;
        }
        if l.starts_with("Loop time") {
            on = false;
        }
        if on && w.first().is_some_and(|s| s.parse::<i64>().is_ok()) {
            rows.push(w.iter().map(|v| v.parse().unwrap()).collect());
        }
    }
    rows
}

/// The `inserted N particle templates (mass M) at step S` lines, and the announcement's
/// second line.
fn insertion_lines(text: &str) -> Vec<String> {
    text.lines()
        .filter(|l| l.contains(": inserted ") || l.contains(" within "))
        .map(String::from)
        .collect()
}

fn column(s: &Snapshot, name: &str) -> usize {
    s.cols.iter().position(|c| c == name).unwrap()
}

/// Compare two dumps of the single-particle run: the same particles at the same steps,
/// velocities, angular velocities and forces to the bit, z to 1e-12 (the face point's
/// z is a barycentric sum), x and y as displacements from the particle's first row in
/// the file (the face point is random).
fn same_motion(reference: &Path, ours: &Path) {
    let a = read_dump(reference);
    let b = read_dump(ours);
    assert!(!a.is_empty());
    assert_eq!(
        a.keys().collect::<Vec<_>>(),
        b.keys().collect::<Vec<_>>(),
        "{}",
        ours.display()
    );
    let mut first_a = std::collections::HashMap::new();
    let mut first_b = std::collections::HashMap::new();
    for (step, sa) in &a {
        let sb = &b[step];
        assert_eq!(sa.cols, sb.cols);
        assert_eq!(sa.rows.len(), sb.rows.len(), "step {step}");
        let (x, z) = (column(sa, "x"), column(sa, "z"));
        for (ra, rb) in sa.rows.iter().zip(&sb.rows) {
            assert_eq!(ra[0], rb[0], "ids at step {step}");
            let fa = first_a.entry(ra[0] as i64).or_insert([ra[x], ra[x + 1]]);
            let fb = first_b.entry(rb[0] as i64).or_insert([rb[x], rb[x + 1]]);
            for k in 0..2 {
                let (da, db) = (ra[x + k] - fa[k], rb[x + k] - fb[k]);
                assert!(
                    (da - db).abs() < 1e-12,
                    "step {step} id {}: displacement {da} vs {db}",
                    ra[0]
                );
            }
            assert!(
                (ra[z] - rb[z]).abs() < 1e-12,
                "step {step} id {}: z {} vs {}",
                ra[0],
                ra[z],
                rb[z]
            );
            for c in z + 1..sa.cols.len() {
                assert_eq!(
                    ra[c].to_bits(),
                    rb[c].to_bits(),
                    "step {step} id {} column {}: {} vs {}",
                    ra[0],
                    sa.cols[c],
                    ra[c],
                    rb[c]
                );
            }
        }
    }
}

/// One particle per insertion (steps 1, 1429, 2857), inserted a radius upstream of the
/// face: it moves at (0, 0, -0.7) without rotation, whatever gravity does, until step
/// i + 714, where it takes the velocity (0.3, 0, -0.7) and omega (1, 2, 3), and then
/// falls freely: the same bits as LIGGGHTS.
#[test]
fn single_particles_move_and_are_released_as_in_liggghts() {
    let dir = copy_case("liggghts/insert_stream");
    let d = dir.path();
    let out = granroast_ok(d, &["-in", "in.single", "-log", "none"]);
    let lig = std::fs::read_to_string(d.join("log.single")).unwrap();
    assert_eq!(insertion_lines(&out), insertion_lines(&lig));
    assert!(out.contains(
        "INFO: Particle insertion ins: 1.000001 particles every 1428 steps - particle rate 70.028100  (mass rate 9.166657e-02)"
    ));
    let (ra, rb) = (thermo_rows(&lig), thermo_rows(&out));
    assert_eq!(ra.len(), rb.len());
    for (a, b) in ra.iter().zip(&rb) {
        assert_eq!((a[0], a[1], a[3], a[4]), (b[0], b[1], b[3], b[4]));
        assert!((a[2] - b[2]).abs() <= 1e-14 * a[2].abs(), "{a:?} {b:?}");
    }
    // copy_case gave the references; granroast wrote its own dumps over them
    let refs = copy_case("liggghts/insert_stream");
    for f in ["dump.w1", "dump.w2", "dump.coarse"] {
        same_motion(&refs.path().join(f), &d.join(f));
    }
    // the release steps: velocity (0, 0, -0.7) up to step 714, (0.3, 0, -0.7) at 715
    let w1 = read_dump(&d.join("dump.w1"));
    let vx = |step: i64| {
        let s = &w1[&step];
        s.rows[0][column(s, "vx")]
    };
    assert_eq!((vx(714), vx(715)), (0.0, 0.3));
}

/// 20 particles per insertion with overlapcheck (insert_every 1000, duration 600: an
/// extrusion of 0.012), 50 in all from step 1000: the counts, masses and kinetic energies
/// of LIGGGHTS, and particles spread through the extruded volume as there.
#[test]
fn batches_fill_the_extruded_volume_as_in_liggghts() {
    let dir = copy_case("liggghts/insert_stream");
    let d = dir.path();
    let lig_dump = read_dump(&d.join("dump.batches"));
    let out = granroast_ok(d, &["-in", "in.batches", "-log", "none"]);
    let lig = std::fs::read_to_string(d.join("log.batches")).unwrap();
    assert_eq!(insertion_lines(&out), insertion_lines(&lig));
    let (ra, rb) = (thermo_rows(&lig), thermo_rows(&out));
    assert_eq!(ra.len(), rb.len());
    for (a, b) in ra.iter().zip(&rb) {
        assert_eq!((a[0], a[1], a[3], a[4]), (b[0], b[1], b[3], b[4]));
        // all at v_n until the first release (step 1200 at the least depth, r); then the
        // release steps (random depths) decide
        let tol = if a[0] <= 1200.0 { 1e-12 } else { 1e-2 };
        assert!((a[2] - b[2]).abs() <= tol * a[2].abs(), "{a:?} {b:?}");
    }
    let ours = read_dump(&d.join("dump.batches"));
    let (r, l, z_face) = (0.004, 0.012, 0.15);
    let depths = |dump: &std::collections::BTreeMap<i64, Snapshot>| -> Vec<f64> {
        let mut all = Vec::new();
        for (step, s) in dump {
            let (x, z, vz) = (column(s, "x"), column(s, "z"), column(s, "vz"));
            let first_new = 20 * (*step as usize / 1000 - 1);
            for row in s.rows.iter().filter(|row| row[0] as usize > first_new) {
                // a new particle: on the face, between r and L + r upstream, at v_n
                for k in 0..2 {
                    assert!((0.02..=0.08).contains(&row[x + k]), "{row:?}");
                }
                let depth = row[z] - z_face;
                assert!(depth >= r - 1e-15 && depth <= l + r + 1e-15, "{row:?}");
                assert_eq!((row[vz - 2], row[vz - 1], row[vz]), (0.0, 0.0, -2.0));
                all.push(depth);
            }
            // no two particles overlap
            for (i, a) in s.rows.iter().enumerate() {
                for b in &s.rows[..i] {
                    let d2: f64 = (0..3).map(|k| (a[x + k] - b[x + k]).powi(2)).sum();
                    assert!(d2.sqrt() >= 2.0 * r - 1e-15, "step {step}: {a:?} {b:?}");
                }
            }
        }
        all
    };
    let (da, db) = (depths(&lig_dump), depths(&ours));
    assert_eq!((da.len(), db.len()), (50, 50));
    let mean = |v: &[f64]| v.iter().sum::<f64>() / v.len() as f64;
    // uniform over [r, L + r]: mean 0.01, standard error of a mean of 50 about 5e-4
    for m in [mean(&da), mean(&db)] {
        assert!((m - (r + l / 2.0)).abs() < 2e-3, "mean depth {m}");
    }
}

/// The error of `script` (a word marked, see `marked`) run with face.stl beside it.
fn face_error(script: &str, msg: &str) -> Option<String> {
    let dir = copy_case("liggghts/insert_stream");
    std::fs::write(
        dir.path().join("bent.stl"),
        "solid b\nfacet normal 0 0 1\nouter loop\nvertex 0.02 0.02 0.15\nvertex 0.08 0.02 0.15\nvertex 0.08 0.08 0.15\nendloop\nendfacet\nfacet normal 0 0 1\nouter loop\nvertex 0.02 0.02 0.15\nvertex 0.08 0.08 0.15\nvertex 0.02 0.02 0.1\nendloop\nendfacet\nendsolid b\n",
    )
    .unwrap();
    let (mark, text) = marked("in.x", script);
    std::fs::write(dir.path().join("in.x"), text).unwrap();
    let out = granroast(
        dir.path(),
        &["-in", "in.x", "-log", "none", "-screen", "none"],
    );
    error_problem(&out, &mark, msg)
}

const HEAD: &str = "units si
region reg block 0 0.1 0 0.1 0 0.2 units box
create_box 1 reg
fix m1 all property/global youngsModulus peratomtype 5.e6
fix m2 all property/global poissonsRatio peratomtype 0.45
fix m3 all property/global coefficientRestitution peratomtypepair 1 0.7
fix m4 all property/global coefficientFriction peratomtypepair 1 0.05
pair_style gran model hertz tangential history
pair_coeff * *
timestep 1e-5
fix pts1 all particletemplate/sphere 15485863 atom_type 1 density constant 2500 radius constant 0.005
fix pdd1 all particledistribution/discrete 15485867 1 pts1 1.0
fix face all mesh/surface file face.stl type 1
fix integr all nve/sphere
";

const INS: &str = "fix ins all insert/stream seed 32452843 distributiontemplate pdd1 nparticles 10 particlerate 1000";

#[test]
fn bad_input_is_an_error_at_its_word() {
    let cases: Vec<(String, &str)> = vec![
        (format!("{INS} vel constant 0 0 -1 extrude_length 0.1 ⟦⟧"), "needs 'insertion_face ID'"),
        (format!("{INS} vel constant 0 0 -1 insertion_face ⟦nope⟧ extrude_length 0.1"), "'nope' is not the ID of a fix mesh/surface (defined: face)"),
        (format!("{INS} vel constant 0 0 -1 insertion_face face ⟦⟧"), "needs 'extrude_length L' or 'insert_every N'"),
        (format!("{INS} vel constant 0 0 -1 insertion_face face insert_every 1000 extrude_length ⟦0.1⟧"), "give only one of insert_every and extrude_length"),
        (format!("{INS} vel constant 0 0 -1 insertion_face face extrude_length 0.1 duration ⟦100⟧"), "duration needs insert_every"),
        (format!("{INS} vel constant 0 0 -1 insertion_face face insert_every 1000 duration ⟦2000⟧"), "duration (2000) must not exceed insert_every (1000)"),
        (format!("{INS} ⟦vel⟧ constant 1 0 0 insertion_face face extrude_length 0.1"), "along the normal"),
        (format!("{INS} insertion_face face extrude_length 0.1 ⟦⟧"), "along the normal"),
        (format!("{INS} vel constant 0 0 -1 insertion_face face extrude_length ⟦0.01⟧"), "extrude_length 0.01 is too small"),
        (format!("{INS} vel constant 0 0 -1 insertion_face face extrude_length ⟦-1⟧"), "extrude_length must be positive"),
        (format!("{INS} vel constant 0 0 -1 insertion_face face extrude_length 0.1 ⟦region⟧ reg"), "unknown fix insert/stream keyword 'region'"),
        (format!("{INS} vel constant 0 0 -1 insertion_face face extrude_length 0.1 ntry_mc ⟦10⟧"), "ntry_mc must be at least 1000"),
        (format!("{INS} vel constant 0 0 -1 insertion_face face extrude_length 0.1 save_template ⟦yes⟧"), "not supported yet"),
        (format!("{INS} vel constant 0 0 -1 insertion_face face extrude_length 0.1 mass ⟦1⟧"), "give only one of nparticles and mass"),
        (format!("{INS} vel constant 0 0 -1 insertion_face face insert_every ⟦once⟧"), "expected an integer for insert_every"),
        (format!("fix bent all mesh/surface file bent.stl type 1\n{INS} vel constant 0 0 -1 insertion_face ⟦bent⟧ extrude_length 0.1"), "is not planar"),
        (format!("{INS} vel constant 0 0 -1 ⟦insert_every⟧ 10 insertion_face face\nrun 1"), "less than the largest diameter"),
        (format!("{INS} vel constant 0 0 -1000 insertion_face face extrude_length ⟦0.0001⟧ overlapcheck no\nrun 1"), "less than one step"),
        (format!("{INS} vel constant 0 0 -1 insertion_face ⟦face⟧ extrude_length 0.1\nfix mv all move/mesh mesh face linear 0 0 0.1\nrun 1"), "cannot move"),
        (format!("{INS} vel constant 0 0 -1 insertion_face ⟦face⟧ extrude_length 0.1\nrun 1"), "lies in the simulation box"),
    ];
    check_all_at_once(&cases, |(line, msg)| {
        face_error(&format!("{HEAD}{line}\n"), msg).map(|p| format!("{line}: {p}"))
    });
}

const TUTORIALS: &str = "/usr/share/doc/liggghts/examples/LIGGGHTS/Tutorials_public";

/// Run an installed tutorial unchanged (its meshes beside it); None where it is not
/// installed. The files may be gzip'd as the Debian package installs them.
fn run_tutorial(name: &str, script: &str) -> Option<String> {
    let src = Path::new(TUTORIALS).join(name);
    let find = |p: &Path| -> Option<Vec<u8>> {
        if let Ok(b) = std::fs::read(p) {
            return Some(b);
        }
        let gz = std::process::Command::new("gzip")
            .arg("-dc")
            .arg(format!("{}.gz", p.display()))
            .output()
            .ok()?;
        gz.status.success().then_some(gz.stdout)
    };
    let Some(text) = find(&src.join(script)) else {
        eprintln!("skipped: {} is not installed", src.join(script).display());
        return None;
    };
    let dir = tempfile::tempdir().unwrap();
    std::fs::create_dir(dir.path().join("post")).unwrap();
    std::fs::create_dir(dir.path().join("meshes")).unwrap();
    for e in std::fs::read_dir(src.join("meshes")).unwrap() {
        let p = e.unwrap().path();
        let name = p.file_name().unwrap().to_string_lossy().to_string();
        let stl = name.trim_end_matches(".gz");
        let bytes = find(&src.join("meshes").join(stl)).unwrap();
        std::fs::write(dir.path().join("meshes").join(stl), bytes).unwrap();
    }
    std::fs::write(dir.path().join(script), text).unwrap();
    Some(granroast_ok(dir.path(), &["-in", script, "-log", "none"]))
}

/// (step, count, mass) of each insertion.
fn insertions(out: &str) -> Vec<(i64, usize, f64)> {
    out.lines()
        .filter_map(|l| l.split(": inserted ").nth(1))
        .map(|l| {
            let w: Vec<&str> = l.split_whitespace().collect();
            let mass = w[4].trim_end_matches(')').parse().unwrap();
            (w[7].parse().unwrap(), w[0].parse().unwrap(), mass)
        })
        .collect()
}

/// insert_stream: 300 particles every 30000 steps (extrude_length 0.6 at |v_n| = 2,
/// dt 1e-5), at the steps LIGGGHTS inserts them, each batch's mass within LIGGGHTS's
/// (23.43 and 23.56: the split between the two templates is random), all moving at
/// v_n when inserted (the kinetic energy of step 1 is LIGGGHTS's to all digits), and
/// the kinetic energy at the end near LIGGGHTS's 2182.39. About 15 s.
#[test]
fn tutorial_insert_stream_pours_as_liggghts() {
    let Some(out) = run_tutorial("insert_stream", "in.insert_stream") else {
        return;
    };
    assert!(out.contains("INFO: Particle insertion ins: 300.000000 particles every 30000 steps - particle rate 1000.000000  (mass rate 7.833093e+01)\n      5000 particles (mass 3.916547e+02) within 480000 steps"), "{out}");
    let ins = insertions(&out);
    let steps: Vec<(i64, usize)> = ins.iter().map(|&(s, n, _)| (s, n)).collect();
    assert_eq!(steps, [(1, 300), (30001, 300), (60001, 300), (90001, 300)]);
    for &(_, _, m) in &ins {
        assert!((23.2..23.8).contains(&m), "{m}");
    }
    let rows = thermo_rows(&out);
    let step1 = rows.iter().find(|r| r[0] == 1.0).unwrap();
    assert_eq!(format!("{:.6}", step1[2]), "47.118654");
    let last = rows.last().unwrap();
    assert_eq!((last[0], last[1]), (100001.0, 1200.0));
    assert!((last[2] / 2182.3925 - 1.0).abs() < 0.03, "{last:?}");
}

/// conveyor: mass 30 at massrate 30 (382 particles, 38.299 per insertion every 10000
/// steps: 38 or 39), all inserted by step 90001 as in LIGGGHTS. About 10 s.
#[test]
fn tutorial_conveyor_inserts_the_mass_as_liggghts() {
    let Some(out) = run_tutorial("conveyor", "in.conveyor") else {
        return;
    };
    assert!(out.contains("INFO: Particle insertion ins: 38.299046 particles every 10000 steps - particle rate 382.990455  (mass rate 3.000000e+01)\n      382 particles (mass 2.992242e+01) within 90000 steps"), "{out}");
    let ins = insertions(&out);
    assert_eq!(ins.len(), 10);
    for (k, &(s, n, _)) in ins.iter().enumerate() {
        assert_eq!(s, 1 + 10000 * k as i64);
        assert!(k == 9 || n == 38 || n == 39, "{ins:?}");
    }
    assert_eq!(ins.iter().map(|i| i.1).sum::<usize>(), 382);
    let total: f64 = ins.iter().map(|i| i.2).sum();
    assert!((total - 29.92).abs() < 0.4, "{total}");
}

/// meshGran: 20 particles every 400 steps through a face under a CAD mesh, 500 by the
/// unfix at step 10000, none lost by step 40000, as in LIGGGHTS. About 20 s.
#[test]
fn tutorial_mesh_gran_inserts_as_liggghts() {
    let Some(out) = run_tutorial("meshGran", "in.meshGran") else {
        return;
    };
    let ins = insertions(&out);
    assert_eq!(ins.len(), 25);
    assert!(ins
        .iter()
        .enumerate()
        .all(|(k, &(s, n, _))| s == 1 + 400 * k as i64 && n == 20));
    let last = thermo_rows(&out).last().unwrap().clone();
    assert_eq!((last[0], last[1]), (40000.0, 500.0));
}
