//! The script language as a user sees it: command-line options (`-var`,
//! `-log`, `-echo`, `-screen`, `-h`, standard input), variables of every
//! style and their substitution, continuation lines, quotes, comments,
//! `print`, `include`, loops with `label`/`jump`/`next`, `echo`, `log`,
//! `clear`, and thermo output of variables, computes and fixes.

mod common;

use common::{granroast, DATA_TWO};
use std::io::Write;
use std::path::Path;
use std::process::{Command, Output, Stdio};

/// A box with the two spheres, materials and a contact model.
const SETUP: &str = concat!(
    common::settings!(),
    "read_data data.two
neighbor 0.002 bin
neigh_modify delay 0
fix m1 all property/global youngsModulus peratomtype 5e6 2e7
fix m2 all property/global poissonsRatio peratomtype 0.45 0.3
fix m3 all property/global coefficientRestitution peratomtypepair 2 0.7 0.6 0.6 0.8
fix m4 all property/global coefficientFriction peratomtypepair 2 0.5 0.3 0.3 0.4
fix m5 all property/global characteristicVelocity scalar 1.5
pair_style gran model hertz tangential history
pair_coeff * *
timestep 1e-6
fix integr all nve/sphere
"
);

/// A temporary folder with `files` written into it.
fn folder(files: &[(&str, &str)]) -> tempfile::TempDir {
    let dir = tempfile::tempdir().expect("temp dir");
    for (name, text) in files {
        std::fs::write(dir.path().join(name), text).expect("write file");
    }
    dir
}

/// Run granroast on `script` (as in.x) with `args`; requires success and returns stdout.
fn run_ok(script: &str, args: &[&str]) -> String {
    let dir = folder(&[("in.x", script), ("data.two", DATA_TWO)]);
    run_in(dir.path(), args)
}

/// Run granroast in `dir`; requires success and returns stdout.
fn run_in(dir: &Path, args: &[&str]) -> String {
    let out = granroast(dir, args);
    check_ok(&out, args)
}

fn check_ok(out: &Output, args: &[&str]) -> String {
    let stdout = String::from_utf8_lossy(&out.stdout).to_string();
    assert!(
        out.status.success(),
        "granroast {args:?} failed ({:?}):\n{stdout}\n{}",
        out.status.code(),
        String::from_utf8_lossy(&out.stderr)
    );
    stdout
}

/// The lines of `out` that `print` wrote after `marker`, without the marker.
fn printed<'a>(out: &'a str, marker: &str) -> Vec<&'a str> {
    out.lines().filter_map(|l| l.strip_prefix(marker)).collect()
}

/// The screen output between granroast's first line and its last.
fn script_output(out: &str) -> Vec<&str> {
    let lines: Vec<&str> = out.lines().collect();
    assert!(
        lines.len() >= 2 && lines[0].starts_with("granroast "),
        "{out}"
    );
    assert!(
        lines[lines.len() - 1].starts_with("Total wall time"),
        "{out}"
    );
    lines[1..lines.len() - 1].to_vec()
}

const QUIET: &[&str] = &["-in", "in.x", "-log", "none"];

#[test]
fn var_defines_index_variables() {
    let script = "variable n index 5\nprint \">n=${n}\"\nprint \">x=$x y=${y}\"\n";
    // -var NAME VALUE, and -var overriding the script's index variable
    let mut args = QUIET.to_vec();
    args.extend(["-var", "n", "7", "-var", "x", "9", "-var", "y", "-2.5"]);
    assert_eq!(printed(&run_ok(script, &args), ">"), ["n=7", "x=9 y=-2.5"]);
    // without -var n the script's value
    let mut args = QUIET.to_vec();
    args.extend(["-var", "x", "1", "-var", "y", "2"]);
    assert_eq!(printed(&run_ok(script, &args), ">"), ["n=5", "x=1 y=2"]);
}

