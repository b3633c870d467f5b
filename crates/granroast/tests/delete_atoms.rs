//! `delete_atoms`: the particles are removed, and with `compress yes` (the
//! default, as LIGGGHTS) the remaining ones get the IDs 1..N in their old order.

mod common;
use common::*;

fn ids_after(keyword: &str) -> Vec<i64> {
    let dir = copy_case("liggghts/settle");
    let script = format!(
        "atom_style granular\nboundary f f f\nunits si\nread_data data.settle\n\
         region low block INF INF INF INF INF 0.01 units box\n\
         delete_atoms region low {keyword}\n\
         write_dump all custom dump.ids id z modify sort id\n"
    );
    std::fs::write(dir.path().join("in.d"), script).unwrap();
    granroast_ok(
        dir.path(),
        &["-in", "in.d", "-log", "none", "-screen", "none"],
    );
    let d = read_dump(&dir.path().join("dump.ids"));
    let snap = d.values().next().unwrap();
    assert!(
        snap.rows.iter().all(|r| r[1] >= 0.01),
        "particles below z = 0.01 remain"
    );
    snap.rows.iter().map(|r| r[0] as i64).collect()
}

#[test]
fn compress_renumbers_ids() {
    let kept = ids_after("compress no");
    assert!(kept.len() > 10 && kept.len() < 384);
    assert!(kept.windows(2).all(|w| w[0] < w[1]));
    assert!(
        kept.iter().enumerate().any(|(k, &id)| id != k as i64 + 1),
        "some IDs must have gone"
    );
    let compressed = ids_after("");
    let expect: Vec<i64> = (1..=kept.len() as i64).collect();
    assert_eq!(compressed, expect);
}
