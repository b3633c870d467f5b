//! `lattice` and `create_atoms` against LIGGGHTS 3.8.0 (tests/data/liggghts/create_atoms):
//! the particles' IDs, types and positions to the bit (sc, bcc, fcc and diamond lattices
//! with origins and spacings, in the box, in regions and single, on periodic and fixed
//! faces), their default size and mass, the fall that follows to 1e-12, the `Created N
//! atoms` and `Lattice spacing` lines, and the errors.

mod common;
use common::*;

/// The lines LIGGGHTS and granroast print for `lattice` and `create_atoms`, in order.
fn create_lines(text: &str) -> Vec<String> {
    text.lines()
        .filter(|l| {
            l.starts_with("Created ") && l.ends_with(" atoms") || l.starts_with("Lattice spacing")
        })
        .filter(|l| !l.starts_with("Created orthogonal box"))
        .map(String::from)
        .collect()
}

/// The dump's lines after each `ITEM: ATOMS` header, as written (for exact comparison).
fn atom_lines(path: &std::path::Path) -> Vec<String> {
    let text = std::fs::read_to_string(path).unwrap();
    let lines: Vec<&str> = text.lines().collect();
    let mut out = Vec::new();
    let mut i = 0;
    while i < lines.len() {
        if lines[i] == "ITEM: NUMBER OF ATOMS" {
            let n: usize = lines[i + 1].trim().parse().unwrap();
            out.extend(
                lines[i + 7..i + 7 + n]
                    .iter()
                    .map(|l| l.trim_end().to_string()),
            );
            i += 7 + n;
        } else {
            i += 1;
        }
    }
    out
}

/// First snapshot's rows of a dump.
fn first_rows(path: &std::path::Path) -> Vec<String> {
    let text = std::fs::read_to_string(path).unwrap();
    let lines: Vec<&str> = text.lines().collect();
    let n: usize = lines[3].trim().parse().unwrap();
    lines[9..9 + n]
        .iter()
        .map(|l| l.trim_end().to_string())
        .collect()
}

#[test]
fn lattices_in_box_region_and_single_match_liggghts() {
    let dir = copy_case("liggghts/create_atoms");
    let out = granroast_ok(dir.path(), &["-in", "in.liggghts", "-log", "none"]);
    let log = std::fs::read_to_string(dir.path().join("log.create_atoms")).unwrap();
    assert_eq!(create_lines(&out), create_lines(&log));
    assert_eq!(create_lines(&log).len(), 11);
    let want = dir.path().join("dump.create_atoms");
    let got = dir.path().join("dump.ref");
    // step 0: ids, types and positions written with %.17g are the same text
    let (a, b) = (first_rows(&want), first_rows(&got));
    assert_eq!(a.len(), 120);
    for (ra, rb) in a.iter().zip(&b) {
        let head = |r: &str| r.split_whitespace().take(5).collect::<Vec<_>>().join(" ");
        assert_eq!(head(ra), head(rb));
    }
    // the whole fall, with contacts among the lattices and with the floor
    compare_dumps(&want, &got, 1e-12, None, &[], 0.0);
    let last = read_dump(&got);
    let (_, snap) = last.iter().next_back().unwrap();
    let vz = snap.cols.iter().position(|c| c == "vz").unwrap();
    assert!(
        snap.rows.iter().any(|r| r[vz] > 0.0),
        "some particles bounced"
    );
}

#[test]
fn face_points_ids_and_lattice_units_match_liggghts() {
    let dir = copy_case("liggghts/create_atoms");
    let out = granroast_ok(dir.path(), &["-in", "in.faces", "-log", "none"]);
    let log = std::fs::read_to_string(dir.path().join("log.faces")).unwrap();
    assert_eq!(create_lines(&out), create_lines(&log));
    let (a, b) = (
        atom_lines(&dir.path().join("dump.faces")),
        atom_lines(&dir.path().join("dump.ref")),
    );
    assert_eq!(a.len(), 34);
    assert_eq!(a, b, "the dumps differ");
}

