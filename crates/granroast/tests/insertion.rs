//! Particle insertion through the program: fix particletemplate/sphere,
//! particledistribution/discrete, insert/pack and insert/rate/region.
//! No overlaps, the requested counts, mass fractions and rates, and the same
//! particles for the same seed on every run and any thread count.

mod common;
use common::*;
use std::path::Path;

/// Box, materials, contact model, two templates (r 0.005 and 0.008, mass 30 : 70).
const SETUP: &str = "atom_style granular
atom_modify map array
boundary m m m
newton off
communicate single vel yes
units si
region reg block -0.05 0.05 -0.05 0.05 0. 0.15 units box
create_box 1 reg
neighbor 0.002 bin
neigh_modify delay 0
fix m1 all property/global youngsModulus peratomtype 5.e6
fix m2 all property/global poissonsRatio peratomtype 0.45
fix m3 all property/global coefficientRestitution peratomtypepair 1 0.3
fix m4 all property/global coefficientFriction peratomtypepair 1 0.5
pair_style gran model hertz tangential history
pair_coeff * *
timestep 0.00001
fix zwall all wall/gran model hertz tangential history primitive type 1 zplane 0.0
fix pts1 all particletemplate/sphere 15485863 atom_type 1 density constant 2500 radius constant 0.005
fix pts2 all particletemplate/sphere 15485867 atom_type 1 density constant 2500 radius constant 0.008
fix pdd1 all particledistribution/discrete 32452843 2 pts1 0.3 pts2 0.7
";

const DUMP: &str = "dump d all custom 1 dump.ins id type radius x y z vx vy vz
dump_modify d format \"%d %d %.17g %.17g %.17g %.17g %.17g %.17g %.17g\" sort id
";

/// Write `in.t` (SETUP + `body`) into a fresh folder and run it.
fn run(body: &str, extra_args: &[&str]) -> (tempfile::TempDir, String) {
    let dir = tempfile::tempdir().unwrap();
    std::fs::write(dir.path().join("in.t"), format!("{SETUP}{body}")).unwrap();
    let mut args = vec!["-in", "in.t", "-log", "log.t"];
    args.extend_from_slice(extra_args);
    let out = granroast_ok(dir.path(), &args);
    (dir, out)
}

/// Rows of the last snapshot of `dump.ins` as (radius, [x, y, z]).
fn last_snapshot(dir: &Path) -> Vec<(f64, [f64; 3])> {
    let d = read_dump(&dir.join("dump.ins"));
    let s = d.values().last().unwrap();
    rows(s)
}

fn rows(s: &Snapshot) -> Vec<(f64, [f64; 3])> {
    let c = |n: &str| s.cols.iter().position(|x| x == n).unwrap();
    let (r, x, y, z) = (c("radius"), c("x"), c("y"), c("z"));
    s.rows
        .iter()
        .map(|row| (row[r], [row[x], row[y], row[z]]))
        .collect()
}

fn assert_no_overlaps(ps: &[(f64, [f64; 3])]) {
    for i in 0..ps.len() {
        for j in 0..i {
            let d = (0..3)
                .map(|k| (ps[i].1[k] - ps[j].1[k]).powi(2))
                .sum::<f64>()
                .sqrt();
            assert!(
                d >= ps[i].0 + ps[j].0 - 1e-12,
                "particles {i} and {j} overlap: distance {d}, radii {} {}",
                ps[i].0,
                ps[j].0
            );
        }
    }
}

/// Numbers of the "inserted N particle templates" lines.
fn inserted(out: &str) -> Vec<usize> {
    out.lines()
        .filter(|l| l.contains("particle templates"))
        .filter_map(|l| l.split(": inserted ").nth(1))
        .map(|l| l.split(' ').next().unwrap().parse().unwrap())
        .collect()
}