#[test]
fn var_empty_value_and_several_values() {
    let script = "print \">[${e}] [${f}]\"\nlabel l\nprint \">v=$v\"\nnext v\njump SELF l\n";
    let mut args = QUIET.to_vec();
    args.extend(["-var", "e", "-var", "f", "", "-var", "v", "a", "b", "c"]);
    let out = run_ok(script, &args);
    assert_eq!(printed(&out, ">"), ["[] []", "v=a", "v=b", "v=c"]);
}

#[test]
fn variable_styles_and_substitution() {
    let script = r#"variable n index 5 6
variable s string "two words"
variable q equal 2*${n}+1
variable third equal 1/3
variable p loop 8 10 pad
variable w loop 2
print ">n=${n} s=${s} q=${q} v_q*2=$(v_q*2)"
print ">third=${third} $(1/4) $(2^10) $(-2^2) $(7%3) $(sqrt(16)) $(count(all))"
print ">p=$p w=$w"
next p
print ">p=$p"
variable s string again
variable n index 99
print ">s=${s} n=${n}"
variable s delete
variable s index back
print ">s=${s}"
"#;
    let out = run_ok(script, QUIET);
    assert_eq!(
        printed(&out, ">"),
        [
            "n=5 s=two words q=11 v_q*2=22",
            "third=0.333333333333333 0.25 1024 4 1 4 0",
            "p=08 w=1",
            "p=09",
            "s=again n=5",
            "s=back",
        ]
    );
}

#[test]
fn equal_variables_are_evaluated_when_used() {
    let script =
        "variable t equal step*2\nprint \">$t\"\nreset_timestep 21\nprint \">$t ${t} $(v_t+1)\"\n";
    let out = run_ok(script, QUIET);
    assert_eq!(printed(&out, ">"), ["0", "42 42 43"]);
}

#[test]
fn continuation_quotes_and_comments() {
    let script = "print \">joined &\nline\" # a comment\n\
                  # a whole comment line\n\
                  print '>single # not a comment'\n\
                  print \"\"\">triple \"quoted\" 'text'\"\"\"\n\
                  print >glued\"a b\"'c d'\n\
                  variable x string \"# kept\"\n\
                  print \">${x}\"   # ${undefined} in a comment is not substituted\n\
                  print \">a &\n   &\n   b\"\n";
    let out = run_ok(script, QUIET);
    assert_eq!(
        printed(&out, ">"),
        [
            "joined  line",
            "single # not a comment",
            "triple \"quoted\" 'text'",
            "glueda bc d",
            "# kept",
            "a         b",
        ]
    );
}

#[test]
fn print_to_files() {
    let script = "print \"first\" file out.txt\nprint \"second\" append out.txt screen no\nprint \">shown\" screen yes\n";
    let dir = folder(&[("in.x", script)]);
    let out = run_in(dir.path(), QUIET);
    assert_eq!(printed(&out, ">"), ["shown"]);
    assert!(out.contains("first"));
    assert!(!out.contains("second"), "screen no still printed:\n{out}");
    let file = std::fs::read_to_string(dir.path().join("out.txt")).expect("out.txt");
    assert_eq!(file, "first\nsecond\n");
}

#[test]
fn include_files() {
    let dir = folder(&[
        (
            "in.x",
            "variable a string main\nprint \">before\"\ninclude inc.x\nprint \">after ${b}\"\n",
        ),
        (
            "inc.x",
            "print \">in include: ${a}\"\nvariable b string set-in-include\n",
        ),
    ]);
    let out = run_in(dir.path(), QUIET);
    assert_eq!(
        printed(&out, ">"),
        ["before", "in include: main", "after set-in-include"]
    );
}

#[test]
fn loop_of_three_iterations() {
    let script = "variable i loop 3\nlabel loop\nprint \">iteration $i\"\nnext i\njump SELF loop\nprint \">done\"\n";
    let out = run_ok(script, QUIET);
    assert_eq!(
        printed(&out, ">"),
        ["iteration 1", "iteration 2", "iteration 3", "done"]
    );
}

