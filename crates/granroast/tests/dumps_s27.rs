//! `dump atom`, `xyz`, `atom/vtk` and `local/gran/vtk` against LIGGGHTS 3.8.0
//! (tests/data/liggghts/dump_styles; its LIGGGHTS outputs are in the case's `liggghts/`
//! folder, which `copy_case` does not copy, so granroast's files never overwrite them).
//!
//! * text dumps (`xyz`, `atom`): byte for byte. LIGGGHTS 3.8.0 has no `dump atom`, so its
//!   reference is a `dump custom` of the same columns in dump atom's formats, without the
//!   blank dump custom writes at the end of each line;
//! * VTK dumps: every array value for value (bit-identical where the state is: the
//!   set-up step; 1e-9 of the array's largest value after 50 steps of trajectory
//!   round-off; 1e-10 relative for LIGGGHTS's legacy files, which carry 11 digits), the
//!   points to the precision LIGGGHTS writes (32-bit floats), the topology exactly.
//!
//! When `python3 -c "import vtk"` works, the files are also opened with the VTK library.

mod common;
use common::*;
use std::path::Path;
use std::process::Command;

const CASE: &str = "liggghts/dump_styles";

fn reference(name: &str) -> String {
    let p = data_dir().join(CASE).join("liggghts").join(name);
    std::fs::read_to_string(&p).unwrap_or_else(|e| panic!("{}: {e}", p.display()))
}

fn run_script(dir: &Path, name: &str, threads: &str) {
    granroast_ok(
        dir,
        &[
            "-in", name, "-log", "none", "-screen", "none", "-threads", threads,
        ],
    );
}

/// The granroast side of the atoms case: in.atoms_granroast, without the `dump_modify`
/// keywords of single styles when `style_keywords` is false.
fn atoms_script(dir: &Path, style_keywords: bool) -> &'static str {
    let text = read_text(dir, "in.atoms_granroast");
    let text = if style_keywords {
        text
    } else {
        text.lines()
            .filter(|l| {
                !l.contains(" element ")
                    && !l.starts_with("dump ai")
                    && !l.starts_with("dump an")
                    && !l.starts_with("dump_modify ai")
                    && !l.starts_with("dump_modify an")
            })
            .collect::<Vec<_>>()
            .join("\n")
            + "\n"
    };
    std::fs::write(dir.join("in.run"), text).expect("write script");
    "in.run"
}

/// A dump custom text without the blank at the end of its lines.
fn without_line_end_blanks(text: &str) -> String {
    text.lines()
        .map(|l| l.trim_end_matches(' ').to_string() + "\n")
        .collect()
}

#[test]
fn xyz_and_atom_dumps_are_liggghts_bytes() {
    let tmp = copy_case(CASE);
    let dir = tmp.path();
    run_script(dir, atoms_script(dir, false), "2");
    assert_eq!(
        read_text(dir, "dump.xyz"),
        reference("dump.xyz"),
        "dump.xyz"
    );
    assert_eq!(
        read_text(dir, "dump.atom"),
        without_line_end_blanks(&reference("dump.atom")),
        "dump.atom"
    );
    // without dump_modify element the element is the type number
    for step in [0, 50, 100] {
        let name = format!("elem{step}.xyz");
        let want = reference(&name).replace("Cu ", "1 ").replace("Zn ", "2 ");
        assert_eq!(read_text(&dir.join("post"), &name), want, "{name}");
    }
}

#[test]
fn dump_modify_scale_image_and_element_are_liggghts_bytes() {
    let tmp = copy_case(CASE);
    let dir = tmp.path();
    run_script(dir, atoms_script(dir, true), "2");
    for f in ["dump.atom", "dump.atomimg", "dump.atomnoscale"] {
        assert_eq!(
            read_text(dir, f),
            without_line_end_blanks(&reference(f)),
            "{f}"
        );
    }
    // some spheres crossed a periodic face: image counts other than 0 are in the file
    assert!(read_text(dir, "dump.atomimg")
        .lines()
        .any(|l| l.ends_with(" 1 0 0") || l.ends_with(" 0 -1 0")));
    for step in [0, 50, 100] {
        let name = format!("elem{step}.xyz");
        assert_eq!(
            read_text(&dir.join("post"), &name),
            reference(&name),
            "{name}"
        );
    }
}

// ---- VTK files: a small reader for the XML and legacy layouts of both programs

