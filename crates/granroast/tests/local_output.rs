//! `compute pair/gran/local`, `compute wall/gran/local`, `dump local` and `compute reduce`
//! of local columns, against LIGGGHTS 3.8.0 runs (tests/data/liggghts/pair_gran_local, see
//! its README row), and their errors.
//!
//! * `wall`, `nohist`, `move` (mesh walls, one moving): the dump files are byte-identical to
//!   LIGGGHTS's, on one thread and on two.
//! * `heat` (a static bed): every column bit-identical, rows in LIGGGHTS's order, but the
//!   heat flows, which differ in the last digit where the temperatures do (granroast's
//!   pass integrates them to round-off, not to the bit: 1e-12 of the column's largest).
//! * `pair` (periodic, moving): the first snapshot bit-identical (periodic rows included);
//!   later ones to 1e-9 of each column's largest magnitude (the trajectories agree to
//!   round-off only, measured 3e-13), the same contacts, matched by (id, id, flag) since
//!   the partners of one particle follow LIGGGHTS's bins.

mod common;
use common::*;
use std::collections::BTreeMap;
use std::path::Path;

/// One snapshot of a local dump: the header line and the rows as words.
struct Entries {
    header: String,
    rows: Vec<Vec<String>>,
}

/// Read a local dump: step -> entries (checking the item lines LIGGGHTS writes).
fn read_local(path: &Path) -> BTreeMap<i64, Entries> {
    let text = std::fs::read_to_string(path).unwrap_or_else(|e| panic!("{}: {e}", path.display()));
    let lines: Vec<&str> = text.lines().collect();
    let mut out = BTreeMap::new();
    let mut k = 0;
    while k < lines.len() {
        assert_eq!(
            lines[k],
            "ITEM: TIMESTEP",
            "{}: line {}",
            path.display(),
            k + 1
        );
        assert_eq!(lines[k + 2], "ITEM: NUMBER OF ENTRIES");
        assert!(lines[k + 4].starts_with("ITEM: BOX BOUNDS "));
        let step: i64 = lines[k + 1].parse().expect("step");
        let n: usize = lines[k + 3].parse().expect("count");
        let header = lines[k + 8].to_string();
        assert!(header.starts_with("ITEM: ENTRIES "), "{header}");
        let rows = lines[k + 9..k + 9 + n]
            .iter()
            .map(|l| l.split_whitespace().map(str::to_string).collect())
            .collect();
        out.insert(step, Entries { header, rows });
        k += 9 + n;
    }
    out
}

fn number(w: &str) -> f64 {
    w.parse().unwrap_or_else(|_| panic!("not a number: {w}"))
}

/// Compare two local dumps: the same steps, headers and contacts (rows matched by the
/// words at `key`); every value bit-identical up to step `exact_to`, then within `tol`
/// of its column's largest magnitude (`loose` columns, 1-based as in the files' words,
/// within `loose_tol` at every step). Returns the worst relative difference.
fn compare_local(
    reference: &Path,
    ours: &Path,
    key: &[usize],
    exact_to: i64,
    tol: f64,
    loose: &[usize],
    loose_tol: f64,
) -> f64 {
    let (a, b) = (read_local(reference), read_local(ours));
    assert_eq!(
        a.keys().collect::<Vec<_>>(),
        b.keys().collect::<Vec<_>>(),
        "steps"
    );
    let mut worst: f64 = 0.0;
    for (step, ea) in &a {
        let eb = &b[step];
        assert_eq!(ea.header, eb.header, "step {step}");
        let by_key = |e: &Entries| -> BTreeMap<Vec<String>, Vec<String>> {
            e.rows
                .iter()
                .map(|r| (key.iter().map(|&c| r[c].clone()).collect(), r.clone()))
                .collect()
        };
        let (ra, rb) = (by_key(ea), by_key(eb));
        assert_eq!(ra.len(), ea.rows.len(), "step {step}: keys not unique");
        assert_eq!(
            ra.keys().collect::<Vec<_>>(),
            rb.keys().collect::<Vec<_>>(),
            "step {step}: the contacts listed"
        );
        let ncols = ea.rows.first().map_or(0, Vec::len);
        for c in 1..ncols {
            let scale = ra
                .values()
                .map(|r| number(&r[c]).abs())
                .fold(0.0, f64::max)
                .max(f64::MIN_POSITIVE);
            for (k, row) in &ra {
                let (x, y) = (number(&row[c]), number(&rb[k][c]));
                let err = (x - y).abs() / scale;
                let limit = if loose.contains(&c) {
                    loose_tol
                } else if *step <= exact_to {
                    0.0
                } else {
                    tol
                };
                assert!(
                    err <= limit,
                    "{}: step {step}, contact {k:?}, column {c}: {x:e} vs {y:e} (relative {err:.2e} > {limit:.0e})",
                    ours.display()
                );
                worst = worst.max(err);
            }
        }
    }
    worst
}