#[test]
fn nested_loops_and_jump_to_a_file() {
    let script = "variable a index x y\nlabel outer\nvariable b loop 2\nlabel inner\n\
                  print \">$a$b\"\nnext b\njump SELF inner\nnext a\njump SELF outer\njump other.x\nprint \">never\"\n";
    let dir = folder(&[("in.x", script), ("other.x", "print \">in other\"\n")]);
    let out = run_in(dir.path(), QUIET);
    assert_eq!(printed(&out, ">"), ["x1", "x2", "y1", "y2", "in other"]);
}

#[test]
fn echo_command_and_option() {
    let script = "print \">one\"\necho screen\nprint \">two\"\necho none\nprint \">three\"\n";
    let out = run_ok(script, QUIET);
    assert_eq!(
        script_output(&out),
        [">one", "print \">two\"", ">two", "echo none", ">three"]
    );
    // -echo screen echoes from the first line
    let mut args = QUIET.to_vec();
    args.extend(["-echo", "screen"]);
    let out = run_ok("print \">a\"\nprint \">b\"\n", &args);
    assert_eq!(
        script_output(&out),
        ["print \">a\"", ">a", "print \">b\"", ">b"]
    );
}

#[test]
fn log_files() {
    let dir = folder(&[(
        "in.x",
        "print \">one\"\nlog second.log\nprint \">two\"\nlog none\nprint \">three\"\nlog second.log append\nprint \">four\"\n",
    )]);
    // the default log file log.granroast, with the lines echoed (echo log is the default)
    let out = run_in(dir.path(), &["-in", "in.x"]);
    assert_eq!(printed(&out, ">"), ["one", "two", "three", "four"]);
    let main = std::fs::read_to_string(dir.path().join("log.granroast")).expect("log.granroast");
    assert!(main.contains("print \">one\"\n>one\n"), "{main}");
    assert!(!main.contains(">two"), "{main}");
    let second = std::fs::read_to_string(dir.path().join("second.log")).expect("second.log");
    assert!(
        second.contains(">two") && second.contains(">four"),
        "{second}"
    );
    assert!(!second.contains(">three"), "{second}");
    // -log FILE and -log none
    run_in(dir.path(), &["-in", "in.x", "-log", "mine.log"]);
    assert!(dir.path().join("mine.log").exists());
    let dir = folder(&[("in.x", "print \">x\"\n")]);
    run_in(dir.path(), QUIET);
    assert!(!dir.path().join("log.granroast").exists());
}

#[test]
fn clear_keeps_variables_only() {
    let script = format!(
        "variable keep string kept\n{SETUP}run 0\nclear\nprint \">after clear ${{keep}}\"\n{SETUP}run 0\nprint \">atoms $(count(all))\"\n"
    );
    let out = run_ok(&script, QUIET);
    assert_eq!(printed(&out, ">"), ["after clear kept", "atoms 2"]);
}

