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

/// One row of a scatter table (the temperature and moving-mesh columns are
/// NaN where the table has none).
#[derive(Debug, Clone)]
struct Row {
    inserted: f64,
    max_z: f64,
    mean_z: f64,
    ke_final: f64,
    ke_run2: f64,
    mean_t: f64,
    min_t: f64,
    max_t: f64,
    mean_x: f64,
    ke_30000: f64,
    ke_45000: f64,
    erot_45000: f64,
    erot_70000: f64,
}

fn scatter(name: &str) -> Vec<Row> {
    let p = data_dir().join(format!("tutorials/{name}/liggghts_scatter.csv"));
    let text = std::fs::read_to_string(&p).unwrap();
    let mut lines = text.lines();
    let head: Vec<&str> = lines.next().unwrap().split(',').collect();
    let col = |n: &str| head.iter().position(|h| *h == n);
    lines
        .map(|l| {
            let v: Vec<f64> = l.split(',').map(|x| x.parse().unwrap()).collect();
            let get = |n: &str| col(n).map_or(f64::NAN, |k| v[k]);
            Row {
                inserted: get("inserted"),
                max_z: get("max_z"),
                mean_z: get("mean_z"),
                ke_final: get("ke_final"),
                ke_run2: get("ke_run2"),
                mean_t: get("mean_T"),
                min_t: get("min_T"),
                max_t: get("max_T"),
                mean_x: get("mean_x"),
                ke_30000: get("ke_30000"),
                ke_45000: get("ke_45000"),
                erot_45000: get("erot_45000"),
                erot_70000: get("erot_70000"),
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

/// The LIGGGHTS range of a measure widened on each side by its own spread
/// (five seeds underestimate the scatter), and by at least `floor`.
fn band(rows: &[Row], f: impl Fn(&Row) -> f64, floor: f64) -> (f64, f64) {
    let (lo, hi) = range(rows, f);
    let w = (hi - lo).max(floor);
    (lo - w, hi + w)
}

/// Assert that `v` lies in `(lo, hi)`.
fn within(what: &str, v: f64, (lo, hi): (f64, f64)) {
    assert!(
        v > lo && v < hi,
        "{what} {v}: outside {lo} .. {hi} (the LIGGGHTS scatter, widened)"
    );
}

/// Number of particles inserted, from the `inserted N particle templates` lines.
fn inserted(out: &str) -> usize {
    out.lines()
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
        .sum()
}

/// Run tutorial `name` unchanged, with `dump fin all custom 1 final.dump FIELDS`
/// and `run 0` appended (they measure the final state and do not change it).
/// Returns the screen output and the final snapshot.
fn run_tutorial(name: &str, script: &str, fields: &str) -> Option<(String, Snapshot)> {
    run_tutorial_in(name, script, fields).map(|(_, out, s)| (out, s))
}

/// [`run_tutorial`], also returning the directory it ran in (with the
/// tutorial's `post/` output). A `meshes/` folder of the tutorial is copied
/// next to the script.
fn run_tutorial_in(
    name: &str,
    script: &str,
    fields: &str,
) -> Option<(tempfile::TempDir, String, Snapshot)> {
    let src = tutorial(name, script)?;
    let dir = tempfile::tempdir().unwrap();
    std::fs::create_dir(dir.path().join("post")).unwrap();
    let meshes = src.parent().unwrap().join("meshes");
    if meshes.is_dir() {
        let to = dir.path().join("meshes");
        std::fs::create_dir(&to).unwrap();
        for e in std::fs::read_dir(&meshes).unwrap() {
            let e = e.unwrap();
            std::fs::copy(e.path(), to.join(e.file_name())).unwrap();
        }
    }
    let mut text = std::fs::read_to_string(src).unwrap();
    let formats: Vec<&str> = fields
        .split_whitespace()
        .map(|f| {
            if f == "id" || f == "type" {
                "%d"
            } else {
                "%.17g"
            }
        })
        .collect();
    text.push_str(&format!(
        "\ndump fin all custom 1 final.dump {fields}\ndump_modify fin format \"{}\"\nrun 0\n",
        formats.join(" ")
    ));
    std::fs::write(dir.path().join(script), text).unwrap();
    let out = granroast_ok(dir.path(), &["-in", script, "-log", "none"]);
    let snap = read_dump(&dir.path().join("final.dump"));
    let s = snap.values().last().unwrap().clone();
    Some((dir, out, s))
}

/// Column `name` of a snapshot.
fn column(s: &Snapshot, name: &str) -> Vec<f64> {
    let k = s.cols.iter().position(|c| c == name).unwrap();
    s.rows.iter().map(|r| r[k]).collect()
}

fn mean(v: &[f64]) -> f64 {
    v.iter().sum::<f64>() / v.len() as f64
}

fn max(v: &[f64]) -> f64 {
    v.iter().copied().fold(f64::NEG_INFINITY, f64::max)
}

fn min(v: &[f64]) -> f64 {
    v.iter().copied().fold(f64::INFINITY, f64::min)
}

/// The value of the thermo column `name` in the last thermo row of step `step`.
fn thermo_at(out: &str, name: &str, step: i64) -> f64 {
    let mut col = None;
    let mut found = None;
    for l in out.lines() {
        let w: Vec<&str> = l.split_whitespace().collect();
        if w.first() == Some(&"Step") {
            col = w.iter().position(|c| *c == name);
            continue;
        }
        if let Some(c) = col {
            match (w.first().and_then(|s| s.parse::<i64>().ok()), w.get(c)) {
                (Some(s), Some(v)) => {
                    if s == step {
                        found = v.parse::<f64>().ok();
                    }
                }
                _ => col = None,
            }
        }
    }
    found.unwrap_or_else(|| panic!("no thermo {name} at step {step}:\n{out}"))
}

/// The vertices of an ASCII STL file, in file order.
fn stl_vertices(path: &Path) -> Vec<[f64; 3]> {
    let text = std::fs::read_to_string(path).unwrap_or_else(|e| panic!("{}: {e}", path.display()));
    text.lines()
        .filter_map(|l| l.trim().strip_prefix("vertex "))
        .map(|v| {
            let x: Vec<f64> = v.split_whitespace().map(|c| c.parse().unwrap()).collect();
            [x[0], x[1], x[2]]
        })
        .collect()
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
    script.push_str(
        "\ndump fin all custom 1 final.dump id type radius x y z vx vy vz f_Temp\nrun 0\n",
    );
    std::fs::write(dir.path().join("in.heatGran"), script).unwrap();
    let out = granroast_ok(dir.path(), &["-in", "in.heatGran", "-log", "none"]);
    let lig = scatter("heatTransfer_1");

    // the walls have no temperature: after the hot half is set, the thermal energy of the
    // closed bed stays constant (every thermo row of the last run prints the same digits)
    let tables: Vec<Vec<String>> = {
        let mut t: Vec<Vec<String>> = Vec::new();
        let mut col = None;
        for l in out.lines() {
            let w: Vec<&str> = l.split_whitespace().collect();
            if w.first() == Some(&"Step") {
                col = w.iter().position(|c| *c == "heattransfer");
                t.push(Vec::new());
            } else if let (Some(c), true) =
                (col, w.first().is_some_and(|s| s.parse::<i64>().is_ok()))
            {
                if let Some(v) = w.get(c) {
                    t.last_mut().unwrap().push(v.to_string());
                }
            }
        }
        t
    };
    let heated = tables
        .iter()
        .rev()
        .find(|t| t.len() > 5)
        .expect("thermo of the heating run");
    assert!(
        heated.iter().all(|v| v == &heated[0]),
        "thermal energy not constant: {heated:?}"
    );

    let n = inserted(&out);
    let (lo, hi) = range(&lig, |r| r.inserted);
    assert!(
        (lo - 1.0..=hi + 1.0).contains(&(n as f64)),
        "inserted {n}, LIGGGHTS {lo}..{hi}"
    );

    let snap = read_dump(&dir.path().join("final.dump"));
    let s = snap.values().last().unwrap();
    assert_eq!(s.rows.len(), n);
    // temperatures: the half x >= 0 was set to 800 K, the rest is at 300 K; by the end heat
    // has flowed from the hot half into the cold one, and the mean is where it started
    let (xc, tc) = (
        s.cols.iter().position(|c| c == "x").unwrap(),
        s.cols.iter().position(|c| c == "f_Temp").unwrap(),
    );
    let half = |hot: bool| -> (f64, usize) {
        let t: Vec<f64> = s
            .rows
            .iter()
            .filter(|r| (r[xc] >= 0.0) == hot)
            .map(|r| r[tc])
            .collect();
        (t.iter().sum::<f64>() / t.len() as f64, t.len())
    };
    let ((t_hot, n_hot), (t_cold, n_cold)) = (half(true), half(false));
    assert!(
        t_hot < 800.0 && t_cold > 300.0 && t_hot > t_cold,
        "half means {t_hot} / {t_cold}"
    );
    let t_mean = (t_hot * n_hot as f64 + t_cold * n_cold as f64) / n as f64;
    let t_start = (800.0 * n_hot as f64 + 300.0 * n_cold as f64) / n as f64;
    assert!(
        (t_mean - t_start).abs() < 1e-6 * t_start,
        "mean T {t_mean}, at the start {t_start}"
    );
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

/// packing, the insertion phase only: 337-338 spheres of two sizes, no
/// overlaps (the whole tutorial: `packing_grows_like_liggghts`).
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

/// packing, the whole tutorial: insertion at volume fraction 0.25, growth of
/// every radius by `Rgrowrate` at the start of the growth run and every 40
/// steps (`variable atom`, `fix adapt`) to 0.67, relaxation. About 4 s in
/// release mode.
///
/// The grown radii are exact; the bed after relaxation (mean and top centre
/// height, final kinetic energy) falls in LIGGGHTS's seed scatter. The
/// kinetic energy at the end of the growth (step 50001) is only bounded
/// above: granroast finds about 100 times less (6e-5 J against 0.006 -
/// 0.02 J) because it rebuilds the neighbor list with the grown sizes,
/// while LIGGGHTS keeps the cutoff of the run's start and finds late, deep
/// overlaps between the large particles (see docs/commands/fix_adapt.md).
#[test]
fn packing_grows_like_liggghts() {
    let Some((out, s)) = run_tutorial(
        "packing",
        "in.packing",
        "id type radius mass x y z vx vy vz",
    ) else {
        return;
    };
    let lig = scatter("packing");
    let n = s.rows.len() as f64;
    let (lo, hi) = range(&lig, |r| r.inserted);
    assert!(
        (lo - 1.0..=hi + 1.0).contains(&n),
        "inserted {n}, LIGGGHTS {lo}..{hi}"
    );
    assert_eq!(n, inserted(&out) as f64);

    // radii: the set-up of the growth run and steps 40, 80, .., 50000 (1251 times)
    let rate = (0.67f64 / 0.25).powf(40.0 / (3.0 * 50000.0));
    let grown = rate.powi(1251);
    let (rad, mass) = (column(&s, "radius"), column(&s, "mass"));
    let mut volume = 0.0;
    for (r, m) in rad.iter().zip(&mass) {
        let r0 = if (r / grown - 0.005).abs() < 1e-6 {
            0.005
        } else {
            0.008
        };
        assert!(
            (r / (r0 * grown) - 1.0).abs() < 1e-9,
            "radius {r}, expected {}",
            r0 * grown
        );
        let m0 = 4.0 / 3.0 * std::f64::consts::PI * r.powi(3) * 2500.0;
        assert!(
            (m / m0 - 1.0).abs() < 1e-9,
            "mass {m}, expected {m0} (density 2500 kept)"
        );
        volume += 4.0 / 3.0 * std::f64::consts::PI * r.powi(3);
    }
    let fraction = volume / (0.1 * 0.1 * 0.15);
    assert!(
        (fraction - 0.6730).abs() < 0.002,
        "volume fraction {fraction}"
    );

    // the relaxed bed fills the box (no gravity): LIGGGHTS spread 1.7 mm (mean),
    // 0.6 mm (top centre)
    let z = column(&s, "z");
    within("mean z", mean(&z), band(&lig, |r| r.mean_z, 1e-3));
    within("max z", max(&z), band(&lig, |r| r.max_z, 1e-3));

    let ke = thermo_last(&out, "KinEng");
    assert!(ke.len() >= 4, "{out}");
    let (_, hi) = range(&lig, |r| r.ke_run2);
    assert!(
        ke[1] > 0.0 && ke[1] < hi,
        "KE after growth {}, LIGGGHTS up to {hi}",
        ke[1]
    );
    let (_, hi) = range(&lig, |r| r.ke_final);
    let last = ke[ke.len() - 1];
    assert!(
        last > 0.0 && last < 10.0 * hi,
        "final KE {last}, LIGGGHTS up to {hi}"
    );
}

/// heatTransfer_2: insert/pack of 890 spheres into a cylinder at -0.3 m/s,
/// settling (e = 0.95), then heat sources of +1.5 W (x > 0.03) and -1.5 W
/// (x < -0.03) with weak conduction (k = 5) for 0.75 s. About 10 s in
/// release mode.
///
/// Compared with LIGGGHTS's scatter over five seeds, each band widened on
/// both sides by the spread itself (or a floor where the spread is tiny):
/// count, bed height, kinetic energy at step 10000 (+-20 %: granroast's five
/// seeds give 0.0136 - 0.0156 J, LIGGGHTS's 0.0133 - 0.0144 J), the settled
/// kinetic energy (bounded above), the mean temperature (set by how many
/// particles sit in each source region) and the extreme temperatures (the
/// least connected source particles: 300 +- 52.46 K less what they
/// conducted away).
#[test]
fn heat_transfer_2_heats_like_liggghts() {
    let Some((out, s)) = run_tutorial(
        "heatTransfer_2",
        "in.heatGran",
        "id type radius x y z vx vy vz f_Temp[0]",
    ) else {
        return;
    };
    let lig = scatter("heatTransfer_2");
    let n = inserted(&out);
    let (lo, hi) = range(&lig, |r| r.inserted);
    assert!(
        (lo - 1.0..=hi + 1.0).contains(&(n as f64)),
        "inserted {n}, LIGGGHTS {lo}..{hi}"
    );
    assert_eq!(s.rows.len(), n);

    let z = column(&s, "z");
    within("mean z", mean(&z), band(&lig, |r| r.mean_z, 1e-4));
    // the top particle: within a radius of LIGGGHTS's range (resting on the surface or not)
    within("max z", max(&z), band(&lig, |r| r.max_z, 4e-3));

    let ke = thermo_last(&out, "KinEng");
    assert!(ke.len() >= 5, "{out}");
    let (lo, hi) = range(&lig, |r| r.ke_run2);
    within("KE at step 10000", ke[1], (lo / 1.2, hi * 1.2));
    let (_, hi) = range(&lig, |r| r.ke_final);
    let last = ke[ke.len() - 1];
    assert!(last < 10.0 * hi, "final KE {last}, LIGGGHTS up to {hi}");

    let t = column(&s, "f_Temp[0]");
    within("mean T", mean(&t), band(&lig, |r| r.mean_t, 0.3));
    within("min T", min(&t), band(&lig, |r| r.min_t, 0.01));
    within("max T", max(&t), band(&lig, |r| r.max_t, 0.01));
}

/// movingMeshGran: spheres of radius 40 mm inserted into the lower half of a
/// box (insert/pack up to 1500 in the region, every 2000 steps until step
/// 8000; the region fills, so 1335 - 1355 go in), settling; at step 30000 an
/// STL bucket becomes a wall (`fix wall/gran ... mesh`), moves at (-0.5, 0,
/// -0.3) m/s into the bed for 0.75 s (`fix move/mesh linear`, to step
/// 45000), then turns about the y axis (period 2 s) for 1.25 s, lifting
/// particles and pouring them out. About 20 s in release mode.
///
/// The bucket's position is exact: its vertices at steps 45000 and 70000
/// (the tutorial's `post/dump*.stl`) are those of step 30000 moved by the
/// velocity for 0.75 s, then turned by 225 degrees. The particles are
/// compared with LIGGGHTS's scatter over five seeds, each band widened on
/// both sides by its own spread (or a floor): the count, the final bed (mean
/// centre x and z, top particle), the kinetic energy when the bucket is
/// added (a settled bed, bounded above), at the end of the linear move and
/// at the end of the rotation, and the rotational energy at both ends. With
/// a bucket that does not move (or no bucket wall) the kinetic energy at
/// steps 45000 and 70000 is below 2e-5 J instead of 6 - 10 J and the top
/// particle is 0.3 m lower. granroast at ff9fe85 inserts too few (1305 -
/// 1314): it gives the insertions at steps 2001 - 6001 about half the tries
/// LIGGGHTS's insert/pack gives them (see tests/data/tutorials/README.md).
#[test]
fn moving_mesh_gran_lifts_like_liggghts() {
    let Some((dir, out, s)) = run_tutorial_in(
        "movingMeshGran",
        "in.movingMeshGran",
        "id type radius x y z vx vy vz",
    ) else {
        return;
    };

    // the bucket: linear move for 15000 steps of 5e-5 s, then 25000 steps of a
    // rotation of period 2 s about the y axis through the origin
    let post = dir.path().join("post");
    let v30 = stl_vertices(&post.join("dump30000.stl"));
    let v45 = stl_vertices(&post.join("dump45000.stl"));
    let v70 = stl_vertices(&post.join("dump70000.stl"));
    assert!(!v30.is_empty() && v45.len() == v30.len() && v70.len() == v30.len());
    let shift = [-0.5 * 0.75, 0.0, -0.3 * 0.75];
    let (sin, cos) = (2.0 * std::f64::consts::PI * 1.25 / 2.0).sin_cos();
    for ((a, b), c) in v30.iter().zip(&v45).zip(&v70) {
        let m = [a[0] + shift[0], a[1] + shift[1], a[2] + shift[2]];
        let t = [m[0] * cos + m[2] * sin, m[1], -m[0] * sin + m[2] * cos];
        for k in 0..3 {
            // the STL files print 6 digits
            assert!(
                (b[k] - m[k]).abs() < 2e-5 && (c[k] - t[k]).abs() < 2e-5,
                "bucket vertex {a:?}: {b:?} at step 45000 (expected {m:?}), {c:?} at step 70000 (expected {t:?})"
            );
        }
    }

    let lig = scatter("movingMeshGran");
    let n = inserted(&out);
    within("inserted", n as f64, band(&lig, |r| r.inserted, 1.0));
    assert_eq!(s.rows.len(), n);
    // the script ignores lost particles: none are lost
    assert_eq!(thermo_at(&out, "Atoms", 70000), n as f64);

    let (x, z) = (column(&s, "x"), column(&s, "z"));
    within("mean z", mean(&z), band(&lig, |r| r.mean_z, 1e-3));
    within("mean x", mean(&x), band(&lig, |r| r.mean_x, 1e-3));
    // the top particle: within a radius at least
    within("max z", max(&z), band(&lig, |r| r.max_z, 0.04));

    let (_, hi) = range(&lig, |r| r.ke_30000);
    let ke = thermo_at(&out, "KinEng", 30000);
    assert!(ke < 10.0 * hi, "KE at step 30000 {ke}, LIGGGHTS up to {hi}");
    let ke = |step| thermo_at(&out, "KinEng", step);
    let erot = |step| thermo_at(&out, "1", step);
    within(
        "KE at step 45000",
        ke(45000),
        band(&lig, |r| r.ke_45000, 0.0),
    );
    within(
        "KE at step 70000",
        ke(70000),
        band(&lig, |r| r.ke_final, 0.0),
    );
    within(
        "rotational KE at step 45000",
        erot(45000),
        band(&lig, |r| r.erot_45000, 0.0),
    );
    within(
        "rotational KE at step 70000",
        erot(70000),
        band(&lig, |r| r.erot_70000, 0.0),
    );
}
