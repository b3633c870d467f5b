//! `fix ID group spring tether K x y z R0` and `fix ID group spring couple group2 K x y z
//! R0`: a spring on the centre of mass of the group, as LIGGGHTS 3.8.0 (from LAMMPS) does
//! in `post_force`, in definition order with the other fixes (and in the set-up of each
//! run).
//!
//! The centre of mass `c = sum m_i u_i / M` uses the unwrapped positions `u = x + ix L`
//! (summed in the order of the atom IDs, see [`in_id_order`]) and
//! the group's mass `M`, taken when each run starts (as LIGGGHTS: particles that join
//! during a run do not change it). `tether` pulls `c` towards the point `(x, y, z)`;
//! `couple` pulls the centre of mass `c2` of `group2` towards `c + (x, y, z)`. A `NULL`
//! coordinate leaves that dimension free. With the free components of the separation
//! `d = c - (x, y, z)` (tether) or `d = c2 - c - (x, y, z)` (couple) set to 0,
//!
//! ```text
//! r = max(|d|, 1e-10)    dr = r - R0    F = K d dr / r    E = K/2 · dr²
//! ```
//!
//! and each particle of the group gets `-F m_i / M` (tether) or `+F m_i / M` (couple; the
//! particles of `group2` get `-F m_i / M2`), so the group moves as a whole, its particles'
//! relative motion unchanged.
//!
//! The global scalar `f_ID` is `E`; the global vector `f_ID[1..3]` is the spring force on
//! the group (`-F` for tether, `F` for couple) and `f_ID[4]` its magnitude, negative when
//! the spring is compressed (`dr < 0`); all of the last `post_force`, 0 before the first
//! run, and extensive.

use super::{Fix, FixHeader, Hooks};
use crate::error::{InputError, Result};
use crate::particles::momentum::periodic_lengths;
use crate::particles::Particles;
use crate::script::Args;
use crate::world::World;

/// The shortest separation used in `d / r` (LAMMPS' `SMALL`).
const SMALL: f64 = 1.0e-10;

/// What the spring ties the group's centre of mass to.
#[derive(Clone, Debug)]
enum Anchor {
    /// A fixed point.
    Tether,
    /// The centre of mass of another group: its name and (at the run's start) bit.
    Couple { group2: String, bit2: u32 },
}

/// A spring on a group's centre of mass.
pub struct Spring {
    header: FixHeader,
    anchor: Anchor,
    k: f64,
    /// The point (tether) or offset (couple); None: that dimension is free.
    at: [Option<f64>; 3],
    r0: f64,
    /// The masses of the group and of `group2`, taken at the start of the run.
    mass: f64,
    mass2: f64,
    /// `E` and the vector `f_ID[1..4]` of the last `post_force`.
    energy: f64,
    total: [f64; 4],
    /// The particles of the group (of `group2`) in ID order, this step's.
    order: Vec<usize>,
    order2: Vec<usize>,
}

/// Parse `tether K x y z R0` or `couple group2 K x y z R0`.
pub fn create(w: &mut World, header: FixHeader, args: &mut Args) -> Result<Box<dyn Fix>> {
    let style = args.choice("fix spring style", &["tether", "couple"])?;
    let anchor = if style == "couple" {
        let g = args.word("group2 ID (the group the spring couples to)")?;
        let bit2 = w.groups.require(&g.text, &g.span)?;
        if g.text == header.group_name {
            return Err(InputError::at(
                g.span.clone(),
                format!(
                    "fix spring couple: group2 '{}' is the fix's own group: the two groups must differ",
                    g.text
                ),
            ));
        }
        Anchor::Couple {
            group2: g.text.clone(),
            bit2,
        }
    } else {
        Anchor::Tether
    };
    let k = args.f64("spring constant K (force/distance)")?;
    let mut at = [None; 3];
    for (c, name) in at.iter_mut().zip(["x", "y", "z"]) {
        if !args.eat("NULL") {
            *c = Some(args.f64(&format!("{name} (a number or NULL)"))?);
        }
    }
    let r0 = args.f64_where("R0 (equilibrium distance)", "0 or more", |r| r >= 0.0)?;
    args.finish()?;
    Ok(Box::new(Spring {
        header,
        anchor,
        k,
        at,
        r0,
        mass: 0.0,
        mass2: 0.0,
        energy: 0.0,
        total: [0.0; 4],
        order: Vec::new(),
        order2: Vec::new(),
    }))
}

/// The owned particles for which `pick` holds, in the order of their atom IDs, into
/// `order` (cleared first; kept by the fix, so no allocation once it is large enough).
/// Sums over them in this order are the same bits on any number of threads and whatever
/// the storage order (the spatial sort), and LIGGGHTS' while its storage order is that of
/// the IDs (until its first atom sort, at step 1000 by default).
pub(super) fn in_id_order(p: &Particles, order: &mut Vec<usize>, pick: impl Fn(usize) -> bool) {
    order.clear();
    order.extend((0..p.nlocal).filter(|&i| pick(i)));
    order.sort_unstable_by_key(|&i| p.tag[i]);
}

