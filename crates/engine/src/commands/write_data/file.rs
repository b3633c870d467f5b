//! The text of a data file, as LIGGGHTS 3.8.0's `write_data` lays it out for
//! atom_style granular (`WriteData::header`, `AtomVecSphere::write_data`,
//! `write_vel`):
//!
//! ```text
//! LAMMPS data file via write_data, version granroast 0.1.0, timestep = 2000
//!
//! 75 atoms
//! 2 atom types
//!
//! 0.0000000000000000e+00 2.4000000000000000e-02 xlo xhi
//! ...
//!
//! Atoms
//!
//! id type diameter density x y z ix iy iz
//!
//! Velocities
//!
//! id vx vy vz omegax omegay omegaz
//! ```
//!
//! Every real number is written with C's `%-1.16e` (17 significant digits, as
//! LIGGGHTS), which a correctly rounding reader (granroast's `read_data`: Rust's
//! `f64` parser) turns back into the same double. The sections are left out when
//! there are no particles, as in LIGGGHTS. Rows are in storage order (LIGGGHTS
//! writes each process's particles in its storage order too), so the particles
//! that `read_data` creates are in the order they had: the next run's spatial
//! sort (a stable sort) starts from the order the run that wrote the file has.
//!
//! The values are those the next run's set-up would give
//! ([`crate::domain::Domain::apply_boundaries`]), computed on copies:
//! * positions wrapped into periodic dimensions by
//!   [`crate::domain::wrap_periodic`], the image flags counting the wraps;
//! * shrink-wrapped faces (`s`, `m`) at the extent of the particles (`m`: not
//!   inside the initial box);
//! * particles beyond a fixed face are left out (the caller decides, by the
//!   `thermo_modify lost` policy, whether that is an error).
//!
//! The density column: `read_data` sets the mass to `m = 4/3 pi r^3 rho`
//! ([`crate::particles::sphere_mass`]). LIGGGHTS writes `rho = m / (4/3 pi r^3)`,
//! which may come back an ulp away from `m`. granroast writes the particle's own
//! density when it gives back its mass exactly (the usual case: the mass was
//! computed from it); else (particles inserted by `fix insert/stream`, whose mass
//! is computed in another order, or given by `set mass`) the density within a few
//! ulps of `m / (4/3 pi r^3)` whose mass is nearest `m`: exactly `m` when such a
//! density exists, else one ulp off (`fl(c rho)` for doubles `rho` does not take
//! every double value when the significand of `c = 4/3 pi r^3` is above 1), as
//! with LIGGGHTS' own density.

use crate::domain::{wrap_periodic, BoxBounds};
use crate::output::cformat::{Arg, Format};
use crate::particles::sphere_mass;
use crate::world::World;
use std::io::{self, Write};

/// The row layout of the Atoms section (LIGGGHTS 3.8.0, atom_style granular).
const ATOM_ROW: &str = "%d %d %-1.16e %-1.16e %-1.16e %-1.16e %-1.16e %d %d %d\n";
/// The row layout of the Velocities section.
const VELOCITY_ROW: &str = "%d %-1.16e %-1.16e %-1.16e %-1.16e %-1.16e %-1.16e\n";
/// A box line: lo, hi, then the names.
const BOX_ROW: &str = "%-1.16e %-1.16e %s\n";
/// How many ulps either side of `m / (4/3 pi r^3)` are tried for a density that gives
/// the mass back.
const DENSITY_ULPS: u64 = 4;

/// One particle to write: its index, its position wrapped into the periodic
/// dimensions and its image flags.
struct Row {
    index: usize,
    x: [f64; 3],
    image: [i32; 3],
}

/// What the file will hold: the box the next set-up would give and the particles in it.
pub struct FileState {
    bounds: BoxBounds,
    rows: Vec<Row>,
    /// Indices of the particles beyond a fixed face (not written).
    pub lost: Vec<usize>,
}

impl FileState {
    /// The state of `w` as the file holds it (the box must exist; without one, an empty
    /// unit box is taken, which the command never writes).
    pub fn gather(w: &World) -> FileState {
        let dom = &w.domain;
        let p = &w.particles;
        let mut b = dom.bounds.clone().unwrap_or(BoxBounds {
            lo: [0.0; 3],
            hi: [1.0; 3],
        });
        let mut rows: Vec<Row> = (0..p.nlocal)
            .map(|i| {
                let (mut x, mut image) = (p.x[i], p.image[i]);
                for d in (0..3).filter(|&d| dom.periodic(d)) {
                    wrap_periodic(&mut x[d], &mut image[d], b.lo[d], b.hi[d]);
                }
                Row { index: i, x, image }
            })
            .collect();
        b = dom.shrink_wrapped(&b, rows.iter().map(|r| r.x));
        let mut lost = Vec::new();
        rows.retain(|r| {
            let out = dom.fixed_face_crossed(&b, &r.x).is_some();
            if out {
                lost.push(r.index);
            }
            !out
        });
        FileState {
            bounds: b,
            rows,
            lost,
        }
    }

    /// How many particles the file holds.
    pub fn count(&self) -> usize {
        self.rows.len()
    }

