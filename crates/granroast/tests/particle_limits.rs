//! `hard_particles` and `soft_particles`: LIGGGHTS 3.8.0's bounds on Young's modulus
//! (5e6-1e9 in si units, 5e7-1e10 in cgs) and the commands that lift them, against
//! LIGGGHTS (tests/data/liggghts/particle_limits: steel-like spheres with `hard_particles
//! yes`, rubber-like ones with `soft_particles yes`, colliding with each other and a floor).

mod common;

use common::{check_all_at_once, compare_dumps, copy_case, error_problem, granroast_ok, marked};

#[test]
fn hard_and_soft_spheres_collide_as_in_liggghts() {
    for case in ["hard", "soft"] {
        for threads in ["1", "2"] {
            let dir = copy_case("liggghts/particle_limits");
            let d = dir.path();
            let ours = format!("dump.granroast.{case}");
            let script = std::fs::read_to_string(d.join(format!("in.{case}"))).unwrap();
            let script = script.replace(&format!("dump.{case} "), &format!("{ours} "));
            std::fs::write(d.join("in.x"), script).unwrap();
            granroast_ok(d, &["-in", "in.x", "-log", "none", "-threads", threads]);
            let reference = d.join(format!("dump.{case}"));
            compare_dumps(&reference, &d.join(&ours), 0.0, None, &[], 0.0);
        }
    }
}

/// The reference case's script with its line of the command replaced by `first`, and the
/// replacements of `edit` (`from => to`, separated by ` ;; `) made; what is wrong with the
/// error it stops with, if anything.
fn bounded(case: &(&str, &str, &str, &str)) -> Option<String> {
    let (name, first, edit, msg) = *case;
    let dir = copy_case("liggghts/particle_limits");
    let d = dir.path();
    let script = std::fs::read_to_string(d.join(format!("in.{name}"))).unwrap();
    let mut lines: Vec<String> = script.lines().map(str::to_string).collect();
    let cmd = lines
        .iter()
        .position(|l| l.ends_with("_particles yes"))
        .unwrap();
    lines[cmd] = first.to_string();
    let mut text = lines.join("\n") + "\n";
    for one in edit.split(" ;; ").filter(|e| !e.is_empty()) {
        let (from, to) = one.split_once(" => ").expect("from => to");
        assert!(text.contains(from), "{from}");
        text = text.replace(from, to);
    }
    let (mark, text) = marked("in.x", &text);
    std::fs::write(d.join("in.x"), text).unwrap();
    let out = common::granroast(d, &["-in", "in.x", "-log", "none", "-screen", "none"]);
    error_problem(&out, &mark, msg).map(|p| format!("{name} / {first} / {edit}: {p}"))
}

#[test]
fn moduli_out_of_bounds_are_refused_without_the_command() {
    const ABOVE: &str = "youngsModulus 2e11 of type 1 is above 1e9, LIGGGHTS' bound for units si (stiffer particles need a much smaller time step): add 'hard_particles yes' to allow it";
    const BELOW: &str = "youngsModulus 3e5 of type 2 is below 5e6, LIGGGHTS' bound for units si (softer particles overlap deeply): add 'soft_particles yes' to allow it";
    const CASES: &[(&str, &str, &str, &str)] = &[
        ("hard", "# none", "peratomtype 2e11 => peratomtype ⟦2e11⟧", ABOVE),
        // `no` keeps the bound, as in LIGGGHTS 3.8.0, also after a `yes`
        ("hard", "hard_particles no", "peratomtype 2e11 => peratomtype ⟦2e11⟧", ABOVE),
        ("hard", "hard_particles yes\nhard_particles no", "peratomtype 2e11 => peratomtype ⟦2e11⟧", ABOVE),
        // soft_particles does not lift the upper bound
        ("hard", "soft_particles yes", "peratomtype 2e11 => peratomtype ⟦2e11⟧", ABOVE),
        ("soft", "# none", "peratomtype 1e5 3e5 => peratomtype 5e6 ⟦3e5⟧", BELOW),
        ("soft", "hard_particles yes", "peratomtype 1e5 3e5 => peratomtype 5e6 ⟦3e5⟧", BELOW),
        // the floor alone (no pair style) is checked too, naming the wall fix
        (
            "hard",
            "# none",
            "pair_style gran model hertz tangential history => # no pair ;; pair_coeff * * => # ;; peratomtype 2e11 => peratomtype ⟦2e11⟧",
            "fix floor wall/gran: youngsModulus 2e11 of type 1 is above 1e9",
        ),
        // cgs: the bounds are ten times larger
        (
            "soft",
            "# none",
            "units si => units cgs ;; peratomtype 1e5 3e5 => peratomtype 5e7 ⟦5e6⟧",
            "youngsModulus 5e6 of type 2 is below 5e7, LIGGGHTS' bound for units cgs",
        ),
        ("hard", "hard_particles ⟦maybe⟧", "", "hard_particles setting"),
        ("hard", "hard_particles ⟦⟧", "", "missing argument"),
        ("soft", "soft_particles yes ⟦more⟧", "", "unexpected extra argument 'more'"),
    ];
    check_all_at_once(CASES, bounded);
}
