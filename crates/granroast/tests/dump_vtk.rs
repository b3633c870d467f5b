//! `dump custom/vtk`: scripts run through the granroast binary write VTK
//! files; they are read back with the engine's small reader and compared,
//! value for value, with a `dump custom` of the same quantities written with
//! `%.17g`; the names follow what LIGGGHTS 3.8.0 writes. Every file written
//! here is also opened with the VTK library (tests/tools/check_vtk.py) when
//! `python3 -c "import vtk"` works, and what VTK reads must be what our
//! reader reads.

mod common;
use common::*;
use granroast_engine::output::dump_vtk::read::{self, VtkData};
use std::collections::BTreeMap;
use std::path::{Path, PathBuf};
use std::process::Command;

/// Run `script` (written to `in.vtk`) in `dir`; returns the output.
fn run(dir: &Path, script: &str) -> std::process::Output {
    std::fs::write(dir.join("in.vtk"), script).expect("write script");
    granroast(
        dir,
        &[
            "-in", "in.vtk", "-log", "none", "-screen", "none", "-threads", "2",
        ],
    )
}

fn run_ok(dir: &Path, script: &str) {
    let out = run(dir, script);
    assert!(
        out.status.success(),
        "granroast failed:\n{}\n{}",
        String::from_utf8_lossy(&out.stdout),
        String::from_utf8_lossy(&out.stderr)
    );
}

/// The case's script without its dumps and its last run, `${model}` set to
/// hertz, `${areakw}` to nothing.
fn base(dir: &Path) -> String {
    let text = std::fs::read_to_string(dir.join("in.liggghts")).expect("in.liggghts");
    let mut lines: Vec<String> = text
        .lines()
        .filter(|l| !l.starts_with("dump"))
        .map(|l| l.replace("${model}", "hertz").replace("${areakw}", ""))
        .collect();
    let last = lines
        .iter()
        .rposition(|l| l.starts_with("run"))
        .expect("a run");
    lines.remove(last);
    lines.join("\n") + "\n"
}

/// All files under `dir/sub`, relative to `dir`, sorted.
fn files(dir: &Path, sub: &str) -> Vec<String> {
    let mut out = Vec::new();
    let mut todo = vec![dir.join(sub)];
    while let Some(d) = todo.pop() {
        for e in std::fs::read_dir(&d).unwrap_or_else(|e| panic!("{}: {e}", d.display())) {
            let p = e.expect("entry").path();
            if p.is_dir() {
                todo.push(p);
            } else {
                out.push(
                    p.strip_prefix(dir)
                        .expect("under dir")
                        .to_string_lossy()
                        .to_string(),
                );
            }
        }
    }
    out.sort();
    out
}

fn load(path: &Path) -> VtkData {
    read::file(path).unwrap_or_else(|e| panic!("{e}"))
}

/// The data of a particle file; a parallel file is followed to its piece.
fn particles(path: &Path) -> VtkData {
    let d = load(path);
    if d.pieces.is_empty() {
        return d;
    }
    assert_eq!(d.pieces.len(), 1, "{}", path.display());
    let piece = load(&path.parent().expect("folder").join(&d.pieces[0]));
    assert_eq!(
        d.names(),
        piece.names(),
        "{}: declared arrays differ from the piece's",
        path.display()
    );
    for (a, b) in d.arrays.iter().zip(&piece.arrays) {
        assert_eq!((a.ncomp, &a.ty), (b.ncomp, &b.ty), "{}", a.name);
    }
    piece
}

