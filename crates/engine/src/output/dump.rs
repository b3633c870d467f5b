//! `dump ID group custom N FILE fields...`: LAMMPS text snapshots.
//!
//! Each snapshot is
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
//! ITEM: ATOMS <fields>
//! <values>                       (each value followed by one space)
//! ```
//!
//! as OVITO, Pizza.py and the LIGGGHTS post tools read it. Values are printed
//! with `%d` (integer attributes) or `%g`; `dump_modify ID format "..."` gives
//! one C format per column (the string is split at blanks, as LAMMPS does).
//! A `*` in the file name is replaced by the step (zero-padded to
//! `dump_modify pad` digits) and gives one file per snapshot; otherwise all
//! snapshots go to one file. Missing folders of the file name are created,
//! as LIGGGHTS does.
//!
//! Each snapshot is built as one text and written to its file with one write
//! as the step ends (as LAMMPS' default `dump_modify flush yes`: the file is
//! complete after every snapshot), so a failed write (a full disk) is an
//! error of the step that wrote it, naming the file and the system's reason.
//!
//! `custom/vtk` dumps are the same [`Dump`] with [`Style::Vtk`]; the VTK
//! writer is [`super::dump_vtk`]. `local` dumps ([`Style::Local`]) write the
//! local values of computes ([`super::dump_local`]) the same way, one text per snapshot.

use super::cformat::{Arg, Format};
use super::dump_vtk;
use super::values;
use crate::simulation::Simulation;
use std::fs::File;
use std::io::Write;

/// What a dump writes.
#[derive(Clone, Debug)]
pub enum Style {
    /// `custom`: LAMMPS text snapshots.
    Custom,
    /// `custom/vtk`: VTK files, one per snapshot.
    Vtk(dump_vtk::Vtk),
    /// `mesh/stl`: the meshes of `fix mesh/surface` as STL, one file per snapshot.
    MeshStl(super::dump_mesh_stl::MeshStl),
    /// `local`: the local values of computes ([`super::dump_local`]).
    Local(super::dump_local::LocalDump),
    /// `mesh/vtk` (also `mesh/gran/VTK`): meshes with per-triangle values as legacy VTK.
    MeshVtk(super::dump_mesh_vtk::MeshVtk),
    /// `euler/vtk`: the cells of `fix ave/euler` as legacy VTK.
    EulerVtk(super::dump_euler_vtk::EulerVtk),
    /// `atom`: LAMMPS atom text snapshots ([`super::dump_atom`]).
    Atom(super::dump_atom::AtomDump),
    /// `xyz`: XYZ text snapshots ([`super::dump_xyz`]).
    Xyz(super::dump_xyz::XyzDump),
    /// `atom/vtk`: the particles as a VTK XML grid ([`super::dump_atom_vtk`]).
    AtomVtk(super::dump_atom_vtk::AtomVtk),
    /// `local/gran/vtk`: contacts as VTK lines ([`super::dump_local_gran_vtk`]).
    LocalGranVtk(super::dump_local_gran_vtk::LocalGranVtk),
}

/// The file name of a dump that writes one file per snapshot (`mesh/stl`, `euler/vtk`):
/// it must hold a `*` for the step, as LIGGGHTS requires.
pub fn per_snapshot_file<'a>(
    args: &mut crate::script::Args<'a>,
    style: &str,
    example: &str,
) -> crate::error::Result<&'a crate::script::Word> {
    let fw = args.word("dump file name (with * for the step)")?;
    if !fw.text.contains('*') {
        return Err(crate::error::InputError::at(
            fw.span.clone(),
            format!(
                "dump {style} writes one file per snapshot: the file name needs a * for the step (e.g. {example}), as LIGGGHTS requires, found '{}'",
                fw.text
            ),
        ));
    }
    Ok(fw)
}

/// The fix a dump line names by `w`, which must be one that `fits`: otherwise an error
/// `fix ID is a STYLE fix{wrong}` or `unknown fix ID 'ID'{unknown}`.
pub fn named_fix<'s>(
    sim: &'s Simulation,
    w: &crate::script::Word,
    fits: impl Fn(&dyn crate::fix::Fix) -> bool,
    wrong: &str,
    unknown: &str,
) -> crate::error::Result<&'s dyn crate::fix::Fix> {
    match sim.fixes.iter().find(|f| f.header().id == w.text) {
        Some(f) if fits(f.as_ref()) => Ok(f.as_ref()),
        Some(f) => Err(crate::error::InputError::at(
            w.span.clone(),
            format!("fix {} is a {} fix{wrong}", w.text, f.header().style),
        )),
        None => Err(crate::error::InputError::at(
            w.span.clone(),
            format!("unknown fix ID '{}'{unknown}", w.text),
        )),
    }
}

/// Refuse a dump ID that is taken (`dump ID already exists: undump it first`).
pub fn check_free_id(sim: &Simulation, id: &crate::script::Word) -> crate::error::Result<()> {
    if sim.dumps.iter().any(|d| d.id == id.text) {
        return Err(crate::error::InputError::at(
            id.span.clone(),
            format!("dump {} already exists: undump it first", id.text),
        ));
    }
    Ok(())
}

