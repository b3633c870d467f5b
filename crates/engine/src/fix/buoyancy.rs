//! `fix ID group buoyancy dim x|y|z density RHO [level L] [region R]`: the buoyancy of a
//! fluid of density `ρ` whose surface is the plane `x_dim = L`, on each particle of the
//! group (inside region `R`, if given), as LIGGGHTS 3.8.0's `fix buoyancy` (facts read
//! off `fix_buoyancy.cpp` and measured, see tests/data/liggghts/buoyancy).
//!
//! Gravity comes from the run's one `fix gravity` (acceleration `g`, magnitude `|g|`),
//! which must point along `dim`: `s = sign(g_dim)`, the other two components exactly 0.
//! With `h = (x_dim - L) s` (how deep the centre is below the surface, as gravity points)
//! and `r` the radius, the immersed volume is
//!
//! * `0` if `h < -r` (above the surface),
//! * `V = 4/3 π r³` if `h > r`,
//! * `V - V_cap(r - h)` if `0 < h ≤ r`, and `V_cap(r + h)` if `-r ≤ h ≤ 0`,
//!
//! with the spherical cap `V_cap(c) = c π/6 (3 a² + c²)`, `a² = 2 r c - c²`. The force
//! `F = -s |g| V_imm ρ` is added along `dim` in `post_force`, in definition order with
//! the other fixes (and in each run's set-up). The global vector `f_ID[1..3]` is the
//! sum of the last step's forces over the particles (extensive), in the order of their
//! IDs (so the same bits whatever the particles' order in memory; LIGGGHTS sums in its
//! storage order, the IDs' until its first atom sort): the sum along `dim`, 0 along the
//! others.

use super::force_args::{applies, find_region};
use super::{Fix, FixHeader, Hooks};
use crate::domain::region::region_word;
use crate::error::{InputError, Result, Span};
use crate::script::cursor::Seen;
use crate::script::Args;
use crate::world::World;
use std::f64::consts::PI;

/// Buoyancy in a fluid below a level.
pub struct Buoyancy {
    header: FixHeader,
    /// The axis of gravity and of the level (0, 1, 2).
    dim: usize,
    /// Fluid density.
    density: f64,
    /// Where the fluid's surface is along `dim`.
    level: f64,
    /// Only particles inside this region (its ID).
    region: Option<String>,
    /// Where the fix line's style word is (for the errors of a run's set-up).
    span: Span,
    /// The sign of gravity along `dim` and its magnitude, set by `init`.
    gravity: (f64, f64),
    /// The last `post_force`'s forces along `dim`: particle ID and force.
    forces: Vec<(i64, f64)>,
}

/// Parse the keywords.
pub fn create(w: &mut World, header: FixHeader, args: &mut Args) -> Result<Box<dyn Fix>> {
    let span = args.last().span.clone();
    let (mut dim, mut density, mut level, mut region) = (None, None, 0.0, None);
    let mut seen = Seen::new();
    while !args.is_done() {
        let at = args.position();
        match args.choice(
            "fix buoyancy keyword",
            &["density", "dim", "level", "region"],
        )? {
            "density" => {
                density = Some(args.f64_where("fluid density", "a number > 0", |d| {
                    d > 0.0 && d.is_finite()
                })?);
            }
            "dim" => {
                dim = Some(
                    match args.choice("dim (axis of gravity)", &["x", "y", "z"])? {
                        "x" => 0,
                        "y" => 1,
                        _ => 2,
                    },
                );
            }
            "level" => {
                level = args.f64_where("fluid level", "a finite number", f64::is_finite)?;
            }
            _ => {
                let r = region_word(args, &w.regions, None)?;
                region = Some(r.text.clone());
            }
        }
        seen.given(args, at);
    }
    w.warnings.extend(seen.take_warnings());
    let missing = |what: &str| {
        args.error_next(format!(
            "fix buoyancy needs the keyword {what}: e.g. 'fix ID all buoyancy density 1000 dim z level 0.05'"
        ))
    };
    let dim = dim.ok_or_else(|| missing("dim (x, y or z: the axis of gravity)"))?;
    let density = density.ok_or_else(|| missing("density (the fluid's)"))?;
    Ok(Box::new(Buoyancy {
        header,
        dim,
        density,
        level,
        region,
        span,
        gravity: (1.0, 0.0),
        forces: Vec::new(),
    }))
}

