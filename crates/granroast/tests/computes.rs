//! The computes com, ke/atom, erotate/sphere/atom, displace/atom, msd, gyration,
//! contact/atom and contact/atom/gran against LIGGGHTS 3.8.0 on the scripts of
//! tests/data/liggghts/computes (a bed of 96 spheres, periodic in x and y, group `small` =
//! type 2, atom sorting off so that both keep the particles in the data file's order):
//! the dumps and thermo rows, what happens to inserted and deleted spheres, the stored
//! positions in restart files, 1 and 2 threads, and the errors of bad input.

mod common;
use common::*;
use std::collections::BTreeMap;
use std::path::Path;

/// Compare the thermo rows of run `run` (0-based) of two outputs up to step `upto`: each
/// column to `tol` of its largest magnitude (a tensor element near 0 is a difference of
/// large sums). Returns the worst error.
fn compare_thermo(ours: &str, theirs: &str, run: usize, upto: f64, tol: f64) -> f64 {
    let (a, b) = (&thermo_blocks(ours)[run], &thermo_blocks(theirs)[run]);
    let a: Vec<_> = a.iter().filter(|r| r[0] <= upto).collect();
    let b: Vec<_> = b.iter().filter(|r| r[0] <= upto).collect();
    assert_eq!(a.len(), b.len(), "rows of run {}", run + 1);
    assert!(!a.is_empty());
    let mut worst: f64 = 0.0;
    for c in 0..b[0].len() {
        let scale = b.iter().map(|r| r[c].abs()).fold(0.0, f64::max).max(1e-300);
        for (ra, rb) in a.iter().zip(&b) {
            let err = (ra[c] - rb[c]).abs() / scale;
            assert!(
                err <= tol,
                "run {}, step {}, column {}: granroast {:e}, LIGGGHTS {:e} ({err:.1e})",
                run + 1,
                ra[0],
                c + 1,
                ra[c],
                rb[c]
            );
            worst = worst.max(err);
        }
    }
    worst
}

/// Column `name` of a snapshot, by particle ID.
fn column(s: &Snapshot, name: &str) -> BTreeMap<i64, f64> {
    let c = s
        .cols
        .iter()
        .position(|n| n == name)
        .unwrap_or_else(|| panic!("no column {name}"));
    s.rows.iter().map(|r| (r[0] as i64, r[c])).collect()
}

/// Run `script` in `dir` with `threads`; returns the screen output (the dump is dump.ref).
fn run(dir: &Path, script: &str, threads: &str) -> String {
    granroast_ok(dir, &["-in", script, "-log", "none", "-threads", threads])
}

/// Contact counts are whole numbers and match exactly; the per-particle energies and
/// displacements at step 0 to the bit, later to round-off of the motion (1e-12 of the
/// column's largest value); the thermo rows (com, msd with and without `com yes`,
/// gyration and its tensor, `norm yes`, which divides none of them) to the bit at step 0,
/// later to 1e-12 of the column.
#[test]
fn bed_matches_liggghts() {
    let dir = copy_case("liggghts/computes");
    let d = dir.path();
    let out = run(d, "in.bed", "1");
    let (reference, ours) = (d.join("dump.bed"), d.join("dump.ref"));
    let counts = [
        "c_ca", "c_cs", "c_ck", "c_cl", "c_cg", "c_cgs", "ix", "iy", "iz",
    ];
    compare_dumps(&reference, &ours, 0.0, Some(0), &[], 0.0);
    compare_dumps(&reference, &ours, 1e-12, None, &counts, 0.0);
    let log = std::fs::read_to_string(d.join("log.bed")).unwrap();
    compare_thermo(&out, &log, 0, 0.0, 0.0);
    compare_thermo(&out, &log, 0, 400.0, 1e-12);
    // the case tests what it says: spheres cross the periodic faces, a sphere outside the
    // group gets counts from its partners in it, the skin keyword counts more pairs and the
    // gran style counts pairs that touched since the last rebuild
    let snaps = read_dump(&reference);
    let last = &snaps[&400];
    let any = |f: &dyn Fn(i64) -> bool| last.rows.iter().any(|r| f(r[0] as i64));
    let (ix, ty) = (column(last, "ix"), column(last, "type"));
    let (ca, cs, ck, cg) = (
        column(last, "c_ca"),
        column(last, "c_cs"),
        column(last, "c_ck"),
        column(last, "c_cg"),
    );
    assert!(any(&|i| ix[&i] != 0.0));
    assert!(any(&|i| ty[&i] == 1.0 && cs[&i] > 0.0));
    assert!(any(&|i| ck[&i] > ca[&i]));
    assert!(any(&|i| cg[&i] > ca[&i]));
}