/// A dump.
pub struct Dump {
    /// Dump ID.
    pub id: String,
    /// Group bit.
    pub group: u32,
    /// Write every this many steps.
    pub every: i64,
    /// File name (may contain `*`).
    pub file: String,
    /// Field names.
    pub fields: Vec<String>,
    /// One format per field.
    pub formats: Vec<Format>,
    /// `dump_modify sort id`.
    pub sort: bool,
    /// Last step written (a step is never written twice).
    pub last_step: Option<i64>,
    /// `custom` or `custom/vtk`.
    pub style: Style,
    /// `dump_modify pad`: digits of the step in the file name (0: as is).
    pub pad: usize,
    /// `dump_modify first yes`: write at the first output after the definition.
    pub first: bool,
    /// The file name's word in the `dump` command (for [`super::files::claim`]'s
    /// messages), when the dump was defined by one.
    pub at: Option<crate::error::Span>,
    /// The file of a dump without `*`, open from the first snapshot on.
    out: Option<File>,
}

impl Dump {
    /// A new dump with default formats.
    pub fn new(id: String, group: u32, every: i64, file: String, fields: Vec<String>) -> Self {
        let formats = fields
            .iter()
            .map(|f| {
                Format::parse(if values::is_integer(f) { "%d" } else { "%g" })
                    .expect("valid default format")
            })
            .collect();
        Dump {
            id,
            group,
            every,
            file,
            fields,
            formats,
            sort: false,
            last_step: None,
            style: Style::Custom,
            pad: 0,
            first: false,
            at: None,
            out: None,
        }
    }

    /// A new `custom/vtk` dump; the file name's ending picks the format.
    pub fn new_vtk(
        id: String,
        group: u32,
        every: i64,
        file: String,
        fields: Vec<String>,
    ) -> std::result::Result<Self, String> {
        let vtk = dump_vtk::Vtk::new(&file, &fields)?;
        let mut d = Dump::new(id, group, every, file, fields);
        d.style = Style::Vtk(vtk);
        Ok(d)
    }

    /// A new `local` dump of `fields` (names as written, resolved), with default formats.
    pub fn new_local(
        id: String,
        every: i64,
        file: String,
        names: Vec<String>,
        local: super::dump_local::LocalDump,
    ) -> Self {
        let mut d = Dump::new(id, 0, every, file, names);
        d.formats = local
            .fields
            .iter()
            .map(super::dump_local::default_format)
            .collect();
        d.style = Style::Local(local);
        d
    }

    /// Whether column `k` holds integers (a format for it may be `%d`): `id`, `type`,
    /// `ix`, ... of a custom dump, `index` of a local dump.
    pub fn integer_column(&self, k: usize) -> bool {
        match &self.style {
            Style::Local(l) => l.fields.get(k) == Some(&super::dump_local::LocalField::Index),
            _ => self.fields.get(k).is_some_and(|f| values::is_integer(f)),
        }
    }

    /// The names (with `*` for the step) of every file the dump writes: its file, and a
    /// `custom/vtk` dump's pieces and bounding-box files.
    pub fn files(&self) -> Vec<String> {
        match &self.style {
            Style::Custom
            | Style::MeshStl(_)
            | Style::Local(_)
            | Style::MeshVtk(_)
            | Style::EulerVtk(_)
            | Style::Atom(_)
            | Style::Xyz(_)
            | Style::AtomVtk(_)
            | Style::LocalGranVtk(_) => vec![self.file.clone()],
            Style::Vtk(v) => v.files(&self.file),
        }
    }

    /// Is this a `custom/vtk` dump?
    pub fn is_vtk(&self) -> bool {
        matches!(self.style, Style::Vtk(_))
    }

    /// The default formats again (`dump_modify format none`).
    pub fn reset_formats(&mut self) {
        if let Style::Local(l) = &self.style {
            self.formats = l
                .fields
                .iter()
                .map(super::dump_local::default_format)
                .collect();
            return;
        }
        let fresh = Dump::new(String::new(), 0, 1, String::new(), self.fields.clone());
        self.formats = fresh.formats;
    }

    /// Should the dump write at `step`?
    pub fn due(&self, step: i64) -> bool {
        if self.last_step == Some(step) {
            return false;
        }
        (self.first && self.last_step.is_none()) || (self.every > 0 && step % self.every == 0)
    }

    /// The step as it goes into file names (zero-padded to `pad` digits).
    pub fn step_text(&self, step: i64) -> String {
        format!("{step:0width$}", width = self.pad)
    }

    /// The file name for `step`: the first `*` replaced by the step text.
    pub fn file_name(&self, step: i64) -> String {
        self.file.replacen('*', &self.step_text(step), 1)
    }

