//! `dump ID group xyz N FILE`: XYZ snapshots (the format of VMD, OVITO, Jmol), as
//! LIGGGHTS 3.8.0's `DumpXYZ` writes them (read off `dump_xyz.cpp`, measured):
//!
//! ```text
//! <n>                            (particles of the group)
//! Atoms. Timestep: <step>
//! <element> <x> <y> <z>          (%s %g %g %g, one line per particle)
//! ```
//!
//! The element of a particle is its type number (`1`, `2`, ...) unless
//! `dump_modify element` names one per type. The rows are sorted by ID by default (the
//! dump's `sort` is on from the start, as LIGGGHTS sets it); `dump_modify sort off` gives
//! memory order. `dump_modify format` gives one conversion per column `type x y z`: the
//! coordinates' conversions are used; the element column's is used when it is a `%s`
//! (with its width, flags, precision), otherwise the element is written as its text.
//! Without a `*` in the file name every snapshot is appended to one file.

use super::cformat::{Arg, Format};
use crate::simulation::Simulation;
use std::fmt::Write as _;

/// Settings of an xyz dump.
#[derive(Clone, Debug, Default)]
pub struct XyzDump {
    /// Element names per type (`dump_modify element`), index type-1; empty: the type number.
    pub elements: Vec<String>,
}

/// The columns of an xyz dump, as `dump_modify format` counts them.
pub fn fields() -> Vec<String> {
    ["type", "x", "y", "z"].map(String::from).to_vec()
}

impl XyzDump {
    /// The text of one snapshot; `formats` has one conversion per column of [`fields`].
    pub fn snapshot(
        &self,
        sim: &Simulation,
        group: u32,
        formats: &[Format],
        sort: bool,
    ) -> Result<String, String> {
        let p = &sim.world.particles;
        let mut rows: Vec<usize> = (0..p.nlocal).filter(|&i| p.mask[i] & group != 0).collect();
        if sort {
            rows.sort_by_key(|&i| p.tag[i]);
        }
        let mut s = String::with_capacity(64 + rows.len() * 48);
        s.push_str(&format!(
            "{}\nAtoms. Timestep: {}\n",
            rows.len(),
            sim.world.step
        ));
        // a `%s` element format is used; a number conversion there is not (the element is
        // written as its text)
        let element_format = formats
            .first()
            .filter(|f| f.conversions() == 1 && f.kinds()[0] == 's');
        let mut number = String::new();
        for &i in &rows {
            let t = p.kind[i];
            let name = match self.elements.get(t.wrapping_sub(1)) {
                Some(name) => name.as_str(),
                None => {
                    number.clear();
                    let _ = write!(number, "{t}");
                    number.as_str()
                }
            };
            match element_format {
                Some(f) => f.write(&mut s, &[Arg::Str(name)])?,
                None => s.push_str(name),
            }
            for d in 0..3 {
                s.push(' ');
                formats[d + 1].write(&mut s, &[Arg::Float(p.x[i][d])])?;
            }
            s.push('\n');
        }
        Ok(s)
    }
}
