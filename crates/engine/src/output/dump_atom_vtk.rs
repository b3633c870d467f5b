//! `dump ID group atom/vtk N FILE`: the particles as a VTK XML unstructured grid, as
//! LIGGGHTS 3.8.0's `DumpATOMVTK` writes them (read off `dump_atom_vtk.cpp`, measured with
//! the 3.8.0 program):
//!
//! * always the XML `UnstructuredGrid` format, ASCII, whatever the file name's ending
//!   (LIGGGHTS writes it with `vtkXMLUnstructuredGridWriter` also into `a_*.vtk`);
//! * one point (the position) and one `VERTEX` cell per particle of the group, sorted
//!   by ID (the dump's `sort` is on from the start, as LIGGGHTS sets it;
//!   `dump_modify sort off` gives memory order);
//! * point data, in this order: `radii` (Float64), `id`, `type`, `proc` (Int32; the
//!   process, always 0), `mass` (Float64), `velocity_lin`, `velocity_ang` (the angular
//!   velocity), `force` (Float64, 3 components);
//! * no bounding-box file (unlike `custom/vtk`); without a `*` each snapshot overwrites
//!   the file.
//!
//! The text is [`super::dump_vtk::xml`]'s: points and values as doubles in the shortest
//! form that reads back to the same bits (LIGGGHTS: Float32 points).

use super::dump_vtk::{self, Frame, FrameArray};
use crate::simulation::Simulation;

/// Settings of an atom/vtk dump (none: the arrays are fixed).
#[derive(Clone, Debug, Default)]
pub struct AtomVtk;

fn array(name: &str, ncomp: usize, int: bool, n: usize) -> FrameArray {
    FrameArray {
        name: name.to_string(),
        ncomp,
        int,
        values: Vec::with_capacity(n * ncomp),
    }
}

impl AtomVtk {
    /// The snapshot of the particles in `group`.
    pub fn frame(&self, sim: &Simulation, group: u32, sort: bool) -> Frame {
        let p = &sim.world.particles;
        let mut rows: Vec<usize> = (0..p.nlocal).filter(|&i| p.mask[i] & group != 0).collect();
        if sort {
            rows.sort_by_key(|&i| p.tag[i]);
        }
        let n = rows.len();
        let mut a = [
            array("radii", 1, false, n),
            array("id", 1, true, n),
            array("type", 1, true, n),
            array("proc", 1, true, n),
            array("mass", 1, false, n),
            array("velocity_lin", 3, false, n),
            array("velocity_ang", 3, false, n),
            array("force", 3, false, n),
        ];
        for &i in &rows {
            a[0].values.push(p.radius[i]);
            a[1].values.push(p.tag[i] as f64);
            a[2].values.push(p.kind[i] as f64);
            a[3].values.push(0.0);
            a[4].values.push(p.rmass[i]);
            a[5].values.extend(p.v[i]);
            a[6].values.extend(p.omega[i]);
            a[7].values.extend(p.f[i]);
        }
        Frame {
            points: rows.iter().map(|&i| p.x[i]).collect(),
            arrays: a.into_iter().collect(),
        }
    }

    /// Write the snapshot to `name`.
    pub fn write(
        &self,
        sim: &Simulation,
        group: u32,
        sort: bool,
        name: &str,
    ) -> Result<(), String> {
        let text = dump_vtk::xml(&self.frame(sim, group, sort), false);
        dump_vtk::ensure_dir(name)?;
        std::fs::write(name, text).map_err(|e| format!("cannot write dump file {name}: {e}"))
    }
}
