//! A run split by write_restart / read_restart gives the same numbers, to the
//! bit, as the same two runs in one process: particles with all their columns
//! (Temp, heatSource, roastDegree, wall histories), pair contact histories,
//! groups, step, time and the roasting energy bookkeeping are all restored.

mod common;
use common::*;

/// Materials, contacts, walls and fixes: defined again after read_restart.
const DEFINITIONS: &str = "neighbor 0.001 bin\nneigh_modify delay 0\n\
fix m1 all property/global youngsModulus peratomtype 5e6 1e7\n\
fix m2 all property/global poissonsRatio peratomtype 0.45 0.3\n\
fix m3 all property/global coefficientRestitution peratomtypepair 2 0.7 0.6 0.6 0.8\n\
fix m4 all property/global coefficientFriction peratomtypepair 2 0.5 0.3 0.3 0.4\n\
fix tk all property/global thermalConductivity peratomtype 10 2\n\
fix tc all property/global thermalCapacity peratomtype 1000 800\n\
fix rh all property/global roastHeat peratomtype -2e4 1e4\n\
fix rt all property/global roastTemp peratomtype 350 330\n\
pair_style gran model hertz tangential history\npair_coeff * *\ntimestep 2e-5\n\
fix gravi all gravity 9.81 vector 0.0 0.0 -1.0\n\
fix roast all heat/gran/roasting initial_temperature 300 time_scale 20\n\
fix w1 all wall/gran model hertz tangential history primitive type 1 xplane 0.0\n\
fix w2 all wall/gran model hertz tangential history primitive type 1 xplane 0.04\n\
fix w3 all wall/gran model hertz tangential history primitive type 1 yplane 0.0\n\
fix w4 all wall/gran model hertz tangential history primitive type 1 yplane 0.04\n\
fix floor all wall/gran model hertz tangential history primitive type 2 zplane 0.0 temperature 500\n\
fix integr all nve/sphere\n\
thermo_style custom step atoms ke f_roast[1] f_roast[4] f_roast[5]\nthermo_modify format float %.17g\nthermo 200\n";

const START: &str = "atom_style granular\natom_modify map array\nboundary f f f\nnewton off\nunits si\nread_data data.settle\n";

const HOT: &str = "region hot block INF INF INF INF INF 0.01 units box\ngroup hot region hot\n\
set group hot property/atom Temp 420\nset group hot property/atom heatSource 0.01\n";

const DUMP: &str = "dump d all custom 400 dump.end id x y z vx vy vz omegax omegay omegaz f_Temp f_roastDegree\n\
dump_modify d format \"%d %.17g %.17g %.17g %.17g %.17g %.17g %.17g %.17g %.17g %.17g %.17g\" sort id\n";

#[test]
fn split_run_matches_one_process() {
    let dir = copy_case("liggghts/settle");
    let d = dir.path();
    // one process: run 400, run 400
    let whole = format!("{START}{DEFINITIONS}{HOT}run 400\n{DUMP}run 400\n");
    std::fs::write(d.join("in.whole"), whole).unwrap();
    granroast_ok(d, &["-in", "in.whole", "-log", "none", "-screen", "none"]);
    std::fs::rename(d.join("dump.end"), d.join("dump.whole")).unwrap();
    // two processes: run 400, write_restart; read_restart, define again, run 400
    let first = format!("{START}{DEFINITIONS}{HOT}run 400\nwrite_restart restart.*\n");
    std::fs::write(d.join("in.first"), first).unwrap();
    granroast_ok(d, &["-in", "in.first", "-log", "none", "-screen", "none"]);
    assert!(d.join("restart.400").exists());
    let second = format!(
        "atom_style granular\natom_modify map array\nnewton off\nunits si\nread_restart restart.400\n{DEFINITIONS}{DUMP}run 400\n"
    );
    std::fs::write(d.join("in.second"), second).unwrap();
    let out = granroast_ok(d, &["-in", "in.second", "-log", "none"]);
    assert!(
        out.contains("read restart file restart.400: 384 particles at step 400"),
        "{out}"
    );
    let a = std::fs::read_to_string(d.join("dump.whole")).unwrap();
    let b = std::fs::read_to_string(d.join("dump.end")).unwrap();
    assert!(a.contains("ITEM: TIMESTEP\n800\n"));
    assert_eq!(a, b, "the split run differs from the one-process run");
}

#[test]
fn restart_errors() {
    let dir = tempfile::tempdir().unwrap();
    std::fs::write(dir.path().join("junk"), "not a restart file").unwrap();
    std::fs::write(dir.path().join("in.x"), "units si\nread_restart junk\n").unwrap();
    let out = granroast(dir.path(), &["-in", "in.x", "-log", "none"]);
    let err = String::from_utf8_lossy(&out.stderr);
    assert_eq!(out.status.code(), Some(1));
    assert!(
        err.contains("in.x:2:14: restart file junk: not a granroast restart file"),
        "{err}"
    );
    std::fs::write(dir.path().join("in.y"), "units si\nwrite_restart r\n").unwrap();
    let out = granroast(dir.path(), &["-in", "in.y", "-log", "none"]);
    assert!(String::from_utf8_lossy(&out.stderr)
        .contains("write_restart before the simulation box exists"));
}

