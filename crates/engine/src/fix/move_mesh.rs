//! `fix ID group move/mesh mesh MESH STYLE args`: moves the triangles of a `fix
//! mesh/surface` mesh every time step, as LIGGGHTS 3.8.0 does (`FixMoveMesh`,
//! `MeshMover*`; facts read off them and measured, node positions and velocities to the
//! bit). The group is not used.
//!
//! Each step, at the start (with the particles' first half kick; the two are
//! independent), the fix counts its time on, `t += dt` (from 0 when the fix was defined,
//! through every run), and moves the mesh by one small step (see [`crate::mesh::store`]
//! for what a step changes). The first mover of a mesh first zeroes the node velocities
//! (also at each run set-up); each mover then adds its own, so the walls see the sum
//! (`v_wall` at a contact = the barycentric mix of the nodes' velocities). With `ω = 2π /
//! period`, axes normalised (`â = a (1/|a|)`) and `x` a node after the move:
//!
//! ```text
//! linear V:                       dx = dt V,                      v += V
//! wiggle amplitude A period T:    s = ω cos(ω t),  v_n = s A,     dx = dt v_n,  v += v_n
//! viblin axis D order n amplitude C_j phase φ_j period T_j:
//!                                 v_A = - Σ_j (C_j ω_j) sin(ω_j t + φ_j),  v_n = v_A D,
//!                                 dx = dt v_n,  v += v_n
//! rotate origin P axis a period T:  dφ = ω dt about the axis through R (P, carried by the
//!                                 moves of this mesh's earlier movers), v += (ω â) × (x - R)
//! riggle origin P axis a period T amplitude A (degrees):
//!                                 w = (ω A π/180) cos(ω t),  dφ = w dt about the axis
//!                                 through P,  v += (w â) × (x - P)
//! vibrot origin P axis a order n amplitude C_j phase φ_j period T_j:
//!                                 w = - Σ_j (C_j ω_j) sin(ω_j t + φ_j),  dφ = w dt about
//!                                 the axis through P,  v += (w â) × (x - P)
//! linear/variable v_x v_y v_z:    as linear with V the variables' values at the step
//! rotate/variable origin P axis a omega v_w:
//!                                 as rotate with ω the variable's value at the step
//! ```
//!
//! The moves are steps, not positions from the total time: a wiggle drifts slowly from
//! `A sin(ω t)` (as in LIGGGHTS). A mesh that moves more than half the neighbor skin since
//! the last build makes the next step rebuild the neighbor lists.

use super::{Fix, FixHeader, Hooks};
use crate::error::{InputError, Result};
use crate::mesh::store::Mover;
use crate::mesh::{cross, normalised, V3};
use crate::script::Args;
use crate::world::World;
use std::f64::consts::PI;

/// How the mesh moves.
#[derive(Clone, Debug, PartialEq)]
enum Motion {
    Linear(V3),
    /// `linear/variable`: the velocity of the variables, evaluated each step.
    LinearVariable(V3),
    /// `rotate/variable`: the angular velocity of the variable, evaluated each step.
    RotateVariable {
        axis: V3,
        omega: f64,
    },
    Wiggle {
        amplitude: V3,
        omega: f64,
    },
    Rotate {
        axis: V3,
        omega: f64,
    },
    Riggle {
        origin: V3,
        axis: V3,
        omega: f64,
        amplitude: f64,
    },
    Viblin {
        axis: V3,
        modes: Vec<Mode>,
    },
    Vibrot {
        origin: V3,
        axis: V3,
        modes: Vec<Mode>,
    },
}

/// One term of a vibration: amplitude, phase, angular frequency.
#[derive(Clone, Copy, Debug, PartialEq)]
struct Mode {
    amplitude: f64,
    phase: f64,
    omega: f64,
}

/// A mesh mover.
pub struct MoveMesh {
    header: FixHeader,
    mesh_id: String,
    motion: Motion,
    /// The fix's time: the sum of the time steps since it was defined.
    time: f64,
    /// The equal-style variables of `linear/variable` (3) or `rotate/variable` (1).
    variables: Vec<String>,
}

/// `2π / period`.
fn omega_of(period: f64) -> f64 {
    2.0 * PI / period
}

