//! `write_data`: the data file granroast writes is the one LIGGGHTS 3.8.0 writes from
//! the same state (same layout, same values to the bit; only the title line and the
//! order of the rows differ), LIGGGHTS reads it and goes on exactly as from its own, and
//! granroast's `read_data` of it goes on to the bit as the run that wrote it.
//!
//! The case (tests/data/liggghts/write_data): 75 spheres in a box periodic in x and y,
//! pushed sideways onto a floor, Hertz with `tangential no_history` (no contact history,
//! which a data file does not hold); `write_data` at step 1220, when 10 spheres have
//! crossed a periodic face since the last neighbor rebuild (so the file's positions are
//! wrapped and their image flags counted by write_data itself).

mod common;
use common::*;
use std::collections::BTreeMap;
use std::path::Path;

const CASE: &str = "liggghts/write_data";

/// A data file: the header lines after the title, and the Atoms and Velocities rows by
/// atom ID (the words of each row).
struct DataFile {
    title: String,
    header: Vec<String>,
    sections: BTreeMap<String, BTreeMap<i64, Vec<String>>>,
    /// The atom IDs in the order of the Atoms rows.
    order: Vec<i64>,
}

fn read_data_file(path: &Path) -> DataFile {
    let text = std::fs::read_to_string(path).unwrap_or_else(|e| panic!("{}: {e}", path.display()));
    let mut lines = text.lines();
    let title = lines.next().expect("a title line").to_string();
    let (mut header, mut sections, mut order) = (Vec::new(), BTreeMap::new(), Vec::new());
    let mut section: Option<String> = None;
    for line in lines {
        let words: Vec<String> = line.split_whitespace().map(str::to_string).collect();
        if words.is_empty() {
            continue;
        }
        if words.len() == 1 && words[0].starts_with(char::is_uppercase) {
            section = Some(words[0].clone());
            continue;
        }
        match &section {
            None => header.push(line.to_string()),
            Some(s) => {
                let id: i64 = words[0].parse().expect("an atom ID");
                if s == "Atoms" {
                    order.push(id);
                }
                let rows: &mut BTreeMap<i64, Vec<String>> = sections.entry(s.clone()).or_default();
                assert!(rows.insert(id, words).is_none(), "atom {id} twice in {s}");
            }
        }
    }
    DataFile {
        title,
        header,
        sections,
        order,
    }
}

/// Run `in.liggghts` (run 1220, write_data data.*, run 1000 with a dump) in `dir`.
fn write_at_1220(dir: &Path, more: &[&str]) {
    let mut args = vec!["-in", "in.liggghts", "-log", "none", "-screen", "none"];
    args.extend_from_slice(more);
    granroast_ok(dir, &args);
}

#[test]
fn file_matches_liggghts_write_data() {
    let dir = copy_case(CASE);
    let d = dir.path();
    write_at_1220(d, &[]);
    let ours = read_data_file(&d.join("data.1220"));
    let theirs = read_data_file(&d.join("data.liggghts"));
    assert!(
        ours.title
            .starts_with("LAMMPS data file via write_data, version granroast ")
            && ours.title.ends_with(", timestep = 1220"),
        "{}",
        ours.title
    );
    assert!(theirs.title.ends_with(", timestep = 1220"));
    assert_eq!(ours.header, theirs.header, "header lines");
    assert_eq!(
        ours.sections.keys().collect::<Vec<_>>(),
        ["Atoms", "Velocities"],
        "sections"
    );
    // every row the same text: the same values to the bit, in the same format
    assert_eq!(ours.sections, theirs.sections);
    // and the whole file as stored (the one LIGGGHTS read), title and order included
    let now = std::fs::read_to_string(d.join("data.1220")).unwrap();
    let stored = std::fs::read_to_string(d.join("data.granroast")).unwrap();
    let body = |t: &str| t.split_once('\n').map(|(_, b)| b.to_string()).unwrap();
    assert_eq!(
        body(&now),
        body(&stored),
        "data.granroast is no longer what granroast writes"
    );
    // the rows are in storage order, not by ID (as LIGGGHTS: its storage order)
    assert_ne!(ours.order, (1..=75).collect::<Vec<i64>>());
    assert_ne!(
        ours.order, theirs.order,
        "LIGGGHTS sorts its particles otherwise"
    );
}