/// A damaged restart file is an error that says so, never a panic or a run on garbage.
#[test]
fn damaged_restart_files_are_refused() {
    let dir = copy_case("liggghts/settle");
    let d = dir.path();
    let first = format!("{START}{DEFINITIONS}run 10\nwrite_restart r.good\n");
    std::fs::write(d.join("in.first"), first).unwrap();
    granroast_ok(d, &["-in", "in.first", "-log", "none", "-screen", "none"]);
    let good = std::fs::read(d.join("r.good")).unwrap();
    // the header: magic (20 bytes), units, the box and its initial size (12 values),
    // six boundary codes, then the number of atom types
    let types_at = 20 + 8 + 12 * 8 + 6 * 8;
    // the same records as a version 1 file (no checksum), whose records are checked one
    // by one
    let mut v1 = good[..good.len() - 4].to_vec();
    v1[18] = b'1';
    let damage = |file: &Vec<u8>, f: &dyn Fn(&mut Vec<u8>)| {
        let mut b = file.clone();
        f(&mut b);
        b
    };
    let checksum = "the file is damaged: its checksum is ";
    let cases: [(Vec<u8>, &str); 10] = [
        (
            damage(&v1, &|b| b[types_at..types_at + 8].fill(0xff)),
            "the file is damaged: impossible number of atom types 18446744073709551615",
        ),
        (
            damage(&v1, &|b| b[28..36].fill(0xff)),
            "the file is damaged: box bounds NaN to",
        ),
        (
            damage(&v1, &|b| b.extend_from_slice(b"garbage")),
            "the file is damaged: 7 bytes after its end",
        ),
        (
            damage(&v1, &|b| b.truncate(b.len() - 3)),
            "the file is truncated",
        ),
        // version 2: any change is caught by the checksum, a value as well as the structure
        (damage(&good, &|b| b[types_at + 200] ^= 1), checksum),
        (damage(&good, &|b| b[28..36].fill(0xff)), checksum),
        (
            damage(&good, &|b| b.extend_from_slice(b"garbage")),
            checksum,
        ),
        (damage(&good, &|b| b.truncate(b.len() - 3)), checksum),
        (damage(&good, &|b| b.truncate(22)), "the file is truncated"),
        (
            damage(&good, &|b| b[18] = b'3'),
            "restart format version 3 is not one this granroast reads (it reads versions 1 and 2)",
        ),
    ];
    for (bytes, msg) in cases {
        std::fs::write(d.join("r.bad"), bytes).unwrap();
        let script = "atom_style granular\nnewton off\nunits si\nread_restart r.bad\n";
        std::fs::write(d.join("in.x"), script).unwrap();
        let out = granroast(d, &["-in", "in.x", "-log", "none"]);
        let err = String::from_utf8_lossy(&out.stderr);
        assert_eq!(out.status.code(), Some(1), "{msg}: {err}");
        assert!(err.contains("in.x:4:14: restart file r.bad: "), "{err}");
        assert!(err.contains(msg), "expected '{msg}' in {err}");
    }
    // a version 1 file, undamaged, is read as the version 2 file it was made from
    let mut state = Vec::new();
    for (name, bytes) in [("r.v1", &v1), ("r.v2", &good)] {
        std::fs::write(d.join(name), bytes).unwrap();
        let script = format!(
            "atom_style granular\nnewton off\nunits si\nread_restart {name}\nwrite_dump all custom dump.{name} id x y z vx vy vz\n"
        );
        std::fs::write(d.join("in.x"), script).unwrap();
        granroast_ok(d, &["-in", "in.x", "-log", "none"]);
        state.push(std::fs::read(d.join(format!("dump.{name}"))).unwrap());
    }
    assert_eq!(state[0], state[1]);
}

#[test]
fn periodic_restart_files() {
    let dir = copy_case("liggghts/settle");
    let d = dir.path();
    let script = format!("{START}{DEFINITIONS}restart 100 rs.*\nrun 200\nrestart 50 ra rb\nrun 150\nrestart 0\nrun 50\n");
    std::fs::write(d.join("in.p"), script).unwrap();
    let out = granroast_ok(d, &["-in", "in.p", "-log", "none"]);
    assert!(d.join("rs.100").exists() && d.join("rs.200").exists());
    assert!(
        !d.join("rs.0").exists(),
        "no restart file at the setup of a run"
    );
    // 250, 300 and 350 went to ra, rb, ra: ra holds step 350, rb step 300
    assert!(
        out.contains("wrote restart file ra: 384 particles at step 350"),
        "{out}"
    );
    assert!(
        out.contains("wrote restart file rb: 384 particles at step 300"),
        "{out}"
    );
    assert!(!out.contains("step 400"), "restart 0 turns the files off");
    std::fs::write(d.join("in.r"), "units si\nread_restart rs.200\n").unwrap();
    let out = granroast_ok(d, &["-in", "in.r", "-log", "none"]);
    assert!(out.contains("384 particles at step 200"), "{out}");
}

#[test]
fn redefined_wall_with_more_history_does_not_crash() {
    let dir = copy_case("liggghts/settle");
    let d = dir.path();
    let script = format!(
        "{START}{DEFINITIONS}restart 100 plain\nrun 100\n\
         fix floor all wall/gran model hertz tangential history rolling_friction epsd2 primitive type 2 zplane 0.0 temperature 500\n\
         fix m5 all property/global coefficientRollingFriction peratomtypepair 2 0.1 0.1 0.1 0.1\nrun 100\n"
    );
    std::fs::write(d.join("in.w"), script).unwrap();
    granroast_ok(d, &["-in", "in.w", "-log", "none", "-screen", "none"]);
    assert!(
        d.join("plain.100").exists(),
        "a single name without '*' gets the step appended"
    );
}