/// Read `KEYWORD x y z`.
fn keyword_vector(args: &mut Args, keyword: &str, what: &str) -> Result<V3> {
    let w = args.word(&format!("'{keyword}'"))?;
    if w.text != keyword {
        return Err(args.error_last(format!("expected '{keyword}' ({what}), found '{}'", w.text)));
    }
    Ok([
        args.f64(&format!("{what} x"))?,
        args.f64(&format!("{what} y"))?,
        args.f64(&format!("{what} z"))?,
    ])
}

/// Read `axis x y z` (not the zero vector), normalised.
fn axis(args: &mut Args) -> Result<V3> {
    let at = args.position();
    let a = keyword_vector(args, "axis", "axis")?;
    if a == [0.0; 3] {
        let span = args.line().words[at + 1].span.clone();
        return Err(InputError::at(span, "the axis must not be the zero vector"));
    }
    Ok(normalised(&a))
}

/// Read `KEYWORD value`, a number with `rule`.
fn keyword_value(
    args: &mut Args,
    keyword: &str,
    what: &str,
    rule: &str,
    ok: impl Fn(f64) -> bool,
) -> Result<f64> {
    let w = args.word(&format!("'{keyword}'"))?;
    if w.text != keyword {
        return Err(args.error_last(format!("expected '{keyword}' ({what}), found '{}'", w.text)));
    }
    args.f64_where(what, rule, ok)
}

/// `order n amplitude C.. phase φ.. period T..`.
fn modes(args: &mut Args) -> Result<Vec<Mode>> {
    let w = args.word("'order'")?;
    if w.text != "order" {
        return Err(args.error_last(format!(
            "expected 'order N' (the number of vibration terms), found '{}'",
            w.text
        )));
    }
    let n = args.positive("vibration order")?;
    if n > 30 {
        return Err(args.error_last(format!(
            "vibration order {n} is too large: LIGGGHTS allows at most 30 terms"
        )));
    }
    let mut list = |keyword: &str, what: &str, positive: bool| -> Result<Vec<f64>> {
        let w = args.word(&format!("'{keyword}'"))?;
        if w.text != keyword {
            return Err(args.error_last(format!(
                "expected '{keyword}' and {n} {what}(s), found '{}'",
                w.text
            )));
        }
        (0..n)
            .map(|_| {
                if positive {
                    args.f64_where(what, "positive", |v| v > 0.0)
                } else {
                    args.f64(what)
                }
            })
            .collect()
    };
    let amplitudes = list("amplitude", "amplitude", false)?;
    let phases = list("phase", "phase", false)?;
    let periods = list("period", "period", true)?;
    Ok((0..n)
        .map(|j| Mode {
            amplitude: amplitudes[j],
            phase: phases[j],
            omega: omega_of(periods[j]),
        })
        .collect())
}

/// The vibration velocity at time `t`: `- Σ_j (C_j ω_j) sin(ω_j t + φ_j)`, from 0.
fn vibration(modes: &[Mode], t: f64) -> f64 {
    let mut v = 0.0;
    for m in modes {
        v -= (m.amplitude * m.omega) * (m.omega * t + m.phase).sin();
    }
    v
}

