//! `fix property/atom`: the dumps and thermo rows of tests/data/liggghts/fix_property_atom
//! against those LIGGGHTS 3.8.0 wrote (a scalar, a vector and a one-entry vector set by
//! region, type, atom and group, read in an atom-style variable and compute reduce, the
//! defaults and `set_property` of inserted particles, a restart file read back), the
//! interplay with the heat fixes, and the errors of bad input at their word.

mod common;
use common::*;

/// The lines of a dump, trailing blanks removed (LIGGGHTS ends each row with one).
fn dump_lines(path: &std::path::Path) -> Vec<String> {
    std::fs::read_to_string(path)
        .unwrap_or_else(|e| panic!("{}: {e}", path.display()))
        .lines()
        .map(|l| l.trim_end().to_string())
        .collect()
}

/// The thermo rows after each `Step` header (as many numbers as the header has names).
fn thermo_rows(text: &str) -> Vec<Vec<f64>> {
    let mut rows = Vec::new();
    let mut width = 0;
    for line in text.lines() {
        let words: Vec<&str> = line.split_whitespace().collect();
        if words.first() == Some(&"Step") {
            width = words.len();
            continue;
        }
        let nums: Vec<f64> = words.iter().filter_map(|w| w.parse().ok()).collect();
        if width > 0 && words.len() == width && nums.len() == width {
            rows.push(nums);
        }
    }
    rows
}

#[test]
fn dumps_and_reductions_match_liggghts() {
    let dir = copy_case("liggghts/fix_property_atom");
    let out = granroast_ok(dir.path(), &["-in", "in.liggghts", "-log", "none"]);
    // %.17g of the same doubles: the dumps are identical, line by line
    let ours = dump_lines(&dir.path().join("dump.ref"));
    let theirs = dump_lines(&dir.path().join("dump.fix_property_atom"));
    assert_eq!(ours.len(), theirs.len(), "dump length");
    for (k, (a, b)) in ours.iter().zip(&theirs).enumerate() {
        assert_eq!(a, b, "dump line {}", k + 1);
    }
    let log = std::fs::read_to_string(dir.path().join("log.fix_property_atom")).unwrap();
    // the rows of `thermo_style custom step atoms c_r[1] c_r[2] c_r[3]` (the first run,
    // `run 0` with the default thermo, prints CPU in LIGGGHTS only)
    let custom = |rows: Vec<Vec<f64>>| -> Vec<Vec<f64>> {
        rows.into_iter().filter(|r| r.len() == 5).collect()
    };
    let (a, b) = (custom(thermo_rows(&out)), custom(thermo_rows(&log)));
    assert_eq!(a.len(), 11, "thermo rows of the custom style");
    assert_eq!(a.len(), b.len(), "thermo rows");
    for (ra, rb) in a.iter().zip(&b) {
        assert_eq!(ra.len(), rb.len());
        for (x, y) in ra.iter().zip(rb) {
            assert!(
                (x - y).abs() <= 1e-12 * y.abs().max(1.0),
                "thermo {ra:?} vs LIGGGHTS {rb:?}"
            );
        }
    }
    // the restart file keeps restartvalue-yes values under the fix ID
    granroast_ok(dir.path(), &["-in", "in.restart", "-log", "none"]);
    let ours = dump_lines(&dir.path().join("dump.restart"));
    let theirs = dump_lines(&common::data_dir().join("liggghts/fix_property_atom/dump.restart"));
    assert_eq!(ours, theirs, "dump after read_restart");
}

/// The usual start: settings, two particles, materials (lines 1 to 17).
const PRE: &str = concat!(
    common::settings!(),
    "read_data data.two
neighbor 0.002 bin
neigh_modify delay 0
"
);

