//! A keyword given twice in one command, where the second overrides the first, runs as in
//! LIGGGHTS (which takes one of the values silently) and warns at the second:
//!
//! ```text
//! WARNING: in.x:17:53: initial_temperature is given twice (first at column 25); the first value, 300, is used, as in LIGGGHTS
//!   fix h all heat/gran initial_temperature 300 initial_temperature 900
//!                                                     ^^^^^^^^^^^^^^^^^^^
//! ```
//!
//! Keywords that accumulate or name different things (`thermo_modify format 2` and
//! `format 3`, `set` of two properties) do not warn. Each case is a small script in which
//! the second keyword is written between `⟦` and `⟧`; the harness removes the marks, runs
//! granroast in a temporary folder and checks the warning's location, text, echoed line and
//! carets.

mod common;
use common::{DATA_TWO, MATERIALS_TWO};

use std::path::Path;
use std::process::Output;

/// Settings and two particles of two types (lines 1 to 9).
const PRE: &str = concat!(
    common::settings!(),
    "read_data data.two
neighbor 0.002 bin
neigh_modify delay 0"
);

/// Heat materials, after [`MATERIALS_TWO`]: with it, `{M}` of the cases (10 lines).
const HEAT: &str = "fix k all property/global thermalConductivity peratomtype 10 2
fix c all property/global thermalCapacity peratomtype 10 8";

/// Materials, contact model, time step and integration, heat materials.
fn mat() -> String {
    format!("{MATERIALS_TWO}\n{HEAT}")
}

/// The wall of the wall cases, up to its keywords.
const WALL: &str =
    "fix w all wall/gran model hertz tangential history primitive type 1 zplane -0.04";

/// One case: the script (`{P}`, `{M}`, `{W}` for [`PRE`], [`mat`], [`WALL`]) with the
/// second keyword marked, and what the warning must say after `FILE:LINE:COL: `.
struct Case {
    script: &'static str,
    msg: Msg,
}