/// `fix ID group move/mesh mesh MESH STYLE args`.
pub fn create(w: &mut World, header: FixHeader, args: &mut Args) -> Result<Box<dyn Fix>> {
    let kw = args.word("'mesh' (the fix ID of the mesh to move)")?;
    if kw.text != "mesh" {
        return Err(args.error_last(format!(
            "expected 'mesh MESH' (the fix ID of the mesh/surface to move), found '{}'",
            kw.text
        )));
    }
    let id = args.word("mesh ID (a fix mesh/surface)")?;
    let Some(mesh) = w.meshes.get(&id.text) else {
        let defined: Vec<&str> = w.meshes.iter().map(|m| m.fix_id.as_str()).collect();
        let known = if defined.is_empty() {
            "no mesh is defined".to_string()
        } else {
            format!("defined: {}", defined.join(", "))
        };
        return Err(InputError::at(
            id.span.clone(),
            format!(
                "{} is not the ID of a fix mesh/surface defined before ({known})",
                id.text
            ),
        ));
    };
    if mesh.surface_velocity {
        return Err(InputError::at(
            id.span.clone(),
            format!(
                "mesh {} has a surface velocity (surface_vel or surface_ang_vel): it cannot also be moved, as in LIGGGHTS",
                id.text
            ),
        ));
    }
    let style = args.word("move/mesh style (linear, wiggle, rotate, riggle, viblin, vibrot)")?;
    let period = |args: &mut Args| {
        keyword_value(args, "period", "period", "positive", |v| v > 0.0).map(omega_of)
    };
    let mut reference = None;
    let mut variables = Vec::new();
    let motion = match style.text.as_str() {
        "linear" => Motion::Linear([
            args.f64("velocity x")?,
            args.f64("velocity y")?,
            args.f64("velocity z")?,
        ]),
        "wiggle" => {
            let amplitude = keyword_vector(args, "amplitude", "amplitude")?;
            Motion::Wiggle {
                amplitude,
                omega: period(args)?,
            }
        }
        "rotate" => {
            reference = Some(keyword_vector(args, "origin", "origin")?);
            let axis = axis(args)?;
            Motion::Rotate {
                axis,
                omega: period(args)?,
            }
        }
        "riggle" => {
            let origin = keyword_vector(args, "origin", "origin")?;
            let axis = axis(args)?;
            let omega = period(args)?;
            let degrees = keyword_value(args, "amplitude", "amplitude (degrees)", "a number", |_| true)?;
            Motion::Riggle {
                origin,
                axis,
                omega,
                amplitude: PI * degrees / 180.0,
            }
        }
        "viblin" => {
            let axis = axis(args)?;
            Motion::Viblin {
                axis,
                modes: modes(args)?,
            }
        }
        "vibrot" => {
            let origin = keyword_vector(args, "origin", "origin")?;
            let axis = axis(args)?;
            Motion::Vibrot {
                origin,
                axis,
                modes: modes(args)?,
            }
        }
        "linear/variable" => {
            for what in ["x velocity", "y velocity", "z velocity"] {
                variables.push(variable_name(args, what)?);
            }
            Motion::LinearVariable([0.0; 3])
        }
        "rotate/variable" => {
            reference = Some(keyword_vector(args, "origin", "origin")?);
            let axis = axis(args)?;
            let w = args.word("'omega'")?;
            if w.text != "omega" {
                return Err(args.error_last(format!(
                    "expected 'omega v_name' (the angular velocity, rad/time), found '{}'",
                    w.text
                )));
            }
            variables.push(variable_name(args, "angular velocity")?);
            Motion::RotateVariable { axis, omega: 0.0 }
        }
        o => {
            return Err(InputError::at(
                style.span.clone(),
                format!(
                    "unknown fix move/mesh style '{o}': expected linear, linear/variable, wiggle, rotate, rotate/variable, riggle, viblin or vibrot"
                ),
            ))
        }
    };
    args.finish()?;
    let mesh_id = id.text.clone();
    if let Some(m) = w.meshes.get_mut(&mesh_id) {
        m.movers.push(Mover {
            fix_id: header.id.clone(),
            reference,
        });
        if m.node_velocity.is_none() {
            m.zero_velocity();
        }
        m.nodes_at_build.clone_from(&m.mesh.nodes);
    }
    Ok(Box::new(MoveMesh {
        header,
        mesh_id,
        motion,
        time: 0.0,
        variables,
    }))
}

/// `v_name` (an equal-style variable, evaluated at each step): the name.
fn variable_name(args: &mut Args, what: &str) -> Result<String> {
    let w = args.word(&format!("{what} (v_name, an equal-style variable)"))?;
    match w.text.strip_prefix("v_") {
        Some(name) if !name.is_empty() => Ok(name.to_string()),
        _ => Err(args.error_last(format!(
            "expected the {what} as v_name (an equal-style variable), found '{}'",
            w.text
        ))),
    }
}