    /// Write the file's text to `out`.
    pub fn write(&self, w: &World, out: &mut impl Write) -> io::Result<()> {
        let parse = |f: &str| Format::parse(f).expect("write_data's own formats are valid");
        let (atom_row, velocity_row, box_row) =
            (parse(ATOM_ROW), parse(VELOCITY_ROW), parse(BOX_ROW));
        let mut line = String::new();
        let mut put = |out: &mut dyn Write, format: &Format, args: &[Arg]| -> io::Result<()> {
            line.clear();
            format.write(&mut line, args).map_err(io::Error::other)?;
            out.write_all(line.as_bytes())
        };
        writeln!(
            out,
            "LAMMPS data file via write_data, version granroast {}, timestep = {}",
            env!("CARGO_PKG_VERSION"),
            w.step
        )?;
        writeln!(out)?;
        writeln!(out, "{} atoms", self.rows.len())?;
        writeln!(out, "{} atom types", w.domain.ntypes)?;
        writeln!(out)?;
        for (d, names) in ["xlo xhi", "ylo yhi", "zlo zhi"].iter().enumerate() {
            let (lo, hi) = (self.bounds.lo[d], self.bounds.hi[d]);
            put(
                out,
                &box_row,
                &[Arg::Float(lo), Arg::Float(hi), Arg::Str(names)],
            )?;
        }
        if self.rows.is_empty() {
            return Ok(());
        }
        let p = &w.particles;
        write!(out, "\nAtoms\n\n")?;
        for r in &self.rows {
            let i = r.index;
            let rho = density_to_write(p.radius[i], p.density[i], p.rmass[i]);
            let [x, y, z] = r.x;
            let [ix, iy, iz] = r.image;
            put(
                out,
                &atom_row,
                &[
                    Arg::Int(p.tag[i]),
                    Arg::Int(p.kind[i] as i64),
                    Arg::Float(2.0 * p.radius[i]),
                    Arg::Float(rho),
                    Arg::Float(x),
                    Arg::Float(y),
                    Arg::Float(z),
                    Arg::Int(ix.into()),
                    Arg::Int(iy.into()),
                    Arg::Int(iz.into()),
                ],
            )?;
        }
        write!(out, "\nVelocities\n\n")?;
        for r in &self.rows {
            let i = r.index;
            let ([vx, vy, vz], [wx, wy, wz]) = (p.v[i], p.omega[i]);
            let values = [vx, vy, vz, wx, wy, wz].map(Arg::Float);
            let mut args = [Arg::Int(p.tag[i]); 7];
            args[1..].copy_from_slice(&values);
            put(out, &velocity_row, &args)?;
        }
        Ok(())
    }
}

/// The density to write for a sphere of radius `r`, density `rho` and mass `m`: one
/// from which `read_data` computes `m` again, or the nearest mass it can (see the module
/// documentation).
fn density_to_write(r: f64, rho: f64, m: f64) -> f64 {
    if r == 0.0 {
        // LIGGGHTS writes the mass of a point particle (granroast has none)
        return m;
    }
    if sphere_mass(r, rho) == m {
        return rho;
    }
    let guess = m / sphere_mass(r, 1.0);
    // (a subnormal or non-finite guess is written as it is: no neighbours to look at)
    if !(guess.is_normal() && guess > 0.0) {
        return guess;
    }
    let bits = guess.to_bits();
    let miss = |c: f64| (sphere_mass(r, c) - m).abs();
    // the nearest mass, the guess on a tie (an exact one when there is one)
    (1..=DENSITY_ULPS)
        .flat_map(|k| [bits + k, bits - k])
        .map(f64::from_bits)
        .fold(guess, |best, c| if miss(c) < miss(best) { c } else { best })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_density_gives_the_mass_back() {
        // masses computed as fix insert/stream does: rho * (r^3 * 4 pi / 3)
        let (mut own, mut exact) = (0, 0);
        for k in 0..2000 {
            let r = 0.0005 + 1e-7 * k as f64;
            let rho = 2500.0 + 0.37 * k as f64;
            let m = rho * (r * r * r * 4.0 * std::f64::consts::PI / 3.0);
            let w = density_to_write(r, rho, m);
            let back = sphere_mass(r, w);
            assert!(
                back == m || back == m.next_up() || back == m.next_down(),
                "r {r} rho {rho}"
            );
            exact += usize::from(back == m);
            assert!((w - rho).abs() <= 1e-12 * rho);
            own += usize::from(w == rho);
        }
        // most keep their own density; some need another one
        assert!(own > 500 && own < exact && exact < 2000, "{own} {exact}");
        assert_eq!(
            density_to_write(0.001, 2500.0, sphere_mass(0.001, 2500.0)),
            2500.0
        );
    }

    #[test]
    fn numbers_are_written_as_liggghts_writes_them() {
        let f = Format::parse(ATOM_ROW).unwrap();
        let mut s = String::new();
        let args = [
            Arg::Int(5),
            Arg::Int(1),
            Arg::Float(0.004),
            Arg::Float(2500.0),
            Arg::Float(3.0433845800268864e-03),
            Arg::Float(-0.0),
            Arg::Float(1e-300),
            Arg::Int(1),
            Arg::Int(-2),
            Arg::Int(0),
        ];
        f.write(&mut s, &args).unwrap();
        assert_eq!(
            s,
            "5 1 4.0000000000000001e-03 2.5000000000000000e+03 3.0433845800268864e-03 -0.0000000000000000e+00 1.0000000000000000e-300 1 -2 0\n"
        );
    }
}
