//! `dump mesh/vtk` (and `mesh/gran/VTK`) and `fix mesh/surface/stress ... wear finnie`
//! against LIGGGHTS 3.8.0 (tests/data/liggghts/mesh_wear): every value of every mesh
//! file, at the precision LIGGGHTS writes it (points as 32-bit floats with `%g`, arrays
//! with `%.11g`), and the particles bit for bit; the same bytes on 1 and 2 threads; and
//! the errors of bad dump lines.

mod common;

use common::{compare_dumps, copy_case, error_problem, granroast, granroast_ok, marked};
use std::collections::BTreeMap;
use std::path::Path;

/// C's `%.{prec}g` of `x`.
fn fmt_g(x: f64, prec: usize) -> String {
    if x == 0.0 {
        return if x.is_sign_negative() { "-0" } else { "0" }.to_string();
    }
    let e = format!("{:.*e}", prec - 1, x);
    let (mant, exp) = e.split_once('e').expect("exponent");
    let exp: i32 = exp.parse().expect("exponent digits");
    let trim = |s: &str| -> String {
        if s.contains('.') {
            s.trim_end_matches('0').trim_end_matches('.').to_string()
        } else {
            s.to_string()
        }
    };
    if exp < -4 || exp >= prec as i32 {
        let sign = if exp < 0 { '-' } else { '+' };
        format!("{}e{sign}{:02}", trim(mant), exp.abs())
    } else {
        let decimals = (prec as i32 - 1 - exp).max(0) as usize;
        trim(&format!("{x:.decimals$}"))
    }
}

/// One data array of a legacy file: type, components and the numbers as written.
#[derive(Debug)]
struct Array {
    ty: String,
    ncomp: usize,
    values: Vec<String>,
}

/// A legacy VTK poly data file: the points as written, the cell arrays and the point
/// arrays in order.
#[derive(Debug, Default)]
struct Legacy {
    points: Vec<String>,
    polygons: usize,
    cell: Vec<(String, Array)>,
    point: Vec<(String, Array)>,
}

/// Read a legacy file (LIGGGHTS's 5.1 or granroast's 4.2 layout).
fn read_legacy(path: &Path) -> Legacy {
    let text = std::fs::read_to_string(path).unwrap_or_else(|e| panic!("{}: {e}", path.display()));
    let mut words = text.split_whitespace().peekable();
    let mut out = Legacy::default();
    let mut section = 0;
    let take = |words: &mut std::iter::Peekable<std::str::SplitWhitespace>, n: usize| {
        (0..n)
            .map(|_| words.next().expect("value").to_string())
            .collect::<Vec<_>>()
    };
    while let Some(w) = words.next() {
        match w {
            "POINTS" => {
                let n: usize = words.next().and_then(|n| n.parse().ok()).expect("count");
                words.next();
                out.points = take(&mut words, 3 * n);
            }
            "POLYGONS" => {
                out.polygons = words.next().and_then(|n| n.parse().ok()).expect("count");
            }
            "CELL_DATA" => section = 1,
            "POINT_DATA" => section = 2,
            "FIELD" => {
                words.next();
                let k: usize = words.next().and_then(|n| n.parse().ok()).expect("arrays");
                for _ in 0..k {
                    let name = words.next().expect("name").to_string();
                    let ncomp: usize = words.next().and_then(|n| n.parse().ok()).expect("ncomp");
                    let nt: usize = words.next().and_then(|n| n.parse().ok()).expect("tuples");
                    let ty = words.next().expect("type").to_string();
                    let values = take(&mut words, ncomp * nt);
                    let a = Array { ty, ncomp, values };
                    if section == 1 {
                        out.cell.push((name, a));
                    } else {
                        out.point.push((name, a));
                    }
                }
            }
            _ => {}
        }
    }
    out
}