#[test]
fn new_particles_have_diameter_1_density_1_and_rest() {
    let dir = tempfile::tempdir().unwrap();
    let script = concat!(
        common::settings!(),
        "region reg block 0 3 0 3 0 3 units box
create_box 1 reg
lattice bcc 1.5
create_atoms 1 box
write_dump all custom dump.d id radius density mass vx vy vz omegax omegay omegaz modify format \"%d %.17g %.17g %.17g %g %g %g %g %g %g\"
"
    );
    std::fs::write(dir.path().join("in.d"), script).unwrap();
    let out = granroast_ok(dir.path(), &["-in", "in.d", "-log", "none"]);
    assert!(out.contains("Created 16 atoms"), "{out}");
    let rows = first_rows(&dir.path().join("dump.d"));
    assert_eq!(rows.len(), 16);
    for (k, r) in rows.iter().enumerate() {
        // LIGGGHTS 3.8.0 writes these values for create_atoms' particles
        let want = format!("{} 0.5 1 0.52359877559829882 0 0 0 0 0 0", k + 1);
        assert_eq!(r, &want);
    }
}

/// One error case: the script after a box of two types, with the word to blame marked.
struct Case {
    script: &'static str,
    msg: &'static str,
}

/// Box and settings of the error cases.
const PRE: &str = concat!(
    common::settings!(),
    "region reg block 0 0.1 0 0.1 0 0.1 units box\ncreate_box 2 reg"
);

#[rustfmt::skip]
const CASES: &[Case] = &[
    Case { script: "create_atoms 1 ⟦box⟧", msg: "create_atoms box and region need a lattice with points: give a lattice sc, bcc, fcc or diamond command first" },
    Case { script: "lattice none 0.01\ncreate_atoms 1 ⟦region⟧ reg", msg: "need a lattice with points" },
    Case { script: "create_atoms 1 ⟦cube⟧", msg: "unknown create_atoms style 'cube': expected box, region or single" },
    Case { script: "create_atoms 1 ⟦random⟧ 5 12345 NULL", msg: "create_atoms random is not supported yet by granroast" },
    Case { script: "create_atoms ⟦3⟧ single 0 0 0", msg: "atom type 3 is out of range: the box has 2 atom type(s)" },
    Case { script: "create_atoms ⟦0⟧ single 0 0 0", msg: "atom type 0 is out of range" },
    Case { script: "create_atoms ⟦one⟧ single 0 0 0", msg: "expected an integer for atom type" },
    Case { script: "lattice sc 0.01\ncreate_atoms 1 region ⟦nope⟧", msg: "unknown region 'nope'" },
    Case { script: "create_atoms 1 single ⟦0.1 0.05 0.05⟧", msg: "the point (0.1 0.05 0.05) is not in the box" },
    Case { script: "create_atoms 1 single ⟦20 5 5⟧ units lattice", msg: "the point (20 5 5) is not in the box" },
    Case { script: "create_atoms 1 single 0 0 0 units ⟦cell⟧", msg: "unknown units 'cell': expected one of box, lattice" },
    Case { script: "create_atoms 1 single 0 0 0 ⟦remap⟧ yes", msg: "create_atoms keyword 'remap' is not supported yet by granroast" },
    Case { script: "create_atoms 1 single 0 0 0 ⟦ratio⟧ 2", msg: "unknown create_atoms keyword 'ratio': expected basis or units" },
    Case { script: "lattice bcc 0.01\ncreate_atoms 1 box basis ⟦3⟧ 2", msg: "basis point 3 does not exist: the bcc lattice has 2" },
    Case { script: "lattice bcc 0.01\ncreate_atoms 1 box basis 2 ⟦5⟧", msg: "atom type 5 is out of range" },
    Case { script: "lattice ⟦hcp⟧ 0.01", msg: "lattice style hcp is not supported yet by granroast" },
    Case { script: "lattice ⟦sq⟧ 0.01", msg: "lattice style sq is for 2d simulations, and granroast is 3d only" },
    Case { script: "lattice ⟦cubic⟧ 0.01", msg: "unknown lattice style 'cubic': expected none, sc, bcc, fcc or diamond" },
    Case { script: "lattice sc ⟦-1⟧", msg: "lattice scale (the lattice constant) must be positive, found -1" },
    Case { script: "lattice sc 0.01 origin 0 ⟦1⟧ 0", msg: "origin fraction must be in [0, 1), found 1" },
    Case { script: "lattice sc 0.01 spacing 1 ⟦0⟧ 1", msg: "lattice spacing must be positive, found 0" },
    Case { script: "lattice sc 0.01 ⟦orient⟧ x 1 1 0", msg: "lattice keyword 'orient' is not supported yet by granroast" },
    Case { script: "lattice sc 0.01 ⟦a1⟧ 1 0 0", msg: "lattice keyword 'a1' belongs to style custom" },
    Case { script: "lattice sc 0.01 ⟦scale⟧ 2", msg: "unknown lattice keyword 'scale': expected origin or spacing" },
    Case { script: "lattice none 0.01 ⟦origin⟧ 0 0 0", msg: "lattice none takes no keywords, found 'origin'" },
    Case { script: "lattice sc 0.01 origin 0 0 ⟦⟧", msg: "missing argument: expected origin fraction (a number)" },
    Case { script: "lattice sc 1e-9\ncreate_atoms 1 ⟦box⟧", msg: "the box holds more than 1e9 lattice cells of edge 1e-09" },
];

