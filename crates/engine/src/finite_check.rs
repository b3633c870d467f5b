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

use crate::particles::Particles;
use crate::world::World;

/// The first non-finite value of the state, as the end of an error message, or None.
pub fn first_non_finite(w: &World) -> Option<String> {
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

fn describe(p: &Particles, i: usize, bad: &str) -> String {
    format!(
        "particle {} has a non-finite {bad}: the simulation became unstable. Usual causes: two \
         particles at the same position, a particle centre on a wall, a time step too large for \
         the contact stiffness (see fix check/timestep/gran), or material or heat values so \
         large that they overflow",
        p.tag[i]
    )
}
