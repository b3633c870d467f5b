//! The check that the state is still made of numbers.
//!
//! A run whose state holds a NaN or an infinity goes on printing `nan` in
//! LIGGGHTS and ends with exit status 0. granroast looks at the state of every
//! owned particle (position, velocity, angular velocity, force, torque and,
//! with heat conduction, temperature) whenever it writes a thermo row, and at
//! the end of a run, and stops with an error that names the first particle and
//! value that is not finite.
//!
//! A non-finite value comes from input that no step can cope with: two
//! particles at the same position (the contact normal is `0 / 0`), a particle
//! centre on a plane wall, a time step far above the contact time (see
//! `fix check/timestep/gran`), or material values that overflow (a
//! conductivity of `1e308`). The check costs one pass over the particles per
//! thermo row, nothing in the other steps.
//!
//! A temperature below absolute zero stops the run the same way: the
//! explicit temperature update overshoots when the time step is above its
//! stability limit (the run warns of that at the build that finds it), and
//! the temperatures then swing further each step, below zero long before
//! they overflow (two touching spheres at ten times the limit: -3e27 K after
//! a few steps, `inf` only after hundreds). Temperatures are in kelvin here,
//! as `set property/atom Temp` and the heat fixes' `initial_temperature`
//! require values of at least 0.
//!
//! A finite state can still give a thermo value that is not (a kinetic energy
//! of velocities near `1e160`): the row itself refuses to print it
//! ([`crate::output::thermo::non_finite_column`]).

use crate::particles::Particles;
use crate::world::World;

/// The first non-finite value of the state, or else the first temperature below absolute
/// zero, as the end of an error message; None when there is neither.
pub fn first_bad_value(w: &World) -> Option<String> {
    first_non_finite(w).or_else(|| first_below_absolute_zero(w))
}

/// The first non-finite value of the state, as the end of an error message, or None.
fn first_non_finite(w: &World) -> Option<String> {
    let p = &w.particles;
    let temp = w.conduction.as_ref().map(|c| p.values(c.temp));
    (0..p.nlocal).find_map(|i| {
        let vectors = [
            ("position", p.x[i]),
            ("velocity", p.v[i]),
            ("angular velocity", p.omega[i]),
            ("force", p.f[i]),
            ("torque", p.torque[i]),
        ];
        let bad = vectors
            .iter()
            .find(|(_, v)| v.iter().any(|c| !c.is_finite()))
            .map(|(name, v)| format!("{name} ({}, {}, {})", v[0], v[1], v[2]))
            .or_else(|| {
                let t = temp?.get(i).copied()?;
                (!t.is_finite()).then(|| format!("temperature {t}"))
            })?;
        Some(describe(p, i, &bad))
    })
}

/// The first particle whose temperature is below 0 K, as the end of an error message.
fn first_below_absolute_zero(w: &World) -> Option<String> {
    let c = w.conduction.as_ref()?;
    let p = &w.particles;
    let temp = p.values(c.temp);
    let i = (0..p.nlocal).find(|&i| temp.get(i).is_some_and(|&t| t < 0.0))?;
    Some(format!(
        "particle {} has a temperature of {} K, below absolute zero: the heat conduction \
         became unstable (with a time step above the limit of the explicit temperature \
         update, given in the run's warning, the temperatures swing further \
         each step); use a smaller time step",
        p.tag[i],
        crate::simulation::fmt_g6(temp[i])
    ))
}

fn describe(p: &Particles, i: usize, bad: &str) -> String {
    format!(
        "particle {} has a non-finite {bad}: the simulation became unstable. Usual causes: two \
         particles at the same position, a particle centre on a wall, a time step too large for \
         the contact stiffness (see fix check/timestep/gran), or material or heat values so \
         large that they overflow",
        p.tag[i]
    )
}