/// What differs between LIGGGHTS's file `reference` and ours, read at LIGGGHTS's
/// precision (empty: nothing).
fn differences(reference: &Path, ours: &Path) -> Vec<String> {
    let (a, b) = (read_legacy(reference), read_legacy(ours));
    let mut bad = Vec::new();
    // LIGGGHTS 5.1 counts the offsets (cells + 1)
    if a.polygons != b.polygons + 1 {
        bad.push(format!("polygons {} vs {}", a.polygons, b.polygons));
    }
    if a.points.len() != b.points.len() {
        bad.push(format!("points {} vs {}", a.points.len(), b.points.len()));
    }
    for (k, (t, o)) in a.points.iter().zip(&b.points).enumerate() {
        let v: f64 = o.parse().expect("our point");
        if &fmt_g(v as f32 as f64, 6) != t {
            bad.push(format!("point value {k}: {t} vs ours {o}"));
            break;
        }
    }
    for (what, ra, oa) in [("cell", &a.cell, &b.cell), ("point", &a.point, &b.point)] {
        let names = |l: &Vec<(String, Array)>| l.iter().map(|x| x.0.clone()).collect::<Vec<_>>();
        if names(ra) != names(oa) {
            bad.push(format!("{what} arrays {:?} vs {:?}", names(ra), names(oa)));
            continue;
        }
        for ((name, r), (_, o)) in ra.iter().zip(oa) {
            if (r.ty.as_str(), r.ncomp, r.values.len()) != (o.ty.as_str(), o.ncomp, o.values.len())
            {
                bad.push(format!("{what} array {name}: {r:?} vs {o:?}"));
                continue;
            }
            let wrong = r
                .values
                .iter()
                .zip(&o.values)
                .filter(|(t, v)| {
                    let v: f64 = v.parse().expect("our value");
                    let want = if r.ty == "int" {
                        format!("{}", v as i64)
                    } else {
                        fmt_g(v, 11)
                    };
                    &&want != t
                })
                .count();
            if wrong > 0 {
                bad.push(format!(
                    "{what} array {name}: {wrong} of {} values differ",
                    r.values.len()
                ));
            }
        }
    }
    bad
}

/// Run `script` of the case and compare each reference mesh file (`<prefix>_<step>.vtk`
/// in the case folder) with ours (`post/`), and the particle dump `dump.<name>` bit for
/// bit. Returns the files compared.
fn check_case(name: &str, prefixes: &[&str], threads: &str) -> usize {
    let dir = copy_case("liggghts/mesh_wear");
    let d = dir.path();
    granroast_ok(
        d,
        &[
            "-in",
            &format!("in.{name}"),
            "-log",
            "none",
            "-screen",
            "none",
            "-threads",
            threads,
        ],
    );
    let mut compared = 0;
    let mut bad = Vec::new();
    for e in std::fs::read_dir(d).expect("case dir") {
        let f = e.expect("entry").file_name().to_string_lossy().to_string();
        if !f.ends_with(".vtk") || !prefixes.iter().any(|p| f.starts_with(&format!("{p}_"))) {
            continue;
        }
        compared += 1;
        for what in differences(&d.join(&f), &d.join("post").join(&f)) {
            bad.push(format!("{f}: {what}"));
        }
    }
    assert!(bad.is_empty(), "{}", bad.join("\n"));
    let worst = compare_dumps(
        &d.join(format!("dump.{name}")),
        &d.join("dump.ref"),
        0.0,
        None,
        &[],
        0.0,
    );
    assert_eq!(worst, 0.0, "particles differ from LIGGGHTS");
    compared
}

#[test]
fn the_container_meshes_stresses_and_wear_are_liggghts_values() {
    // every field on the floor (stress, wear) and the sides (stress only), and the
    // floor alone interpolated to the points
    assert_eq!(check_case("container", &["all", "wear"], "1"), 8);
}

#[test]
fn the_moving_plate_wears_as_in_liggghts_in_every_output_mode() {
    // node velocities (vel), wear with the wall velocity, three meshes, -0 stresses
    assert_eq!(check_case("plate", &["face", "orig", "interp"], "1"), 11);
}

/// The bytes of every file under `post/` after running `in.container` on `threads`.
fn container_files(threads: &str) -> BTreeMap<String, Vec<u8>> {
    let dir = copy_case("liggghts/mesh_wear");
    let d = dir.path();
    let args = ["-in", "in.container", "-log", "none", "-screen", "none"];
    granroast_ok(d, &[&args[..], &["-threads", threads]].concat());
    std::fs::read_dir(d.join("post"))
        .expect("post")
        .map(|e| {
            let p = e.expect("entry").path();
            let name = p.file_name().unwrap().to_string_lossy().to_string();
            (name, std::fs::read(&p).expect("read"))
        })
        .collect()
}

