//! Acceptance: LIGGGHTS tutorials (as installed by the Debian package
//! liggghts 3.8.0) run unchanged through granroast, and the measured numbers
//! fall in the scatter LIGGGHTS itself shows over insertion seeds
//! (tests/data/tutorials/<name>/liggghts_scatter.csv, made by
//! tests/data/tutorials/run_scatter.sh; see the README there).
//!
//! The tutorials are not copied into this repository: the tests read them
//! from the installed examples and are skipped (with a message) where those
//! are missing.

mod common;
use common::*;
use std::path::{Path, PathBuf};

const TUTORIALS: &str = "/usr/share/doc/liggghts/examples/LIGGGHTS/Tutorials_public";

/// The installed tutorial script, or `None` (and a note) if it is not installed.
fn tutorial(name: &str, script: &str) -> Option<PathBuf> {
    let p = Path::new(TUTORIALS).join(name).join(script);
    if p.is_file() {
        Some(p)
    } else {
        eprintln!("skipped: {} is not installed", p.display());
        None
    }
}

/// One row of a scatter table.
#[derive(Debug, Clone)]
struct Row {
    inserted: f64,
    max_z: f64,
    mean_z: f64,
    ke_final: f64,
    ke_run2: f64,
}

fn scatter(name: &str) -> Vec<Row> {
    let p = data_dir().join(format!("tutorials/{name}/liggghts_scatter.csv"));
    let text = std::fs::read_to_string(&p).unwrap();
    let mut lines = text.lines();
    let head: Vec<&str> = lines.next().unwrap().split(',').collect();
    let col = |n: &str| head.iter().position(|h| *h == n).unwrap();
    lines
        .map(|l| {
            let v: Vec<f64> = l.split(',').map(|x| x.parse().unwrap()).collect();
            Row {
                inserted: v[col("inserted")],
                max_z: v[col("max_z")],
                mean_z: v[col("mean_z")],
                ke_final: v[col("ke_final")],
                ke_run2: v[col("ke_run2")],
            }
        })
        .collect()
}

fn range(rows: &[Row], f: impl Fn(&Row) -> f64) -> (f64, f64) {
    rows.iter()
        .map(f)
        .fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), v| {
            (a.min(v), b.max(v))
        })
}

/// Last value of the thermo column `name` in each thermo table of `out`.
fn thermo_last(out: &str, name: &str) -> Vec<f64> {
    let mut res = Vec::new();
    let mut col = None;
    for l in out.lines() {
        let w: Vec<&str> = l.split_whitespace().collect();
        if w.first() == Some(&"Step") {
            col = w.iter().position(|c| *c == name);
            res.push(f64::NAN);
            continue;
        }
        if let Some(c) = col {
            match w.get(c).and_then(|v| v.parse::<f64>().ok()) {
                Some(v) if w[0].parse::<i64>().is_ok() => *res.last_mut().unwrap() = v,
                _ => col = None,
            }
        }
    }
    res
}