/// 1 and 2 threads write the same dump and thermo rows, to the bit.
#[test]
fn one_and_two_threads_give_the_same_bits() {
    let dir = copy_case("liggghts/computes");
    let d = dir.path();
    let mut outputs = Vec::new();
    for threads in ["1", "2"] {
        let out = run(d, "in.bed", threads);
        let dump = std::fs::read_to_string(d.join("dump.ref")).unwrap();
        outputs.push((thermo_blocks(&out), dump));
    }
    assert_eq!(outputs[0].0, outputs[1].0, "thermo rows");
    assert!(outputs[0].1 == outputs[1].1, "the dumps differ");
}

/// The rules of in.later, true of LIGGGHTS's output and granroast's: a sphere inserted
/// after displace/atom was defined stores 0 (its displacement is its unwrapped position);
/// com and msd divide by the group's mass and count when the run started (96 spheres in
/// the run that inserts 8 more); the stored positions follow the spheres through
/// delete_atoms and its compressed IDs.
fn check_later_rules(dump: &Path, screen: &str, who: &str) {
    let snaps = read_dump(dump);
    let blocks = thermo_blocks(screen);
    assert_eq!(blocks.len(), 3, "{who}: three runs");
    let close = |a: f64, b: f64, what: &str| {
        assert!(
            (a - b).abs() <= 1e-12 * a.abs().max(b.abs()).max(1e-3),
            "{who}: {what}: {a:e} vs {b:e}"
        );
    };
    let mass_count = |s: &Snapshot| (column(s, "mass").values().sum::<f64>(), s.rows.len());
    let at_start = mass_count(&snaps[&100]);
    for (run, block) in blocks[1..].iter().enumerate() {
        for row in block {
            let step = row[0] as i64;
            if run == 1 && step == 200 {
                // the dump holds step 200 before the deletion
                continue;
            }
            let s = &snaps[&step];
            // run 3 inserts nothing: its start is what it has
            let (mass, count) = if run == 0 { at_start } else { mass_count(s) };
            let m = column(s, "mass");
            for (k, u) in ["xu", "yu", "zu"].iter().enumerate() {
                let u = column(s, u);
                let com = u.iter().map(|(id, x)| x * m[id]).sum::<f64>() / mass;
                close(row[2 + k], com, &format!("step {step} com[{}]", k + 1));
                let d = column(s, &format!("c_d[{}]", k + 1));
                let msd = d.values().map(|x| x * x).sum::<f64>() / count as f64;
                close(row[5 + k], msd, &format!("step {step} msd[{}]", k + 1));
                if run == 0 && step > 100 {
                    for id in 97..=104 {
                        assert_eq!(d[&id], u[&id], "{who}: step {step}, new sphere {id}");
                    }
                }
            }
        }
    }
    assert_eq!(snaps[&200].rows.len(), 104);
    assert!(snaps[&250].rows.len() < 104, "{who}: spheres deleted");
    // stored position u0 = u - d: the spheres left at step 250 have stored positions of
    // step 200 (LIGGGHTS moves the last spheres into the deleted ones' places and then
    // numbers them in that order, granroast in the order of the old IDs: the positions
    // are compared as a set)
    let stored = |s: &Snapshot| -> Vec<[f64; 3]> {
        let cols: Vec<_> = ["xu", "yu", "zu", "c_d[1]", "c_d[2]", "c_d[3]"]
            .iter()
            .map(|c| column(s, c))
            .collect();
        cols[0]
            .keys()
            .map(|id| std::array::from_fn(|k| cols[k][id] - cols[k + 3][id]))
            .collect()
    };
    let (mut before, after) = (stored(&snaps[&200]), stored(&snaps[&250]));
    for (k, u0) in after.iter().enumerate() {
        let same = |a: &[f64; 3]| (0..3).all(|d| (a[d] - u0[d]).abs() <= 1e-15);
        let found = before.iter().position(same);
        let found = found.unwrap_or_else(|| {
            panic!(
                "{who}: sphere {} at step 250 has no stored position of step 200",
                k + 1
            )
        });
        before.swap_remove(found);
    }
}

/// in.later: displace/atom and msd defined after a first run, insertion, deletion. The
/// spheres are inserted at other places than in LIGGGHTS (insert/pack's random positions
/// are granroast's own), so the rows after step 100 are checked against the rules above
/// (in both outputs); up to step 100 they match LIGGGHTS to round-off.
#[test]
fn later_definition_insertion_and_deletion() {
    let dir = copy_case("liggghts/computes");
    let d = dir.path();
    let out = run(d, "in.later", "1");
    compare_dumps(
        &d.join("dump.later"),
        &d.join("dump.ref"),
        1e-13,
        Some(100),
        &[],
        0.0,
    );
    let log = std::fs::read_to_string(d.join("log.later")).unwrap();
    compare_thermo(&out, &log, 1, 100.0, 1e-13);
    check_later_rules(&d.join("dump.later"), &log, "LIGGGHTS");
    check_later_rules(&d.join("dump.ref"), &out, "granroast");
}