/// Check one snapshot file against a row-sorted custom snapshot: points are
/// `x y z`, each array's components are the named columns, exactly.
fn check_against(path: &Path, snap: &Snapshot, want: &[(&str, &[&str])]) {
    let d = particles(path);
    let col = |n: &str| {
        snap.cols
            .iter()
            .position(|c| c == n)
            .unwrap_or_else(|| panic!("column {n} not in the custom dump"))
    };
    let n = snap.rows.len();
    assert_eq!(d.points.len(), n, "{}", path.display());
    let (cx, cy, cz) = (col("x"), col("y"), col("z"));
    for (p, r) in d.points.iter().zip(&snap.rows) {
        assert_eq!(*p, [r[cx], r[cy], r[cz]], "{}: points", path.display());
    }
    let names: Vec<&str> = want.iter().map(|(n, _)| *n).collect();
    assert_eq!(d.names(), names, "{}: array names", path.display());
    for (name, comps) in want {
        let a = d.array(name).expect("array");
        assert_eq!(a.ncomp, comps.len(), "{name}");
        let cols: Vec<usize> = comps.iter().map(|c| col(c)).collect();
        let expect: Vec<f64> = snap
            .rows
            .iter()
            .flat_map(|r| cols.iter().map(move |&c| r[c]))
            .collect();
        assert_eq!(a.values, expect, "{}: array {name}", path.display());
        let int = matches!(*name, "id" | "type" | "i" | "ix" | "iy" | "iz");
        let ty = a.ty.as_str();
        assert_eq!(
            int,
            ty == "int" || ty == "Int32",
            "{}: {name} has type {ty}",
            path.display()
        );
    }
}

/// Check a box file: a 2x2x2 grid on `lo`..`hi`.
fn check_box(path: &Path, lo: [f64; 3], hi: [f64; 3]) {
    let mut d = load(path);
    if !d.pieces.is_empty() {
        assert_eq!(d.dataset, "PRectilinearGrid");
        d = load(&path.parent().expect("folder").join(&d.pieces[0]));
    }
    let want: Vec<Vec<f64>> = (0..3).map(|k| vec![lo[k], hi[k]]).collect();
    assert_eq!(d.coords, want, "{}", path.display());
}

/// `%.17g` for every column of a custom dump.
fn exact_format(fields: &str) -> String {
    fields
        .split_whitespace()
        .map(|f| {
            if matches!(f, "id" | "type" | "ix" | "iy" | "iz") {
                "%d"
            } else {
                "%.17g"
            }
        })
        .collect::<Vec<_>>()
        .join(" ")
}

// ---------------------------------------------------------------- VTK library

/// What check_vtk.py says VTK read from one file.
#[derive(Debug, Default)]
struct VtkRead {
    dataset: String,
    npoints: usize,
    points: Vec<[f64; 3]>,
    arrays: Vec<(String, usize, usize, String, Vec<f64>)>,
    coords: Vec<Vec<f64>>,
}

fn vtk_available() -> bool {
    Command::new("python3")
        .args(["-c", "import vtk"])
        .output()
        .map(|o| o.status.success())
        .unwrap_or(false)
}

fn nums(s: &str) -> Vec<f64> {
    s.split_whitespace()
        .map(|v| v.parse::<f64>().unwrap_or_else(|_| panic!("number {v}")))
        .collect()
}

/// Open `paths` (relative to `dir`) with the VTK library; None if it is missing.
fn vtk_read(dir: &Path, paths: &[String]) -> Option<BTreeMap<String, VtkRead>> {
    if !vtk_available() {
        eprintln!(
            "note: python3 with the vtk module is missing (pip install vtk): \
             VTK library check skipped"
        );
        return None;
    }
    let tool: PathBuf =
        Path::new(env!("CARGO_MANIFEST_DIR")).join("../../tests/tools/check_vtk.py");
    let out = Command::new("python3")
        .arg(&tool)
        .args(paths)
        .current_dir(dir)
        .output()
        .expect("run check_vtk.py");
    let text = String::from_utf8_lossy(&out.stdout).to_string();
    assert!(
        out.status.success(),
        "VTK could not read every file:\n{}\n{}",
        text.lines()
            .filter(|l| l.starts_with("FAIL"))
            .collect::<Vec<_>>()
            .join("\n"),
        String::from_utf8_lossy(&out.stderr)
    );
    let mut res = BTreeMap::new();
    let mut cur: Option<(String, VtkRead)> = None;
    for line in text.lines() {
        let (key, rest) = line.split_once(' ').unwrap_or((line, ""));
        match key {
            "FILE" => cur = Some((rest.to_string(), VtkRead::default())),
            "END" => {
                let (f, r) = cur.take().expect("FILE before END");
                res.insert(f, r);
            }
            _ => {
                let r = &mut cur.as_mut().expect("inside a FILE block").1;
                match key {
                    "DATASET" => r.dataset = rest.to_string(),
                    "POINTS" => r.npoints = rest.parse().expect("count"),
                    "P" => {
                        let v = nums(rest);
                        r.points.push([v[0], v[1], v[2]]);
                    }
                    "ARRAY" => {
                        let w: Vec<&str> = rest.split_whitespace().collect();
                        r.arrays.push((
                            w[0].to_string(),
                            w[1].parse().expect("components"),
                            w[2].parse().expect("tuples"),
                            w[3].to_string(),
                            Vec::new(),
                        ));
                    }
                    "V" => r.arrays.last_mut().expect("ARRAY before V").4 = nums(rest),
                    "COORDS" => r.coords.push(nums(&rest[2..])),
                    k => panic!("unexpected line from check_vtk.py: {k}"),
                }
            }
        }
    }
    assert_eq!(res.len(), paths.len(), "check_vtk.py skipped files");
    Some(res)
}

