//! `fix ID group move STYLE args [units box|lattice]`: prescribed motion of a group of
//! particles, as LIGGGHTS 3.8.0 (`FixMove`) does it: a stirrer or a piston made of
//! spheres, a plate of glued beans, a probe pushed through a bed. The fix is the group's
//! integrator (give the group no nve/sphere).
//!
//! Each particle keeps its position `X0` when the fix was defined (unwrapped through its
//! image flags; the fix's per-particle array `f_ID[1..3]`). At the start of step `n`, with
//! `t = (n − n0)·dt` since the step `n0` the fix was defined, `ω = 2π/period`:
//!
//! ```text
//! linear Vx Vy Vz:                  x = X0 + V t,             v = V
//! wiggle Ax Ay Az period:           x = X0 + A sin(ω t),      v = A ω cos(ω t)
//! rotate Px Py Pz Rx Ry Rz period:  r̂ = R/|R|, D = X0 − P, C = (D·r̂) r̂, A = D − C,
//!                                   B = r̂ × A, d = A cos(ω t) + B sin(ω t),
//!                                   x = P + C + d,  v = ω r̂ × d,  omega = ω r̂
//! variable v_dx v_dy v_dz v_vx v_vy v_vz (equal-style):
//!                                   x = X0 + dx (and v = vx if given), or
//!                                   v = vx, x += dt v (velocity only)
//! ```
//!
//! A component given as `NULL` (and, for `variable`, one with neither variable) moves
//! with the forces like nve: `v += (dt/2) f/m`, `x += dt v` at the start of the step and
//! `v += (dt/2) f/m` at its end; rotation is not integrated (only `rotate` sets omega).
//! The new position is then moved by whole periods of a periodic box to within half a
//! period of the old one (LAMMPS' `remap_near`), so that the particle is wrapped only at
//! the next neighbor build.
//!
//! Particles that join the group's fix later (inserted) take as `X0` their position
//! backed up by the motion to the fix's definition, as LIGGGHTS does when it creates
//! them (the rotate style backs up the wrapped position, as LIGGGHTS' does).

use super::{Fix, FixHeader, Hooks, PerParticle};
use crate::error::{InputError, Result};
use crate::particles::PropId;
use crate::script::{Args, Word};
use crate::world::World;
use std::f64::consts::PI;

/// The motion of the group.
#[derive(Clone, Debug, PartialEq)]
enum Style {
    /// Velocities per component (None: `NULL`).
    Linear([Option<f64>; 3]),
    /// Amplitudes per component and `ω`.
    Wiggle([Option<f64>; 3], f64),
    /// Point, unit axis, `ω`.
    Rotate([f64; 3], [f64; 3], f64),
    /// Displacement and velocity variables per component (indices into the fix's variable
    /// list).
    Variable([Option<usize>; 3], [Option<usize>; 3]),
}

/// Prescribed motion of particles.
pub struct MoveParticles {
    header: FixHeader,
    style: Style,
    /// The variables of the `variable` style (names without `v_`), and their values at
    /// this step.
    variables: Vec<String>,
    values: Vec<f64>,
    /// The column of original positions (3 per particle; NaN until a new particle's is
    /// set).
    col: PropId,
    /// The step the fix was defined at.
    time_origin: i64,
}