#[test]
fn read_data_goes_on_to_the_bit() {
    let dir = copy_case(CASE);
    let d = dir.path();
    // one process: run 1220, write_data, run 1000
    write_at_1220(d, &[]);
    std::fs::rename(d.join("dump.ref"), d.join("dump.straight_ours")).unwrap();
    // a second process from the file, 1 and 2 threads
    for threads in ["1", "2"] {
        granroast_ok(
            d,
            &[
                "-in",
                "in.readback",
                "-var",
                "data",
                "data.1220",
                "-threads",
                threads,
                "-log",
                "none",
                "-screen",
                "none",
            ],
        );
        let straight = std::fs::read_to_string(d.join("dump.straight_ours")).unwrap();
        let again = std::fs::read_to_string(d.join("dump.ref")).unwrap();
        assert!(straight.contains("ITEM: TIMESTEP\n2000\n"));
        assert_eq!(
            straight, again,
            "the run from the data file differs ({threads} threads)"
        );
    }
    // and both are LIGGGHTS' run that did not stop, to the bit
    compare_dumps(
        &d.join("dump.straight"),
        &d.join("dump.straight_ours"),
        0.0,
        None,
        &[],
        0.0,
    );
}

#[test]
fn liggghts_read_our_file_and_went_on_as_we_do() {
    // data.granroast is the file granroast wrote; LIGGGHTS 3.8.0 read it (log.readback:
    // 75 atoms, 75 velocities) and ran on: dump.readback
    let dir = copy_case(CASE);
    let d = dir.path();
    let log = std::fs::read_to_string(d.join("log.readback")).unwrap();
    assert!(log.contains("read_data data.granroast\n"), "{log}");
    assert!(log.contains("  75 atoms\n  75 velocities\n"), "{log}");
    assert!(log.contains("Loop time of") && !log.contains("ERROR"));
    granroast_ok(
        d,
        &[
            "-in",
            "in.readback",
            "-var",
            "data",
            "data.granroast",
            "-log",
            "none",
            "-screen",
            "none",
        ],
    );
    compare_dumps(
        &d.join("dump.readback"),
        &d.join("dump.ref"),
        0.0,
        None,
        &[],
        0.0,
    );
    // LIGGGHTS from our file = LIGGGHTS without the file
    let a = std::fs::read_to_string(d.join("dump.readback")).unwrap();
    let b = std::fs::read_to_string(d.join("dump.straight")).unwrap();
    assert_eq!(a, b);
}

/// A script in a new folder with the two spheres; returns the folder and stdout.
fn run_two(script: &str) -> (tempfile::TempDir, String) {
    let dir = tempfile::tempdir().expect("temp dir");
    std::fs::write(dir.path().join("data.two"), DATA_TWO).unwrap();
    std::fs::write(dir.path().join("in.x"), script).unwrap();
    let out = granroast_ok(dir.path(), &["-in", "in.x", "-log", "none"]);
    (dir, out)
}

#[test]
fn names_keywords_and_an_empty_box() {
    let script = format!(
        "{TWO_SPHERES}{MATERIALS_TWO}\nrun 10\nwrite_data a*b*c pair ii pair ij\n\
         delete_atoms group all\nwrite_data empty.*\nclear\natom_style granular\nunits si\n\
         read_data empty.10\nwrite_data empty.again\n"
    );
    let (dir, out) = run_two(&script);
    let d = dir.path();
    // only the first '*' becomes the step, as in LIGGGHTS
    assert!(d.join("a10b*c").exists(), "{out}");
    assert!(
        out.contains("wrote data file a10b*c: 2 atoms at step 10"),
        "{out}"
    );
    assert!(out.contains("pair is given twice"), "{out}");
    let two = read_data_file(&d.join("a10b*c"));
    assert_eq!(two.header[..2], ["2 atoms", "2 atom types"]);
    assert_eq!(
        two.header[2],
        "-5.0000000000000003e-02 5.0000000000000003e-02 xlo xhi"
    );
    // no atoms: no sections, and read_data reads it back
    let empty = std::fs::read_to_string(d.join("empty.10")).unwrap();
    assert!(
        !empty.contains("Atoms") && empty.contains("\n0 atoms\n2 atom types\n"),
        "{empty}"
    );
    let again = std::fs::read_to_string(d.join("empty.again")).unwrap();
    assert_eq!(empty.replace("timestep = 10", "timestep = 0"), again);
}