/// One data array: section (`PointData`, `CellData`, `Points`, `Cells`, `Lines`, or
/// `legacy`), name, type, components and values.
#[derive(Debug, Clone)]
struct Array {
    section: String,
    name: String,
    ty: String,
    ncomp: usize,
    values: Vec<f64>,
}

fn attr(tag: &str, key: &str) -> Option<String> {
    let k = tag.find(&format!(" {key}=\""))? + key.len() + 3;
    let end = tag[k..].find('"')? + k;
    Some(tag[k..end].to_string())
}

fn numbers(s: &str) -> Vec<f64> {
    s.split_whitespace()
        .map(|v| v.parse::<f64>().unwrap_or_else(|_| panic!("number '{v}'")))
        .collect()
}

/// The arrays of an XML file, in file order (empty sections dropped).
fn xml_arrays(text: &str) -> Vec<Array> {
    const SECTIONS: &[&str] = &[
        "PointData",
        "CellData",
        "Points",
        "Cells",
        "Verts",
        "Lines",
        "Strips",
        "Polys",
    ];
    let mut out = Vec::new();
    let mut section = String::new();
    let mut rest = text;
    while let Some(open) = rest.find('<') {
        let close = rest[open..].find('>').expect("tag end") + open;
        let tag = &rest[open + 1..close];
        let name = tag.split_whitespace().next().unwrap_or("");
        if SECTIONS.contains(&name) {
            section = name.to_string();
        }
        if name == "DataArray" {
            let end = rest[close..].find("</DataArray>").expect("array end") + close;
            let mut body = &rest[close + 1..end];
            // LIGGGHTS's VTK 9 adds range information after the values
            if let Some(k) = body.find("<InformationKey") {
                body = &body[..k];
            }
            let values = numbers(body);
            if !values.is_empty() {
                out.push(Array {
                    section: section.clone(),
                    name: attr(tag, "Name").unwrap_or_default(),
                    ty: attr(tag, "type").unwrap_or_default(),
                    ncomp: attr(tag, "NumberOfComponents").map_or(1, |n| n.parse().expect("n")),
                    values,
                });
            }
            rest = &rest[end..];
            continue;
        }
        rest = &rest[close + 1..];
    }
    out
}

/// A legacy POLYDATA file of points, lines and cell data: (points, lines, cell arrays).
/// Reads version 4.2 (`LINES n 3n` of `2 a b`) and 5.1 (`OFFSETS` / `CONNECTIVITY`).
fn legacy(text: &str) -> (Vec<f64>, Vec<[usize; 2]>, Vec<Array>) {
    let t: Vec<&str> = text.split_whitespace().collect();
    let num = |k: usize| -> f64 { t[k].parse().unwrap_or_else(|_| panic!("number '{}'", t[k])) };
    let int = |k: usize| -> usize { t[k].parse().unwrap_or_else(|_| panic!("count '{}'", t[k])) };
    let mut points = Vec::new();
    let mut lines = Vec::new();
    let mut arrays = Vec::new();
    let mut k = t.iter().position(|w| *w == "POINTS").expect("POINTS");
    let np = int(k + 1);
    k += 3;
    for j in 0..3 * np {
        points.push(num(k + j));
    }
    k += 3 * np;
    if k >= t.len() {
        return (points, lines, arrays);
    }
    assert_eq!(t[k], "LINES");
    let (a, b) = (int(k + 1), int(k + 2));
    k += 3;
    if t[k] == "OFFSETS" {
        let offsets: Vec<usize> = (0..a).map(|j| int(k + 2 + j)).collect();
        k += 2 + a;
        assert_eq!(t[k], "CONNECTIVITY");
        let conn: Vec<usize> = (0..b).map(|j| int(k + 2 + j)).collect();
        k += 2 + b;
        for w in offsets.windows(2) {
            assert_eq!(w[1] - w[0], 2, "a line of two points");
            lines.push([conn[w[0]], conn[w[0] + 1]]);
        }
    } else {
        for j in 0..a {
            assert_eq!(t[k + 3 * j], "2");
            lines.push([int(k + 3 * j + 1), int(k + 3 * j + 2)]);
        }
        k += b;
    }
    if k >= t.len() {
        // no cell arrays (a compute of pos only)
        return (points, lines, arrays);
    }
    assert_eq!(
        (t[k], t[k + 2], t[k + 3]),
        ("CELL_DATA", "FIELD", "FieldData")
    );
    let n = int(k + 4);
    k += 5;
    for _ in 0..n {
        let (ncomp, ntup) = (int(k + 1), int(k + 2));
        let values = (0..ncomp * ntup).map(|j| num(k + 4 + j)).collect();
        arrays.push(Array {
            section: "legacy".into(),
            name: t[k].to_string(),
            ty: t[k + 3].to_string(),
            ncomp,
            values,
        });
        k += 4 + ncomp * ntup;
    }
    (points, lines, arrays)
}