#[test]
fn thermo_references() {
    let script = format!(
        "{SETUP}compute rke all erotate/sphere
compute vxs all property/atom vx
compute vmax all reduce max c_vxs
compute vsum all reduce sum vx vy
variable n equal count(all)
variable m equal mass(all)
variable twice equal 2*v_n
thermo_style custom step atoms v_n v_m v_twice c_vmax c_vsum[1] c_vsum[2] f_m5 c_rke
thermo_modify format float %.10g
thermo 5
run 10
print \">count=$(count(all)) mass=$(mass(all))\"
"
    );
    let out = run_ok(&script, QUIET);
    let header = out
        .lines()
        .find(|l| l.trim_start().starts_with("Step"))
        .expect("thermo header");
    let names: Vec<&str> = header.split_whitespace().collect();
    assert_eq!(
        names,
        ["Step", "Atoms", "n", "m", "twice", "vmax", "vsum[1]", "vsum[2]", "m5", "rke"]
    );
    let rows: Vec<Vec<f64>> = out
        .lines()
        .skip_while(|l| !l.trim_start().starts_with("Step"))
        .skip(1)
        .take_while(|l| !l.starts_with("Loop"))
        .map(|l| l.split_whitespace().map(|v| v.parse().unwrap()).collect())
        .collect();
    assert_eq!(rows.len(), 3, "steps 0, 5, 10:\n{out}");
    // mass of the spheres: pi/6 d^3 rho
    let mass = std::f64::consts::PI / 6.0 * (0.01f64.powi(3) * 2500.0 + 0.008f64.powi(3) * 7800.0);
    // rotational energy: 1/2 (2/5 m r^2) w^2 of each sphere
    let m1 = std::f64::consts::PI / 6.0 * 0.01f64.powi(3) * 2500.0;
    let m2 = std::f64::consts::PI / 6.0 * 0.008f64.powi(3) * 7800.0;
    let rke = 0.5 * 0.4 * (m1 * 0.005f64.powi(2) * 100.0 + m2 * 0.004f64.powi(2) * 25.0);
    for (k, r) in rows.iter().enumerate() {
        assert_eq!(r[0], 5.0 * k as f64);
        assert_eq!(&r[1..3], &[2.0, 2.0]);
        assert!((r[3] - mass).abs() < 1e-9 * mass, "mass {} vs {mass}", r[3]);
        assert_eq!(r[4], 4.0);
        assert_eq!(r[5], 1.0, "max vx");
        assert!((r[6] - 0.5).abs() < 1e-12 && (r[7] - 0.2).abs() < 1e-12);
        assert_eq!(r[8], 1.5, "f_m5 is the scalar property");
        assert!((r[9] - rke).abs() < 1e-8 * rke, "rke {} vs {rke}", r[9]);
    }
    let last = printed(&out, ">")[0];
    let (count, m) = last
        .strip_prefix("count=")
        .and_then(|s| s.split_once(" mass="))
        .expect("count and mass");
    assert_eq!(count, "2");
    assert!((m.parse::<f64>().unwrap() - mass).abs() < 1e-12 * mass);
}

#[test]
fn script_from_standard_input() {
    let dir = folder(&[("data.two", DATA_TWO)]);
    let script = format!("print \">from stdin\"\n{SETUP}run 0\nprint \">atoms $(count(all))\"\n");
    let mut child = Command::new(env!("CARGO_BIN_EXE_granroast"))
        .current_dir(dir.path())
        .args(["-log", "none"])
        .stdin(Stdio::piped())
        .stdout(Stdio::piped())
        .stderr(Stdio::piped())
        .spawn()
        .expect("start granroast");
    child
        .stdin
        .take()
        .expect("stdin")
        .write_all(script.as_bytes())
        .expect("write stdin");
    let out = child.wait_with_output().expect("output");
    let stdout = check_ok(&out, &["< in.x"]);
    assert_eq!(printed(&stdout, ">"), ["from stdin", "atoms 2"]);
    // errors in standard input are located in <stdin>
    let mut child = Command::new(env!("CARGO_BIN_EXE_granroast"))
        .current_dir(dir.path())
        .args(["-log", "none"])
        .stdin(Stdio::piped())
        .stdout(Stdio::piped())
        .stderr(Stdio::piped())
        .spawn()
        .expect("start granroast");
    child
        .stdin
        .take()
        .expect("stdin")
        .write_all(b"print ok\ntimestep abc\n")
        .expect("write stdin");
    let out = child.wait_with_output().expect("output");
    assert_eq!(out.status.code(), Some(1));
    let err = String::from_utf8_lossy(&out.stderr);
    assert!(err.starts_with("ERROR: <stdin>:2:10: "), "{err}");
}

#[test]
fn screen_none_is_silent() {
    let dir = folder(&[("in.x", "echo screen\nprint \">quiet\"\n")]);
    let out = granroast(
        dir.path(),
        &["-in", "in.x", "-log", "quiet.log", "-screen", "none"],
    );
    let stdout = check_ok(&out, &["-screen", "none"]);
    assert_eq!(stdout, "", "-screen none printed something");
    let log = std::fs::read_to_string(dir.path().join("quiet.log")).expect("quiet.log");
    assert!(log.contains(">quiet"), "{log}");
}

#[test]
fn help_option() {
    for h in ["-h", "--help"] {
        let dir = folder(&[]);
        let out = granroast(dir.path(), &[h]);
        let stdout = check_ok(&out, &[h]);
        for word in [
            "Usage", "-in", "-var", "-log", "-echo", "-screen", "-threads",
        ] {
            assert!(stdout.contains(word), "{h}: no '{word}' in\n{stdout}");
        }
    }
}

