//! `thermo_log FILE` against LIGGGHTS 3.8.0 (tests/data/liggghts/thermo_log): each run's
//! thermo header and rows in the file, a second file, `none`, the same file again
//! (emptied), `thermo_style` and `thermo_modify` between runs.

mod common;
use common::*;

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
            assert!(
                same_line(x, y, 1e-12),
                "{f}: LIGGGHTS '{x}', granroast '{y}'"
            );
        }
    }
    // the headers follow thermo_style, the widths thermo_modify; c.txt was emptied again
    assert_eq!(want[0].matches("Atoms").count(), 2);
    assert!(want[1].contains("0.0007288131063953318"));
    assert_eq!(want[2].lines().count(), 3);
}
