//! `fix property/global` with a name no model reads: a name close to one a model
//! reads (a typo) gets a located warning with a suggestion; the names LIGGGHTS
//! knows and the user's own names stay silent.

mod common;

use common::{granroast_ok, DATA_TWO, MATERIALS_TWO};

/// The box with the two spheres of [`DATA_TWO`] (6 lines; the next line is 7).
const BOX: &str = "atom_style granular
atom_modify map array
boundary f f f
newton off
units si
read_data data.two
";

/// Run `lines` (in in.x, after [`BOX`] and before the materials, then `run 1`);
/// requires success and returns stdout.
fn run_ok(lines: &str) -> String {
    run_with(lines, &[])
}

/// [`run_ok`] with more files (name, text) in the folder.
fn run_with(lines: &str, files: &[(&str, &str)]) -> String {
    let dir = tempfile::tempdir().expect("temp dir");
    for (name, text) in files {
        std::fs::write(dir.path().join(name), text).expect("write file");
    }
    let script = format!("{BOX}{lines}{MATERIALS_TWO}\nneigh_modify delay 0\nrun 1\n");
    std::fs::write(dir.path().join("in.x"), script).expect("write in.x");
    std::fs::write(dir.path().join("data.two"), DATA_TWO).expect("write data.two");
    granroast_ok(dir.path(), &["-in", "in.x", "-log", "none"])
}

/// What is wrong with the warning in `stdout` about `name` on `line` (1-based, of
/// in.x): it must be `WARNING: in.x:LINE:COL: MSG`, then the line and carets under
/// exactly the name.
fn warning_problem(stdout: &str, line: usize, text: &str, name: &str, msg: &str) -> Option<String> {
    let col = text.find(name).expect("name in line") + 1;
    let head = format!("WARNING: in.x:{line}:{col}: {msg}");
    let lines: Vec<&str> = stdout.lines().collect();
    let Some(k) = lines.iter().position(|l| *l == head) else {
        return Some(format!("no line '{head}' in:\n{stdout}"));
    };
    let (echo, caret) = (lines.get(k + 1), lines.get(k + 2));
    let want_caret = format!("  {}{}", " ".repeat(col - 1), "^".repeat(name.len()));
    if echo != Some(&format!("  {text}").as_str()) || caret != Some(&want_caret.as_str()) {
        return Some(format!(
            "expected the line and carets under '{name}' after '{head}':\n{stdout}"
        ));
    }
    None
}

/// Names LIGGGHTS models read that granroast lacks, names granroast's heat fixes read,
/// and the user's own (lines 7 to 15).
const SILENT: &str =
    "fix a all property/global coefficientRollingViscousDamping peratomtypepair 2 0 0 0 0
fix b all property/global surfaceTension scalar 0.07
fix c all property/global k_finnie peratomtypepair 2 1 1 1 1
fix d all property/global thermalCapacity peratomtype 1000 800
fix e all property/global roastHeat peratomtype -2e5 5e4
fix f all property/global youngsModulusWall scalar 7e7
fix g all property/global roastTime scalar 3
fix h all property/global myFactor scalar 2
fix i all property/global Kn scalar 0.1
";

#[test]
fn a_misspelt_property_name_is_warned_about_with_a_suggestion() {
    let line =
        "fix m5 all property/global coefficientRollingFrictoin peratomtypepair 2 0.1 0.1 0.1 0.1";
    let out = run_ok(&format!("{SILENT}{line}\n"));
    let msg = "no model reads a property 'coefficientRollingFrictoin'; did you mean 'coefficientRollingFriction'?";
    if let Some(problem) = warning_problem(&out, 16, line, "coefficientRollingFrictoin", msg) {
        panic!("{problem}");
    }
    // the other names stay silent
    assert_eq!(out.matches("WARNING").count(), 1, "{out}");
}

#[test]
fn a_name_in_the_wrong_case_and_other_typos_are_warned_about() {
    for (name, known) in [
        ("YoungsModulus", "youngsModulus"),
        ("thermalConductivty", "thermalConductivity"),
        ("roastTmp", "roastTemp"),
        ("cohesionEnergyDensty", "cohesionEnergyDensity"),
    ] {
        let line = format!("fix extra  all property/global {name} peratomtype 1 2");
        let out = run_ok(&format!("{line}\n"));
        let msg = format!("no model reads a property '{name}'; did you mean '{known}'?");
        if let Some(problem) = warning_problem(&out, 7, &line, name, &msg) {
            panic!("{problem}");
        }
    }
}

#[test]
fn the_warning_names_the_included_file() {
    let line = "fix m9 all property/global poissonsRatioo peratomtype 0.3 0.3";
    let out = run_with(
        "include in.mat\n",
        &[("in.mat", &format!("# materials\n{line}\n"))],
    );
    let msg = "no model reads a property 'poissonsRatioo'; did you mean 'poissonsRatio'?";
    let head = format!("WARNING: in.mat:2:28: {msg}");
    assert!(
        out.lines().any(|l| l == head),
        "expected '{head}' in:\n{out}"
    );
}