/// The volume of a sphere of radius `r` below a plane `h` above its centre, along the
/// side gravity points to (`h` as in the module docs).
fn immersed_volume(r: f64, h: f64) -> f64 {
    let sphere = 4.0 * PI / 3.0 * r * r * r;
    // LIGGGHTS' operation order: (c π/6) (3 a a + c c), a from its square root
    let cap = |c: f64| {
        let a = (2.0 * r * c - c * c).sqrt();
        c * (PI / 6.0) * (3.0 * a * a + c * c)
    };
    if h.abs() > r {
        if h < 0.0 {
            0.0
        } else {
            sphere
        }
    } else if h > 0.0 {
        sphere - cap(r - h)
    } else {
        cap(r + h)
    }
}

impl Fix for Buoyancy {
    fn header(&self) -> &FixHeader {
        &self.header
    }
    fn hooks(&self) -> Hooks {
        Hooks::POST_FORCE
    }
    fn init(&mut self, w: &mut World) -> Result<()> {
        let who = format!("fix {} (buoyancy)", self.header.id);
        let g = match w.gravities[..] {
            [g] => g,
            _ => {
                return Err(InputError::at(
                    self.span.clone(),
                    format!(
                        "{who} needs exactly one fix gravity, found {}",
                        w.gravities.len()
                    ),
                ))
            }
        };
        // (LIGGGHTS tests only the sum of the other two components, so it takes gravity
        // along (1, -1, -1) for dim z, with all of |g| along z)
        let across = (0..3).any(|d| d != self.dim && g[d] != 0.0);
        if across || g[self.dim] == 0.0 {
            return Err(InputError::at(
                self.span.clone(),
                format!(
                    "{who}: fix gravity points along ({}, {}, {}), not along its dim {}",
                    g[0],
                    g[1],
                    g[2],
                    ["x", "y", "z"][self.dim]
                ),
            ));
        }
        let magnitude = (g[0] * g[0] + g[1] * g[1] + g[2] * g[2]).sqrt();
        self.gravity = (g[self.dim] / g[self.dim].abs(), magnitude);
        if let Some(id) = &self.region {
            if w.region(id).is_none() {
                return Err(InputError::at(
                    self.span.clone(),
                    format!("{who}: its region {id} no longer exists"),
                ));
            }
        }
        Ok(())
    }
    fn post_force(&mut self, w: &mut World) {
        let p = &mut w.particles;
        let region = find_region(&w.regions, self.region.as_deref());
        let (sign, magnitude) = self.gravity;
        let (d, group) = (self.dim, self.header.group);
        self.forces.clear();
        for i in 0..p.nlocal {
            if !applies(p, group, region, i) {
                continue;
            }
            let h = (p.x[i][d] - self.level) * sign;
            let volume = immersed_volume(p.radius[i], h);
            if volume == 0.0 && h < 0.0 {
                continue;
            }
            let force = -sign * magnitude * volume * self.density;
            p.f[i][d] += force;
            self.forces.push((p.tag[i], force));
        }
    }
    fn vector(&self, _w: &World, index: usize) -> Option<f64> {
        match index {
            1..=3 if index - 1 == self.dim => {
                let mut forces = self.forces.clone();
                forces.sort_unstable_by_key(|&(tag, _)| tag);
                Some(forces.iter().fold(0.0, |sum, &(_, f)| sum + f))
            }
            1..=3 => Some(0.0),
            _ => None,
        }
    }
    fn extensive(&self, index: Option<usize>) -> bool {
        index.is_some()
    }
}

#[cfg(test)]
mod tests {
    use super::immersed_volume;
    use std::f64::consts::PI;

    #[test]
    fn the_immersed_volume_grows_from_nothing_to_the_sphere() {
        let r = 0.002;
        let sphere = 4.0 * PI / 3.0 * r * r * r;
        assert_eq!(immersed_volume(r, -1.5 * r), 0.0);
        assert_eq!(immersed_volume(r, 1.5 * r), sphere);
        // half immersed: half the sphere, from either side of the formula
        assert!((immersed_volume(r, 0.0) - sphere / 2.0).abs() < 1e-15 * sphere);
        assert!((immersed_volume(r, 1e-12) - sphere / 2.0).abs() < 1e-6 * sphere);
        // a cap of height c: pi c^2 (3 r - c) / 3
        let c = 0.5 * r;
        let cap = PI * c * c * (3.0 * r - c) / 3.0;
        assert!((immersed_volume(r, c - r) - cap).abs() < 1e-12 * sphere);
        assert!((immersed_volume(r, r - c) - (sphere - cap)).abs() < 1e-12 * sphere);
    }
}