#[test]
fn shrink_wrapped_faces_and_lost_particles() {
    // the box written is the one the next run's set-up makes: shrink-wrapped z at the
    // particles' extent plus 1e-4 of the box length (LIGGGHTS 3.8.0 writes these bits)
    let script = concat!(
        "atom_style granular\natom_modify map array\nboundary f f s\nnewton off\n",
        "communicate single vel yes\nunits si\nread_data data.two\nwrite_data s.data\n"
    );
    let (dir, _) = run_two(script);
    let s = read_data_file(&dir.path().join("s.data"));
    assert_eq!(
        s.header[4],
        "-1.0000000000000001e-05 5.1000000000000004e-04 zlo zhi"
    );
    // a particle beyond a fixed face (moved since the last rebuild) follows thermo_modify lost
    let lost = |policy: &str| {
        format!(
            "{}read_data data.two\nneighbor 0.2 bin\ntimestep 1e-3\nfix integr all nve/sphere\n\
             thermo_modify lost {policy}\nrun 70\nwrite_data l.data\n",
            settings!()
        )
    };
    let (dir, out) = run_two(&lost("warn"));
    assert!(
        out.contains(
            "write_data: 1 particle(s) lie beyond a fixed face of the box (the first: atom 1)"
        ),
        "{out}"
    );
    let l = read_data_file(&dir.path().join("l.data"));
    assert_eq!(l.header[0], "1 atoms");
    assert_eq!(l.order, [2]);
    let (mark, text) = marked(
        "in.x",
        &lost("error").replace("write_data l.data", "⟦write_data⟧ l.data"),
    );
    let dir = tempfile::tempdir().unwrap();
    std::fs::write(dir.path().join("data.two"), DATA_TWO).unwrap();
    std::fs::write(dir.path().join("in.x"), text).unwrap();
    let out = granroast(
        dir.path(),
        &["-in", "in.x", "-log", "none", "-screen", "none"],
    );
    assert_eq!(
        error_problem(&out, &mark, "LIGGGHTS loses them before it writes"),
        None
    );
    assert!(!dir.path().join("l.data").exists());
}

#[test]
fn write_data_errors() {
    check_error_cases(
        "",
        &[
            error_case("write_data ⟦⟧", "missing argument: expected data file name"),
            error_case(
                "write_data d.x ⟦extra⟧",
                "unknown write_data keyword 'extra': LIGGGHTS 3.8.0 knows only pair (ii or ij)",
            ),
            error_case(
                "write_data d.x ⟦nocoeff⟧",
                "unknown write_data keyword 'nocoeff'",
            ),
            error_case(
                "write_data d.x pair ⟦xx⟧",
                "unknown pair coefficient layout 'xx': expected one of ii, ij",
            ),
            error_case(
                "write_data d.x pair ⟦⟧",
                "missing argument: expected pair coefficient layout (ii, ij)",
            ),
            error_case(
                "write_data d.x pair ij pair ⟦⟧",
                "missing argument: expected pair coefficient layout",
            ),
            error_case(
                "write_data d.x ⟦tag_offset⟧ 5",
                "write_data keyword 'tag_offset' is not supported yet by granroast",
            ),
            error_case(
                "write_data ⟦/nonexistent/dir/d.x⟧",
                "cannot write data file /nonexistent/dir/d.x: No such file or directory",
            ),
            error_case(
                "write_data ⟦/no/dir/d.*⟧",
                "cannot write data file /no/dir/d.0:",
            ),
        ],
    );
    // before the box: the command word
    let problem = marked_error(
        "atom_style granular\nunits si\n⟦write_data⟧ d.x\n",
        "write_data before the simulation box exists: use create_box or read_data first",
    );
    assert_eq!(problem, None);
}