#[test]
fn pack_fills_the_volume_fraction_without_overlaps() {
    let body = format!(
        "fix ins all insert/pack seed 32452867 distributiontemplate pdd1 maxattempt 200 insert_every once overlapcheck yes all_in yes vel constant 0. 0. 0. region reg volumefraction_region 0.25
thermo 1
run 1
{DUMP}run 0
"
    );
    let (dir, out) = run(&body, &[]);
    let ps = last_snapshot(dir.path());
    assert_eq!(inserted(&out), vec![ps.len()], "{out}");
    assert_no_overlaps(&ps);
    // the whole sphere inside the region (the box)
    for (r, x) in &ps {
        assert!(x[0] - r >= -0.05 && x[0] + r <= 0.05, "{x:?}");
        assert!(x[2] - r >= 0.0 && x[2] + r <= 0.15, "{x:?}");
    }
    let vol: f64 = ps
        .iter()
        .map(|(r, _)| 4.0 / 3.0 * std::f64::consts::PI * r.powi(3))
        .sum();
    let frac = vol / 0.0015;
    // within one large particle of the target (LIGGGHTS inserts 338 here, fraction 0.251)
    assert!((frac - 0.25).abs() < 2.2e-6 / 0.0015, "{frac}");
    assert!((330..=345).contains(&ps.len()), "{}", ps.len());
    // no particle at step 0, all at step 1 (as LIGGGHTS)
    assert!(out.contains("INFO: Particle insertion ins: inserting every 0 steps"));
    let step0 = out
        .lines()
        .find(|l| l.split_whitespace().next() == Some("0"))
        .unwrap();
    assert_eq!(step0.split_whitespace().nth(1), Some("0"), "{out}");
}

#[test]
fn particles_in_region_counts_and_top_up() {
    // particles fall out of the upper region; every 400 steps from 400 on it is topped up to 40
    let body = format!(
        "region top block -0.05 0.05 -0.05 0.05 0.1 0.15
fix gravi all gravity 9.81 vector 0.0 0.0 -1.0
fix integr all nve/sphere
fix ins all insert/pack seed 32452867 distributiontemplate pdd1 insert_every 400 start 400 overlapcheck yes all_in yes vel constant 0 0 -3 region top particles_in_region 40
{DUMP}dump_modify d every 400
thermo 400
thermo_style custom step atoms f_ins[1] f_ins[2]
run 1600
"
    );
    let (dir, out) = run(&body, &[]);
    let dump = read_dump(&dir.path().join("dump.ins"));
    let counts = inserted(&out);
    assert_eq!(counts.len(), 4, "{out}");
    assert_eq!(counts[0], 40);
    let mut total = 0;
    for (k, n) in counts.iter().enumerate() {
        total += n;
        let step = 400 * (k + 1) as i64;
        let ps = rows(&dump[&step]);
        assert_eq!(ps.len(), total, "step {step}");
        // right after an insertion the region holds the target
        let in_top = ps
            .iter()
            .filter(|(_, x)| x[2] >= 0.1 && x[2] <= 0.15)
            .count();
        assert_eq!(in_top, 40, "step {step}");
        assert_no_overlaps(&ps);
    }
    // particles left the region in between, so later insertions added some
    assert!(counts[1..].iter().sum::<usize>() > 0, "{counts:?}");
    // f_ins[1] reports the total
    let last = out
        .lines()
        .find(|l| l.split_whitespace().next() == Some("1600"))
        .unwrap();
    let v: Vec<f64> = last
        .split_whitespace()
        .map(|t| t.parse().unwrap())
        .collect();
    assert_eq!(v[1] as usize, total);
    assert_eq!(v[2] as usize, total);
}

/// A short dynamic run with both insert fixes.
fn dynamic(seed: &str) -> String {
    format!(
        "region top block -0.04 0.04 -0.04 0.04 0.08 0.14
fix gravi all gravity 9.81 vector 0.0 0.0 -1.0
fix integr all nve/sphere
fix ins all insert/pack seed {seed} distributiontemplate pdd1 insert_every once overlapcheck yes all_in yes vel uniform 0 0 -0.5 0.1 0.1 0.1 region reg volumefraction_region 0.15
fix ins2 all insert/rate/region seed 49979687 distributiontemplate pdd1 nparticles 60 particlerate 20000 insert_every 100 overlapcheck yes vel gaussian 0 0 -1 0.1 0.1 0.1 region top
{DUMP}dump_modify d every 100
run 600
"
    )
}