/// in.restart1 writes a restart file 200 steps after defining displace/atom d and msd m
/// (com yes); in.restart2 reads it and defines them again: they take their stored
/// positions from the file (LIGGGHTS's fix STORE), e (a new ID) starts there. The dump
/// and the msd rows match LIGGGHTS's to round-off (1e-12 of the column; observed 3e-15).
#[test]
fn restart_restores_the_stored_positions() {
    let dir = copy_case("liggghts/computes");
    let d = dir.path();
    run(d, "in.restart1", "1");
    let out = run(d, "in.restart2", "1");
    compare_dumps(
        &d.join("dump.restart2"),
        &d.join("dump.ref"),
        1e-12,
        None,
        &[],
        0.0,
    );
    let log = std::fs::read_to_string(d.join("log.restart2")).unwrap();
    compare_thermo(&out, &log, 0, 400.0, 1e-12);
    let first = &read_dump(&d.join("dump.ref"))[&200];
    assert!(column(first, "c_d[4]").values().all(|&x| x > 0.0));
    assert!(column(first, "c_e[4]").values().all(|&x| x == 0.0));
}

/// After `uncompute`, a compute defined again with the same ID stores the positions anew
/// (LIGGGHTS deletes the compute's fix STORE with it), also after read_restart.
#[test]
fn uncompute_forgets_the_stored_positions() {
    let dir = copy_case("liggghts/computes");
    let d = dir.path();
    run(d, "in.restart1", "1");
    let script = std::fs::read_to_string(d.join("in.restart2"))
        .unwrap()
        .replace(
            "compute d all displace/atom\n",
            "compute d all displace/atom\nuncompute d\ncompute d all displace/atom\n",
        );
    std::fs::write(d.join("in.again"), script).unwrap();
    let out = run(d, "in.again", "1");
    let snaps = read_dump(&d.join("dump.ref"));
    for s in snaps.values() {
        assert_eq!(column(s, "c_d[4]"), column(s, "c_e[4]"));
    }
    // m was not uncomputed: it still starts from the restart file's positions
    assert!(thermo_blocks(&out)[0][0][5] > 0.0);
}

/// The usual start: two spheres, no pair style yet.
const PRE: &str = "atom_style granular
atom_modify map array
boundary f f f
newton off
communicate single vel yes
units si
read_data data.two
neighbor 0.002 bin
neigh_modify delay 0";

/// An error case: the script after [`PRE`] with the blamed word between `⟦` and `⟧`
/// (`⟦⟧`: just past the end of the line), and a part of the message.
struct Case {
    script: &'static str,
    msg: &'static str,
}