/// The mass of the particles `order`, summed in that order.
fn total_mass(p: &Particles, order: &[usize]) -> f64 {
    order.iter().fold(0.0, |m, &i| m + p.rmass[i])
}

/// The centre of mass of the particles `order` of total mass `mass` from the unwrapped
/// positions, as LAMMPS' `Group::xcm` (the sums alone when `mass` is not positive).
fn centre_of_mass(p: &Particles, order: &[usize], mass: f64, lengths: [f64; 3]) -> [f64; 3] {
    let mut c = [0.0; 3];
    for &i in order {
        for d in 0..3 {
            c[d] += p.unwrapped(i, lengths)[d] * p.rmass[i];
        }
    }
    if mass > 0.0 {
        c = c.map(|x| x / mass);
    }
    c
}

impl Spring {
    /// The spring force `F` for the separation `d` (free components 0); sets `E` and
    /// the vector (its first three components times `sign`).
    fn force(&mut self, d: [f64; 3], sign: f64) -> [f64; 3] {
        let r = (d[0] * d[0] + d[1] * d[1] + d[2] * d[2]).sqrt().max(SMALL);
        let dr = r - self.r0;
        let f = d.map(|x| self.k * x * dr / r);
        self.total = [sign * f[0], sign * f[1], sign * f[2], 0.0];
        let magnitude = (f[0] * f[0] + f[1] * f[1] + f[2] * f[2]).sqrt();
        self.total[3] = if dr < 0.0 { -magnitude } else { magnitude };
        self.energy = 0.5 * self.k * dr * dr;
        f
    }
}

impl Fix for Spring {
    fn header(&self) -> &FixHeader {
        &self.header
    }
    fn hooks(&self) -> Hooks {
        Hooks::POST_FORCE
    }
    fn init(&mut self, w: &mut World) -> Result<()> {
        if let Anchor::Couple { group2, bit2 } = &mut self.anchor {
            *bit2 = w.groups.bit(group2).ok_or_else(|| {
                InputError::new(format!(
                    "fix {} spring couple: group2 '{group2}' does not exist any more",
                    self.header.id
                ))
            })?;
            let bit2 = *bit2;
            let p = &w.particles;
            in_id_order(p, &mut self.order2, |i| p.mask[i] & bit2 != 0);
            self.mass2 = total_mass(p, &self.order2);
        }
        let (p, group) = (&w.particles, self.header.group);
        in_id_order(p, &mut self.order, |i| p.mask[i] & group != 0);
        self.mass = total_mass(p, &self.order);
        Ok(())
    }
    fn post_force(&mut self, w: &mut World) {
        let lengths = periodic_lengths(&w.domain);
        let group = self.header.group;
        let p = &w.particles;
        in_id_order(p, &mut self.order, |i| p.mask[i] & group != 0);
        let c = centre_of_mass(p, &self.order, self.mass, lengths);
        let separation = |from: [f64; 3], at: [Option<f64>; 3]| -> [f64; 3] {
            [0, 1, 2].map(|d| at[d].map_or(0.0, |a| from[d] - a))
        };
        let coupled = match &self.anchor {
            Anchor::Tether => None,
            Anchor::Couple { bit2, .. } => Some(*bit2),
        };
        match coupled {
            None => {
                let f = self.force(separation(c, self.at), -1.0);
                let a = f.map(|x| x / self.mass);
                let p = &mut w.particles;
                for i in 0..p.nlocal {
                    if p.mask[i] & group != 0 {
                        let m = p.rmass[i];
                        for d in 0..3 {
                            p.f[i][d] -= a[d] * m;
                        }
                    }
                }
            }
            Some(bit2) => {
                let p = &w.particles;
                in_id_order(p, &mut self.order2, |i| p.mask[i] & bit2 != 0);
                let c2 = centre_of_mass(p, &self.order2, self.mass2, lengths);
                let gap = [0, 1, 2].map(|d| c2[d] - c[d]);
                let f = self.force(separation(gap, self.at), 1.0);
                let a2 = f.map(|x| x / self.mass2);
                let a = f.map(|x| x / self.mass);
                let p = &mut w.particles;
                for i in 0..p.nlocal {
                    let m = p.rmass[i];
                    if p.mask[i] & group != 0 {
                        for d in 0..3 {
                            p.f[i][d] += a[d] * m;
                        }
                    }
                    if p.mask[i] & bit2 != 0 {
                        for d in 0..3 {
                            p.f[i][d] -= a2[d] * m;
                        }
                    }
                }
            }
        }
    }
    fn scalar(&self, _w: &World) -> Option<f64> {
        Some(self.energy)
    }
    fn vector(&self, _w: &World, index: usize) -> Option<f64> {
        (1..=4).contains(&index).then(|| self.total[index - 1])
    }
    fn extensive(&self, _index: Option<usize>) -> bool {
        true
    }
}