#[test]
fn run_progress_functions() {
    // ramp, vdisplace, swiggle and cwiggle follow the run's progress (LAMMPS definitions)
    let script = format!(
        "{}timestep 0.001\n\
         variable r equal ramp(2,4)\nvariable d equal vdisplace(1,3)\n\
         variable s equal swiggle(0,2,0.04)\nvariable c equal cwiggle(0,2,0.04)\n\
         thermo_style custom step v_r v_d v_s v_c\nthermo_modify format float %.12g\nthermo 10\nrun 20\n",
        "atom_style granular\nunits si\nread_data data.two\n"
    );
    let dir = tempfile::tempdir().unwrap();
    std::fs::write(dir.path().join("in.x"), script).unwrap();
    std::fs::write(dir.path().join("data.two"), DATA_TWO).unwrap();
    let out = granroast(dir.path(), &["-in", "in.x", "-log", "none"]);
    let text = String::from_utf8_lossy(&out.stdout);
    assert!(
        out.status.success(),
        "{text}{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let row = |step: &str| -> Vec<f64> {
        text.lines()
            .find(|l| l.split_whitespace().next() == Some(step))
            .unwrap_or_else(|| panic!("no thermo row {step}: {text}"))
            .split_whitespace()
            .skip(1)
            .map(|v| v.parse().unwrap())
            .collect()
    };
    let pi = std::f64::consts::PI;
    for (step, n) in [("0", 0.0), ("10", 10.0), ("20", 20.0)] {
        let r = row(step);
        let t = n * 0.001;
        let expect = [
            2.0 + 2.0 * n / 20.0,
            1.0 + 3.0 * t,
            2.0 * (2.0 * pi * t / 0.04).sin(),
            2.0 * (1.0 - (2.0 * pi * t / 0.04).cos()),
        ];
        for (a, b) in r.iter().zip(expect) {
            assert!((a - b).abs() < 1e-10, "step {step}: {r:?} vs {expect:?}");
        }
    }
    // outside a run they are an error
    let dir = tempfile::tempdir().unwrap();
    std::fs::write(
        dir.path().join("in.y"),
        "units si\nvariable r equal ramp(0,1)\nprint \"$(v_r)\"\n",
    )
    .unwrap();
    let out = granroast(dir.path(), &["-in", "in.y", "-log", "none"]);
    assert_eq!(out.status.code(), Some(1));
    assert!(
        String::from_utf8_lossy(&out.stderr).contains("ramp() can only be evaluated during a run")
    );
}

/// Input that runs but cannot mean what it says gets a warning.
#[test]
fn a_wall_temperature_without_heat_conduction_is_warned_about_once() {
    let floor = "fix floor all wall/gran model hertz tangential history primitive type 1 zplane -0.05 temperature 600\nrun 10\n";
    let out = run_ok(&format!("{SETUP}{floor}"), &["-in", "in.x", "-log", "none"]);
    let warning = "WARNING: fix floor wall/gran: the wall's temperature 600 has no effect";
    assert_eq!(out.matches(warning).count(), 1, "{out}");
    let heat = "fix k all property/global thermalConductivity peratomtype 10 2
fix c all property/global thermalCapacity peratomtype 10 8
fix ht all heat/gran/conduction initial_temperature 300\n";
    let out = run_ok(
        &format!("{SETUP}{heat}{floor}"),
        &["-in", "in.x", "-log", "none"],
    );
    assert!(!out.contains("WARNING"), "{out}");
}

#[test]
fn particles_integrated_by_two_fixes_are_warned_about() {
    let args = ["-in", "in.x", "-log", "none"];
    let out = run_ok(&format!("{SETUP}fix again all nve/sphere\nrun 10\n"), &args);
    let warning = "WARNING: 2 particle(s) are integrated by more than one fix (integr, again)";
    assert!(out.contains(warning), "{out}");
    assert!(!run_ok(&format!("{SETUP}run 10\n"), &args).contains("WARNING"));
}