const CASES: &[Case] = &[
    Case {
        script: "compute r all reduce/region ⟦nowhere⟧ sum z",
        msg: "unknown region ID 'nowhere'",
    },
    Case {
        script: "region b block 0 1 0 1 0 1\ncompute r all reduce/region b ⟦total⟧ z",
        msg: "reduce mode",
    },
    Case {
        script: "region b block 0 1 0 1 0 1\ncompute r all reduce/region b sum ⟦zz⟧",
        msg: "unknown per-particle value 'zz'",
    },
    Case {
        script: "region b block 0 1 0 1 0 1\ncompute r all reduce/region b sum z\nthermo_style custom step c_r\nregion b delete\n⟦run⟧ 0",
        msg: "compute r: region b no longer exists",
    },
    Case {
        script: "compute c all com ⟦extra⟧",
        msg: "unexpected extra argument 'extra'",
    },
    Case {
        script: "compute g all gyration ⟦1⟧",
        msg: "unexpected extra argument '1'",
    },
    Case {
        script: "compute k all ke/atom ⟦1⟧",
        msg: "unexpected extra argument '1'",
    },
    Case {
        script: "compute e all erotate/sphere/atom ⟦x⟧",
        msg: "unexpected extra argument 'x'",
    },
    Case {
        script: "compute d all displace/atom ⟦yes⟧",
        msg: "unexpected extra argument 'yes'",
    },
    Case {
        script: "compute m all msd com ⟦⟧",
        msg: "missing argument: expected com (yes or no)",
    },
    Case {
        script: "compute m all msd com ⟦maybe⟧",
        msg: "expected yes or no for com, found 'maybe'",
    },
    Case {
        script: "compute m all msd ⟦average⟧ yes",
        msg: "unknown compute msd keyword 'average': expected one of com",
    },
    Case {
        script: "compute m all msd com yes com ⟦⟧",
        msg: "missing argument: expected com (yes or no)",
    },
    Case {
        script: "compute c all contact/atom skin ⟦⟧",
        msg: "missing argument: expected skin distance (a number)",
    },
    Case {
        script: "compute c all contact/atom ⟦cutoff⟧ 0.1",
        msg: "unknown compute contact/atom keyword 'cutoff': expected one of skin",
    },
    Case {
        script: "compute c all contact/atom skin 0.001 ⟦extra⟧",
        msg: "unexpected extra argument 'extra'",
    },
    Case {
        script: "compute c all contact/atom/gran skin ⟦abc⟧",
        msg: "expected a number for skin distance, found 'abc'",
    },
    Case {
        script: "compute c all contact/atom/gran ⟦0.001⟧",
        msg: "unknown compute contact/atom/gran keyword '0.001': expected one of skin",
    },
    Case {
        script: "compute c ⟦nosuch⟧ com",
        msg: "nosuch",
    },
    Case {
        script: "compute c all com\nthermo_style custom step ⟦c_c[4]⟧\nrun 0",
        msg: "compute c has no global vector element 4",
    },
    Case {
        script: "compute c all com\nthermo_style custom step ⟦c_c⟧\nrun 0",
        msg: "compute c has no global scalar",
    },
    Case {
        script: "compute g all gyration\nthermo_style custom step ⟦c_g[7]⟧\nrun 0",
        msg: "compute g has no global vector element 7",
    },
    Case {
        script: "compute m all msd\nthermo_style custom step ⟦c_m[5]⟧\nrun 0",
        msg: "compute m has no global vector element 5",
    },
    Case {
        script: "compute d all displace/atom\nthermo_style custom step ⟦c_d[1]⟧\nrun 0",
        msg: "compute d has no global vector element 1",
    },
    Case {
        script: "compute d all displace/atom\ndump x all custom 1 d.x id ⟦c_d⟧",
        msg: "compute d (displace/atom) gives 4 values per particle: name one, c_d[1] .. c_d[4]",
    },
    Case {
        script: "compute d all displace/atom\ndump x all custom 1 d.x id ⟦c_d[5]⟧",
        msg: "c_d[5]: compute d (displace/atom) has 4 values per particle: expected an index from 1 to 4, found 5",
    },
    Case {
        script: "compute k all ke/atom\ndump x all custom 1 d.x id ⟦c_k[1]⟧",
        msg: "compute k (ke/atom) gives one value per particle: write c_k without an index",
    },
    Case {
        script: "compute c all contact/atom\ndump x all custom 1 d.x id c_c\n⟦run⟧ 0",
        msg: "compute c (contact/atom) needs a pair style",
    },
    Case {
        script: "compute c all contact/atom/gran\ndump x all custom 1 d.x id c_c\n⟦run⟧ 0",
        msg: "compute c (contact/atom/gran) needs a pair style",
    },
];

/// What is wrong with the error of case `c` (after [`PRE`]), if anything.
fn problem(c: &Case) -> Option<String> {
    marked_error(&format!("{PRE}\n{}\n", c.script), c.msg).map(|p| format!("{}: {p}", c.script))
}

#[test]
fn bad_input_names_its_word() {
    check_all_at_once(CASES, problem);
}

/// compute reduce/region (in.reduce_region: sum, min, max and ave over the particles of a
/// group in a region the bed moves through, a `side out` sphere, a region without
/// particles, whose `min` is 1e20 as in LIGGGHTS) and compute erotate against LIGGGHTS: to the bit at step 0,
/// later to 1e-12 of each column (the motion's round-off); 1 and 2 threads to the bit.
#[test]
fn reduce_region_matches_liggghts() {
    let dir = copy_case("liggghts/computes");
    let d = dir.path();
    let log = std::fs::read_to_string(d.join("log.reduce_region")).unwrap();
    let one = run(d, "in.reduce_region", "1");
    compare_thermo(&one, &log, 0, 0.0, 0.0);
    compare_thermo(&one, &log, 0, 300.0, 1e-12);
    let rows = &thermo_blocks(&log)[0];
    assert!(rows
        .iter()
        .all(|r| r[12] == 0.0 && r[13] == 1e20 && r[14] == 0.0));
    // the regions select: the sums over the lower layer and over all particles differ
    assert!(rows.iter().all(|r| r[2] < 0.5 * r[15]));
    // compute erotate is erotate/sphere (columns 17 and 18), and not zero
    assert!(rows.iter().all(|r| r[16] == r[17] && r[16] > 0.0));
    let two = run(d, "in.reduce_region", "2");
    assert_eq!(thermo_blocks(&one), thermo_blocks(&two));
}