#[test]
fn the_mesh_files_are_the_same_bytes_on_one_and_two_threads() {
    let one = container_files("1");
    assert_eq!(one.len(), 8);
    assert!(
        container_files("2") == one,
        "2 threads wrote other mesh files"
    );
}

#[test]
fn a_vtp_file_holds_the_values_of_the_legacy_file() {
    let dir = copy_case("liggghts/mesh_wear");
    let d = dir.path();
    let script = std::fs::read_to_string(d.join("in.plate")).expect("script");
    let script = script.replace(
        "run 4000",
        "dump xml all mesh/vtk 4000 post/xml_*.vtp vel stress wear plate gate roof\nrun 4000",
    );
    std::fs::write(d.join("in.xml"), script).expect("write");
    granroast_ok(d, &["-in", "in.xml", "-log", "none", "-screen", "none"]);
    let xml = std::fs::read_to_string(d.join("post/xml_4000.vtp")).expect("vtp");
    let legacy = read_legacy(&d.join("post/face_4000.vtk"));
    assert!(xml.contains("NumberOfPolys=\"9\""), "{xml}");
    for name in ["normal_stress_average", "shear_stress_average", "wear"] {
        let (_, a) = legacy.cell.iter().find(|(n, _)| n == name).expect(name);
        let head = format!("<DataArray type=\"Float64\" Name=\"{name}\" format=\"ascii\">");
        let at = xml.find(&head).unwrap_or_else(|| panic!("{name} in {xml}")) + head.len();
        let body = &xml[at..at + xml[at..].find("</DataArray>").expect("end")];
        let values: Vec<&str> = body.split_whitespace().collect();
        assert_eq!(values, a.values, "{name}");
    }
    // vel is a point array in .vtp as in the legacy file's original mode: here (face) a
    // cell array after the others
    assert!(xml.contains("Name=\"v\" NumberOfComponents=\"3\""), "{xml}");
}

/// A one-triangle STL for the error cases.
const TRIANGLE: &str = "solid t\nfacet normal 0 0 1\nouter loop\nvertex -0.04 -0.04 -0.04\nvertex 0.04 -0.04 -0.04\nvertex 0 0.04 -0.04\nendloop\nendfacet\nendsolid t\n";

/// The lines before each error case: the two spheres, a stress mesh `cad` with wear and
/// a plain mesh `plain`, a wall using both.
fn error_head() -> String {
    format!(
        "{}{}\nfix kf all property/global k_finnie peratomtypepair 2 1 1 1 1\nfix cad all mesh/surface/stress file tri.stl type 1 wear finnie\nfix plain all mesh/surface file tri.stl type 2\nfix w all wall/gran model hertz tangential history mesh n_meshes 2 meshes cad plain\n",
        common::TWO_SPHERES,
        common::MATERIALS_TWO
    )
}

/// What is wrong with the error of `line` (one word marked) after [`error_head`].
fn line_error(line: &str, msg: &str) -> Option<String> {
    let dir = tempfile::tempdir().expect("temp dir");
    let d = dir.path();
    std::fs::write(d.join("data.two"), common::DATA_TWO).expect("data");
    std::fs::write(d.join("tri.stl"), TRIANGLE).expect("stl");
    let (mark, text) = marked("in.x", &format!("{}{line}\nrun 1\n", error_head()));
    std::fs::write(d.join("in.x"), text).expect("script");
    let out = granroast(d, &["-in", "in.x", "-log", "none", "-screen", "none"]);
    error_problem(&out, &mark, msg).map(|what| format!("{line}: {what}"))
}