/// Run `in.<case>` in a copy of the reference folder; the copy.
fn run_case(case: &str, more: &[&str]) -> tempfile::TempDir {
    let dir = copy_case("liggghts/pair_gran_local");
    let script = format!("in.{case}");
    let mut args = vec!["-in", &script, "-log", "log.ours", "-screen", "none"];
    args.extend_from_slice(more);
    granroast_ok(dir.path(), &args);
    dir
}

/// The thermo rows (words) of a log: the lines after the `Step` header, up to `Loop`.
fn thermo_rows(log: &Path) -> Vec<String> {
    let text = std::fs::read_to_string(log).expect("log");
    text.lines()
        .skip_while(|l| !l.trim_start().starts_with("Step"))
        .skip(1)
        .take_while(|l| !l.starts_with("Loop"))
        .filter(|l| !l.starts_with("WARNING"))
        .map(str::to_string)
        .collect()
}

#[test]
fn pair_contacts_match_liggghts_with_periodic_ones() {
    let dir = run_case("pair", &["-threads", "1"]);
    let d = dir.path();
    // words: index, pos 1-6, vel 7-12, id 13-15, ...
    let worst = compare_local(
        &d.join("dump.pair"),
        &d.join("dump.ref"),
        &[13, 14, 15],
        0,
        1e-9,
        &[],
        0.0,
    );
    eprintln!("pair: worst relative difference {worst:.3e}");
    let snaps = read_local(&d.join("dump.ref"));
    let periodic = snaps
        .values()
        .flat_map(|e| &e.rows)
        .filter(|r| r[15] == "1")
        .count();
    assert!(
        periodic > 20,
        "the case must hold contacts across the periodic faces"
    );
    // compute reduce of local columns: the thermo rows of LIGGGHTS's log
    let (lig, ours) = (
        thermo_rows(&d.join("log.pair")),
        thermo_rows(&d.join("log.ours")),
    );
    assert_eq!(lig.len(), 7, "{lig:?}");
    assert_eq!(lig.len(), ours.len());
    assert_eq!(lig[0], ours[0], "step 0 is bit-identical");
    for (a, b) in lig.iter().zip(&ours) {
        assert!(same_line(a, b, 1e-9), "{a}\n{b}");
    }
    // the same bytes on two threads
    let two = run_case("pair", &["-threads", "2"]);
    assert_eq!(
        std::fs::read(d.join("dump.ref")).unwrap(),
        std::fs::read(two.path().join("dump.ref")).unwrap(),
        "1 and 2 threads"
    );
}