    /// Write one snapshot of the simulation's current state.
    pub fn write(&mut self, sim: &Simulation) -> std::result::Result<(), String> {
        let step = sim.world.step;
        if let Style::Vtk(v) = &self.style {
            let name = self.file_name(step);
            v.write(
                sim,
                self.group,
                self.sort,
                &self.file,
                &name,
                &self.step_text(step),
            )?;
            self.last_step = Some(step);
            return Ok(());
        }
        if let Style::MeshStl(m) = &self.style {
            m.write(sim, &self.file_name(step))?;
            self.last_step = Some(step);
            return Ok(());
        }
        if let Style::MeshVtk(m) = &self.style {
            m.write(sim, &self.file_name(step))?;
            self.last_step = Some(step);
            return Ok(());
        }
        if let Style::EulerVtk(e) = &self.style {
            e.write(sim, &self.file_name(step))?;
            self.last_step = Some(step);
            return Ok(());
        }
        if let Style::AtomVtk(a) = &self.style {
            a.write(sim, self.group, self.sort, &self.file_name(step))?;
            self.last_step = Some(step);
            return Ok(());
        }
        if let Style::LocalGranVtk(g) = &self.style {
            g.write(sim, &self.file_name(step))?;
            self.last_step = Some(step);
            return Ok(());
        }
        let text = match &self.style {
            Style::Local(l) => super::dump_local::snapshot(sim, l, &self.fields, &self.formats)?,
            Style::Atom(a) => a.snapshot(sim, self.group, &self.formats, self.sort)?,
            Style::Xyz(x) => x.snapshot(sim, self.group, &self.formats, self.sort)?,
            _ => snapshot(sim, self.group, &self.fields, &self.formats, self.sort)?,
        };
        if self.file.contains('*') {
            let name = self.file_name(step);
            dump_vtk::ensure_dir(&name)?;
            std::fs::write(&name, text)
                .map_err(|e| format!("cannot write dump file {name}: {e}"))?;
        } else {
            self.append(&text)?;
        }
        self.last_step = Some(step);
        Ok(())
    }

    /// Add a snapshot's text to the one file of a dump without `*` (created,
    /// empty, at the first snapshot).
    fn append(&mut self, text: &str) -> std::result::Result<(), String> {
        let out = match self.out.as_mut() {
            Some(out) => out,
            None => {
                dump_vtk::ensure_dir(&self.file)?;
                let f = File::create(&self.file)
                    .map_err(|e| format!("cannot open dump file {}: {e}", self.file))?;
                self.out.insert(f)
            }
        };
        out.write_all(text.as_bytes())
            .map_err(|e| format!("cannot write dump file {}: {e}", self.file))
    }
}

/// The text of one snapshot.
pub fn snapshot(
    sim: &Simulation,
    group: u32,
    fields: &[String],
    formats: &[Format],
    sort: bool,
) -> std::result::Result<String, String> {
    let w = &sim.world;
    let p = &w.particles;
    let cols: Vec<Vec<f64>> = fields
        .iter()
        .map(|f| values::per_particle(sim, f))
        .collect::<std::result::Result<_, _>>()?;
    let mut rows: Vec<usize> = (0..p.nlocal).filter(|&i| p.mask[i] & group != 0).collect();
    if sort {
        rows.sort_by_key(|&i| p.tag[i]);
    }
    let mut s = String::with_capacity(64 + rows.len() * fields.len() * 12);
    s.push_str(&format!(
        "ITEM: TIMESTEP\n{}\nITEM: NUMBER OF ATOMS\n{}\n",
        w.step,
        rows.len()
    ));
    box_bounds(sim, &mut s)?;
    s.push_str("ITEM: ATOMS");
    for f in fields {
        s.push(' ');
        s.push_str(f);
    }
    s.push_str(" \n");
    let int_col: Vec<bool> = formats
        .iter()
        .map(|f| f.kinds().first() == Some(&'d'))
        .collect();
    for &i in &rows {
        for (c, fmt) in formats.iter().enumerate() {
            let v = cols[c][i];
            let arg = if int_col[c] {
                Arg::Int(v as i64)
            } else {
                Arg::Float(v)
            };
            fmt.write(&mut s, &[arg])?;
            s.push(' ');
        }
        s.push('\n');
    }
    Ok(s)
}

/// The `ITEM: BOX BOUNDS` lines of a snapshot (the boundary letters, then each axis's
/// bounds with `%g`).
pub fn box_bounds(sim: &Simulation, s: &mut String) -> std::result::Result<(), String> {
    let w = &sim.world;
    s.push_str(&format!("ITEM: BOX BOUNDS {}\n", w.domain.flags()));
    let g = Format::parse("%g").expect("valid format");
    let b = w.domain.bounds.clone().unwrap_or(crate::domain::BoxBounds {
        lo: [0.0; 3],
        hi: [0.0; 3],
    });
    for d in 0..3 {
        g.write(s, &[Arg::Float(b.lo[d])])?;
        s.push(' ');
        g.write(s, &[Arg::Float(b.hi[d])])?;
        s.push('\n');
    }
    Ok(())
}