/// Run `script` after [`PRE`] and the materials; return the dump `dump.x` (`id` and the
/// named columns, sorted by id) as rows of numbers.
fn run_dump(script: &str) -> Vec<Vec<f64>> {
    let dir = tempfile::tempdir().unwrap();
    std::fs::write(dir.path().join("data.two"), DATA_TWO).unwrap();
    let text = format!("{PRE}{MATERIALS_TWO}\n{script}\n");
    std::fs::write(dir.path().join("in.x"), text).unwrap();
    granroast_ok(dir.path(), &["-in", "in.x", "-log", "none"]);
    let snaps = read_dump(&dir.path().join("dump.x"));
    snaps.values().last().expect("a snapshot").rows.clone()
}

#[test]
fn heat_fix_replaces_a_property_atom_of_its_own_id() {
    // as LIGGGHTS: fix Temp ... property/atom Temp before heat/gran is replaced by the
    // heat fix's Temp, which starts from initial_temperature (the set 350 is gone), and so
    // is a heatSource of ID heatSource (it starts from 0)
    let rows = run_dump(
        "fix k all property/global thermalConductivity peratomtype 10 2
fix c all property/global thermalCapacity peratomtype 10 8
fix Temp all property/atom Temp vector yes no no 300 400
set atom 1 property/atom Temp 350 360
fix heatSource all property/atom heatSource scalar yes no no 5
set atom 2 property/atom heatSource 7
fix ht all heat/gran initial_temperature 500
dump d all custom 1 dump.x id f_Temp f_ht f_heatSource
dump_modify d sort id
run 0",
    );
    assert_eq!(
        rows,
        vec![vec![1.0, 500.0, 500.0, 0.0], vec![2.0, 500.0, 500.0, 0.0]]
    );
}

#[test]
fn redefined_or_unfixed_property_starts_from_its_defaults() {
    let rows = run_dump(
        "fix p all property/atom myS scalar yes no no 1.5
set atom 1 property/atom myS 9
fix p all property/atom myS scalar yes no no 2.5
fix q all property/atom myQ vector no no no 1 2
set atom 2 property/atom myQ 3 4
unfix q
fix q all property/atom myQ vector no no no 5 6
dump d all custom 1 dump.x id f_p f_q[1] f_q[2]
dump_modify d sort id
run 0",
    );
    assert_eq!(
        rows,
        vec![vec![1.0, 2.5, 5.0, 6.0], vec![2.0, 2.5, 5.0, 6.0]]
    );
}

/// An error case: the script after [`PRE`] and the materials with the blamed word between
/// `⟦` and `⟧` (`⟦⟧`: just past the end of the line), and a part of the message.
struct Case {
    script: &'static str,
    msg: &'static str,
}

const HEAT: &str = "fix k all property/global thermalConductivity peratomtype 10 2
fix c all property/global thermalCapacity peratomtype 10 8
";