/// Parse the fix line (args after the style name) and note the group's positions.
pub fn create(w: &mut World, header: FixHeader, args: &mut Args) -> Result<Box<dyn Fix>> {
    let which = args.choice(
        "fix move style",
        &["linear", "wiggle", "rotate", "variable"],
    )?;
    let mut variables = Vec::new();
    let style = match which {
        "linear" => Style::Linear(three_or_null(args, "V")?),
        "wiggle" => {
            let a = three_or_null(args, "A")?;
            let period = period(args)?;
            Style::Wiggle(a, 2.0 * PI / period)
        }
        "rotate" => {
            let mut point = [0.0; 3];
            for (d, c) in point.iter_mut().zip(["Px", "Py", "Pz"]) {
                *d = args.f64(&format!("{c} (a point on the axis)"))?;
            }
            let mut axis = [0.0; 3];
            for (d, c) in axis.iter_mut().zip(["Rx", "Ry", "Rz"]) {
                *d = args.f64(&format!("{c} (the rotation axis)"))?;
            }
            let len = (axis[0] * axis[0] + axis[1] * axis[1] + axis[2] * axis[2]).sqrt();
            if len == 0.0 {
                return Err(args.error_last(
                    "the rotation axis Rx Ry Rz is zero: give its direction (LIGGGHTS: Zero length rotation vector with fix move)",
                ));
            }
            let period = period(args)?;
            Style::Rotate(point, axis.map(|a| a / len), 2.0 * PI / period)
        }
        _ => {
            let mut pick = |what: &str| -> Result<[Option<usize>; 3]> {
                let mut out = [None; 3];
                for (o, c) in out.iter_mut().zip(["x", "y", "z"]) {
                    let word = args.word(&format!("{what}{c} variable (v_name or NULL)"))?;
                    *o = variable_name(word, &mut variables)?;
                }
                Ok(out)
            };
            let displace = pick("d")?;
            let velocity = pick("v")?;
            Style::Variable(displace, velocity)
        }
    };
    let mut lattice = false;
    while args.peek().is_some() {
        let k = args.choice("fix move keyword", &["units"])?;
        debug_assert_eq!(k, "units");
        lattice = args.choice("units", &["box", "lattice"])? == "lattice";
    }
    let style = if lattice {
        let s = w.lattice.spacing;
        match style {
            Style::Linear(v) => Style::Linear([0, 1, 2].map(|d| v[d].map(|x| x * s[d]))),
            Style::Wiggle(a, o) => Style::Wiggle([0, 1, 2].map(|d| a[d].map(|x| x * s[d])), o),
            Style::Rotate(p, r, o) => Style::Rotate([0, 1, 2].map(|d| p[d] * s[d]), r, o),
            v => v,
        }
    } else {
        style
    };
    let (col, fill) = header.position_column(w, format!("_move_{}", header.id));
    if fill {
        let lens = w.domain.bounds.as_ref().map_or([0.0; 3], |b| b.size());
        let p = &mut w.particles;
        let n = p.nlocal;
        for i in 0..n {
            let x0 = if p.mask[i] & header.group != 0 {
                p.unwrapped(i, lens)
            } else {
                [0.0; 3]
            };
            p.values_mut(col)[3 * i..3 * i + 3].copy_from_slice(&x0);
        }
    }
    let values = vec![0.0; variables.len()];
    Ok(Box::new(MoveParticles {
        header,
        style,
        variables,
        values,
        col,
        time_origin: w.step,
    }))
}

/// Three numbers or `NULL`s.
fn three_or_null(args: &mut Args, what: &str) -> Result<[Option<f64>; 3]> {
    let mut out = [None; 3];
    for (o, c) in out.iter_mut().zip(["x", "y", "z"]) {
        if args.eat("NULL") {
            continue;
        }
        *o = Some(args.f64(&format!("{what}{c} (a number or NULL)"))?);
    }
    Ok(out)
}

fn period(args: &mut Args) -> Result<f64> {
    args.f64_where("period", "positive", |p| p > 0.0)
}

/// `v_name` (its index in `names`, added once) or `NULL`.
fn variable_name(word: &Word, names: &mut Vec<String>) -> Result<Option<usize>> {
    if word.text == "NULL" {
        return Ok(None);
    }
    let Some(name) = word.text.strip_prefix("v_").filter(|n| !n.is_empty()) else {
        return Err(InputError::at(
            word.span.clone(),
            format!(
                "'{}': expected an equal-style variable v_name or NULL",
                word.text
            ),
        ));
    };
    Ok(Some(match names.iter().position(|n| n == name) {
        Some(k) => k,
        None => {
            names.push(name.to_string());
            names.len() - 1
        }
    }))
}

/// Move `x` by whole periods of the periodic dimensions to within half a period of
/// `old` (LAMMPS' `Domain::remap_near`: one jump when more than a period away, then
/// period by period).
fn remap_near(x: &mut [f64; 3], old: &[f64; 3], periodic: [bool; 3], period: [f64; 3]) {
    for d in 0..3 {
        if !periodic[d] {
            continue;
        }
        let (p, half) = (period[d], 0.5 * period[d]);
        if x[d] - old[d] > p {
            let n = ((x[d] - old[d]) / p) as i32;
            x[d] -= n as f64 * p;
        }
        while x[d] - old[d] > half {
            x[d] -= p;
        }
        if old[d] - x[d] > p {
            let n = ((old[d] - x[d]) / p) as i32;
            x[d] += n as f64 * p;
        }
        while old[d] - x[d] > half {
            x[d] += p;
        }
    }
}