/// The largest difference of `a` and `b` relative to `a`'s largest magnitude.
fn worst(a: &[f64], b: &[f64]) -> f64 {
    assert_eq!(a.len(), b.len(), "value counts differ");
    let scale = a.iter().fold(0.0f64, |m, v| m.max(v.abs()));
    let scale = if scale == 0.0 { 1.0 } else { scale };
    a.iter()
        .zip(b)
        .map(|(x, y)| (x - y).abs())
        .fold(0.0, f64::max)
        / scale
}

/// Compare XML arrays: same sections, names and counts; `Points` as 32-bit floats (as
/// LIGGGHTS writes them), the rest to `tol` (0: bit-identical).
fn same_xml(reference: &str, ours: &str, tol: f64, what: &str) {
    let a = xml_arrays(reference);
    let b = xml_arrays(ours);
    let names = |v: &[Array]| {
        v.iter()
            .map(|x| format!("{}/{}/{}", x.section, x.name, x.ncomp))
            .collect::<Vec<_>>()
    };
    assert_eq!(names(&a), names(&b), "{what}: arrays");
    for (x, y) in a.iter().zip(&b) {
        if x.section == "Points" {
            assert_eq!(x.ty, "Float32");
            let yf: Vec<f64> = y.values.iter().map(|v| f64::from(*v as f32)).collect();
            let xf: Vec<f64> = x.values.iter().map(|v| f64::from(*v as f32)).collect();
            assert_eq!(xf, yf, "{what}: points as 32-bit floats");
            continue;
        }
        assert_eq!(x.ty, y.ty, "{what}: type of {}", x.name);
        let err = worst(&x.values, &y.values);
        assert!(
            err <= tol,
            "{what}: {} differs by {err:.3e} > {tol:.1e}",
            x.name
        );
    }
}

/// Compare legacy files: the points to LIGGGHTS's `%g` of floats (6 digits), the lines
/// exactly, the arrays to 1e-10 of each value (LIGGGHTS writes 11 digits) plus `tol` of
/// the array's largest magnitude.
fn same_legacy(reference: &str, ours: &str, tol: f64, what: &str) {
    let (pa, la, aa) = legacy(reference);
    let (pb, lb, ab) = legacy(ours);
    assert_eq!(pa.len(), pb.len(), "{what}: points");
    for (x, y) in pa.iter().zip(&pb) {
        assert!(
            (x - y).abs() <= 5e-6 * x.abs().max(1e-300),
            "{what}: point {x} vs {y}"
        );
    }
    assert_eq!(la, lb, "{what}: lines");
    assert_eq!(
        aa.iter().map(|a| (&a.name, a.ncomp)).collect::<Vec<_>>(),
        ab.iter().map(|a| (&a.name, a.ncomp)).collect::<Vec<_>>(),
        "{what}: arrays"
    );
    for (x, y) in aa.iter().zip(&ab) {
        assert_eq!(y.ty, "double", "{what}: {}", x.name);
        let scale = x.values.iter().fold(0.0f64, |m, v| m.max(v.abs()));
        for (u, v) in x.values.iter().zip(&y.values) {
            let d = (u - v).abs();
            assert!(
                d <= 1e-10 * u.abs() + tol * scale,
                "{what}: {} value {u} vs {v}",
                x.name
            );
        }
    }
}

fn vtk_available() -> bool {
    Command::new("python3")
        .args(["-c", "import vtk"])
        .output()
        .map(|o| o.status.success())
        .unwrap_or(false)
}

