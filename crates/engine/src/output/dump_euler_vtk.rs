//! `dump ID group euler/vtk N FILE [fix-ID]`: the cells of a `fix ave/euler` as legacy
//! ASCII VTK polydata, one file per snapshot, as LIGGGHTS 3.8.0's `DumpEulerVTK` writes
//! them:
//!
//! ```text
//! # vtk DataFile Version 2.0
//! LIGGGHTS mesh/VTK export
//! ASCII
//! DATASET POLYDATA
//! POINTS <n> float
//! <x> <y> <z>                     (cell centres, %f, in cell order)
//! VERTICES <n> <2n>
//! 1 <k>                           (k = 0 .. n-1)
//! POINT_DATA <n>
//! VECTORS v_avg float
//! <vx> <vy> <vz>
//! SCALARS volumefraction float 1
//! LOOKUP_TABLE default
//! <value>
//! SCALARS radius float 1          (and the same for pressure)
//! ```
//!
//! Every number is printed with C's `%f`. The file name must hold a `*` (LIGGGHTS:
//! "You should use a filename like 'dump*.vtk'"), replaced by the step. The group is
//! not used. LIGGGHTS takes the first `fix ave/euler` (at the run's start; none is an
//! error) and ignores further words; granroast takes the fix named by the optional last
//! word, else the first `fix ave/euler` when the snapshot is written.

use super::cformat::{Arg, Format};
use crate::error::InputError;
use crate::fix::Fix;
use crate::simulation::Simulation;

/// What a `euler/vtk` dump writes.
#[derive(Clone, Debug)]
pub struct EulerVtk {
    /// The fix ave/euler named on the dump line, if any.
    pub fix: Option<String>,
}

/// Whether `f` is a fix ave/euler or its other name ave/euler/stress (LIGGGHTS 3.8.0's
/// dump takes only a fix of style `ave/euler`: with an `ave/euler/stress` fix it stops with
/// "need a fix ave/euler", measured).
fn is_ave_euler(f: &dyn crate::fix::Fix) -> bool {
    f.header().style.starts_with("ave/euler")
}

impl EulerVtk {
    /// The fix whose cells are written.
    fn fix<'a>(&self, sim: &'a Simulation) -> Result<&'a dyn Fix, String> {
        let found = match &self.fix {
            Some(id) => sim.fixes.iter().find(|f| &f.header().id == id).ok_or_else(|| {
                format!("dump euler/vtk: fix {id} (ave/euler) no longer exists")
            })?,
            None => sim
                .fixes
                .iter()
                .find(|f| is_ave_euler(f.as_ref()))
                .ok_or_else(|| {
                    "dump euler/vtk needs a fix ave/euler (LIGGGHTS: Illegal dump euler/vtk command, need a fix ave/euler)".to_string()
                })?,
        };
        Ok(found.as_ref())
    }

    /// Write the snapshot to `name`.
    pub fn write(&self, sim: &Simulation, name: &str) -> Result<(), String> {
        let fix = self.fix(sim)?;
        let w = &sim.world;
        let f = Format::parse("%f").map_err(|e| e.to_string())?;
        // the cells: f_ID[1] of them, row I of f_ID[I][J] (1-3 centre, 4 volume fraction,
        // 5-7 velocity, 8 pressure, 15 radius)
        let n = fix.vector(w, 1).unwrap_or(0.0) as usize;
        let value = |row: usize, col: usize| fix.array(w, row, col).unwrap_or(0.0);
        let mut s = String::with_capacity(64 + n * 120);
        let put = |s: &mut String, cols: &[usize], row: usize| -> Result<(), String> {
            for (k, &c) in cols.iter().enumerate() {
                if k > 0 {
                    s.push(' ');
                }
                f.write(s, &[Arg::Float(value(row, c))])?;
            }
            s.push('\n');
            Ok(())
        };
        s.push_str("# vtk DataFile Version 2.0\nLIGGGHTS mesh/VTK export\nASCII\n");
        s.push_str(&format!("DATASET POLYDATA\nPOINTS {n} float\n"));
        for r in 1..=n {
            put(&mut s, &[1, 2, 3], r)?;
        }
        s.push_str(&format!("VERTICES {n} {}\n", 2 * n));
        for k in 0..n {
            s.push_str(&format!("1 {k}\n"));
        }
        s.push_str(&format!("POINT_DATA {n}\nVECTORS v_avg float\n"));
        for r in 1..=n {
            put(&mut s, &[5, 6, 7], r)?;
        }
        for (title, col) in [("volumefraction", 4), ("radius", 15), ("pressure", 8)] {
            s.push_str(&format!("SCALARS {title} float 1\nLOOKUP_TABLE default\n"));
            for r in 1..=n {
                put(&mut s, &[col], r)?;
            }
        }
        super::dump_vtk::ensure_dir(name)?;
        std::fs::write(name, s).map_err(|e| format!("cannot write dump file {name}: {e}"))
    }
}

/// `dump ID group euler/vtk N FILE [fix-ID]` (the words after the style).
pub fn define(
    sim: &mut Simulation,
    args: &mut crate::script::Args,
    id: &crate::script::Word,
    group: u32,
) -> crate::error::Result<()> {
    let every = args.positive("dump interval N")? as i64;
    let fw = super::dump::per_snapshot_file(args, "euler/vtk", "euler*.vtk")?;
    if fw.text.contains('%') {
        return Err(InputError::at(
            fw.span.clone(),
            "dump euler/vtk writes one file for all processes: a % in the file name is refused, as LIGGGHTS refuses it",
        ));
    }
    let mut fix = None;
    if let Some(w) = args.peek() {
        args.word("fix ave/euler ID")?;
        super::dump::named_fix(
            sim,
            w,
            is_ave_euler,
            ": dump euler/vtk writes the cells of a fix ave/euler",
            ": dump euler/vtk takes the ID of a fix ave/euler",
        )?;
        fix = Some(w.text.clone());
    }
    args.finish()?;
    super::dump::check_free_id(sim, id)?;
    let mut d = super::dump::Dump::new(id.text.clone(), group, every, fw.text.clone(), Vec::new());
    d.style = super::dump::Style::EulerVtk(EulerVtk { fix });
    d.at = Some(fw.span.clone());
    super::files::claim(sim, super::files::Output::Dump(&id.text), fw, &d.files())?;
    sim.dumps.push(d);
    Ok(())
}