/// Open every file with VTK and require that it reads what our reader reads.
fn vtk_agrees(dir: &Path, paths: &[String]) {
    let Some(vtk) = vtk_read(dir, paths) else {
        return;
    };
    for p in paths {
        let v = &vtk[p];
        let full = dir.join(p);
        let ours = load(&full);
        if !ours.coords.is_empty() || ours.dataset.contains("Rectilinear") {
            let ours = if ours.pieces.is_empty() {
                ours
            } else {
                load(&full.parent().unwrap().join(&ours.pieces[0]))
            };
            assert_eq!(v.dataset, "vtkRectilinearGrid", "{p}");
            assert_eq!(v.npoints, 8, "{p}");
            assert_eq!(v.coords, ours.coords, "{p}");
            continue;
        }
        let ours = particles(&full);
        let class = match full.extension().and_then(|e| e.to_str()) {
            Some("vtk" | "vtp" | "pvtp") => "vtkPolyData",
            _ => "vtkUnstructuredGrid",
        };
        assert_eq!(v.dataset, class, "{p}");
        assert_eq!(v.npoints, ours.points.len(), "{p}");
        assert_eq!(v.points, ours.points, "{p}: points");
        if ours.points.is_empty() && class == "vtkPolyData" && p.ends_with(".vtk") {
            // VTK keeps no arrays of a legacy file without points
            continue;
        }
        let names: Vec<&str> = v.arrays.iter().map(|a| a.0.as_str()).collect();
        assert_eq!(names, ours.names(), "{p}: array names");
        for (a, b) in v.arrays.iter().zip(&ours.arrays) {
            assert_eq!(a.1, b.ncomp, "{p}: {} components", a.0);
            assert_eq!(a.2, ours.points.len(), "{p}: {} tuples", a.0);
            let want_ty = if b.ty == "int" || b.ty == "Int32" {
                "int"
            } else {
                "double"
            };
            assert_eq!(a.3, want_ty, "{p}: {} type", a.0);
            assert_eq!(a.4, b.values, "{p}: {} values", a.0);
        }
    }
}

// ---------------------------------------------------------------- tests

const ALL: &str = "id type x y z xu yu zu ix iy iz vx vy vz fx fy fz omegax omegay omegaz \
                   tqx tqy tqz radius diameter mass density c_pa[1] c_pa[2] c_pa[3] c_pa[4]";

/// The arrays LIGGGHTS writes for the VTK dumps below (whatever the order of
/// the fields given).
const WANT: &[(&str, &[&str])] = &[
    ("id", &["id"]),
    ("type", &["type"]),
    ("mass", &["mass"]),
    ("xu", &["xu", "yu", "zu"]),
    ("i", &["ix", "iy", "iz"]),
    ("v", &["vx", "vy", "vz"]),
    ("f", &["fx", "fy", "fz"]),
    ("radius", &["radius"]),
    ("diameter", &["diameter"]),
    ("omega", &["omegax", "omegay", "omegaz"]),
    ("tq", &["tqx", "tqy", "tqz"]),
    ("density", &["density"]),
    ("c_pa[1-3]", &["c_pa[1]", "c_pa[2]", "c_pa[3]"]),
    ("c_pa[4]", &["c_pa[4]"]),
];

