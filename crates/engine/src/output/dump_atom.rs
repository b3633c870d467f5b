//! `dump ID group atom N FILE`: the LAMMPS `atom` text snapshots, as LAMMPS'
//! `DumpAtom` (and the LIGGGHTS versions that still had it) writes them:
//!
//! ```text
//! ITEM: TIMESTEP
//! <step>
//! ITEM: NUMBER OF ATOMS
//! <n>
//! ITEM: BOX BOUNDS xx yy zz      (boundary letters, e.g. pp pp ff)
//! <xlo> <xhi>                    (%g)
//! <ylo> <yhi>
//! <zlo> <zhi>
//! ITEM: ATOMS id type xs ys zs   (no blank at the end)
//! <id> <type> <xs> <ys> <zs>     (%d %d %g %g %g, no blank at the end)
//! ```
//!
//! Scaled coordinates (the default, `dump_modify scale yes`) are
//! `xs = (x - xlo) * (1 / (xhi - xlo))`, the product with the inverse as LAMMPS
//! computes it, so the digits agree with its `dump custom ... xs ys zs`. With `scale no`
//! the columns are `x y z`; with `image yes` the image counts `ix iy iz` follow
//! (`%d`). `dump_modify format` gives one conversion per column (LAMMPS takes one
//! string for the whole line; split at blanks it is the same). Rows are in memory order
//! unless `dump_modify sort id`.
//!
//! LIGGGHTS 3.8.0's program does not have this style any more (`Invalid dump style`,
//! although its manual lists it): granroast writes what the LAMMPS/LIGGGHTS source of
//! `dump_atom.cpp` writes.

use super::cformat::{Arg, Format};
use crate::simulation::Simulation;

/// Settings of an atom dump (`dump_modify scale` and `image`).
#[derive(Clone, Copy, Debug)]
pub struct AtomDump {
    /// Scaled coordinates `xs ys zs` (default yes).
    pub scale: bool,
    /// Image counts `ix iy iz` after the coordinates (default no).
    pub image: bool,
}

impl Default for AtomDump {
    fn default() -> Self {
        AtomDump {
            scale: true,
            image: false,
        }
    }
}

impl AtomDump {
    /// The column names, as the `ITEM: ATOMS` line gives them.
    pub fn fields(&self) -> Vec<String> {
        let mut f = vec!["id", "type"];
        f.extend(if self.scale {
            ["xs", "ys", "zs"]
        } else {
            ["x", "y", "z"]
        });
        if self.image {
            f.extend(["ix", "iy", "iz"]);
        }
        f.into_iter().map(String::from).collect()
    }

    /// The text of one snapshot; `formats` has one conversion per column of
    /// [`AtomDump::fields`].
    pub fn snapshot(
        &self,
        sim: &Simulation,
        group: u32,
        formats: &[Format],
        sort: bool,
    ) -> Result<String, String> {
        let w = &sim.world;
        let p = &w.particles;
        let mut rows: Vec<usize> = (0..p.nlocal).filter(|&i| p.mask[i] & group != 0).collect();
        if sort {
            rows.sort_by_key(|&i| p.tag[i]);
        }
        let (lo, hi) = w
            .domain
            .bounds
            .as_ref()
            .map(|b| (b.lo, b.hi))
            .unwrap_or(([0.0; 3], [1.0; 3]));
        let inv = [0, 1, 2].map(|d| 1.0 / (hi[d] - lo[d]));
        let fields = self.fields();
        let mut s = String::with_capacity(200 + rows.len() * fields.len() * 12);
        s.push_str(&format!(
            "ITEM: TIMESTEP\n{}\nITEM: NUMBER OF ATOMS\n{}\n",
            w.step,
            rows.len()
        ));
        super::dump::box_bounds(sim, &mut s)?;
        s.push_str("ITEM: ATOMS ");
        s.push_str(&fields.join(" "));
        s.push('\n');
        let int_col: Vec<bool> = formats
            .iter()
            .map(|f| f.kinds().first() == Some(&'d'))
            .collect();
        let mut values = [0.0f64; 8];
        for &i in &rows {
            values[0] = p.tag[i] as f64;
            values[1] = p.kind[i] as f64;
            for d in 0..3 {
                values[2 + d] = if self.scale {
                    (p.x[i][d] - lo[d]) * inv[d]
                } else {
                    p.x[i][d]
                };
                values[5 + d] = f64::from(p.image[i][d]);
            }
            for (c, fmt) in formats.iter().enumerate() {
                if c > 0 {
                    s.push(' ');
                }
                let v = values[c];
                let arg = if int_col[c] {
                    Arg::Int(v as i64)
                } else {
                    Arg::Float(v)
                };
                fmt.write(&mut s, &[arg])?;
            }
            s.push('\n');
        }
        Ok(s)
    }
}