impl MoveParticles {
    /// Which components move with the forces (nve-like) rather than as prescribed.
    fn free(&self) -> [bool; 3] {
        match &self.style {
            Style::Linear(v) => v.map(|c| c.is_none()),
            Style::Wiggle(a, _) => a.map(|c| c.is_none()),
            Style::Rotate(..) => [false; 3],
            Style::Variable(dx, vx) => [0, 1, 2].map(|d| dx[d].is_none() && vx[d].is_none()),
        }
    }

    /// The original position of a particle that has none yet: its position (wrapped, as
    /// LIGGGHTS takes it) backed up by the motion over `t`.
    fn back_up(&self, x: [f64; 3], unwrapped: [f64; 3], t: f64) -> [f64; 3] {
        let mut x0 = unwrapped;
        if t == 0.0 {
            // joined at the step the fix was defined: its position then
            return x0;
        }
        match &self.style {
            Style::Linear(v) => (0..3).for_each(|d| {
                if let Some(v) = v[d] {
                    x0[d] -= v * t;
                }
            }),
            Style::Wiggle(a, omega) => {
                let sine = (omega * t).sin();
                (0..3).for_each(|d| {
                    if let Some(a) = a[d] {
                        x0[d] -= a * sine;
                    }
                })
            }
            Style::Rotate(point, r, omega) => {
                let (sine, cosine) = ((-omega * t).sin(), (-omega * t).cos());
                x0 = rotated(x, point, r, sine, cosine).0;
            }
            Style::Variable(dx, _) => (0..3).for_each(|d| {
                if let Some(k) = dx[d] {
                    x0[d] -= self.values[k];
                }
            }),
        }
        x0
    }
}

/// The rotation of `x0` about the axis `r` through `point` by the angle whose sine and
/// cosine are given: the new position and the displacement `d` from the axis.
fn rotated(
    x0: [f64; 3],
    point: &[f64; 3],
    r: &[f64; 3],
    sine: f64,
    cosine: f64,
) -> ([f64; 3], [f64; 3]) {
    let d = [0, 1, 2].map(|k| x0[k] - point[k]);
    let ddotr = d[0] * r[0] + d[1] * r[1] + d[2] * r[2];
    let c = r.map(|x| ddotr * x);
    let a = [0, 1, 2].map(|k| d[k] - c[k]);
    let b = [
        r[1] * a[2] - r[2] * a[1],
        r[2] * a[0] - r[0] * a[2],
        r[0] * a[1] - r[1] * a[0],
    ];
    let disp = [0, 1, 2].map(|k| a[k] * cosine + b[k] * sine);
    ([0, 1, 2].map(|k| point[k] + c[k] + disp[k]), disp)
}