#[test]
fn two_spheres_every_format() {
    let dir = copy_case("reference/two_spheres");
    let d = dir.path();
    // the fields shuffled and repeated: the arrays come out in LIGGGHTS's order
    let shuffled = "fz fy fx tqx tqy tqz c_pa[1] c_pa[2] c_pa[3] c_pa[4] xu yu zu mass density \
                    diameter radius vz vy vx z y x type id omegax omegay omegaz ix iy iz type";
    let mut s = base(d);
    s += "compute pa all property/atom vx vy vz mass\n";
    s += &format!(
        "dump ref all custom 250 post/ref.txt {ALL}\ndump_modify ref format \"{}\" sort id\n",
        exact_format(ALL)
    );
    for (id, file) in [
        ("a", "post/legacy/a_*.vtk"),
        ("b", "post/b_*.vtu"),
        ("c", "post/c_*.vtp"),
        ("p", "post/par/p_*.pvtu"),
        ("q", "post/par/q_*.pvtp"),
    ] {
        s += &format!("dump {id} all custom/vtk 250 {file} {shuffled}\ndump_modify {id} sort id\n");
    }
    s += "dump one all custom/vtk 500 post/one.vtu id vx vy vz\n";
    s += "run 1000\n";
    run_ok(d, &s);

    let snaps = read_dump(&d.join("post/ref.txt"));
    assert_eq!(
        snaps.keys().copied().collect::<Vec<_>>(),
        [0, 250, 500, 750, 1000]
    );
    let (lo, hi) = ([-0.05; 3], [0.05; 3]);
    let mut expect = vec![
        "post/one.vtu".to_string(),
        "post/one_boundingBox.vtr".into(),
        "post/ref.txt".into(),
    ];
    for (step, snap) in &snaps {
        for (file, boxf) in [
            (
                format!("post/legacy/a_{step}.vtk"),
                format!("post/legacy/a_boundingBox_{step}.vtk"),
            ),
            (
                format!("post/b_{step}.vtu"),
                format!("post/b_boundingBox_{step}.vtr"),
            ),
            (
                format!("post/c_{step}.vtp"),
                format!("post/c_boundingBox_{step}.vtr"),
            ),
            (
                format!("post/par/p_{step}.pvtu"),
                format!("post/par/p_boundingBox_{step}.pvtr"),
            ),
            (
                format!("post/par/q_{step}.pvtp"),
                format!("post/par/q_boundingBox_{step}.pvtr"),
            ),
        ] {
            check_against(&d.join(&file), snap, WANT);
            check_box(&d.join(&boxf), lo, hi);
            if file.contains(".pv") {
                let piece = |f: &str, e: &str| format!("{}_0{e}", &f[..f.rfind('.').unwrap()]);
                expect.push(piece(
                    &file,
                    if file.ends_with("pvtu") {
                        ".vtu"
                    } else {
                        ".vtp"
                    },
                ));
                expect.push(piece(&boxf, ".vtr"));
            }
            expect.extend([file, boxf]);
        }
    }
    // no `*`: one file, overwritten, holding the last snapshot
    check_against(
        &d.join("post/one.vtu"),
        &snaps[&1000],
        &[("id", &["id"]), ("v", &["vx", "vy", "vz"])],
    );
    expect.sort();
    let got = files(d, "post");
    assert_eq!(got, expect);
    let legacy = std::fs::read_to_string(d.join("post/legacy/a_500.vtk")).unwrap();
    assert!(legacy.starts_with("# vtk DataFile Version 4.2\nGenerated by granroast\nASCII\nDATASET POLYDATA\nPOINTS 2 double\n"));
    let vtk: Vec<String> = got.into_iter().filter(|f| !f.ends_with(".txt")).collect();
    vtk_agrees(d, &vtk);
}