/// Open `files` in `dir` with the VTK library (reader chosen by `readers`: one of
/// `xml_ug`, `xml_pd`, `legacy`); per file "points cells arrays" as VTK reads them, and no
/// error or warning. None when python3 has no vtk module.
fn vtk_counts(dir: &Path, files: &[(&str, &str)]) -> Option<Vec<String>> {
    if !vtk_available() {
        eprintln!("note: python3 with the vtk module is missing: VTK library check skipped");
        return None;
    }
    const PY: &str = r#"
import sys, vtk
w = vtk.vtkStringOutputWindow(); vtk.vtkOutputWindow.SetInstance(w)
vtk.vtkLogger.SetStderrVerbosity(vtk.vtkLogger.VERBOSITY_OFF)
R = {"xml_ug": vtk.vtkXMLUnstructuredGridReader, "xml_pd": vtk.vtkXMLPolyDataReader, "legacy": vtk.vtkPolyDataReader}
for arg in sys.argv[1:]:
    kind, path = arg.split("=", 1)
    r = R[kind](); r.SetFileName(path)
    if kind == "legacy": r.ReadAllFieldsOn()
    r.Update()
    msg = w.GetOutput(); w.SetOutput("") if hasattr(w, "SetOutput") else None
    d = r.GetOutput()
    cd = d.GetCellData() if d.GetNumberOfCells() else d.GetPointData()
    names = [d.GetPointData().GetArrayName(i) for i in range(d.GetPointData().GetNumberOfArrays())]
    names += [d.GetCellData().GetArrayName(i) for i in range(d.GetCellData().GetNumberOfArrays())]
    types = sorted(set(d.GetCellType(i) for i in range(d.GetNumberOfCells())))
    print(path, d.GetNumberOfPoints(), d.GetNumberOfCells(), types, ",".join(names), "ERR" if ("ERROR" in msg or "Warning" in msg) and "No points read" not in msg else "ok")
"#;
    let args: Vec<String> = files.iter().map(|(k, f)| format!("{k}={f}")).collect();
    let out = Command::new("python3")
        .arg("-c")
        .arg(PY)
        .args(&args)
        .current_dir(dir)
        .output()
        .expect("python3");
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    Some(
        String::from_utf8_lossy(&out.stdout)
            .lines()
            .map(String::from)
            .collect(),
    )
}

#[test]
fn atom_vtk_arrays_are_liggghts_values() {
    let tmp = copy_case(CASE);
    let dir = tmp.path();
    run_script(dir, atoms_script(dir, false), "2");
    let post = dir.join("post");
    // LIGGGHTS writes the XML grid whatever the ending: atom100.vtk holds XML too
    for name in ["atom0.vtu", "atom100.vtk"] {
        let ours = read_text(&post, name);
        assert!(ours.starts_with("<?xml"), "{name} is XML");
        same_xml(&reference(name), &ours, 0.0, name);
    }
    if let Some(lines) = vtk_counts(
        &post,
        &[("xml_ug", "atom100.vtu"), ("xml_ug", "atom50.vtk")],
    ) {
        for l in &lines {
            // 75 points, 75 vertex cells (type 1), the eight arrays
            assert!(
                l.ends_with(
                    " 75 75 [1] radii,id,type,proc,mass,velocity_lin,velocity_ang,force ok"
                ),
                "VTK read: {l}"
            );
        }
    }
}

#[test]
fn local_gran_vtk_pair_contacts_are_liggghts_values() {
    let tmp = copy_case(CASE);
    let dir = tmp.path();
    run_script(dir, "in.pair", "1");
    let post = dir.join("post");
    same_xml(
        &reference("pair0.vtu"),
        &read_text(&post, "pair0.vtu"),
        0.0,
        "pair0.vtu",
    );
    same_xml(
        &reference("pair50.vtp"),
        &read_text(&post, "pair50.vtp"),
        1e-9,
        "pair50.vtp",
    );
    same_legacy(
        &reference("pair0.vtk"),
        &read_text(&post, "pair0.vtk"),
        0.0,
        "pair0.vtk",
    );
    same_legacy(
        &reference("pair50.vtk"),
        &read_text(&post, "pair50.vtk"),
        1e-9,
        "pair50.vtk",
    );
    // contactPoint given: three points and three lines per contact (16 contacts at step 0)
    let (p, l, _) = legacy(&read_text(&post, "pair0.vtk"));
    assert_eq!((p.len() / 3, l.len()), (48, 48));
    // the files do not depend on the number of threads
    let first: Vec<String> = ["pair0.vtk", "pair50.vtp", "pair50.vtu"]
        .iter()
        .map(|f| read_text(&post, f))
        .collect();
    run_script(dir, "in.pair", "2");
    for (f, text) in ["pair0.vtk", "pair50.vtp", "pair50.vtu"].iter().zip(&first) {
        assert_eq!(&read_text(&post, f), text, "{f} with 2 threads");
    }
    if let Some(lines) = vtk_counts(
        &post,
        &[
            ("legacy", "pair0.vtk"),
            ("xml_pd", "pair50.vtp"),
            ("xml_ug", "pair0.vtu"),
        ],
    ) {
        let arrays =
            "vel1,vel2,id1,id2,force,force_normal,force_tangential,torque,contact_area,delta ok";
        for l in &lines {
            // VTK_LINE is 3
            assert!(l.contains(" [3] ") && l.ends_with(arrays), "VTK read: {l}");
        }
        assert!(lines[0].starts_with("pair0.vtk 48 48 "), "{}", lines[0]);
    }
}