#[test]
fn same_seed_same_particles_for_any_thread_count() {
    let body = dynamic("32452867");
    let (a, _) = run(&body, &["-threads", "1"]);
    let (b, _) = run(&body, &["-threads", "2"]);
    let (c, _) = run(&body, &["-threads", "1"]);
    let da = std::fs::read(a.path().join("dump.ins")).unwrap();
    assert!(da.len() > 10_000);
    assert!(
        da == std::fs::read(b.path().join("dump.ins")).unwrap(),
        "1 and 2 threads differ"
    );
    assert!(
        da == std::fs::read(c.path().join("dump.ins")).unwrap(),
        "two runs differ"
    );
    // another seed of insert/pack gives its particles other positions (insert/rate/region
    // keeps its seed, so most of its particles keep theirs, as in LIGGGHTS)
    let (d, _) = run(&dynamic("49979693"), &[]);
    let first = |dir: &Path| rows(&read_dump(&dir.join("dump.ins"))[&100]);
    let (pa, pd) = (first(a.path()), first(d.path()));
    let same = pa.iter().zip(&pd).filter(|(p, q)| p.1 == q.1).count();
    assert!(
        same <= 60 && same < pa.len() / 2,
        "seeds 32452867 and 49979693 placed {same} of {} particles at the same spot",
        pa.len()
    );
}

#[test]
fn mass_fractions_follow_the_weights() {
    // many particles without overlap check (fast); pts2 (r 0.008) must carry 70 % of the mass
    for (mode, tol) in [("exact", 0.003), ("uncorrelated", 0.02)] {
        let body = format!(
            "fix ins all insert/pack seed 32452867 distributiontemplate pdd1 insert_every once overlapcheck no random_distribute {mode} region reg particles_in_region 5000
run 1
{DUMP}run 0
"
        );
        let (dir, out) = run(&body, &[]);
        let ps = last_snapshot(dir.path());
        assert_eq!(ps.len(), 5000, "{out}");
        let m = |sel: &dyn Fn(f64) -> bool| -> f64 {
            ps.iter()
                .filter(|(r, _)| sel(*r))
                .map(|(r, _)| r.powi(3))
                .sum()
        };
        let big = m(&|r| r > 0.006);
        let all = m(&|_| true);
        let frac = big / all;
        // 3 sigma of the number of big ones is about 0.02 in mass fraction for 5000 particles
        assert!((frac - 0.7).abs() < tol, "{mode}: mass fraction {frac}");
        // the printed table
        assert!(
            out.contains("    pts1: d=1.000000e-02 (max. bounding sphere) number%=63.708005%"),
            "{out}"
        );
    }
}

#[test]
fn rate_region_inserts_at_the_rate() {
    // 6172.5 particles/s every 200 steps of 1e-5 s: 12.345 per insertion
    let body = "region top block -0.05 0.05 -0.05 0.05 0.1 0.15
fix gravi all gravity 9.81 vector 0.0 0.0 -1.0
fix integr all nve/sphere
fix ins all insert/rate/region seed 32452867 distributiontemplate pdd1 nparticles INF particlerate 6172.5 insert_every 200 overlapcheck yes all_in yes vel constant 0 0 -5 region top
thermo 200
thermo_style custom step atoms f_ins[1]
run 4000
";
    let (_dir, out) = run(body, &[]);
    let counts = inserted(&out);
    // insertions at steps 1, 201, ..., 3801
    assert_eq!(counts.len(), 20, "{out}");
    assert!(!out.contains("WARNING"), "{out}");
    assert!(counts.iter().all(|&n| n == 12 || n == 13), "{counts:?}");
    let mut total = 0.0;
    for (k, n) in counts.iter().enumerate() {
        total += *n as f64;
        let expect = 12.345 * (k + 1) as f64;
        // floor(x + u) per insertion: the running total stays within a few sigma
        let sigma = (0.345 * 0.655 * (k + 1) as f64).sqrt();
        assert!(
            (total - expect).abs() <= 4.0 * sigma + 1.0,
            "after {k}: {total}"
        );
    }
    assert!(out.contains(
        "INFO: Particle insertion ins: 12.345000 particles every 200 steps - particle rate 6172.500000"
    ));
    // a finite total: nparticles 50 at 12.345 per insertion is done after 4 or 5 insertions
    let body = body
        .replace("nparticles INF", "nparticles 50")
        .replace("run 4000", "run 2000");
    let (_dir, out) = run(&body, &[]);
    let counts = inserted(&out);
    assert_eq!(counts.iter().sum::<usize>(), 50, "{out}");
    assert!((4..=5).contains(&counts.len()), "{counts:?}");
    assert!(out.contains("      50 particles (mass"), "{out}");
}