#[test]
fn bad_mesh_vtk_lines_stop_at_the_word_to_blame() {
    let cases: &[(&str, &str)] = &[
        (
            "dump d all mesh/vtk 10 post/m_*.vtk stress ⟦pressure⟧",
            "unknown dump mesh/vtk field 'pressure'",
        ),
        (
            "dump d all mesh/vtk 10 post/m_*.vtk stress ⟦integr⟧",
            "fix integr is a nve/sphere fix, not a mesh",
        ),
        (
            "dump d all mesh/vtk 10 post/m_*.vtk stress cad ⟦cad⟧",
            "mesh cad is listed twice",
        ),
        (
            "dump d all mesh/vtk 10 post/m_*.vtk cad ⟦⟧",
            "no field given",
        ),
        (
            "dump d all mesh/vtk 10 ⟦post/m_*.txt⟧ stress",
            "ends in neither",
        ),
        (
            "dump d all mesh/gran/VTK 10 ⟦post/m_*.pvtp⟧ stress",
            "not supported yet by granroast",
        ),
        (
            "dump d all mesh/vtk 10 post/m_*.vtk output ⟦faces⟧ stress",
            "face",
        ),
        (
            "dump d all mesh/vtk 10 post/m_*.vtk output ⟦⟧",
            "output mode",
        ),
        (
            "dump d all mesh/vtk ⟦0⟧ post/m_*.vtk stress",
            "dump interval",
        ),
        ("dump d all mesh/vtk 10 ⟦⟧", "dump file name"),
        (
            "fix cad2 all mesh/surface/stress file tri.stl type 1 wear ⟦finny⟧",
            "finnie",
        ),
    ];
    let bad: Vec<String> = cases
        .iter()
        .filter_map(|(line, msg)| line_error(line, msg))
        .collect();
    assert!(bad.is_empty(), "{}", bad.join("\n"));
}

#[test]
fn wear_without_k_finnie_stops_the_run() {
    let dir = tempfile::tempdir().expect("temp dir");
    let d = dir.path();
    std::fs::write(d.join("data.two"), common::DATA_TWO).expect("data");
    std::fs::write(d.join("tri.stl"), TRIANGLE).expect("stl");
    let script = error_head().replace("fix kf all property/global k_finnie", "#");
    std::fs::write(d.join("in.x"), format!("{script}run 1\n")).expect("script");
    let out = granroast(d, &["-in", "in.x", "-log", "none", "-screen", "none"]);
    let text = format!(
        "{}{}",
        String::from_utf8_lossy(&out.stdout),
        String::from_utf8_lossy(&out.stderr)
    );
    assert_eq!(out.status.code(), Some(1), "{text}");
    assert!(text.contains("k_finnie"), "{text}");
}

#[test]
fn the_wear_goes_through_a_restart_file() {
    let dir = copy_case("liggghts/mesh_wear");
    let d = dir.path();
    let script = std::fs::read_to_string(d.join("in.container")).expect("script");
    let first = script.replace("run 1000", "run 500\nwrite_restart restart.500");
    let first = first.replace("post/all_", "post/first_");
    std::fs::write(d.join("in.first"), first).expect("write");
    // the same script from the restart file: the box, particles and settings come from it
    let settings = [
        "atom_style",
        "atom_modify",
        "boundary",
        "newton",
        "communicate",
        "units",
    ];
    let second: Vec<String> = script
        .lines()
        .filter(|l| !settings.iter().any(|s| l.starts_with(s)))
        .map(|l| match l {
            l if l.starts_with("read_data") => "read_restart restart.500".to_string(),
            l if l.starts_with("run") => "run 0".to_string(),
            l => l.to_string(),
        })
        .collect();
    std::fs::write(d.join("in.second"), second.join("\n") + "\n").expect("write");
    let quiet = ["-log", "none", "-screen", "none"];
    granroast_ok(d, &[&["-in", "in.first"][..], &quiet].concat());
    granroast_ok(d, &[&["-in", "in.second"][..], &quiet].concat());
    let wear = |p: &Path| {
        let l = read_legacy(p);
        l.cell
            .into_iter()
            .find(|(n, _)| n == "wear")
            .map(|(_, a)| a.values)
            .expect("wear array")
    };
    let before = wear(&d.join("post/first_500.vtk"));
    assert!(
        before.iter().filter(|v| *v != "0").count() > 10,
        "{before:?}"
    );
    assert_eq!(wear(&d.join("post/all_500.vtk")), before);
}