#[test]
fn local_gran_vtk_wall_contacts_are_liggghts_values() {
    let tmp = copy_case(CASE);
    let dir = tmp.path();
    run_script(dir, "in.wall", "2");
    let post = dir.join("post");
    // no contact at step 0: the file ends after POINTS 0, as LIGGGHTS's
    let empty = read_text(&post, "wall0.vtk");
    assert!(
        empty.ends_with("DATASET POLYDATA\nPOINTS 0 double\n"),
        "{empty}"
    );
    assert!(reference("wall0.vtk").contains("POINTS 0 float"));
    same_legacy(
        &reference("wall500.vtk"),
        &read_text(&post, "wall500.vtk"),
        1e-9,
        "wall500.vtk",
    );
    let (p, l, a) = legacy(&read_text(&post, "wall500.vtk"));
    // no contactPoint: two points and one line per contact
    assert_eq!((p.len() / 3, l.len(), a.len()), (4, 2, 7));
}

// ---- bad input

const PAIR_COMPUTE: &str = "compute pp all pair/gran/local pos force\ncompute k all ke\n";

#[test]
fn bad_dump_lines_stop_at_the_word() {
    check_error_cases(
        "",
        &[
            error_case("dump d all atom 1 dump.x ⟦id⟧", "dump atom takes nothing after the file name"),
            error_case("dump d all xyz 1 dump.x ⟦x⟧ y z", "dump xyz takes nothing after the file name"),
            error_case("dump d all atom/vtk 1 a*.vtu ⟦radius⟧", "dump atom/vtk takes nothing after the file name"),
            error_case("dump d all atom ⟦0⟧ dump.x", "dump interval N must be positive"),
            error_case("dump d all xyz 1 ⟦⟧", "missing argument"),
            error_case("dump d all atom 1 ⟦dump.bin⟧", "binary file ('dump.bin' ends in .bin) is not supported yet by granroast"),
            error_case("dump d all atom 1 ⟦dump.%.txt⟧", "with a % in the file name (one file per process) is not supported yet by granroast"),
            error_case("dump d all xyz 1 ⟦dump%.xyz⟧", "Invalid dump filename"),
            error_case("dump d all atom/vtk 1 ⟦a.bin⟧", "Invalid dump filename"),
            error_case("dump d all ⟦image⟧ 1 a.jpg", "dump style image is not supported yet by granroast"),
            error_case("dump d all ⟦atoms⟧ 1 a.txt", "unknown dump style 'atoms'"),
            error_case("dump d all xyz 1 a.xyz\ndump ⟦d⟧ all atom 1 b.txt", "dump d already exists"),
            error_case("dump d all xyz 1 a.xyz\ndump e all atom 1 ⟦a.xyz⟧", "which dump d"),
            error_case("dump d ⟦nogroup⟧ xyz 1 a.xyz", "nogroup"),
        ],
    );
}