#[test]
fn bad_input_points_at_the_word() {
    // (fix line, expected message part, word the caret must be under)
    let cases = [
        (
            "fix ins all insert/pack seed 32452867 distributiontemplate pddx insert_every once region reg volumefraction_region 0.3",
            "'pddx' is not the ID of a fix particledistribution/discrete",
            "pddx",
        ),
        (
            "fix pdd2 all particledistribution/discrete 15485863 2 pts1 0.5 ptsx 0.5",
            "'ptsx' is not the ID of a fix particletemplate/sphere",
            "ptsx",
        ),
        (
            "fix pdd2 all particledistribution/discrete 15485863 2 pts1 -0.5 pts2 1.5",
            "must be positive",
            "-0.5",
        ),
        (
            "fix ins all insert/pack seed 32452867 distributiontemplate pdd1 insert_every once region reg volumefraction_region 1.5",
            "volumefraction_region must be between 0 and 1",
            "1.5",
        ),
        (
            "fix ins all insert/pack seed 32452867 distributiontemplate pdd1 insert_every once all_in yes region reg particles_in_region 100000",
            "cannot hold the requested particles",
            "100000",
        ),
        (
            "fix ins all insert/pack seed 32452867 distributiontemplate pdd1 insert_every once region reg volumefraction_region 0.3 colour red",
            "unknown fix insert/pack keyword 'colour'",
            "colour",
        ),
        // a count no memory can hold is an error before anything is sized by it (it
        // aborted the process: "memory allocation of 893353197568 bytes failed")
        (
            "fix pdd2 all particledistribution/discrete 15485863 2147483648 pts1 0.3 pts2 0.7",
            "2147483648 templates declared, but 2 template and weight pair(s) follow",
            "2147483648",
        ),
        (
            "fix ins all insert/pack seed 32452867 distributiontemplate pdd1 insert_every once overlapcheck no region reg particles_in_region 2000000000",
            "2000000000 particles need at least",
            "2000000000",
        ),
        (
            "fix ins all insert/pack seed 32452867 distributiontemplate pdd1 insert_every once overlapcheck no region reg particles_in_region 5000000000",
            "more than granroast can hold",
            "5000000000",
        ),
        // all_in no: the region's bounding box, grown by the largest radius (it hung,
        // trying to place ten million spheres a step)
        (
            "fix ins all insert/rate/region seed 32452867 distributiontemplate pdd1 nparticles INF particlerate 1e12 insert_every 1 region reg",
            "cannot hold one batch",
            "1e12",
        ),
        (
            "region far block 1 2 1 2 1 2 units box\nfix ins all insert/pack seed 32452867 distributiontemplate pdd1 insert_every once region far particles_in_region 10",
            "region far lies outside the simulation box: its x runs from 1 to 2",
            "far",
        ),
        (
            "fix ins all insert/pack seed 32452867 distributiontemplate pdd1 insert_every once region reg particles_in_region 10 set_property Temp -5",
            "set_property: Temp must be >= 0 K, found -5",
            "-5",
        ),
    ];
    for (lines, msg, word) in cases {
        // the case's last line is the one at fault
        let (before, line) = lines.rsplit_once('\n').unwrap_or(("", lines));
        let before = if before.is_empty() {
            String::new()
        } else {
            format!("{before}\n")
        };
        let nsetup = SETUP.lines().count() + before.lines().count();
        let dir = tempfile::tempdir().unwrap();
        std::fs::write(dir.path().join("in.t"), format!("{SETUP}{before}{line}\n")).unwrap();
        let out = granroast(dir.path(), &["-in", "in.t", "-log", "none"]);
        assert!(!out.status.success(), "{line}");
        let text = format!(
            "{}{}",
            String::from_utf8_lossy(&out.stdout),
            String::from_utf8_lossy(&out.stderr)
        );
        let col = line.find(&format!(" {word}")).unwrap() + 2;
        let at = format!("ERROR: in.t:{}:{col}: ", nsetup + 1);
        assert!(text.contains(&at), "{line}: expected {at} in\n{text}");
        assert!(text.contains(msg), "{line}: expected '{msg}' in\n{text}");
    }
}

/// The insert fix line of the checks below: ten particles of `pdd1`, once.
const INS_ONCE: &str = "fix ins all insert/pack seed 32452867 distributiontemplate pdd1 insert_every once region reg particles_in_region 10";

/// An insert fix line with particles left to insert after its first step.
const INS_RATE: &str = "fix ins all insert/rate/region seed 32452867 distributiontemplate pdd1 nparticles 100 particlerate 1000 insert_every 1000 region reg";