#[test]
fn heat_flows_of_the_contacts_match_liggghts() {
    let dir = run_case("heat", &["-threads", "1"]);
    let d = dir.path();
    // words: index, id 1-3, force 4-6, contactArea 7, delta 8, heatFlux 9
    let worst = compare_local(
        &d.join("dump.heat"),
        &d.join("dump.ref"),
        &[1, 2],
        i64::MAX,
        0.0,
        &[9],
        1e-12,
    );
    eprintln!("heat: worst relative difference of the heat flows {worst:.3e}");
    // the rows come in LIGGGHTS's order
    let (a, b) = (
        read_local(&d.join("dump.heat")),
        read_local(&d.join("dump.ref")),
    );
    for (step, e) in &a {
        let ids = |e: &Entries| -> Vec<(String, String, String)> {
            e.rows
                .iter()
                .map(|r| (r[0].clone(), r[1].clone(), r[2].clone()))
                .collect()
        };
        assert_eq!(ids(e), ids(&b[step]), "step {step}: row order");
    }
    let flowing = a[&3000]
        .rows
        .iter()
        .filter(|r| number(&r[9]) != 0.0)
        .count();
    assert!(flowing > 100, "heat must flow in the case: {flowing}");
    let two = run_case("heat", &["-threads", "2"]);
    assert_eq!(
        std::fs::read(d.join("dump.ref")).unwrap(),
        std::fs::read(two.path().join("dump.ref")).unwrap(),
        "1 and 2 threads"
    );
}

#[test]
fn mesh_wall_contacts_are_liggghts_bytes() {
    for (case, reference, threads) in [
        ("wall", "dump.wall", "1"),
        ("wall", "dump.wall", "2"),
        ("nohist", "dump.nohist", "2"),
        ("move", "dump.move", "2"),
    ] {
        let dir = run_case(case, &["-threads", threads]);
        let d = dir.path();
        let ours = std::fs::read_to_string(d.join("dump.ref")).unwrap();
        let lig = std::fs::read_to_string(d.join(reference)).unwrap();
        if ours != lig {
            let line = ours
                .lines()
                .zip(lig.lines())
                .position(|(a, b)| a != b)
                .unwrap_or(0);
            panic!(
                "{case} on {threads} threads: first difference at line {}:\n  ours      {}\n  LIGGGHTS  {}",
                line + 1,
                ours.lines().nth(line).unwrap_or(""),
                lig.lines().nth(line).unwrap_or("")
            );
        }
    }
}

/// Two spheres 9.6 mm apart (radii 5 and 4 mm: touching at step 0), with a zplane floor.
const PRE: &str = concat!(
    common::settings!(),
    "read_data data.two
neighbor 0.002 bin
neigh_modify delay 0
"
);