const CASES: &[Case] = &[
    Case { script: "fix p all property/atom myS scalar yes no ⟦1.5⟧", msg: "unknown comm_reverse_ghost_value '1.5': expected one of yes, no" },
    Case { script: "fix p all property/atom myS scalar yes no no ⟦⟧", msg: "missing argument: expected the default value(s) of myS" },
    Case { script: "fix p all property/atom myS ⟦⟧", msg: "missing argument: expected property/atom style (scalar, vector, vector_one_entry)" },
    Case { script: "fix p all property/atom ⟦⟧", msg: "missing argument: expected property name" },
    Case { script: "fix p all property/atom myS ⟦tensor⟧ yes no no 1", msg: "unknown property/atom style 'tensor': expected one of scalar, vector, vector_one_entry" },
    Case { script: "fix p all property/atom myS scalar ⟦on⟧ no no 1", msg: "unknown restartvalue 'on': expected one of yes, no" },
    Case { script: "fix p all property/atom myS scalar yes ⟦1⟧ no 1", msg: "unknown comm_ghost_value '1'" },
    Case { script: "fix p all property/atom myS scalar yes no no ⟦abc⟧", msg: "expected a number for default value 1 of myS, found 'abc'" },
    Case { script: "fix p all property/atom myS scalar yes no no 1 ⟦2x⟧", msg: "expected a number for default value 2 of myS, found '2x'" },
    Case { script: "fix p all property/atom myS scalar yes no no 1 ⟦2⟧", msg: "style scalar takes exactly 1 default value, found 2" },
    Case { script: "fix p all property/atom myV vector yes no no ⟦1⟧", msg: "style vector takes 2 or more default values, found 1" },
    Case { script: "fix p all property/atom ⟦_hidden⟧ scalar yes no no 1", msg: "starts with '_'" },
    Case { script: "fix p all property/atom myS scalar yes no no 1\nfix q all property/atom ⟦myS⟧ scalar yes no no 2", msg: "the per-particle property myS is already defined by fix p (property/atom)" },
    Case { script: "fix p all property/atom myV vector yes no no 1 2 3\nset atom 1 property/atom myV 4 5 ⟦⟧", msg: "missing argument: expected value 3 of myV (3 per particle) (a number)" },
    Case { script: "fix p all property/atom myV vector yes no no 1 2 3\nset atom 1 property/atom myV 4 5 ⟦diameter⟧ 0.01", msg: "expected a number for value 3 of myV (3 per particle), found 'diameter'" },
    Case { script: "fix p all property/atom myV vector yes no no 1 2 3\nset atom 1 property/atom myV 4 5 6 ⟦7⟧", msg: "unknown set keyword '7'" },
    Case { script: "fix p all property/atom myS scalar yes no no 1\nset atom 1 property/atom ⟦p⟧ 2", msg: "unknown per-particle property 'p': defined are myS" },
    Case { script: "fix p all property/atom myV vector yes no no 1 2 3\ndump d all custom 1 dump.x id ⟦f_p⟧", msg: "f_p has 3 components per particle" },
    Case { script: "fix p all property/atom myV vector yes no no 1 2 3\ndump d all custom 1 dump.x id ⟦f_p[4]⟧", msg: "f_p[4] is out of range" },
    Case { script: "fix p all property/atom myV vector yes no no 1 2 3\ndump d all custom 1 dump.x id ⟦f_myV[1]⟧", msg: "myV is the property of fix p (property/atom): outputs name it by the fix ID, f_p" },
    Case { script: "fix p all property/atom myV vector yes no no 1 2 3\ncompute r all reduce sum ⟦f_myV[2]⟧", msg: "outputs name it by the fix ID, f_p" },
    Case { script: "fix p all property/atom Temp scalar yes no no 300\nfix k all property/global thermalConductivity peratomtype 10 2\nfix c all property/global thermalCapacity peratomtype 10 8\n⟦fix⟧ ht all heat/gran initial_temperature 500", msg: "fix ht: the per-particle property Temp is already defined by fix p (property/atom)" },
    Case { script: "fix ht all heat/gran initial_temperature 500\nfix Temp all property/atom ⟦Temp⟧ scalar yes no no 300", msg: "the per-particle property Temp is already defined by the heat fix ht" },
    Case { script: "fix ht all heat/gran initial_temperature 500\nfix hs all property/atom ⟦heatSource⟧ scalar yes no no 3", msg: "already defined by the heat fix ht" },
];

/// What is wrong with the error of case `c`, if anything: its script after the settings,
/// the materials and (for a heat fix without its own) the heat materials.
fn problem(c: &Case) -> Option<String> {
    let heat = if c.script.contains("heat/gran") && !c.script.contains("thermalCapacity") {
        HEAT
    } else {
        ""
    };
    let full = format!("{PRE}{MATERIALS_TWO}\n{heat}{}\n", c.script);
    marked_error(&full, c.msg).map(|p| format!("{}: {p}", c.script))
}

#[test]
fn bad_input_names_its_word() {
    check_all_at_once(CASES, problem);
}
