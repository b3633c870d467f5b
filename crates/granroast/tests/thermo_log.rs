//! `thermo_log FILE` against LIGGGHTS 3.8.0 (tests/data/liggghts/thermo_log): each run's
//! thermo header and rows in the file, a second file, `none`, the same file again
//! (emptied), `thermo_style` and `thermo_modify` between runs.

mod common;
use common::*;

/// Whether two lines are the same: the same words, numbers within 1e-12 relative (the
/// kinetic energy is summed in another order than LIGGGHTS', so its last digit may differ).
fn same_line(a: &str, b: &str) -> bool {
    let (wa, wb): (Vec<&str>, Vec<&str>) = (
        a.split_whitespace().collect(),
        b.split_whitespace().collect(),
    );
    wa.len() == wb.len()
        && wa
            .iter()
            .zip(&wb)
            .all(|(x, y)| match (x.parse::<f64>(), y.parse::<f64>()) {
                (Ok(u), Ok(v)) => (u - v).abs() <= 1e-12 * u.abs().max(v.abs()),
                _ => x == y,
            })
}

#[test]
fn the_files_hold_what_liggghts_writes() {
    let dir = copy_case("liggghts/thermo_log");
    let read = |name: &str| std::fs::read_to_string(dir.path().join(name)).unwrap();
    let names = ["a.txt", "b.txt", "c.txt"];
    let want: Vec<String> = names.iter().map(|f| read(f)).collect();
    for f in names {
        std::fs::remove_file(dir.path().join(f)).unwrap();
    }
    granroast_ok(dir.path(), &["-in", "in.liggghts", "-log", "none"]);
    for (f, want) in names.iter().zip(&want) {
        let got = read(f);
        let (a, b): (Vec<&str>, Vec<&str>) = (want.lines().collect(), got.lines().collect());
        assert_eq!(a.len(), b.len(), "{f}: LIGGGHTS\n{want}\ngranroast\n{got}");
        for (x, y) in a.iter().zip(&b) {
            assert!(same_line(x, y), "{f}: LIGGGHTS '{x}', granroast '{y}'");
        }
    }
    // the headers follow thermo_style, the widths thermo_modify; c.txt was emptied again
    assert_eq!(want[0].matches("Atoms").count(), 2);
    assert!(want[1].contains("0.0007288131063953318"));
    assert_eq!(want[2].lines().count(), 3);
}
