//! `fix print` against LIGGGHTS 3.8.0 (tests/data/liggghts/fix_print): the steps it
//! prints on (not in a run's set-up), the order of its lines among the thermo rows and
//! among several print fixes, `$x`/`${name}`/`$(formula)` substituted when printed,
//! `file`, `append`, `title`, `screen no`, `unfix`, and thermo's `time` to the bit.

mod common;
use common::*;

/// The lines of `got` must be those of `want`, in order.
fn assert_same_lines(what: &str, want: &[&str], got: &[&str]) {
    assert_eq!(
        want.len(),
        got.len(),
        "{what}: LIGGGHTS {want:#?}\ngranroast {got:#?}"
    );
    for (a, b) in want.iter().zip(got) {
        assert!(
            same_line(a, b, 1e-12),
            "{what}: LIGGGHTS '{a}', granroast '{b}'"
        );
    }
}

/// The fix print lines (`P1 ...`, `P3_0`, ...) and thermo rows (numbers only) of a log
/// or screen, in order.
fn printed(text: &str) -> Vec<&str> {
    text.lines()
        .filter(|l| {
            let print_line = l.starts_with('P') && l[1..].starts_with(|c: char| c.is_ascii_digit());
            let thermo_row =
                l.starts_with(' ') && l.split_whitespace().all(|w| w.parse::<f64>().is_ok());
            print_line || thermo_row
        })
        .collect()
}

#[test]
fn prints_what_liggghts_prints_where_it_prints_it() {
    let dir = copy_case("liggghts/fix_print");
    let read = |name: &str| std::fs::read_to_string(dir.path().join(name)).unwrap();
    let want_log = read("log.fix_print");
    let want: Vec<(&str, String)> = ["print1.txt", "print2.txt", "print4.txt"]
        .into_iter()
        .map(|f| (f, read(f)))
        .collect();
    // as before the LIGGGHTS run: print2.txt (append) held one line, the others did not exist
    std::fs::write(dir.path().join("print2.txt"), "first line\n").unwrap();
    for f in ["print1.txt", "print4.txt"] {
        std::fs::remove_file(dir.path().join(f)).unwrap();
    }
    let out = granroast_ok(dir.path(), &["-in", "in.liggghts", "-log", "none"]);
    let (want_rows, got_rows) = (printed(&want_log), printed(&out));
    assert!(want_rows.len() > 20, "{want_rows:?}");
    assert_same_lines("screen", &want_rows, &got_rows);
    // screen no: p2's lines are in its file only
    assert!(!out.contains("P2"));
    for (f, text) in &want {
        let got = read(f);
        let (a, b): (Vec<&str>, Vec<&str>) = (text.lines().collect(), got.lines().collect());
        assert_same_lines(f, &a, &b);
    }
    // the time in p1's lines is LIGGGHTS's to the bit
    let times = |t: &str| -> Vec<String> {
        t.lines()
            .filter_map(|l| l.split_once(" t ").map(|(_, t)| t.to_string()))
            .collect()
    };
    let (a, b) = (times(&want[0].1), times(&read("print1.txt")));
    assert_eq!(a.len(), 6);
    assert_eq!(a, b);
}

/// Thermo's `time` (and a variable of it) across `timestep` changes, `reset_timestep`
/// (which makes the time jump, or start again at 0 where it would turn negative) and
/// runs with and without `pre no`: the same bits as LIGGGHTS
/// (tests/data/liggghts/time_origin).
#[test]
fn time_is_counted_as_liggghts_counts_it() {
    let dir = copy_case("liggghts/time_origin");
    let want = std::fs::read_to_string(dir.path().join("log.time_origin")).unwrap();
    let out = granroast_ok(dir.path(), &["-in", "in.liggghts", "-log", "none"]);
    let (a, b) = (printed(&want), printed(&out));
    assert_eq!(a.len(), 44, "{a:#?}");
    assert_eq!(a, b);
    // the time went back at a reset_timestep and jumped at another
    assert!(a.iter().any(|l| l.trim() == "8 0 0"));
    assert!(a.iter().any(|l| l.starts_with("     100 0.00349")));
}