/// What the warning says.
enum Msg {
    /// `KEY is given twice (first at column C); the last value, VALUE, is used, as in
    /// LIGGGHTS`, the key being the marked words and C the column of their first occurrence.
    Last(&'static str),
    /// A message of its own (the start of it).
    Own(&'static str),
}

const fn last(script: &'static str, value: &'static str) -> Case {
    Case {
        script,
        msg: Msg::Last(value),
    }
}

const fn own(script: &'static str, msg: &'static str) -> Case {
    Case {
        script,
        msg: Msg::Own(msg),
    }
}

const WARN: &[Case] = &[
    // fixes
    own(
        "{P}\n{M}\nfix h all heat/gran initial_temperature 300 ⟦initial_temperature⟧ 900",
        "initial_temperature is given twice (first at column 21); the first value, 300, is used, as in LIGGGHTS",
    ),
    own(
        "{P}\n{M}\nfix h all heat/gran initial_temperature 300 ⟦initial_temperature⟧ 900 contact_area overlap",
        "initial_temperature is given twice (first at column 21); the first value, 300, is used, as in LIGGGHTS, whose heat/gran also ignores every word after this one (granroast reads them)",
    ),
    last(
        "{P}\n{M}\nfix h all heat/gran initial_temperature 300 contact_area constant 1e-4 ⟦contact_area⟧ projection",
        "projection",
    ),
    last(
        "{P}\n{M}\nfix h all heat/gran initial_temperature 300 area_correction no store_contact_data yes ⟦area_correction⟧ no",
        "no",
    ),
    last(
        "{P}\n{M}\nfix h all heat/gran initial_temperature 300 store_contact_data no ⟦store_contact_data⟧ yes",
        "yes",
    ),
    last(
        "{P}\n{M}\nfix h all heat/gran/roasting initial_temperature 300 conduction yes ⟦conduction⟧ no",
        "no",
    ),
    last("{P}\n{M}\n{W} temperature 400 ⟦temperature⟧ 500", "500"),
    last("{P}\n{M}\n{W} shear x 1 ⟦shear⟧ y 2", "y 2"),
    last(
        "{P}\n{M}\nfix h all heat/gran initial_temperature 300\n{W} temperature 400 contact_area overlap ⟦contact_area⟧ constant 1e-4",
        "constant 1e-4",
    ),
    last("{P}\n{M}\n{W} tangential_damping on ⟦tangential_damping⟧ off", "off"),
    // an option in the model part and again after the wall's keywords
    last(
        "{P}\n{M}\nfix w all wall/gran model hertz tangential history limitForce on primitive type 1 zplane -0.04 ⟦limitForce⟧ off",
        "off",
    ),
    last(
        "{P}\n{M}\nfix ct all check/timestep/gran 1 0.1 0.1 vmax 1 warn no ⟦vmax⟧ 2",
        "2",
    ),
    last(
        "{P}\n{M}\nvariable d equal 0.01\nfix a all adapt 0 atom diameter v_d scale no ⟦scale⟧ yes",
        "yes",
    ),
    // commands
    last("{P}\nregion r block -1 1 -1 1 -1 1 side out ⟦side⟧ in", "in"),
    last("{P}\nregion r sphere 0 0 0 1 units box ⟦units⟧ lattice", "lattice"),
    last("atom_modify map array ⟦map⟧ hash\n{P}", "hash"),
    last("{P}\natom_modify sort 0 0 ⟦sort⟧ 10 0", "10 0"),
    last("{P}\ncommunicate single vel yes ⟦vel⟧ yes", "yes"),
    last("{P}\ncomm_modify cutoff 0.1 vel yes ⟦cutoff⟧ 0.2", "0.2"),
    last("{P}\nthermo_modify norm no lost warn ⟦norm⟧ yes", "yes"),
    last("{P}\nthermo_style custom step atoms ke\nthermo_modify format 3 %.3f ⟦format 3⟧ %.6f", "%.6f"),
    last("{P}\nthermo_modify format float %.3f ⟦format float⟧ %.6f", "%.6f"),
    last("{P}\ndump d all custom 10 dump.x id x\ndump_modify d every 5 sort id ⟦every⟧ 2", "2"),
    last("{P}\nwrite_dump all custom dump.w id x modify sort off ⟦sort⟧ id", "id"),
    last("{P}\nprint hello screen no ⟦screen⟧ yes", "yes"),
    own(
        "{P}\nprint hello file a.txt ⟦append⟧ b.txt",
        "append names a second output file (the first at column 13): the text goes to b.txt only, as in LIGGGHTS",
    ),
    last("{P}\nset atom 1 diameter 0.02 density 2000 ⟦diameter⟧ 0.03", "0.03"),
    last(
        "{P}\n{M}\nfix h all heat/gran initial_temperature 300\nset atom 1 property/atom Temp 400 ⟦property/atom Temp⟧ 500",
        "500",
    ),
    // the two names of one keyword
    own(
        "{P}\n{M}\nfix h all heat/gran initial_temperature 300\nset atom 1 property/atom Temp 400 ⟦property/peratom Temp⟧ 500",
        "property/atom Temp is given twice (first at column 12); the last value, 500, is used, as in LIGGGHTS",
    ),
    last("{P}\nvelocity all set 1 0 0 sum yes units box ⟦sum⟧ no", "no"),
    last("{P}\nvelocity all create 1 4 mom no dist gaussian ⟦mom⟧ yes", "yes"),
    last("{P}\ngroup g id 1\ndelete_atoms group g compress yes ⟦compress⟧ no", "no"),
    last("{P}\nneigh_modify every 1 delay 0 ⟦every⟧ 2", "2"),
    last(
        "{P}\n{M}\npair_style gran model hertz tangential history tangential_damping on ⟦tangential_damping⟧ off",
        "off",
    ),
    // insertion (LIGGGHTS 3.8.0 inserted radius 0.003, density 1000, vz -2 for these)
    last(
        "{P}\n{M}\nfix pts1 all particletemplate/sphere 15485863 radius constant 0.002 density constant 2500 ⟦radius⟧ constant 0.003",
        "constant 0.003",
    ),
    last(
        "{P}\n{M}\n{T}\nfix ins all insert/pack seed 32452867 distributiontemplate pdd1 vel constant 0 0 -1 ⟦vel⟧ constant 0 0 -2 insert_every once region box particles_in_region 1",
        "constant 0 0 -2",
    ),
    last(
        "{P}\n{M}\n{T}\nfix ins all insert/rate/region seed 32452867 distributiontemplate pdd1 nparticles 1 particlerate 10 insert_every 100 region box set_property Temp 300 ⟦set_property Temp⟧ 310",
        "310",
    ),
    // the same target again keeps its last value (another target is an error)
    last(
        "{P}\n{M}\n{T}\nfix ins all insert/pack seed 32452867 distributiontemplate pdd1 insert_every once region box particles_in_region 1 ⟦particles_in_region⟧ 2",
        "2",
    ),
    last(
        "{P}\n{M}\n{T}\nfix ins all insert/rate/region seed 32452867 distributiontemplate pdd1 nparticles 1 particlerate 10 ⟦nparticles⟧ 2 insert_every 100 region box",
        "2",
    ),
];

/// Scripts whose keywords accumulate or differ: no warning.
const NO_WARNING: &[&str] = &[
    "{P}\nthermo_style custom step atoms ke\nthermo_modify format 2 %5d format 3 %.3f format float %.4f",
    "{P}\n{M}\nfix h all heat/gran initial_temperature 300\nset atom 1 property/atom Temp 400 property/atom heatSource 1 omega 1 2 3 omegax 4",
    "{P}\ncompute r all reduce sum x x vx\ncompute p all property/atom x x",
    "{P}\nprint hello screen yes file a.txt universe no",
    "{P}\nvelocity all set 1 0 0 sum yes units box",
    "{P}\nregion r block -1 1 -1 1 -1 1 side in units box",
    "{P}\n{M}\nfix h all heat/gran initial_temperature 300 contact_area overlap area_correction no store_contact_data no",
    "{P}\n{M}\nfix w all wall/gran model hertz tangential history tangential_damping on primitive type 1 zplane -0.04 limitForce on shear x 1 temperature 300",
    "{P}\n{M}\nfix h all heat/gran initial_temperature 300\n{T}\nfix ins all insert/rate/region seed 32452867 distributiontemplate pdd1 nparticles 1 particlerate 10 insert_every 100 region box set_property Temp 300 set_property heatSource 1",
];

/// A template and a distribution for the insertion cases, and a region to insert in.
const TEMPLATES: &str =
    "fix pts1 all particletemplate/sphere 15485863 radius constant 0.002 density constant 2500
fix pdd1 all particledistribution/discrete 32452843 1 pts1 1.0
region box block -0.01 0.01 -0.01 0.01 0.02 0.04 units box";

fn expand(s: &str) -> String {
    s.replace("{T}", TEMPLATES)
        .replace("{P}", PRE)
        .replace("{M}", &mat())
        .replace("{W}", WALL)
}

/// Run `script` (with `data.two`) in a fresh folder.
fn run(script: &str) -> Output {
    let dir = tempfile::tempdir().expect("temp dir");
    std::fs::write(dir.path().join("data.two"), DATA_TWO).expect("write data");
    std::fs::write(dir.path().join("in.x"), script).expect("write script");
    granroast(dir.path())
}

fn granroast(dir: &Path) -> Output {
    common::granroast(dir, &["-in", "in.x", "-log", "none"])
}

/// What is wrong with the warning of case `c`, if anything.
fn warning_problem(c: &Case) -> Option<String> {
    let script = expand(c.script);
    let clean = script.replace(['⟦', '⟧'], "");
    let (line_no, text) = clean
        .lines()
        .enumerate()
        .zip(script.lines())
        .find(|(_, marked)| marked.contains('⟦'))
        .map(|((i, l), _)| (i + 1, l.to_string()))
        .expect("a marked line");
    let marked = script.lines().nth(line_no - 1).unwrap();
    let open = marked.find('⟦').unwrap();
    let col = marked[..open].chars().count() + 1;
    let word = &marked[open + '⟦'.len_utf8()..marked.find('⟧').unwrap()];
    let msg = match c.msg {
        Msg::Own(m) => m.to_string(),
        Msg::Last(value) => {
            let first = text.find(&format!(" {word} ")).expect("first occurrence") + 2;
            format!(
                "{word} is given twice (first at column {first}); the last value, {value}, is used, as in LIGGGHTS"
            )
        }
    };
    let out = run(&clean);
    let stdout = String::from_utf8_lossy(&out.stdout).to_string();
    let fail = |what: String| {
        Some(format!(
            "{text}\n  {what}\n--- stdout:\n{stdout}\n--- stderr:\n{}",
            String::from_utf8_lossy(&out.stderr)
        ))
    };
    if !out.status.success() {
        return fail(format!("exit status {:?}", out.status.code()));
    }
    let head = format!("WARNING: in.x:{line_no}:{col}: ");
    let lines: Vec<&str> = stdout.lines().collect();
    let Some(k) = lines.iter().position(|l| l.starts_with(&head)) else {
        return fail(format!("no line starting with '{head}'"));
    };
    if lines.iter().filter(|l| l.starts_with("WARNING")).count() != 1 {
        return fail("expected exactly one warning".into());
    }
    if !lines[k][head.len()..].starts_with(&msg) {
        return fail(format!("expected the message '{msg}'"));
    }
    if lines.get(k + 1) != Some(&format!("  {text}").as_str()) {
        return fail("expected the line after the warning".into());
    }
    let carets = format!(
        "  {}{}",
        " ".repeat(col - 1),
        "^".repeat(word.chars().count())
    );
    if lines.get(k + 2) != Some(&carets.as_str()) {
        return fail(format!("expected the carets '{carets}'"));
    }
    None
}

#[test]
fn a_keyword_given_twice_warns_at_the_second() {
    common::check_all_at_once(WARN, warning_problem);
}

#[test]
fn keywords_that_accumulate_or_differ_do_not_warn() {
    common::check_all_at_once(NO_WARNING, |s| {
        let out = run(&expand(s));
        let stdout = String::from_utf8_lossy(&out.stdout);
        (!out.status.success() || stdout.contains("WARNING")).then(|| {
            format!(
                "{s}\n--- stdout:\n{stdout}\n--- stderr:\n{}",
                String::from_utf8_lossy(&out.stderr)
            )
        })
    });
}

/// The particles' mean temperature after `run 0`, from thermo.
fn mean_temperature(heat_fix: &str) -> String {
    let script = format!(
        "{}\n{}\n{heat_fix}\ncompute t all reduce ave f_Temp\nthermo_style custom step c_t\nrun 0",
        PRE,
        mat()
    );
    let out = run(&script);
    let stdout = String::from_utf8_lossy(&out.stdout).to_string();
    assert!(
        out.status.success(),
        "{stdout}{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let lines: Vec<&str> = stdout.lines().collect();
    let k = lines
        .iter()
        .position(|l| l.trim_start().starts_with("Step"))
        .expect("thermo header");
    lines[k + 1]
        .split_whitespace()
        .nth(1)
        .expect("c_t")
        .to_string()
}

/// LIGGGHTS 3.8.0's heat/gran keeps the first initial_temperature (300 here), not the last:
/// its keyword loop stops at the second one.
#[test]
fn heat_gran_keeps_the_first_initial_temperature_as_liggghts() {
    let t = mean_temperature("fix h all heat/gran initial_temperature 300 initial_temperature 900");
    assert_eq!(t, "300");
    let t = mean_temperature(
        "fix frh all property/global roastHeat peratomtype -2e5 -2e5
fix frt all property/global roastTemp peratomtype 400 450
fix h all heat/gran/roasting initial_temperature 350 initial_temperature 900",
    );
    assert_eq!(t, "350");
}

/// LIGGGHTS's heat/gran/conduction stops at a second initial_temperature ("unknown
/// keyword"), so granroast does too.
#[test]
fn heat_gran_conduction_refuses_a_second_initial_temperature() {
    let script = format!(
        "{PRE}\n{}\nfix h all heat/gran/conduction initial_temperature 300 initial_temperature 900",
        mat()
    );
    let out = run(&script);
    let mark = common::Mark {
        file: "in.x".into(),
        line: 20,
        col: 56,
        word: "initial_temperature".into(),
        text: "fix h all heat/gran/conduction initial_temperature 300 initial_temperature 900"
            .into(),
    };
    let msg = "initial_temperature is given twice (first at column 32): give it once";
    if let Some(problem) = common::error_problem(&out, &mark, msg) {
        panic!("{problem}");
    }
}

/// The carets of a warning (and of an error) sit under the word also after characters that
/// take two columns of the terminal.
#[test]
fn carets_count_the_columns_of_wide_characters() {
    let out = run(&format!("{PRE}\nprint \"温度\" screen no screen yes"));
    let stdout = String::from_utf8_lossy(&out.stdout).to_string();
    let expected = format!(
        "WARNING: in.x:10:22: screen is given twice (first at column 12); the last value, yes, is used, as in LIGGGHTS\n  print \"温度\" screen no screen yes\n  {}^^^^^^\n",
        // print, a blank, the quote (7), two wide characters (4), the quote, ' screen no '
        " ".repeat(7 + 4 + 1 + 11)
    );
    assert!(stdout.contains(&expected), "{stdout}");

    let out = run(&format!("{PRE}\nprint \"温度\" screen maybe"));
    let stderr = String::from_utf8_lossy(&out.stderr).to_string();
    let expected = format!(
        "ERROR: in.x:10:19: expected yes or no for screen, found 'maybe'\n  print \"温度\" screen maybe\n  {}^^^^^\n",
        " ".repeat(7 + 4 + 1 + 8)
    );
    assert!(stderr.starts_with(&expected), "{stderr}");
}
