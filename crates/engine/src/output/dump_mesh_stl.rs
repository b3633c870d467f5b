//! `dump ID group mesh/stl N FILE [mesh IDs]`: the meshes of `fix mesh/surface` as ASCII
//! STL, one file per snapshot, as LIGGGHTS 3.8.0 writes them (measured):
//!
//! ```text
//! solid LIGGGHTS_STL_EXPORT
//!   facet normal <nx> <ny> <nz>
//!     outer loop
//!       vertex <x> <y> <z>        (three times)
//!     endloop
//!   endfacet
//! ...
//! endsolid LIGGGHTS_STL_EXPORT
//! ```
//!
//! Every number is printed with `%g` (so a normal component computed as `-0` prints `-0`);
//! the normal is the mesh's `e_0 × e_1`, not the one in the file read. All the listed
//! meshes (all `fix mesh/surface` meshes, in the order of definition, when none is listed)
//! go into one solid. The file name must hold a `*` (LIGGGHTS: "You should use a filename
//! like 'dump*.stl'"), replaced by the step. The group is not used (LIGGGHTS ignores it).

use super::cformat::{Arg, Format};
use crate::mesh::Mesh;
use crate::simulation::Simulation;

/// What a `mesh/stl` dump writes.
#[derive(Clone, Debug)]
pub struct MeshStl {
    /// The fix IDs of the meshes to write; empty: every mesh.
    pub meshes: Vec<String>,
}

impl MeshStl {
    /// The meshes to write, in order; an error names a listed fix that is gone.
    fn meshes<'a>(&self, sim: &'a Simulation) -> Result<Vec<&'a Mesh>, String> {
        let meshes = &sim.world.meshes;
        if self.meshes.is_empty() {
            return Ok(sim
                .fixes
                .iter()
                .filter_map(|f| f.mesh_id())
                .filter_map(|id| meshes.get(id))
                .map(|m| &m.mesh)
                .collect());
        }
        self.meshes
            .iter()
            .map(|id| {
                meshes.get(id).map(|m| &m.mesh).ok_or_else(|| {
                    format!("dump mesh/stl: fix {id} (mesh/surface) no longer exists")
                })
            })
            .collect()
    }

    /// Write the snapshot to `name`.
    pub fn write(&self, sim: &Simulation, name: &str) -> Result<(), String> {
        let text = stl_text(&self.meshes(sim)?)?;
        super::dump_vtk::ensure_dir(name)?;
        std::fs::write(name, text).map_err(|e| format!("cannot write dump file {name}: {e}"))
    }
}

/// The STL text of `meshes`, in LIGGGHTS's layout.
pub fn stl_text(meshes: &[&Mesh]) -> Result<String, String> {
    let g = Format::parse("%g").map_err(|e| e.to_string())?;
    let three = |s: &mut String, v: &[f64; 3]| -> Result<(), String> {
        for (k, x) in v.iter().enumerate() {
            if k > 0 {
                s.push(' ');
            }
            g.write(s, &[Arg::Float(*x)])?;
        }
        s.push('\n');
        Ok(())
    };
    let mut s = String::from("solid LIGGGHTS_STL_EXPORT\n");
    for m in meshes {
        for i in 0..m.len() {
            s.push_str("  facet normal ");
            three(&mut s, &m.normal[i])?;
            s.push_str("    outer loop\n");
            for node in &m.nodes[i] {
                s.push_str("      vertex ");
                three(&mut s, node)?;
            }
            s.push_str("    endloop\n  endfacet\n");
        }
    }
    s.push_str("endsolid LIGGGHTS_STL_EXPORT\n");
    Ok(s)
}

/// `dump ID group mesh/stl N FILE [mesh IDs]` (the words after the style): defines the
/// dump. `id` is the dump ID's word, `group` the group bit (not used).
pub fn define(
    sim: &mut Simulation,
    args: &mut crate::script::Args,
    id: &crate::script::Word,
    group: u32,
) -> crate::error::Result<()> {
    use crate::error::InputError;
    let every = args.positive("dump interval N")? as i64;
    let fw = super::dump::per_snapshot_file(args, "mesh/stl", "mesh*.stl")?;
    let mut meshes = Vec::new();
    while let Some(w) = args.peek() {
        args.word("mesh ID")?;
        match w.text.as_str() {
            "local" | "all" | "owned" => {
                return Err(InputError::at(
                    w.span.clone(),
                    format!("dump mesh/stl {}: granroast runs one process, which writes the whole mesh; leave the keyword out", w.text),
                ))
            }
            "ghost" | "region" => {
                return Err(InputError::at(
                    w.span.clone(),
                    format!("dump mesh/stl {} is not supported yet by granroast", w.text),
                ))
            }
            _ => {}
        }
        let takes = ": dump mesh/stl takes fix mesh/surface IDs";
        let wrong = format!(", not a mesh{takes}");
        super::dump::named_fix(sim, w, |f| f.mesh_id().is_some(), &wrong, takes)?;
        meshes.push(w.text.clone());
    }
    super::dump::check_free_id(sim, id)?;
    let mut d = super::dump::Dump::new(id.text.clone(), group, every, fw.text.clone(), Vec::new());
    d.style = super::dump::Style::MeshStl(MeshStl { meshes });
    d.at = Some(fw.span.clone());
    super::files::claim(sim, super::files::Output::Dump(&id.text), fw, &d.files())?;
    sim.dumps.push(d);
    Ok(())
}