/// Radii of the particles a script inserted (from `dump.ins`'s last snapshot), sorted.
fn radii(dir: &Path) -> Vec<f64> {
    let mut r: Vec<f64> = last_snapshot(dir).iter().map(|p| p.0).collect();
    r.sort_by(f64::total_cmp);
    r.dedup();
    r
}

#[test]
fn a_template_or_distribution_defined_again_is_an_error_where_it_changes_the_particles() {
    // (lines after SETUP, the line at fault as an index into them, the word, the message)
    let pts1_new = "fix pts1 all particletemplate/sphere 15485863 atom_type 1 density constant 2500 radius constant 0.006";
    let pdd1_new = "fix pdd1 all particledistribution/discrete 32452843 2 pts1 0.5 pts2 0.5";
    let cases = [
        // the distribution the insert fix copies still holds the earlier pts1
        (
            vec![pts1_new, INS_ONCE, "run 1"],
            1,
            "pdd1",
            "distribution pdd1 (in.t:21) holds template pts1 as in.t:19 defined it, but in.t:22 defined pts1 again",
        ),
        // the insert fix has particles left to insert from the earlier definitions
        (
            vec![INS_ONCE, pts1_new, "run 1"],
            1,
            "pts1",
            "fix pts1 is defined again here with other values, but fix ins (in.t:22) inserts distribution pdd1 (in.t:21), made from the earlier pts1 (in.t:19)",
        ),
        (
            vec![INS_ONCE, pdd1_new, "run 1"],
            1,
            "pdd1",
            "fix pdd1 is defined again here with other values, but fix ins (in.t:22) copied the earlier pdd1 (in.t:21)",
        ),
        (
            vec![INS_RATE, pdd1_new, "run 1"],
            1,
            "pdd1",
            "fix pdd1 is defined again here with other values, but fix ins (in.t:22) copied the earlier pdd1 (in.t:21)",
        ),
    ];
    let nsetup = SETUP.lines().count();
    check_all_at_once(&cases, |(lines, bad, word, msg)| {
        let dir = tempfile::tempdir().unwrap();
        std::fs::write(
            dir.path().join("in.t"),
            format!("{SETUP}{}\n", lines.join("\n")),
        )
        .unwrap();
        let out = granroast(dir.path(), &["-in", "in.t", "-log", "none"]);
        let text = lines[*bad];
        let mark = Mark {
            file: "in.t".into(),
            line: nsetup + bad + 1,
            col: text.find(&format!(" {word} ")).unwrap() + 2,
            word: word.to_string(),
            text: text.to_string(),
        };
        error_problem(&out, &mark, msg)
    });
}

#[test]
fn a_template_defined_again_is_fine_where_it_changes_nothing() {
    let pts1_same = "fix pts1 all particletemplate/sphere 15485863 atom_type 1 density constant 2500 radius constant 0.005";
    let pts1_new = "fix pts1 all particletemplate/sphere 15485863 atom_type 1 density constant 2500 radius constant 0.006";
    // the same values again, or another seed for a constant radius (nothing is drawn)
    let (dir, _) = run(&format!("{pts1_same}\n{INS_ONCE}\n{DUMP}run 1\n"), &[]);
    assert_eq!(radii(dir.path()), [0.005, 0.008]);
    let pts1_seed = pts1_same.replace("15485863", "15485917");
    let (dir, _) = run(&format!("{pts1_seed}\n{INS_ONCE}\n{DUMP}run 1\n"), &[]);
    assert_eq!(radii(dir.path()), [0.005, 0.008]);
    // the templates and the distribution removed: the insert fix inserts its copy
    let (dir, _) = run(
        &format!("{INS_ONCE}\nunfix pdd1\nunfix pts1\n{DUMP}run 1\n"),
        &[],
    );
    assert_eq!(radii(dir.path()), [0.005, 0.008]);
    // the first insert fix is done inserting: new definitions for a second one
    let (dir, out) = run(
        &format!(
            "{INS_ONCE}\nrun 1\n{pts1_new}\nfix pdd1 all particledistribution/discrete 32452843 1 pts1 1.0\n\
             fix ins2 all insert/pack seed 32452879 distributiontemplate pdd1 insert_every once region reg particles_in_region 20\n\
             {DUMP}run 1\n"
        ),
        &[],
    );
    assert_eq!(radii(dir.path()), [0.005, 0.006, 0.008], "{out}");
}