/// What is wrong with the error of case `c` (after [`PRE`]), if anything.
fn problem(c: &Case) -> Option<String> {
    marked_error(&format!("{PRE}\n{}\n", c.script), c.msg).map(|p| format!("{}: {p}", c.script))
}

#[test]
fn bad_lattice_and_create_atoms_input_names_its_word() {
    check_all_at_once(CASES, problem);
}

#[test]
fn create_atoms_needs_the_box() {
    let script = concat!(
        common::settings!(),
        "lattice sc 0.01\n⟦create_atoms⟧ 1 box\n"
    );
    let problem = marked_error(
        script,
        "create_atoms before the simulation box exists: use create_box or read_data first",
    );
    assert!(problem.is_none(), "{}", problem.unwrap());
}

#[test]
fn a_keyword_given_twice_warns_and_the_last_counts() {
    let dir = tempfile::tempdir().unwrap();
    let script = concat!(
        common::settings!(),
        "region reg block 0 1 0 1 0 1 units box
create_box 2 reg
lattice bcc 0.5 origin 0.1 0.1 0.1 origin 0.2 0.2 0.2
create_atoms 1 box basis 2 1 basis 2 2
write_dump all custom dump.d id type x modify format \"%d %d %.17g\"
"
    );
    std::fs::write(dir.path().join("in.d"), script).unwrap();
    let out = granroast(dir.path(), &["-in", "in.d", "-log", "none"]);
    let text = format!(
        "{}{}",
        String::from_utf8_lossy(&out.stdout),
        String::from_utf8_lossy(&out.stderr)
    );
    assert!(out.status.success(), "{text}");
    assert!(text.contains("origin is given twice"), "{text}");
    assert!(text.contains("basis 2 is given twice"), "{text}");
    let rows = first_rows(&dir.path().join("dump.d"));
    assert_eq!(rows.len(), 16);
    // origin 0.2: x = i 0.5 + 0.5 * 0.2; the second basis point is type 2
    assert_eq!(rows[0], "1 1 0.10000000000000001");
    assert_eq!(rows[1], "2 2 0.34999999999999998");
}

/// A region, `velocity set` and `displace_atoms` without `units` are in box units even
/// with a lattice defined, as LIGGGHTS 3.8.0 does (measured on this script: 1000 atoms,
/// vx 1, z moved by 1, where lattice units would give 27 atoms, vx 0.01 and 0.01).
#[test]
fn regions_velocities_and_moves_default_to_box_units() {
    let dir = tempfile::tempdir().unwrap();
    let script = concat!(
        common::settings!(),
        "region box block 0 0.1 0 0.1 0 0.1 units box
create_box 1 box
lattice sc 0.01
region r block 0 2 0 2 0 2
create_atoms 1 region r
velocity all set 1 0 0
displace_atoms all move 0 0 1
write_dump all custom dump.lat id x y z vx
"
    );
    std::fs::write(dir.path().join("in.lat"), script).unwrap();
    granroast_ok(dir.path(), &["-in", "in.lat", "-log", "none"]);
    let d = read_dump(&dir.path().join("dump.lat"));
    let rows = &d.values().next().unwrap().rows;
    assert_eq!(rows.len(), 1000);
    let last = rows.iter().find(|r| r[0] == 1000.0).unwrap();
    assert_eq!(last[1..], [0.09, 0.09, 1.09, 1.0]);
}
