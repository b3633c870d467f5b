//! A step that neither rebuilds the neighbor list nor writes output allocates nothing,
//! on one thread and on two (issue #6: "no allocation in the step").
//!
//! Every allocation of the process is counted (this test binary's global allocator);
//! a run of `long` steps must allocate exactly as much as a run of `short` steps from
//! the same state, so the steps between them allocated nothing. On two threads the
//! worker may go idle and be started again (when the test machine stops this thread
//! for a while), and each start allocates (its job, now and then a block of rayon's
//! queue): the starts are counted and allowed, as
//! are a few more for the cross pairs' lists (see `steps_allocate_nothing`).

mod common;
use common::data;
use granroast_engine::output::Log;
use granroast_engine::parallel::worker_starts;
use granroast_engine::Simulation;
use std::alloc::{GlobalAlloc, Layout, System};
use std::sync::atomic::{AtomicU64, Ordering};

struct Counting;

static ALLOCATIONS: AtomicU64 = AtomicU64::new(0);

// SAFETY: every call is passed on to the system allocator unchanged.
unsafe impl GlobalAlloc for Counting {
    unsafe fn alloc(&self, layout: Layout) -> *mut u8 {
        ALLOCATIONS.fetch_add(1, Ordering::Relaxed);
        System.alloc(layout)
    }
    unsafe fn alloc_zeroed(&self, layout: Layout) -> *mut u8 {
        ALLOCATIONS.fetch_add(1, Ordering::Relaxed);
        System.alloc_zeroed(layout)
    }
    unsafe fn realloc(&self, ptr: *mut u8, layout: Layout, new_size: usize) -> *mut u8 {
        ALLOCATIONS.fetch_add(1, Ordering::Relaxed);
        System.realloc(ptr, layout, new_size)
    }
    unsafe fn dealloc(&self, ptr: *mut u8, layout: Layout) {
        System.dealloc(ptr, layout)
    }
}

#[global_allocator]
static GLOBAL: Counting = Counting;

/// The benchmark bed. It has settled: no rebuild in these runs.
fn bench_bed() -> String {
    common::bench_bed(
        "neighbor 0.0008 bin\nneigh_modify delay 0",
        "thermo 0\nthermo_style custom step",
    )
}

/// The README's roasting example without its output (thermo, dump, print, the fix ave/*
/// profiles): a static bed of two bean types,
/// `fix heat/gran/roasting`, a hot floor.
fn roasting_bed() -> String {
    let script = std::fs::read_to_string(data("examples/roasting/in.roasting_bed"))
        .expect("the roasting example");
    let mut out = String::new();
    for line in script.lines() {
        let word = line.split_whitespace().next().unwrap_or("");
        match word {
            "read_data" => out.push_str(&format!(
                "read_data {}\n",
                data("examples/roasting/data.bed")
            )),
            "thermo" => out.push_str("thermo 0\n"),
            "thermo_style" => out.push_str("thermo_style custom step\n"),
            "dump" | "run" | "print" => {}
            // the output fixes (profile and histogram) allocate on their sampling steps
            "fix"
                if line
                    .split_whitespace()
                    .nth(3)
                    .is_some_and(|s| s.starts_with("ave/")) => {}
            _ => {
                out.push_str(line);
                out.push('\n');
            }
        }
    }
    out
}

/// Allocations (less the worker's starts) made by `run steps` after `script` and a run of
/// 20 steps.
fn allocations_of_a_run(script: &str, threads: usize, steps: u32) -> u64 {
    let log = Log::silent();
    let mut sim = Simulation::new(threads, log);
    // a switch to one thread on a busy machine would cut the ranges anew (and allocate)
    sim.thread_policy = granroast_engine::parallel::governor::ThreadPolicy::All;
    sim.run_script("in.test", script).expect("the script runs");
    sim.run_script("in.test", "run 20\n")
        .expect("the first run");
    let (a0, s0) = (ALLOCATIONS.load(Ordering::SeqCst), worker_starts());
    sim.run_script("in.test", &format!("run {steps} post no\n"))
        .expect("the measured run");
    let (a1, s1) = (ALLOCATIONS.load(Ordering::SeqCst), worker_starts());
    (a1 - a0) - (s1 - s0)
}

fn steps_allocate_nothing(name: &str, script: &str) {
    for threads in [1, 2] {
        let short = allocations_of_a_run(script, threads, 10);
        let long = allocations_of_a_run(script, threads, 110);
        let more = long as i64 - short as i64;
        // on two threads the balance moves the cut between the ranges by the threads'
        // measured times, and a cut with more cross pairs than any before grows their
        // lists: a few reallocations in a run, where one allocation a step makes 100
        let allowed = if threads == 1 { 0 } else { 8 };
        assert!(
            more <= allowed,
            "{name} on {threads} thread(s): 100 more steps made {more} more allocations"
        );
    }
}

/// One test for both cases: the counter is the whole process's, so nothing else may run
/// at the same time.
#[test]
fn steps_of_the_benchmark_bed_and_of_the_roasting_example_allocate_nothing() {
    steps_allocate_nothing("bench bed", &bench_bed());
    steps_allocate_nothing("roasting example", &roasting_bed());
}