/// Every error names the place and says what is wrong.
#[test]
fn bad_local_outputs_are_errors_at_their_word() {
    let mat = MATERIALS_TWO;
    let wall =
        "fix floor all wall/gran model hertz tangential history primitive type 1 zplane -0.04";
    let cases: Vec<(String, &str)> = vec![
        (format!("{PRE}{mat}\ncompute c all pair/gran/local pos ⟦bogus⟧"), "unknown compute pair/gran/local keyword 'bogus'"),
        (format!("{PRE}{mat}\ncompute c all pair/gran/local pos ⟦pos⟧"), "keyword 'pos' is given twice"),
        (format!("{PRE}{mat}\ncompute c all wall/gran/local ⟦ms_id⟧"), "'ms_id' is not supported yet by granroast"),
        (format!("{PRE}\ncompute c all ⟦pair/gran/local⟧"), "needs a granular pair style"),
        (format!("{PRE}{mat}\n{wall}\ncompute c all ⟦wall/gran/local⟧"), "needs a fix wall/gran with mesh walls (primitive walls are not listed"),
        (format!("{PRE}{mat}\ncompute c all pair/gran/local\ncompute d all ⟦pair/gran/local⟧ pos"), "LIGGGHTS allows only one per pair style"),
        (format!("{PRE}{mat}\nrun 1\ncompute c all ⟦pair/gran/local⟧"), "must be defined before the first run"),
        (format!("{PRE}{mat}\ncompute c all ⟦pair/gran/local⟧ heatFlux"), "heatFlux needs a fix heat/gran/conduction"),
        (format!("{PRE}fix k all property/global thermalConductivity peratomtype 10 2\nfix c all property/global thermalCapacity peratomtype 10 8\n{mat}\ngroup one id 1\nfix ht all heat/gran/conduction initial_temperature 300\ncompute c one ⟦pair/gran/local⟧ heatFlux"), "the compute's group must be that of fix ht (all)"),
        (format!("{PRE}{mat}\ncompute k all ke\ndump d all local 1 out.txt ⟦c_k⟧"), "compute k (ke) has no local values"),
        (format!("{PRE}{mat}\ndump d all local 1 out.txt ⟦c_nope[1]⟧"), "unknown compute ID 'nope'"),
        (format!("{PRE}{mat}\ncompute c all pair/gran/local pos\ndump d all local 1 out.txt ⟦c_c⟧"), "gives a local array of 6 columns: name a column, c_c[1] to c_c[6]"),
        (format!("{PRE}{mat}\ncompute c all pair/gran/local pos\ndump d all local 1 out.txt ⟦c_c[7]⟧"), "compute c has 6 local columns"),
        (format!("{PRE}{mat}\ndump d all local 1 out.txt ⟦index⟧"), "dump local needs at least one column of a local compute"),
        (format!("{PRE}{mat}\ncompute c all pair/gran/local\ndump d all local 1 out.txt index ⟦vx⟧"), "invalid dump local field 'vx'"),
        (format!("{PRE}{mat}\ncompute c all pair/gran/local\ndump d all local 1 out.txt ⟦f_integr[1]⟧"), "fix integr has no local values"),
        (format!("{PRE}{mat}\ncompute c all pair/gran/local\ndump d all local 1 out.txt ⟦⟧"), "missing argument: expected dump local fields"),
        (format!("{PRE}{mat}\ncompute c all pair/gran/local\ndump d all local ⟦0⟧ out.txt c_c[1]"), "dump interval N"),
        (format!("{PRE}{mat}\ncompute c all pair/gran/local\ndump d all local 1 out.txt c_c[1]\ndump_modify d format ⟦\"%d\"⟧"), "is an integer conversion"),
        (format!("{PRE}{mat}\ncompute c all pair/gran/local\ndump d all local 1 out.txt c_c[1]\ndump_modify d ⟦sort⟧ id"), "dump_modify sort is not supported yet by granroast for local dumps"),
        (format!("{PRE}{mat}\ncompute c all pair/gran/local pos\ncompute r all reduce sum ⟦c_c⟧"), "reduce one of them, c_c[1] to c_c[6]"),
        (format!("{PRE}{mat}\nfix nh all wall/gran model hertz tangential no_history primitive type 1 zplane -0.04\npair_style gran model hertz tangential no_history\ncompute c all ⟦pair/gran/local⟧ history"), "the contact model keeps no history"),
    ];
    check_all_at_once(&cases, |(script, msg)| {
        marked_error(script, msg).map(|p| format!("{script}\n{p}"))
    });
}

/// `compute reduce min|max` of a local column without rows give 1e20 and -1e20, `ave` 0, as
/// LIGGGHTS's (measured); the dump lists no entry.
#[test]
fn reductions_of_no_contacts_are_liggghts_values() {
    let dir = tempfile::tempdir().unwrap();
    let d = dir.path();
    // the two spheres moved apart
    std::fs::write(
        d.join("data.two"),
        DATA_TWO.replace("0.0095 0.001", "0.0295 0.001"),
    )
    .unwrap();
    let script = format!(
        "{PRE}{MATERIALS_TWO}
compute c all pair/gran/local delta
compute mn all reduce min c_c[1]
compute mx all reduce max c_c[1]
compute av all reduce ave c_c[1]
compute sm all reduce sum c_c[1]
dump d all local 1 dump.local index c_c[1]
thermo_style custom step c_mn c_mx c_av c_sm
run 0
"
    );
    std::fs::write(d.join("in.x"), script).unwrap();
    granroast_ok(d, &["-in", "in.x", "-log", "log.x", "-screen", "none"]);
    let rows = thermo_rows(&d.join("log.x"));
    assert!(same_line(&rows[0], "0 1e+20 -1e+20 0 0", 0.0), "{rows:?}");
    let dump = read_local(&d.join("dump.local"));
    assert_eq!(dump[&0].rows.len(), 0);
    assert_eq!(dump[&0].header, "ITEM: ENTRIES index c_c[1] ");
}
