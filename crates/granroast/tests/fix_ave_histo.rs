//! `fix ave/histo` against LIGGGHTS 3.8.0 (tests/data/liggghts/ave_spatial, in.histo): the
//! files it writes (byte for byte) and its global vector and array in thermo (every digit)
//! on the settle bed, per-particle values with beyond ignore, end and extra, ave one,
//! running (with overwrite) and window, and global scalars; on one and two threads. The
//! running minimum and maximum, which LIGGGHTS 3.8.0 starts at 0, against the files'
//! own outputs. And the errors, each at its word.

mod common;
use common::*;

/// The outputs of a histogram file: the line `step nbins binned missing min max` and the
/// rows `bin centre count fraction`.
fn outputs(text: &str) -> Vec<(Vec<f64>, Vec<Vec<f64>>)> {
    let mut out: Vec<(Vec<f64>, Vec<Vec<f64>>)> = Vec::new();
    for line in text.lines().filter(|l| !l.starts_with('#') && *l != "bins") {
        let v: Vec<f64> = line
            .split_whitespace()
            .map(|w| w.parse().unwrap())
            .collect();
        if v.len() == 6 {
            out.push((v, Vec::new()));
        } else {
            out.last_mut().expect("a step line first").1.push(v);
        }
    }
    out
}

#[test]
fn settling_bed_histograms_match_liggghts_on_any_thread_count() {
    for threads in ["1", "2"] {
        let dir = copy_case("liggghts/ave_spatial");
        let out = granroast_ok(
            dir.path(),
            &["-in", "in.histo", "-log", "none", "-threads", threads],
        );
        for f in ["histo1", "histo2", "histo3", "histo4"] {
            let got = read_text(dir.path(), &format!("{f}.txt"));
            let want = read_text(dir.path(), &format!("ref.{f}"));
            assert_eq!(
                got, want,
                "{f}.txt differs from LIGGGHTS' (threads {threads})"
            );
        }
        let want = thermo_rows(&read_text(dir.path(), "log.histo"), 18);
        assert_eq!(want.len(), 8, "LIGGGHTS' log: two runs of 4 rows");
        assert_eq!(thermo_rows(&out, 18), want);
        // beyond extra: 7 bins, the first and last at lo and hi; overwrite: one output
        let h3 = outputs(&read_text(dir.path(), "histo3.txt"));
        assert_eq!(h3.len(), 12);
        assert_eq!((h3[0].1[0][1], h3[0].1[6][1]), (0.0, 0.0015));
        let h4 = outputs(&read_text(dir.path(), "histo4.txt"));
        assert_eq!(h4.len(), 1);
        assert_eq!(h4[0].0[0], 600.0);
        // the counts change as the bed settles
        let h1 = outputs(&read_text(dir.path(), "histo1.txt"));
        assert_ne!(h1[0].1, h1[5].1);
    }
}

/// Under `ave running` the minimum and maximum are those of all outputs so far: heights
/// are positive, so LIGGGHTS 3.8.0's minimum (started at 0) would stay 0.
#[test]
fn running_minimum_and_maximum_are_those_of_the_outputs() {
    let dir = copy_case("liggghts/ave_spatial");
    let script = read_text(dir.path(), "in.histo");
    let head: String = script
        .lines()
        .take_while(|l| !l.starts_with("fix h1"))
        .map(|l| format!("{l}\n"))
        .collect();
    let text = format!(
        "{head}fix one all ave/histo 50 1 50 0 0.05 10 z mode vector file one.txt\n\
         fix run all ave/histo 50 1 50 0 0.05 10 z mode vector ave running file run.txt\n\
         run 300\n"
    );
    std::fs::write(dir.path().join("in.running"), text).unwrap();
    granroast_ok(dir.path(), &["-in", "in.running", "-log", "none"]);
    let one = outputs(&read_text(dir.path(), "one.txt"));
    let run = outputs(&read_text(dir.path(), "run.txt"));
    assert_eq!(one.len(), 7);
    let (mut lo, mut hi, mut binned) = (f64::MAX, f64::MIN, 0.0);
    let mut counts = vec![0.0; 10];
    for ((o, obins), (r, rbins)) in one.iter().zip(&run) {
        lo = lo.min(o[4]);
        hi = hi.max(o[5]);
        binned += o[2];
        for (c, b) in counts.iter_mut().zip(obins) {
            *c += b[2];
        }
        assert!(lo > 0.0);
        assert_eq!([r[2], r[4], r[5]], [binned, lo, hi]);
        assert_eq!(rbins.iter().map(|b| b[2]).collect::<Vec<_>>(), counts);
    }
}