#[test]
fn bad_local_gran_vtk_lines_stop_at_the_word() {
    check_error_cases(
        PAIR_COMPUTE,
        &[
            error_case("dump d all local/gran/vtk 1 a*.vtk ⟦⟧", "missing argument"),
            error_case("dump d all local/gran/vtk 1 a*.vtk ⟦nope⟧", "unknown compute ID 'nope'"),
            error_case("dump d all local/gran/vtk 1 a*.vtk ⟦k⟧", "compute k is a ke compute: dump local/gran/vtk takes"),
            error_case("uncompute pp\ncompute pc all pair/gran/local id force\ndump d all local/gran/vtk 1 a*.vtk ⟦pc⟧", "compute pc does not write the positions"),
            error_case("dump d all local/gran/vtk 1 a*.vtk pp ⟦extra⟧", "extra"),
            error_case("dump d all local/gran/vtk 1 ⟦a*.pvtp⟧ pp", "parallel .pvtu/.pvtp file is not supported yet by granroast"),
            error_case("dump d all local/gran/vtk 1 ⟦a%*.vtk⟧ pp", "a % in the file name is refused"),
            error_case("dump d all local/gran/vtk ⟦-5⟧ a*.vtk pp", "dump interval N must not be negative"),
            error_case("dump d all local/gran/vtk 1 a*.vtk pp\ndump_modify d format ⟦\"%g\"⟧", "the dump has 0 columns"),
        ],
    );
}

#[test]
fn bad_style_keywords_of_dump_modify_stop_at_the_word() {
    check_error_cases(
        PAIR_COMPUTE,
        &[
            error_case(
                "dump d all atom 1 a.txt\ndump_modify d scale ⟦maybe⟧",
                "expected yes or no",
            ),
            error_case(
                "dump d all atom 1 a.txt\ndump_modify d image ⟦⟧",
                "missing argument",
            ),
            error_case(
                "dump d all xyz 1 a.xyz\ndump_modify d element Cu ⟦⟧",
                "element name of type 2",
            ),
            error_case(
                "dump d all xyz 1 a.xyz\ndump_modify d ⟦scale⟧ no",
                "dump_modify scale applies to atom dumps only",
            ),
            error_case(
                "dump d all atom 1 a.txt\ndump_modify d ⟦element⟧ Cu Zn",
                "element",
            ),
            error_case(
                "dump d all local/gran/vtk 1 a*.vtk pp\ndump_modify d binary ⟦yes⟧",
                "dump_modify binary yes is not supported yet by granroast",
            ),
        ],
    );
}

// ---- the compute's keywords come from the compute

/// Run the two spheres (the second one grown so that they touch at step 0) with `lines`
/// after their materials, one
/// step, `dump d all local/gran/vtk 1 g*.vtk pgl` after them, and `files` written into
/// the folder first; the array names of g0.vtk and its number of lines (contacts).
fn gran_vtk_arrays(lines: &str, files: &[(&str, &str)]) -> (Vec<String>, usize) {
    let dir = tempfile::tempdir().expect("temp dir");
    std::fs::write(dir.path().join("data.two"), DATA_TWO).expect("write data");
    for (name, text) in files {
        std::fs::write(dir.path().join(name), text).expect("write file");
    }
    let script = format!(
        "{TWO_SPHERES}{MATERIALS_TWO}\nset atom 2 diameter 0.01\n{lines}\ndump d all local/gran/vtk 1 g*.vtk pgl\nrun 1\n"
    );
    std::fs::write(dir.path().join("in.x"), script).expect("write script");
    granroast_ok(
        dir.path(),
        &["-in", "in.x", "-log", "none", "-screen", "none"],
    );
    let (_, l, a) = legacy(&read_text(dir.path(), "g0.vtk"));
    (a.into_iter().map(|a| a.name).collect(), l.len())
}

#[test]
fn local_gran_vtk_reads_the_keywords_the_compute_was_given() {
    let pos_force = (vec!["force".to_string()], 1);
    // a keyword from a variable
    assert_eq!(
        gran_vtk_arrays(
            "variable k string force\ncompute pgl all pair/gran/local pos ${k}",
            &[]
        ),
        pos_force
    );
    // the ID from a variable
    assert_eq!(
        gran_vtk_arrays(
            "variable cid string pgl\ncompute ${cid} all pair/gran/local pos force",
            &[]
        ),
        pos_force
    );
    // defined in an include file that has ended
    assert_eq!(
        gran_vtk_arrays(
            "include inc.in",
            &[("inc.in", "compute pgl all pair/gran/local pos force\n")]
        ),
        pos_force
    );
    // a definition skipped by a jump is not the compute's (it panicked)
    assert_eq!(
        gran_vtk_arrays(
            "compute pgl all pair/gran/local pos\njump SELF skip\ncompute pgl all pair/gran/local pos vel id force torque delta contactPoint\nlabel skip",
            &[]
        ),
        (vec![], 1)
    );
    // defined again (uncompute, compute) after the dump: the new compute's keywords
    assert_eq!(
        gran_vtk_arrays(
            "compute pgl all pair/gran/local pos\ndump e all local/gran/vtk 1 e*.vtk pgl\nundump e\nuncompute pgl\ncompute pgl all pair/gran/local pos delta",
            &[]
        ),
        (vec!["delta".to_string()], 1)
    );
}

