//! The insertion fixes draw LIGGGHTS 3.8.0's random numbers in its order, so a script
//! with random insertion gives LIGGGHTS' particles to the bit, and then (the physics being
//! deterministic) LIGGGHTS' motion: the reference runs of tests/data/liggghts/insert_random
//! (see its row in tests/data/liggghts/README.md) compared without tolerance, dumps and
//! the insertion reports, on one and two threads.

mod common;
use common::*;

/// The `INFO: Particle insertion` lines LIGGGHTS wrote for `case` (its log file's, which
/// puts a comma before the mass rate that the screen does not have).
fn reference_info(dir: &std::path::Path, case: &str) -> Vec<String> {
    read_text(dir, &format!("info.{case}"))
        .lines()
        .map(|l| l.replace(", (mass rate", "  (mass rate"))
        .collect()
}

/// Run `in.CASE` (then `in.CASE2` if there is one) with `threads`, compare `dump.CASE`
/// with LIGGGHTS' to the bit and the insertion reports (of the last run) line by line.
fn check(case: &str, threads: &str) {
    let dir = copy_case("liggghts/insert_random");
    let reference = dir.path().join(format!("ref.{case}"));
    std::fs::rename(dir.path().join(format!("dump.{case}")), &reference).expect("rename");
    let mut out = granroast_ok(
        dir.path(),
        &["-in", &format!("in.{case}"), "-threads", threads],
    );
    let second = format!("in.{case}2");
    if dir.path().join(&second).exists() {
        out = granroast_ok(dir.path(), &["-in", &second, "-threads", threads]);
    }
    let worst = compare_dumps(
        &reference,
        &dir.path().join(format!("dump.{case}")),
        0.0,
        None,
        &[],
        0.0,
    );
    assert_eq!(worst, 0.0);
    let ours: Vec<&str> = out
        .lines()
        .filter(|l| l.starts_with("INFO: Particle insertion") || l.starts_with(" - a total"))
        .collect();
    assert_eq!(
        ours,
        reference_info(dir.path(), case),
        "{case}: insertion reports"
    );
}

/// insert/pack into a cylinder, `all_in yes`, three number-based templates (two atom
/// types), `vel uniform`, `particles_in_region` topped up every 200 steps while the
/// particles fall onto a floor: 1000 steps.
#[test]
fn pack_into_a_cylinder_as_liggghts() {
    check("pack_cylinder", "1");
}

/// insert/rate/region into a sphere of a box periodic in x and y: `massrate`, two
/// mass-based templates, `vel gaussian`, `random_distribute uncorrelated`, `orientation
/// random` (numbers drawn for spheres too): 1500 steps on two threads.
#[test]
fn rate_into_a_sphere_as_liggghts() {
    check("rate_sphere", "2");
}

/// Two insert/pack fixes on one region (its own `seed`) and one distribution: the first
/// fills `mass_in_region` (`ntry_mc 5000`), the second (`overlapcheck no`) finds the
/// region full and inserts nothing, and says nothing, as LIGGGHTS.
#[test]
fn two_fixes_share_a_region_and_a_distribution_as_liggghts() {
    check("pack_two", "1");
}

/// insert/stream through a planar face: `all_in yes`, `mass` and `massrate`,
/// `extrude_length`, `vel uniform` (drawn at insertion, used at release), uncorrelated,
/// `orientation random`, a box periodic in x: 4000 steps.
#[test]
fn stream_through_a_planar_face_as_liggghts() {
    check("stream_planar", "2");
}

/// The insertion of the heatTransfer_2 tutorial (boundary m m m): with a shrink-wrapped
/// box LIGGGHTS measures the region's Monte Carlo volume again at each insertion, drawing
/// 300000 more numbers before the first position; without that the positions would all
/// differ.
#[test]
fn a_shrink_wrapped_box_measures_again_as_liggghts() {
    check("heat_m", "1");
}

/// insert/pack every 300 steps, written to a restart file at step 700 and read again: the
/// fix, its distribution and its region go on drawing LIGGGHTS' numbers (their generators'
/// states are in the restart file, the region re-seeded from the fix's), inserting at 901
/// and 1201 with the totals carried over.
#[test]
fn a_restarted_insertion_goes_on_as_liggghts() {
    check("restart_pack", "1");
}

/// insert/rate/region every 100 steps, `reset_timestep 1000` after 150 steps: the next
/// insertion moves with the step (to 1051), as LIGGGHTS' reset_timestep hook moves it.
#[test]
fn reset_timestep_moves_the_insertion_schedule_as_liggghts() {
    check("reset_ts", "1");
}