const CASES: &[ErrorCase] = &[
    error_case(
        "fix a all ave/histo 3 1 ⟦10⟧ 0 1 5 c_K",
        "Nfreq 10 must be a multiple of Nevery 3",
    ),
    error_case(
        "fix a all ave/histo 5 ⟦3⟧ 10 0 1 5 c_K",
        "Nrepeat 3 samples every 5 steps reach back 10 steps",
    ),
    error_case(
        "fix a all ave/histo 1 1 10 1 ⟦0⟧ 5 c_K",
        "hi 0 must be above lo 1",
    ),
    error_case(
        "fix a all ave/histo 1 1 10 0 1 ⟦0⟧ c_K",
        "Nbin (number of bins) must be positive",
    ),
    error_case(
        "fix a all ave/histo 1 1 10 ⟦lo⟧ 1 5 c_K",
        "expected a number for lo",
    ),
    error_case(
        "fix a all ave/histo 1 1 10 0 1 5 ⟦⟧",
        "expected a value to histogram",
    ),
    error_case(
        "fix a all ave/histo 1 1 10 0 1 5 ⟦vx⟧",
        "vx is a per-particle value: histograms of per-particle values need 'mode vector'",
    ),
    error_case(
        "fix a all ave/histo 1 1 10 0 1 5 ⟦c_nope⟧",
        "'c_nope': there is no compute nope",
    ),
    error_case(
        "fix a all ave/histo 1 1 10 0 1 5 ⟦f_a⟧",
        "fix a cannot histogram its own values",
    ),
    error_case(
        "fix a all ave/histo 1 1 10 0 1 5 ⟦c_K⟧ mode vector",
        "compute K (ke) has no per-particle value c_K",
    ),
    error_case(
        "fix a all ave/histo 1 1 10 0 1 5 ⟦v_at⟧",
        "variable at is atom-style",
    ),
    error_case(
        "fix a all ave/histo 1 1 10 0 1 5 c_K ⟦bogus⟧",
        "unknown fix ave/histo keyword 'bogus'",
    ),
    error_case(
        "fix a all ave/histo 1 1 10 0 1 5 c_K beyond ⟦far⟧",
        "unknown beyond 'far': expected one of ignore, end, extra",
    ),
    error_case(
        "fix a all ave/histo 1 1 10 0 1 5 c_K mode ⟦array⟧",
        "unknown mode 'array'",
    ),
    error_case(
        "fix a all ave/histo 1 1 10 0 1 5 c_K ⟦overwrite⟧",
        "overwrite keeps only the latest histogram",
    ),
    error_case(
        "fix a all ave/histo 1 1 10 0 1 5 c_K file ⟦no/such/dir/h.txt⟧",
        "fix a (ave/histo): cannot open no/such/dir/h.txt",
    ),
    error_case(
        "fix a all ave/histo 1 1 10 0 1 5 c_K\nthermo_style custom step ⟦f_a[5]⟧",
        "fix a (ave/histo) has no global vector element 5",
    ),
    error_case(
        "fix a all ave/histo 1 1 10 0 1 5 c_K\nthermo_style custom step ⟦f_a[6][1]⟧",
        "fix a (ave/histo) has no global array element [6][1]",
    ),
    error_case(
        "fix a all ave/histo 1 1 10 0 1 5 c_K\nfix t all ave/time 5 1 10 ⟦f_a[1]⟧",
        "fix a (ave/histo) has its values ready every 10 steps only",
    ),
    error_case(
        "fix a all ave/histo 1 1 10 0 1 5 c_K\nrun 3\nreset_timestep 100\n⟦run⟧ 20",
        "fix a (ave/histo) was to sample step 10, but the run starts at step 100",
    ),
];

#[test]
fn every_bad_fix_ave_histo_names_its_word() {
    check_error_cases(
        "compute K all ke
variable at atom x
",
        CASES,
    );
}