#[test]
fn a_dump_local_gran_vtk_of_a_compute_redefined_without_pos_stops_at_the_run() {
    check_error_cases(
        "compute pgl all pair/gran/local pos force\ndump d all local/gran/vtk 1 g*.vtk pgl\n",
        &[
            error_case(
                "uncompute pgl\ncompute pgl all pair/gran/local id force\n⟦run⟧ 1",
                "does not write the positions",
            ),
            error_case(
                "uncompute pgl\ncompute pgl all ke\n⟦run⟧ 1",
                "is no longer a pair/gran/local or wall/gran/local compute",
            ),
        ],
    );
}

#[test]
fn local_gran_vtk_refuses_a_file_name_without_a_vtk_ending() {
    check_error_cases(
        PAIR_COMPUTE,
        &[
            error_case(
                "dump d all local/gran/vtk 5 ⟦dm.dat⟧ pp",
                "the file name 'dm.dat' has no VTK ending: use .vtk (legacy), .vtp or .vtu",
            ),
            error_case("dump d all local/gran/vtk 5 ⟦dm*⟧ pp", "has no VTK ending"),
        ],
    );
}

#[test]
fn xyz_takes_a_string_conversion_for_the_element() {
    let dir = tempfile::tempdir().expect("temp dir");
    std::fs::write(dir.path().join("data.two"), DATA_TWO).expect("write data");
    let script = format!(
        "{TWO_SPHERES}{MATERIALS_TWO}\ndump a all xyz 1 a.xyz\ndump_modify a format \"%s %.10g %.10g %.10g\"\n\
         dump b all xyz 1 b.xyz\ndump_modify b element Cu Zn format \"%-3s %.4f %.4f %.4f\"\n\
         dump c all xyz 1 c.xyz\ndump_modify c format \"%d %.10g %.10g %.10g\"\nrun 0\n"
    );
    std::fs::write(dir.path().join("in.x"), script).expect("write script");
    granroast_ok(
        dir.path(),
        &["-in", "in.x", "-log", "none", "-screen", "none"],
    );
    let head = "2\nAtoms. Timestep: 0\n";
    assert_eq!(
        read_text(dir.path(), "a.xyz"),
        format!("{head}1 0 0 0\n2 0.0095 0.001 0.0005\n")
    );
    assert_eq!(
        read_text(dir.path(), "b.xyz"),
        format!("{head}Cu  0.0000 0.0000 0.0000\nZn  0.0095 0.0010 0.0005\n")
    );
    // a number conversion for the element is not used: the element's text is written
    assert_eq!(
        read_text(dir.path(), "c.xyz"),
        read_text(dir.path(), "a.xyz")
    );
}

/// `dump_modify image yes` after a user's `format` of the atom columns changes the column
/// count: the format is dropped with a warning (a default format is renewed silently).
#[test]
fn image_after_a_user_format_warns_that_the_format_is_dropped() {
    let dir = tempfile::tempdir().unwrap();
    std::fs::write(dir.path().join("data.two"), DATA_TWO).unwrap();
    std::fs::write(
        dir.path().join("in.da"),
        "atom_style granular\natom_modify map array\nboundary f f f\nnewton off\n\
         communicate single vel yes\nunits si\nread_data data.two\n\
         dump d all atom 1 dump.a\ndump_modify d image yes\n\
         dump e all atom 1 dump.b\ndump_modify e format \"%d %d %.3f %.3f %.3f\" image yes\nrun 0\n",
    )
    .unwrap();
    let out = granroast_ok(dir.path(), &["-in", "in.da"]);
    let warned: Vec<&str> = out
        .lines()
        .filter(|l| l.contains("its format of 5 is dropped"))
        .collect();
    assert_eq!(warned.len(), 1, "{out}");
    assert!(warned[0].contains("dump e now has 8 columns"), "{out}");
    let b = std::fs::read_to_string(dir.path().join("dump.b")).unwrap();
    assert!(b.contains("ITEM: ATOMS id type xs ys zs ix iy iz"), "{b}");
}