impl Fix for MoveParticles {
    fn header(&self) -> &FixHeader {
        &self.header
    }
    fn hooks(&self) -> Hooks {
        Hooks::INITIAL_INTEGRATE | Hooks::FINAL_INTEGRATE
    }
    fn initial_integrate_variables(&self) -> &[String] {
        &self.variables
    }
    fn initial_integrate_values(&mut self, values: Vec<f64>) {
        self.values = values;
    }
    fn initial_integrate(&mut self, w: &mut World) {
        let dt = w.dt;
        let dtf = 0.5 * dt;
        let t = (w.step - self.time_origin) as f64 * dt;
        let free = self.free();
        let (periodic, period) = match w.domain.bounds.as_ref() {
            Some(b) => ([0, 1, 2].map(|d| w.domain.periodic(d)), b.size()),
            None => ([false; 3], [0.0; 3]),
        };
        let (sine, cosine) = match &self.style {
            Style::Wiggle(_, o) | Style::Rotate(_, _, o) => ((o * t).sin(), (o * t).cos()),
            _ => (0.0, 0.0),
        };
        // a particle's original position, set when it joined (at the step before this)
        let t_before = (w.step - 1 - self.time_origin) as f64 * dt;
        let group = self.header.group;
        let n = w.particles.nlocal;
        for i in 0..n {
            if w.particles.mask[i] & group == 0 {
                continue;
            }
            let p = &w.particles;
            let mut x0 = [0, 1, 2].map(|d| p.values(self.col)[3 * i + d]);
            if x0[0].is_nan() {
                let unwrapped = p.unwrapped(i, period);
                x0 = self.back_up(p.x[i], unwrapped, t_before);
                w.particles.values_mut(self.col)[3 * i..3 * i + 3].copy_from_slice(&x0);
            }
            let p = &mut w.particles;
            let old = p.x[i];
            let (mut x, mut v) = (p.x[i], p.v[i]);
            let dtfm = dtf / p.rmass[i];
            let f = p.f[i];
            for d in 0..3 {
                if free[d] {
                    v[d] += dtfm * f[d];
                    x[d] += dt * v[d];
                }
            }
            match &self.style {
                Style::Linear(vel) => (0..3).for_each(|d| {
                    if let Some(vd) = vel[d] {
                        v[d] = vd;
                        x[d] = x0[d] + vd * t;
                    }
                }),
                Style::Wiggle(a, omega) => (0..3).for_each(|d| {
                    if let Some(ad) = a[d] {
                        v[d] = ad * omega * cosine;
                        x[d] = x0[d] + ad * sine;
                    }
                }),
                Style::Rotate(point, r, omega) => {
                    let (pos, disp) = rotated(x0, point, r, sine, cosine);
                    x = pos;
                    v = [
                        omega * (r[1] * disp[2] - r[2] * disp[1]),
                        omega * (r[2] * disp[0] - r[0] * disp[2]),
                        omega * (r[0] * disp[1] - r[1] * disp[0]),
                    ];
                    p.omega[i] = r.map(|c| omega * c);
                }
                Style::Variable(dx, vx) => (0..3).for_each(|d| {
                    if let Some(k) = vx[d] {
                        v[d] = self.values[k];
                    }
                    match dx[d] {
                        Some(k) => x[d] = x0[d] + self.values[k],
                        None if vx[d].is_some() => x[d] += dt * v[d],
                        None => {}
                    }
                }),
            }
            remap_near(&mut x, &old, periodic, period);
            p.x[i] = x;
            p.v[i] = v;
        }
    }
    fn final_integrate(&mut self, w: &mut World) {
        let free = self.free();
        if !free.iter().any(|&f| f) {
            return;
        }
        let dtf = 0.5 * w.dt;
        let p = &mut w.particles;
        for i in 0..p.nlocal {
            if p.mask[i] & self.header.group == 0 {
                continue;
            }
            let dtfm = dtf / p.rmass[i];
            for d in 0..3 {
                if free[d] {
                    p.v[i][d] += dtfm * p.f[i][d];
                }
            }
        }
    }
    fn per_particle(&self) -> Option<PerParticle> {
        Some(PerParticle::Column(self.col, 3))
    }
    fn restart_state(&self, _w: &World) -> Option<Vec<f64>> {
        Some(vec![self.time_origin as f64])
    }
    fn restore_state(&mut self, _w: &mut World, state: &[f64]) {
        if let [t] = state {
            self.time_origin = *t as i64;
        }
    }
    fn remove(&mut self, w: &mut World) {
        w.particles
            .retire(self.col, format!("_unfixed_move_{}", self.header.id));
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn remap_near_brings_a_position_back_within_half_a_period() {
        let mut x = [10.3, 0.2, 5.0];
        remap_near(
            &mut x,
            &[0.4, 0.1, 0.0],
            [true, true, false],
            [1.0, 1.0, 1.0],
        );
        assert!((x[0] - 0.3).abs() < 1e-12 && x[1] == 0.2 && x[2] == 5.0);
    }

    #[test]
    fn a_quarter_turn_about_z() {
        let (x, d) = rotated([1.0, 0.0, 0.5], &[0.0; 3], &[0.0, 0.0, 1.0], 1.0, 0.0);
        assert_eq!(x, [0.0, 1.0, 0.5]);
        assert_eq!(d, [0.0, 1.0, 0.0]);
    }
}