impl Fix for MoveMesh {
    fn header(&self) -> &FixHeader {
        &self.header
    }
    fn hooks(&self) -> Hooks {
        Hooks::INITIAL_INTEGRATE
    }
    fn leaves_motion_alone(&self) -> bool {
        true
    }
    fn initial_integrate_variables(&self) -> &[String] {
        &self.variables
    }
    fn initial_integrate_values(&mut self, values: Vec<f64>) {
        match (&mut self.motion, &values[..]) {
            (Motion::LinearVariable(v), &[x, y, z]) => *v = [x, y, z],
            (Motion::RotateVariable { omega, .. }, &[w]) => *omega = w,
            _ => {}
        }
    }
    fn init(&mut self, w: &mut World) -> Result<()> {
        match w.meshes.get(&self.mesh_id) {
            None => Err(InputError::new(format!(
                "fix {} move/mesh: mesh {} no longer exists (fix {} was unfixed)",
                self.header.id, self.mesh_id, self.mesh_id
            ))),
            Some(m) if m.mover(&self.header.id).is_none() => Err(InputError::new(format!(
                "fix {} move/mesh: mesh {} was defined again after this fix, which moved the old one: define the fix move/mesh again",
                self.header.id, self.mesh_id
            ))),
            Some(_) => Ok(()),
        }
    }
    fn setup(&mut self, w: &mut World) {
        if let Some(m) = w.meshes.get_mut(&self.mesh_id) {
            if m.mover(&self.header.id) == Some(0) {
                m.zero_velocity();
            }
        }
    }
    fn initial_integrate(&mut self, w: &mut World) {
        let dt = w.dt;
        self.time += dt;
        let t = self.time;
        let workers = &w.workers;
        let Some(m) = w.meshes.get_mut(&self.mesh_id) else {
            return;
        };
        let Some(k) = m.mover(&self.header.id) else {
            return;
        };
        if k == 0 {
            m.zero_velocity();
        }
        let shift = |m: &mut crate::mesh::MeshWall, v: V3| {
            m.translate(k, [dt * v[0], dt * v[1], dt * v[2]]);
            m.add_velocity(|_| v);
        };
        let turn = |m: &mut crate::mesh::MeshWall, w: f64, axis: V3, origin: V3| {
            m.rotate(k, w * dt, axis, origin, workers);
            let spin = [w * axis[0], w * axis[1], w * axis[2]];
            m.add_velocity(|x| {
                cross(
                    &spin,
                    &[x[0] - origin[0], x[1] - origin[1], x[2] - origin[2]],
                )
            });
        };
        match &self.motion {
            Motion::Linear(v) | Motion::LinearVariable(v) => shift(m, *v),
            Motion::RotateVariable { axis, omega } => {
                let origin = m.movers[k].reference.unwrap_or([0.0; 3]);
                turn(m, *omega, *axis, origin);
            }
            Motion::Wiggle { amplitude, omega } => {
                let s = omega * (omega * t).cos();
                shift(m, [s * amplitude[0], s * amplitude[1], s * amplitude[2]]);
            }
            Motion::Viblin { axis, modes } => {
                let va = vibration(modes, t);
                shift(m, [va * axis[0], va * axis[1], va * axis[2]]);
            }
            Motion::Rotate { axis, omega } => {
                let origin = m.movers[k].reference.unwrap_or([0.0; 3]);
                turn(m, *omega, *axis, origin);
            }
            Motion::Riggle {
                origin,
                axis,
                omega,
                amplitude,
            } => {
                let w = (omega * amplitude) * (omega * t).cos();
                turn(m, w, *axis, *origin);
            }
            Motion::Vibrot {
                origin,
                axis,
                modes,
            } => turn(m, vibration(modes, t), *axis, *origin),
        }
    }
    fn restart_state(&self, _w: &World) -> Option<Vec<f64>> {
        Some(vec![self.time])
    }
    fn restore_state(&mut self, _w: &mut World, state: &[f64]) {
        if let [t] = state {
            self.time = *t;
        }
    }
    fn remove(&mut self, w: &mut World) {
        // as LIGGGHTS: the mesh stays where it is, at rest
        if let Some(m) = w.meshes.get_mut(&self.mesh_id) {
            m.movers.retain(|x| x.fix_id != self.header.id);
            m.zero_velocity();
        }
    }
}