/// heatTransfer_1: insert/pack of 890 spheres into a cylinder, settling on
/// primitive walls, then heat conduction. About 15 s in release mode.
#[test]
fn heat_transfer_1_settles_like_liggghts() {
    let Some(src) = tutorial("heatTransfer_1", "in.heatGran") else {
        return;
    };
    let dir = tempfile::tempdir().unwrap();
    std::fs::create_dir(dir.path().join("post")).unwrap();
    let mut script = std::fs::read_to_string(src).unwrap();
    // measure the final state (does not change it)
    script.push_str("\ndump fin all custom 1 final.dump id type radius x y z vx vy vz\nrun 0\n");
    std::fs::write(dir.path().join("in.heatGran"), script).unwrap();
    let out = granroast_ok(dir.path(), &["-in", "in.heatGran", "-log", "none"]);
    let lig = scatter("heatTransfer_1");

    let n: usize = out
        .lines()
        .filter(|l| l.contains("particle templates") && l.contains(": inserted "))
        .map(|l| {
            l.split(": inserted ")
                .nth(1)
                .unwrap()
                .split(' ')
                .next()
                .unwrap()
                .parse::<usize>()
                .unwrap()
        })
        .sum();
    let (lo, hi) = range(&lig, |r| r.inserted);
    assert!(
        (lo - 1.0..=hi + 1.0).contains(&(n as f64)),
        "inserted {n}, LIGGGHTS {lo}..{hi}"
    );

    let snap = read_dump(&dir.path().join("final.dump"));
    let s = snap.values().last().unwrap();
    assert_eq!(s.rows.len(), n);
    let z = s.cols.iter().position(|c| c == "z").unwrap();
    let zs: Vec<f64> = s.rows.iter().map(|r| r[z]).collect();
    let max_z = zs.iter().copied().fold(f64::NEG_INFINITY, f64::max);
    let mean_z = zs.iter().sum::<f64>() / zs.len() as f64;
    // bed height: mean within 0.5 mm of the LIGGGHTS range (its spread is 0.25 mm),
    // top particle within one diameter (8 mm: one particle resting on the surface or not)
    let (lo, hi) = range(&lig, |r| r.mean_z);
    assert!(
        mean_z > lo - 5e-4 && mean_z < hi + 5e-4,
        "mean z {mean_z}, LIGGGHTS {lo}..{hi}"
    );
    let (lo, hi) = range(&lig, |r| r.max_z);
    assert!(
        max_z > lo - 8e-3 && max_z < hi + 8e-3,
        "max z {max_z}, LIGGGHTS {lo}..{hi}"
    );

    // kinetic energy: settled at step 20000 and at the end, as small as LIGGGHTS
    // (which scatters over orders of magnitude between seeds)
    let ke = thermo_last(&out, "KinEng");
    assert!(ke.len() >= 4, "{out}");
    let (_, hi) = range(&lig, |r| r.ke_run2);
    assert!(
        ke[1] < 10.0 * hi,
        "KE at step 20000 {}, LIGGGHTS up to {hi}",
        ke[1]
    );
    let (_, hi) = range(&lig, |r| r.ke_final);
    assert!(
        ke[ke.len() - 1] < 100.0 * hi,
        "final KE {}, LIGGGHTS up to {hi}",
        ke[ke.len() - 1]
    );
}

/// packing: the insertion phase only (the growth needs `variable atom` and
/// `fix adapt`, which granroast does not have yet): 337-338 spheres of two
/// sizes, no overlaps.
#[test]
fn packing_insertion_like_liggghts() {
    let Some(src) = tutorial("packing", "in.packing") else {
        return;
    };
    let dir = tempfile::tempdir().unwrap();
    std::fs::create_dir(dir.path().join("post")).unwrap();
    let text = std::fs::read_to_string(src).unwrap();
    let cut = text
        .find("unfix\t\tins")
        .expect("the packing script unfixes ins");
    let script = format!(
        "{}\ndump fin all custom 1 final.dump id type radius x y z vx vy vz\ndump_modify fin format \"%d %d %.17g %.17g %.17g %.17g %.17g %.17g %.17g\"\nrun 0\n",
        &text[..cut]
    );
    std::fs::write(dir.path().join("in.packing"), script).unwrap();
    let out = granroast_ok(dir.path(), &["-in", "in.packing", "-log", "none"]);
    let lig = scatter("packing");
    let snap = read_dump(&dir.path().join("final.dump"));
    let s = snap.values().last().unwrap();
    let (lo, hi) = range(&lig, |r| r.inserted);
    let n = s.rows.len() as f64;
    assert!(
        (lo - 1.0..=hi + 1.0).contains(&n),
        "inserted {n}, LIGGGHTS {lo}..{hi}\n{out}"
    );
    let c = |n: &str| s.cols.iter().position(|x| x == n).unwrap();
    let (r, x, y, z) = (c("radius"), c("x"), c("y"), c("z"));
    for i in 0..s.rows.len() {
        for j in 0..i {
            let (a, b) = (&s.rows[i], &s.rows[j]);
            let d = ((a[x] - b[x]).powi(2) + (a[y] - b[y]).powi(2) + (a[z] - b[z]).powi(2)).sqrt();
            assert!(d >= a[r] + b[r] - 1e-12, "{i} and {j} overlap");
        }
    }
    assert!(out.contains("number%=63.708005%"), "{out}");
}