#[test]
fn heat_tutorial_dump_line() {
    // heatTransfer_1's dump line on the heat_lattice bed (1728 particles)
    let dir = copy_case("reference/heat_lattice");
    let d = dir.path();
    let tutorial = "id type type x y z ix iy iz vx vy vz fx fy fz omegax omegay omegaz radius \
                    f_Temp[0] f_heatFlux[0] f_directionalHeatFlux[1] f_directionalHeatFlux[2] \
                    f_directionalHeatFlux[3]";
    let cols = "id type x y z ix iy iz vx vy vz fx fy fz omegax omegay omegaz radius f_Temp \
                f_heatFlux f_directionalHeatFlux[1] f_directionalHeatFlux[2] f_directionalHeatFlux[3]";
    let mut s = base(d);
    s += &format!(
        "dump ref all custom 100 ref.txt {cols}\ndump_modify ref format \"{}\" sort id\n",
        exact_format(cols)
    );
    s += &format!(
        "dump dmp all custom/vtk 100 post/heatGran_*.vtk {tutorial}\ndump_modify dmp sort id\n"
    );
    s += &format!(
        "dump x all custom/vtk 100 post/heatGran_*.vtu {tutorial}\ndump_modify x sort id\n"
    );
    s += "run 200\n";
    run_ok(d, &s);
    let want: &[(&str, &[&str])] = &[
        ("id", &["id"]),
        ("type", &["type"]),
        ("i", &["ix", "iy", "iz"]),
        ("v", &["vx", "vy", "vz"]),
        ("f", &["fx", "fy", "fz"]),
        ("radius", &["radius"]),
        ("omega", &["omegax", "omegay", "omegaz"]),
        ("f_Temp[0]", &["f_Temp"]),
        ("f_heatFlux[0]", &["f_heatFlux"]),
        (
            "f_directionalHeatFlux[1-3]",
            &[
                "f_directionalHeatFlux[1]",
                "f_directionalHeatFlux[2]",
                "f_directionalHeatFlux[3]",
            ],
        ),
    ];
    let snaps = read_dump(&d.join("ref.txt"));
    assert_eq!(snaps.len(), 3);
    for (step, snap) in &snaps {
        assert_eq!(snap.rows.len(), 1728);
        check_against(&d.join(format!("post/heatGran_{step}.vtk")), snap, want);
        check_against(&d.join(format!("post/heatGran_{step}.vtu")), snap, want);
        let (lo, hi) = ([-0.004, -0.004, 0.0], [0.05, 0.05, 0.06]);
        check_box(
            &d.join(format!("post/heatGran_boundingBox_{step}.vtk")),
            lo,
            hi,
        );
        check_box(
            &d.join(format!("post/heatGran_boundingBox_{step}.vtr")),
            lo,
            hi,
        );
    }
    // temperatures differ across the bed, so the check above means something
    let last = particles(&d.join("post/heatGran_200.vtk"));
    let t = &last.array("f_Temp[0]").unwrap().values;
    assert!(t.iter().any(|&v| v > 700.0) && t.iter().any(|&v| v < 400.0));
    vtk_agrees(d, &files(d, "post"));
}

