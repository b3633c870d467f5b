//! What `fix massflow/mesh` writes for each particle it counts (`file`/`append`,
//! `screen yes`), in LIGGGHTS 3.8.0's format (`FixMassflowMesh::post_integrate`):
//!
//! * the file starts with the header `# ID[ time ] diameter x y z u v w  (ex ey ez,
//!   color)`; each counted particle adds the line `ID[  T ] d x y z vx vy vz[    ex ey ez ]
//!   [    c ]`, every number `%4.4g` (`T = dt × step`, with `writeTime`; `d` the diameter;
//!   `ex ey ez` when a per-particle vector `ex` exists, `c` with `%4.0g` when a
//!   per-particle value `color` does);
//! * the screen gets ` ID d x y z vx vy vz ` (`%4.4g` each).

use crate::output::cformat::{format_one, Arg};
use crate::particles::Particles;

/// `%4.4g` (or another conversion) of `v`.
fn g(fmt: &str, v: f64) -> String {
    format_one(fmt, Arg::Float(v)).unwrap_or_else(|_| v.to_string())
}

/// The file's first line.
pub fn header(write_time: bool) -> String {
    let time = if write_time { " time " } else { "" };
    format!("# ID{time} diameter x y z u v w  (ex ey ez, color)\n")
}

/// The seven numbers of particle `i`: diameter, position, velocity.
fn numbers(p: &Particles, i: usize) -> [f64; 7] {
    let (x, v) = (p.x[i], p.v[i]);
    [2.0 * p.radius[i], x[0], x[1], x[2], v[0], v[1], v[2]]
}

/// The file's line for particle `i` (`time`: `dt × step` with `writeTime`).
pub fn file_line(p: &Particles, i: usize, time: Option<f64>) -> String {
    let mut s = p.tag[i].to_string();
    if let Some(t) = time {
        s.push_str(&format!("  {} ", g("%4.4g", t)));
    }
    for v in numbers(p, i) {
        s.push(' ');
        s.push_str(&g("%4.4g", v));
    }
    if let Some(col) = p.find("ex").filter(|&c| p.column(c).spec.width == 3) {
        let e = &p.values(col)[3 * i..3 * i + 3];
        s.push_str(&format!(
            "    {} {} {} ",
            g("%4.4g", e[0]),
            g("%4.4g", e[1]),
            g("%4.4g", e[2])
        ));
    }
    if let Some(col) = p.find("color").filter(|&c| p.column(c).spec.width == 1) {
        s.push_str(&format!("    {} ", g("%4.0g", p.values(col)[i])));
    }
    s.push('\n');
    s
}

/// The screen's line for particle `i`.
pub fn screen_line(p: &Particles, i: usize) -> String {
    let mut s = format!(" {}", p.tag[i]);
    for v in numbers(p, i) {
        s.push(' ');
        s.push_str(&g("%4.4g", v));
    }
    s.push(' ');
    s
}
