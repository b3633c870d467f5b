//! `dump ID group local N FILE index c_ID[1] c_ID[2] ...`: the local values of computes
//! (one row per contact of `compute pair/gran/local` or `wall/gran/local`), as LIGGGHTS
//! 3.8.0's `dump local` writes them (measured):
//!
//! ```text
//! ITEM: TIMESTEP
//! <step>
//! ITEM: NUMBER OF ENTRIES
//! <rows>
//! ITEM: BOX BOUNDS xx yy zz
//! <xlo> <xhi>                    (%g)
//! <ylo> <yhi>
//! <zlo> <zhi>
//! ITEM: ENTRIES index c_c[1] ... (the fields as written, then a space)
//! <values>                       (each value followed by one space)
//! ```
//!
//! `index` is the row number from 1 (`%d`); a compute column `c_ID[N]` (N from 1) is
//! printed with `%g` unless `dump_modify format` says otherwise. Every compute of one dump
//! must give the same number of rows (LIGGGHTS: "Dump local count is not consistent across
//! input fields"). The dump's group is not used (nor in LIGGGHTS: the computes' groups
//! select the rows). At least one field must be a compute.

use super::cformat::{Arg, Format};
use crate::compute::LocalData;
use crate::simulation::Simulation;

/// One column of a local dump.
#[derive(Clone, Debug, PartialEq, Eq)]
pub enum LocalField {
    /// The row number, from 1.
    Index,
    /// Column `col` (1-based) of the local values of compute `id`.
    Compute {
        /// The compute's ID.
        id: String,
        /// The column, from 1.
        col: usize,
    },
}

/// The fields of a local dump.
#[derive(Clone, Debug, Default)]
pub struct LocalDump {
    /// The fields, in the order written.
    pub fields: Vec<LocalField>,
}

/// Resolve one field of `dump local` (at definition time: the compute must exist and
/// give local values with that column).
pub fn parse_field(sim: &Simulation, name: &str) -> std::result::Result<LocalField, String> {
    if name == "index" {
        return Ok(LocalField::Index);
    }
    let Some(r) = crate::output::values::parse_reference(name) else {
        return Err(format!(
            "invalid dump local field '{name}': expected index or c_ID[N] (the column of a local compute such as pair/gran/local)"
        ));
    };
    let r = r?;
    if r.index2.is_some() {
        return Err(format!(
            "'{name}': a local compute's column takes one index, c_ID[N]"
        ));
    }
    match r.kind {
        'c' => {}
        'f' => {
            if !sim.fixes.iter().any(|f| f.header().id == r.id) {
                return Err(format!("unknown fix ID '{}'", r.id));
            }
            return Err(format!(
                "fix {} has no local values: dump local writes the columns of local computes (c_ID[N])",
                r.id
            ));
        }
        _ => {
            return Err(format!(
                "dump local cannot write variables ('{name}'): it writes index and the columns of local computes (c_ID[N])"
            ))
        }
    }
    let Some(c) = sim.computes.iter().find(|c| c.header().id == r.id) else {
        return Err(format!("unknown compute ID '{}'", r.id));
    };
    let Some(ncols) = c.local_columns() else {
        return Err(format!(
            "compute {} ({}) has no local values: dump local writes the columns of local computes such as pair/gran/local and wall/gran/local",
            r.id,
            c.header().style
        ));
    };
    match r.index {
        None | Some(0) => Err(format!(
            "compute {} gives a local array of {ncols} columns: name a column, c_{}[1] to c_{}[{ncols}]",
            r.id, r.id, r.id
        )),
        Some(n) if n > ncols => Err(format!(
            "'{name}': compute {} has {ncols} local columns",
            r.id
        )),
        Some(n) => Ok(LocalField::Compute {
            id: r.id.to_string(),
            col: n,
        }),
    }
}

/// The text of one snapshot (`names` as written on the dump's line, one format per field).
pub fn snapshot(
    sim: &Simulation,
    dump: &LocalDump,
    names: &[String],
    formats: &[Format],
) -> std::result::Result<String, String> {
    // each compute evaluated once
    let mut datas: Vec<(&str, LocalData)> = Vec::new();
    for f in &dump.fields {
        let LocalField::Compute { id, .. } = f else {
            continue;
        };
        if datas.iter().any(|(d, _)| d == id) {
            continue;
        }
        let Some(c) = sim.computes.iter().find(|c| c.header().id == *id) else {
            return Err(format!("dump local: compute {id} no longer exists"));
        };
        let Some(data) = c.local(sim) else {
            return Err(format!("dump local: compute {id} has no local values"));
        };
        datas.push((id, data?));
    }
    let rows = datas.first().map_or(0, |(_, d)| d.rows());
    if let Some((id, d)) = datas.iter().find(|(_, d)| d.rows() != rows) {
        return Err(format!(
            "dump local: the computes give different numbers of rows ({} has {}, {} has {rows}): LIGGGHTS requires the same count",
            id,
            d.rows(),
            datas[0].0
        ));
    }
    let cols: Vec<Option<(&LocalData, usize)>> = dump
        .fields
        .iter()
        .map(|f| match f {
            LocalField::Index => None,
            LocalField::Compute { id, col } => datas
                .iter()
                .find(|(d, _)| d == id)
                .map(|(_, data)| (data, *col)),
        })
        .collect();
    let int_col: Vec<bool> = formats
        .iter()
        .map(|f| f.kinds().first() == Some(&'d'))
        .collect();
    let w = &sim.world;
    let mut s = String::with_capacity(128 + rows * names.len() * 12);
    s.push_str(&format!(
        "ITEM: TIMESTEP\n{}\nITEM: NUMBER OF ENTRIES\n{rows}\n",
        w.step
    ));
    super::dump::box_bounds(sim, &mut s)?;
    s.push_str("ITEM: ENTRIES");
    for n in names {
        s.push(' ');
        s.push_str(n);
    }
    s.push_str(" \n");
    for row in 0..rows {
        for (c, fmt) in formats.iter().enumerate() {
            let v = match cols[c] {
                None => (row + 1) as f64,
                Some((data, col)) => data.get(row, col),
            };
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

/// The default format of a field: `%d` for `index`, `%g` for compute columns.
pub fn default_format(field: &LocalField) -> Format {
    Format::parse(match field {
        LocalField::Index => "%d",
        LocalField::Compute { .. } => "%g",
    })
    .expect("valid default format")
}