#[test]
fn dump_modify_options_and_empty_groups() {
    let dir = copy_case("reference/two_spheres");
    let d = dir.path();
    let mut s = base(d);
    s += "run 7\n"; // the dumps below start at step 7
    s += "dump a all custom/vtk 10 out/deep/er/a_*.vtk id vx vy\n";
    s += "dump_modify a pad 5 label \"my run\" first yes binary no\n";
    s += "dump b all custom/vtk 10 out/b_*.vtu id\ndump_modify b every 5\n";
    s += "region far block 1 2 1 2 1 2 units box\ngroup none region far\n";
    s += "dump e none custom/vtk 10 out/e_*.vtk id type vx vy vz\n";
    s += "dump f none custom/vtk 10 out/f_*.vtu id type vx vy vz\n";
    s += "dump g none custom/vtk 10 out/g_*.pvtp id type vx vy vz\n";
    s += "run 13\n";
    s += "write_dump all custom/vtk out/w_*.vtp id radius modify pad 3\n";
    run_ok(d, &s);
    let got = files(d, "out");
    let mut expect: Vec<String> = [
        "out/deep/er/a_00007.vtk",
        "out/deep/er/a_boundingBox_00007.vtk",
        "out/deep/er/a_00010.vtk",
        "out/deep/er/a_boundingBox_00010.vtk",
        "out/deep/er/a_00020.vtk",
        "out/deep/er/a_boundingBox_00020.vtk",
        "out/b_10.vtu",
        "out/b_15.vtu",
        "out/b_20.vtu",
        "out/b_boundingBox_10.vtr",
        "out/b_boundingBox_15.vtr",
        "out/b_boundingBox_20.vtr",
        "out/w_020.vtp",
        "out/w_boundingBox_020.vtr",
    ]
    .iter()
    .map(|s| s.to_string())
    .collect();
    for step in [10, 20] {
        expect.push(format!("out/e_{step}.vtk"));
        expect.push(format!("out/e_boundingBox_{step}.vtk"));
        expect.push(format!("out/f_{step}.vtu"));
        expect.push(format!("out/f_boundingBox_{step}.vtr"));
        expect.push(format!("out/g_{step}.pvtp"));
        expect.push(format!("out/g_{step}_0.vtp"));
        expect.push(format!("out/g_boundingBox_{step}.pvtr"));
        expect.push(format!("out/g_boundingBox_{step}_0.vtr"));
    }
    expect.sort();
    assert_eq!(got, expect);
    let a = load(&d.join("out/deep/er/a_00007.vtk"));
    assert_eq!(a.title, "my run");
    assert_eq!(a.names(), ["id", "vx", "vy"]);
    assert_eq!(a.points.len(), 2);
    let e = std::fs::read_to_string(d.join("out/e_10.vtk")).unwrap();
    assert!(e.ends_with("POINTS 0 double\n"), "{e}");
    let f = load(&d.join("out/f_20.vtu"));
    assert!(f.points.is_empty());
    assert_eq!(f.names(), ["id", "type", "v"]);
    let g = particles(&d.join("out/g_20.pvtp"));
    assert_eq!(g.names(), ["id", "type", "v"]);
    assert_eq!(load(&d.join("out/w_020.vtp")).names(), ["id", "radius"]);
    vtk_agrees(d, &got);
}

#[test]
fn errors_name_the_problem() {
    let dir = copy_case("reference/two_spheres");
    let d = dir.path();
    let b = base(d);
    for (line, msg) in [
        (
            "dump a all custom/vtk 10 post/a_*.txt id",
            "must end in one of .vtk .vtu .vtp .pvtu .pvtp",
        ),
        ("dump a all custom/vtk 10 post/a_* id", "must end in one of"),
        (
            "dump a all custom/vtk 10 post/a_*.vtk id\ndump_modify a format \"%d\"",
            "no format strings",
        ),
        (
            "dump a all custom/vtk 10 post/a_*.vtk id\ndump_modify a binary yes",
            "binary yes is not supported",
        ),
        (
            "dump a all custom 10 post/a_*.txt id\ndump_modify a label x",
            "custom/vtk dumps only",
        ),
        (
            "dump a all custom/vtk 10 post/a_*.vtk id nonsense",
            "unknown per-particle value 'nonsense'",
        ),
        (
            "dump a all custom/vtk 10 post/a_*.vtk",
            "missing argument: expected dump fields",
        ),
    ] {
        let out = run(d, &format!("{b}{line}\nrun 0\n"));
        let err = String::from_utf8_lossy(&out.stderr).to_string()
            + &String::from_utf8_lossy(&out.stdout);
        assert!(!out.status.success(), "{line}: should fail");
        assert!(err.contains(msg), "{line}: expected '{msg}' in\n{err}");
    }
}
