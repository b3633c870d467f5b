//! Output commands: thermo, thermo_style, thermo_modify, dump, dump_modify,
//! undump, write_dump. A keyword of thermo_modify, dump_modify or write_dump's
//! `modify` given twice keeps its last value, as in LIGGGHTS, with a warning
//! (thermo_modify's `format` once per target: `format 2` and `format 3` are two).

use crate::error::{InputError, Result};
use crate::output::cformat::Format;
use crate::output::dump::{self, Dump, Style};
use crate::output::{dump_local, files, thermo, values};
use crate::script::cursor::Seen;
use crate::script::{Args, Word};
use crate::simulation::Simulation;
use crate::world::LostPolicy;

/// `thermo N`.
pub fn thermo(sim: &mut Simulation, args: &mut Args) -> Result<()> {
    let n = args.usize("thermo output interval")?;
    args.finish()?;
    sim.thermo.every = n as i64;
    Ok(())
}

fn check_keyword(sim: &Simulation, w: &Word) -> Result<()> {
    let k = w.text.as_str();
    if thermo::KEYWORDS.contains(&k) {
        return Ok(());
    }
    let bad = |m: String| Err(InputError::at(w.span.clone(), m));
    match values::parse_reference(k) {
        // LIGGGHTS 3.8.0 has no `temp` keyword either, but its built-in compute
        None if k == "temp" => bad(
            "thermo keyword 'temp' does not exist (nor in LIGGGHTS 3.8.0): print the built-in temperature compute, c_thermo_temp".to_string(),
        ),
        None => bad(format!(
            "unknown thermo keyword '{k}': granroast has {} and c_ID, c_ID[N], f_ID, f_ID[N], v_name",
            thermo::KEYWORDS.join(" ")
        )),
        Some(Err(e)) => bad(e),
        Some(Ok(r)) => match r.kind {
            'c' if !sim.computes.iter().any(|c| c.header().id == r.id) => bad(format!("unknown compute ID '{}'", r.id)),
            'f' if !sim.fixes.iter().any(|f| f.header().id == r.id) => bad(format!("unknown fix ID '{}'", r.id)),
            'v' if !sim.variables.contains(r.id) => bad(format!("unknown variable '{}'", r.id)),
            'c' | 'f' => match thermo::keyword_value(sim, k, 0) {
                // a compute or fix without that global value: say so here, not at `run`
                Err(m) if m.contains("has no global") => bad(m),
                _ => Ok(()),
            },
            _ => Ok(()),
        },
    }
}

/// `thermo_style custom keywords...` (also `one`, the default columns).
pub fn thermo_style(sim: &mut Simulation, args: &mut Args) -> Result<()> {
    let style = args.choice("thermo style", &["custom", "one", "multi"])?;
    match style {
        "one" => {
            args.finish()?;
            sim.thermo.keywords = vec!["step".into(), "atoms".into(), "ke".into()];
        }
        "multi" => {
            return Err(
                args.error_last("thermo_style multi is not supported yet by granroast: use custom")
            )
        }
        _ => {
            let mut keys = Vec::new();
            while let Some(w) = args.peek() {
                args.word("keyword")?;
                check_keyword(sim, w)?;
                keys.push(w.text.clone());
            }
            if keys.is_empty() {
                return Err(args
                    .error_next("missing argument: expected thermo keywords (step atoms ke ...)"));
            }
            // as LAMMPS/LIGGGHTS, a new thermo_style drops earlier thermo_modify formats and norm
            let every = sim.thermo.every;
            sim.thermo = crate::output::thermo::Thermo {
                every,
                keywords: keys,
                ..Default::default()
            };
        }
    }
    Ok(())
}

fn parse_format(w: &Word) -> Result<Format> {
    numeric_format(w, &w.text)
}

/// One C conversion for a number (`%d`, `%g`, `%.8e`, ...), checked when the command is read.
fn numeric_format(w: &Word, text: &str) -> Result<Format> {
    let f = Format::parse(text)
        .map_err(|e| InputError::at(w.span.clone(), format!("bad format: {e}")))?;
    if f.conversions() != 1 {
        return Err(InputError::at(
            w.span.clone(),
            format!(
                "format '{text}' must hold exactly one conversion, found {}",
                f.conversions()
            ),
        ));
    }
    if f.kinds()[0] == 's' {
        return Err(InputError::at(
            w.span.clone(),
            format!("format '{text}' converts a string: thermo and dump values are numbers (use %d, %g, %e or %f)"),
        ));
    }
    Ok(f)
}

/// One format per dump column; a real-valued column (anything but id, type, ix, iy, iz
/// of a custom dump, index of a local dump) needs a float conversion. The element column
/// of an xyz dump also takes `%s` (LIGGGHTS's default there).
fn dump_formats(w: &Word, parts: &[&str], d: &Dump) -> Result<Vec<Format>> {
    parts
        .iter()
        .zip(&d.fields)
        .enumerate()
        .map(|(k, (part, field))| {
            if k == 0 && matches!(d.style, Style::Xyz(_)) {
                string_or_number_format(w, part)
            } else if d.integer_column(k) {
                numeric_format(w, part)
            } else {
                float_format(w, part, &format!("column {field} holds"))
            }
        })
        .collect()
}

/// One C conversion, `%s` (with flags, width, precision) or one for a number.
fn string_or_number_format(w: &Word, text: &str) -> Result<Format> {
    match Format::parse(text) {
        Ok(f) if f.conversions() == 1 && f.kinds()[0] == 's' => Ok(f),
        _ => numeric_format(w, text),
    }
}

/// `pad N`: digits of the step in file names, at most 20 (a step has at most 19).
fn pad(args: &mut Args) -> Result<usize> {
    let n = args.usize("pad (digits of the step in file names)")?;
    if n > 20 {
        return Err(args.error_last(format!(
            "pad must be at most 20 (a step has at most 19 digits), found {n}"
        )));
    }
    Ok(n)
}

/// A format for real values: an integer conversion (`%d`, `%x`, ...) would print them
/// truncated (0 for most), so it is an error.
fn float_format(w: &Word, text: &str, what: &str) -> Result<Format> {
    let f = numeric_format(w, text)?;
    if f.kinds()[0] == 'd' {
        return Err(InputError::at(
            w.span.clone(),
            format!("format '{text}' is an integer conversion, but {what} real values: use %g, %e or %f (e.g. %14.8g)"),
        ));
    }
    Ok(f)
}

/// The format of thermo column `n` (1-based): real-valued columns need a float conversion.
fn column_format(sim: &Simulation, w: &Word, text: &str, n: usize) -> Result<Format> {
    match sim.thermo.keywords.get(n - 1) {
        Some(k) if !crate::output::thermo::is_int_keyword(k) => {
            float_format(w, text, &format!("column {n} ({k}) holds"))
        }
        _ => numeric_format(w, text),
    }
}

/// `thermo_modify lost ignore|warn|error | norm yes|no | format int|float|line|N fmt | flush yes|no`.
pub fn thermo_modify(sim: &mut Simulation, args: &mut Args) -> Result<()> {
    if args.is_done() {
        return Err(
            args.error_next("missing argument: expected a keyword (lost, norm, format, flush)")
        );
    }
    let mut seen = Seen::new();
    while !args.is_done() {
        let at = args.position();
        let mut key_words = 1;
        match args.choice(
            "thermo_modify keyword",
            &[
                "lost",
                "norm",
                "format",
                "flush",
                "every",
                "temp",
                "press",
                "lost/bond",
            ],
        )? {
            "lost" => {
                sim.world.lost_policy =
                    match args.choice("lost setting", &["ignore", "warn", "error"])? {
                        "ignore" => LostPolicy::Ignore,
                        "warn" => LostPolicy::Warn,
                        _ => LostPolicy::Error,
                    }
            }
            "norm" => sim.thermo.norm = args.yes_no("norm")?,
            "flush" => {
                args.yes_no("flush")?;
            }
            "format" => {
                // `format int`, `format 2`, ...: one key per target
                key_words = 2;
                let which = args.word("format target (int, float, line or a column number)")?;
                let fw = args.word("C format string")?;
                match which.text.as_str() {
                    "int" => sim.thermo.int_format = parse_format(fw)?,
                    "float" => {
                        sim.thermo.float_format = float_format(fw, &fw.text, "float columns hold")?
                    }
                    "line" => {
                        let parts: Vec<&str> = fw.text.split_whitespace().collect();
                        let mut formats = Vec::new();
                        let ncols = sim.thermo.keywords.len();
                        if parts.len() != ncols {
                            return Err(InputError::at(
                                fw.span.clone(),
                                format!("the line format has {} conversions but thermo has {ncols} columns", parts.len()),
                            ));
                        }
                        for (k, part) in parts.iter().enumerate() {
                            formats.push((k + 1, column_format(sim, fw, part, k + 1)?));
                        }
                        sim.thermo.column_formats = formats;
                    }
                    t => {
                        let n = t.parse::<usize>().ok().filter(|&n| n >= 1).ok_or_else(|| {
                            InputError::at(
                                which.span.clone(),
                                format!(
                                    "expected int, float, line or a column number, found '{t}'"
                                ),
                            )
                        })?;
                        let ncols = sim.thermo.keywords.len();
                        if n > ncols {
                            return Err(InputError::at(
                                which.span.clone(),
                                format!("column {n} does not exist: thermo has {ncols} columns (set thermo_style first)"),
                            ));
                        }
                        let f = column_format(sim, fw, &fw.text, n)?;
                        sim.thermo.column_formats.retain(|(c, _)| *c != n);
                        sim.thermo.column_formats.push((n, f));
                    }
                }
            }
            kw => {
                return Err(args.error_last(format!(
                    "thermo_modify {kw} is not supported yet by granroast"
                )))
            }
        }
        seen.given_words(args, at, key_words);
    }
    for text in seen.take_warnings() {
        sim.log.warn(&text);
    }
    Ok(())
}

fn read_fields(sim: &Simulation, args: &mut Args) -> Result<Vec<String>> {
    let mut fields = Vec::new();
    while let Some(w) = args.peek() {
        if w.text == "modify" {
            break;
        }
        args.word("field")?;
        values::check_per_particle(sim, &w.text).map_err(|m| InputError::at(w.span.clone(), m))?;
        fields.push(w.text.clone());
    }
    if fields.is_empty() {
        return Err(args.error_next("missing argument: expected dump fields (id type x y z ...)"));
    }
    Ok(fields)
}

/// Fail at the file name if the dump file (one without `*`) cannot be created.
fn check_writable(fw: &Word) -> Result<()> {
    if fw.text.contains('*') {
        return Ok(());
    }
    let path = std::path::Path::new(&fw.text);
    if let Some(dir) = path.parent().filter(|d| !d.as_os_str().is_empty()) {
        if dir.exists() && !dir.is_dir() {
            return Err(InputError::at(
                fw.span.clone(),
                format!(
                    "cannot create dump file {}: {} is not a folder",
                    fw.text,
                    dir.display()
                ),
            ));
        }
        if !dir.exists() {
            return Ok(()); // created when the first snapshot is written
        }
    }
    std::fs::OpenOptions::new()
        .create(true)
        .append(true)
        .open(path)
        .map(|_| ())
        .map_err(|e| {
            InputError::at(
                fw.span.clone(),
                format!("cannot create dump file {}: {e}", fw.text),
            )
        })
}

/// `dump ID group STYLE N FILE ...`: `custom`, `custom/vtk`, `local`, `mesh/stl`,
/// `mesh/vtk`, `euler/vtk`, `atom`, `xyz`, `atom/vtk`, `local/gran/vtk`.
pub fn dump(sim: &mut Simulation, args: &mut Args) -> Result<()> {
    let idw = args.word("dump ID")?;
    let gw = args.word("group ID")?;
    let group = sim.world.groups.require(&gw.text, &gw.span)?;
    let sw = args.word("dump style (custom, custom/vtk, local, atom, xyz, atom/vtk, local/gran/vtk, mesh/stl, mesh/vtk or euler/vtk)")?;
    let vtk = match sw.text.as_str() {
        "custom" => false,
        "custom/vtk" => true,
        "mesh/stl" => {
            super::require_box(sim, args, "dump")?;
            return crate::output::dump_mesh_stl::define(sim, args, idw, group);
        }
        "local" => return dump_local(sim, args, idw),
        "mesh/vtk" | "mesh/gran/VTK" => {
            super::require_box(sim, args, "dump")?;
            return crate::output::dump_mesh_vtk::define(sim, args, idw, group);
        }
        "euler/vtk" => {
            super::require_box(sim, args, "dump")?;
            return crate::output::dump_euler_vtk::define(sim, args, idw, group);
        }
        "atom" | "xyz" | "atom/vtk" => return dump_fixed_columns(sim, args, idw, group, sw),
        "local/gran/vtk" => return dump_local_gran_vtk(sim, args, idw),
        "image" | "movie" | "cfg" | "dcd" | "xtc" | "decomposition/vtk" | "custom/vtm"
        | "mesh/vtm" | "stl" => {
            return Err(InputError::at(
                sw.span.clone(),
                format!(
                "dump style {} is not supported yet by granroast: use custom, custom/vtk, atom, xyz, atom/vtk, local or local/gran/vtk",
                sw.text
            ),
            ))
        }
        o => {
            return Err(InputError::at(
                sw.span.clone(),
                format!("unknown dump style '{o}': expected custom, custom/vtk, local, atom, xyz, atom/vtk, local/gran/vtk, mesh/stl, mesh/vtk or euler/vtk"),
            ))
        }
    };
    let every = args.positive("dump interval N")? as i64;
    let fw = args.word("dump file name")?;
    let file = fw.text.clone();
    let fields = read_fields(sim, args)?;
    args.finish()?;
    super::require_box(sim, args, "dump")?;
    check_writable(fw)?;
    crate::output::dump::check_free_id(sim, idw)?;
    let mut d = if vtk {
        Dump::new_vtk(idw.text.clone(), group, every, file, fields)
            .map_err(|m| InputError::at(fw.span.clone(), m))?
    } else {
        Dump::new(idw.text.clone(), group, every, file, fields)
    };
    d.at = Some(fw.span.clone());
    files::claim(sim, files::Output::Dump(&idw.text), fw, &d.files())?;
    sim.dumps.push(d);
    Ok(())
}

/// `dump ID group atom|xyz|atom/vtk N FILE` (after the style word): styles whose columns
/// are fixed (see [`crate::output::dump_atom`], [`crate::output::dump_xyz`],
/// [`crate::output::dump_atom_vtk`]).
fn dump_fixed_columns(
    sim: &mut Simulation,
    args: &mut Args,
    idw: &Word,
    group: u32,
    sw: &Word,
) -> Result<()> {
    use crate::output::{dump_atom, dump_atom_vtk, dump_xyz};
    let style = sw.text.as_str();
    let every = args.positive("dump interval N")? as i64;
    let fw = args.word("dump file name")?;
    if let Some(w) = args.peek() {
        return Err(InputError::at(
            w.span.clone(),
            format!(
                "dump {style} takes nothing after the file name (LIGGGHTS: Illegal dump {style} command): its columns are fixed, dump custom chooses them"
            ),
        ));
    }
    super::require_box(sim, args, "dump")?;
    let name = fw.text.as_str();
    let refuse = |m: String| Err(InputError::at(fw.span.clone(), m));
    if style == "atom" && name.ends_with(".bin") {
        return refuse(format!(
            "dump atom to a binary file ('{name}' ends in .bin) is not supported yet by granroast: use another name for text snapshots"
        ));
    }
    if style == "atom" && name.contains('%') {
        return refuse(format!(
            "dump atom with a % in the file name (one file per process) is not supported yet by granroast: found '{name}'"
        ));
    }
    if style != "atom" && (name.ends_with(".bin") || name.contains('%')) {
        return refuse(format!(
            "dump {style} writes one text file for all processes: a file name with % or ending in .bin is refused (LIGGGHTS: Invalid dump filename), found '{name}'"
        ));
    }
    check_writable(fw)?;
    crate::output::dump::check_free_id(sim, idw)?;
    let id = idw.text.clone();
    let file = fw.text.clone();
    let mut d = match style {
        "atom" => {
            let a = dump_atom::AtomDump::default();
            let mut d = Dump::new(id, group, every, file, a.fields());
            d.style = Style::Atom(a);
            d
        }
        "xyz" => {
            let mut d = Dump::new(id, group, every, file, dump_xyz::fields());
            d.style = Style::Xyz(dump_xyz::XyzDump::default());
            d.sort = true;
            d
        }
        _ => {
            let mut d = Dump::new(id, group, every, file, Vec::new());
            d.style = Style::AtomVtk(dump_atom_vtk::AtomVtk);
            d.sort = true;
            d
        }
    };
    d.at = Some(fw.span.clone());
    files::claim(sim, files::Output::Dump(&idw.text), fw, &d.files())?;
    sim.dumps.push(d);
    Ok(())
}

/// `dump ID group local/gran/vtk N FILE compute-ID` (after the style word): see
/// [`crate::output::dump_local_gran_vtk`].
fn dump_local_gran_vtk(sim: &mut Simulation, args: &mut Args, idw: &Word) -> Result<()> {
    use crate::output::dump_local_gran_vtk::{Kind, LocalGranVtk, DEFAULT_LABEL};
    let every = args.positive("dump interval N")? as i64;
    let fw = args.word("dump file name")?;
    let cw = args.word("ID of a compute pair/gran/local or wall/gran/local")?;
    args.finish()?;
    super::require_box(sim, args, "dump")?;
    let name = fw.text.as_str();
    if name.contains('%') {
        return Err(InputError::at(
            fw.span.clone(),
            format!("dump local/gran/vtk writes one file for all processes: a % in the file name is refused, as LIGGGHTS refuses it, found '{name}'"),
        ));
    }
    let kind = if name.ends_with(".pvtu") || name.ends_with(".pvtp") {
        return Err(InputError::at(
            fw.span.clone(),
            "dump local/gran/vtk to a parallel .pvtu/.pvtp file is not supported yet by granroast: use .vtk, .vtp or .vtu",
        ));
    } else if name.ends_with(".vtp") {
        Kind::Vtp
    } else if name.ends_with(".vtu") {
        Kind::Vtu
    } else if name.ends_with(".vtk") {
        Kind::Legacy
    } else {
        return Err(InputError::at(
            fw.span.clone(),
            format!("dump local/gran/vtk: the file name '{name}' has no VTK ending: use .vtk (legacy), .vtp or .vtu (as LIGGGHTS 3.8.0, which stops with \"Could not find allowed filetype\")"),
        ));
    };
    let Some(c) = sim.computes.iter().find(|c| c.header().id == cw.text) else {
        return Err(InputError::at(
            cw.span.clone(),
            format!(
                "unknown compute ID '{}': dump local/gran/vtk takes the ID of a compute pair/gran/local or wall/gran/local",
                cw.text
            ),
        ));
    };
    let Some(keywords) = c.gran_local_keywords() else {
        return Err(InputError::at(
            cw.span.clone(),
            format!(
                "compute {} is a {} compute: dump local/gran/vtk takes the ID of a compute pair/gran/local or wall/gran/local",
                cw.text,
                c.header().style
            ),
        ));
    };
    if !keywords.pos {
        return Err(InputError::at(
            cw.span.clone(),
            format!(
                "compute {} does not write the positions: dump local/gran/vtk needs its keyword pos (as LIGGGHTS requires)",
                cw.text
            ),
        ));
    }
    crate::output::dump::check_free_id(sim, idw)?;
    let mut d = Dump::new(idw.text.clone(), 0, every, fw.text.clone(), Vec::new());
    d.style = Style::LocalGranVtk(LocalGranVtk {
        compute: cw.text.clone(),
        kind,
        label: DEFAULT_LABEL.to_string(),
    });
    d.at = Some(fw.span.clone());
    files::claim(sim, files::Output::Dump(&idw.text), fw, &d.files())?;
    sim.dumps.push(d);
    Ok(())
}

/// The `dump_modify` keywords that belong to one dump style: `scale yes|no` and
/// `image yes|no` of `atom`, `element name1 ... nameN` (one per particle type) of `xyz`,
/// `label text` and `binary no` of `local/gran/vtk`. When the next word of `args` is
/// one of these for dump `k`'s style, reads it and its values and returns true; otherwise
/// reads nothing and returns false (`dump_modify` calls this before its own keywords).
pub fn dump_modify_style_keyword(sim: &mut Simulation, k: usize, args: &mut Args) -> Result<bool> {
    let Some(w) = args.peek() else {
        return Ok(false);
    };
    let ntypes = sim.world.domain.ntypes;
    let d = &mut sim.dumps[k];
    match (&mut d.style, w.text.as_str()) {
        (Style::Atom(a), "scale" | "image") => {
            args.word("dump_modify keyword")?;
            let on = args.yes_no(&w.text)?;
            if w.text == "scale" {
                a.scale = on;
            } else {
                a.image = on;
            }
            let defaults = |fields: &[String]| {
                Dump::new(String::new(), 0, 1, String::new(), fields.to_vec()).formats
            };
            let users = d.formats != defaults(&d.fields);
            d.fields = a.fields();
            if d.formats.len() != d.fields.len() && !users {
                d.reset_formats();
            } else if d.formats.len() != d.fields.len() {
                // a format of the other column count (LAMMPS would print its line as is)
                let msg = format!(
                    "dump_modify {} {}: dump {} now has {} columns, so its format of {} is dropped (the default format again): give dump_modify format after {}",
                    w.text,
                    if on { "yes" } else { "no" },
                    d.id,
                    d.fields.len(),
                    d.formats.len(),
                    w.text
                );
                d.reset_formats();
                sim.log.warn(&msg);
            }
        }
        (Style::Xyz(x), "element") => {
            args.word("dump_modify keyword")?;
            let mut names = Vec::with_capacity(ntypes);
            for t in 1..=ntypes {
                let nw = args.word(&format!(
                    "element name of type {t} (dump_modify element takes one name per type, {ntypes} here)"
                ))?;
                names.push(nw.text.clone());
            }
            x.elements = names;
        }
        (Style::LocalGranVtk(g), "label") => {
            args.word("dump_modify keyword")?;
            g.label = args
                .word("label (title line of legacy VTK files)")?
                .text
                .clone();
        }
        (Style::LocalGranVtk(_), "binary") => {
            args.word("dump_modify keyword")?;
            if args.yes_no("binary")? {
                return Err(args.error_last(
                    "dump_modify binary yes is not supported yet by granroast: local/gran/vtk files are ASCII",
                ));
            }
        }
        (_, kw @ ("scale" | "image")) => {
            return Err(InputError::at(
                w.span.clone(),
                format!("dump_modify {kw} applies to atom dumps only (as in LIGGGHTS)"),
            ))
        }
        _ => return Ok(false),
    }
    Ok(true)
}

/// `dump ID group local N FILE fields...` (after the style word): `index` and columns of
/// local computes, `c_ID[N]` (see [`crate::output::dump_local`]).
fn dump_local(sim: &mut Simulation, args: &mut Args, idw: &Word) -> Result<()> {
    let every = args.positive("dump interval N")? as i64;
    let fw = args.word("dump file name")?;
    let mut names = Vec::new();
    let mut fields = Vec::new();
    while let Some(w) = args.peek() {
        args.word("field")?;
        let f =
            dump_local::parse_field(sim, &w.text).map_err(|m| InputError::at(w.span.clone(), m))?;
        names.push(w.text.clone());
        fields.push(f);
    }
    if fields.is_empty() {
        return Err(args.error_next(
            "missing argument: expected dump local fields (index c_ID[1] c_ID[2] ...)",
        ));
    }
    if !fields
        .iter()
        .any(|f| matches!(f, dump_local::LocalField::Compute { .. }))
    {
        return Err(InputError::at(
            args.last().span.clone(),
            "dump local needs at least one column of a local compute (c_ID[N], e.g. of compute pair/gran/local), as in LIGGGHTS",
        ));
    }
    super::require_box(sim, args, "dump")?;
    check_writable(fw)?;
    crate::output::dump::check_free_id(sim, idw)?;
    let mut d = Dump::new_local(
        idw.text.clone(),
        every,
        fw.text.clone(),
        names,
        dump_local::LocalDump { fields },
    );
    d.at = Some(fw.span.clone());
    files::claim(sim, files::Output::Dump(&idw.text), fw, &d.files())?;
    sim.dumps.push(d);
    Ok(())
}

/// `dump_modify ID keyword value ...`: `format`, `sort`, `every`, `first`,
/// `pad`, and for custom/vtk `label` and `binary no`.
pub fn dump_modify(sim: &mut Simulation, args: &mut Args) -> Result<()> {
    let idw = args.word("dump ID")?;
    let Some(k) = sim.dumps.iter().position(|d| d.id == idw.text) else {
        return Err(InputError::at(
            idw.span.clone(),
            format!("unknown dump ID '{}'", idw.text),
        ));
    };
    if args.is_done() {
        return Err(args.error_next(
            "missing argument: expected a keyword (format, sort, every, first, pad, label)",
        ));
    }
    let vtk = sim.dumps[k].is_vtk();
    let mut seen = Seen::new();
    while !args.is_done() {
        let at = args.position();
        if dump_modify_style_keyword(sim, k, args)? {
            seen.given(args, at);
            continue;
        }
        match args.choice(
            "dump_modify keyword",
            &[
                "format",
                "sort",
                "first",
                "pad",
                "every",
                "append",
                "label",
                "binary",
                "region",
                "thresh",
                "element",
                "nfile",
                "fileper",
                "compressor",
            ],
        )? {
            "format" if vtk => {
                return Err(args.error_last(
                    "dump custom/vtk takes no format strings (nor does LIGGGHTS): \
                     numbers are written in full precision",
                ))
            }
            "format" => {
                let fw = args.word("C format string (one conversion per column)")?;
                let d = &mut sim.dumps[k];
                if fw.text == "none" {
                    d.reset_formats();
                    seen.given(args, at);
                    continue;
                }
                let parts: Vec<&str> = fw.text.split_whitespace().collect();
                if parts.len() != d.fields.len() {
                    return Err(InputError::at(
                        fw.span.clone(),
                        format!(
                            "the format has {} conversions but the dump has {} columns",
                            parts.len(),
                            d.fields.len()
                        ),
                    ));
                }
                let formats = dump_formats(fw, &parts, d)?;
                d.formats = formats;
            }
            "sort" if matches!(sim.dumps[k].style, Style::Local(_)) => {
                return Err(args.error_last(
                    "dump_modify sort is not supported yet by granroast for local dumps (rows come in the computes' order)",
                ))
            }
            "sort" => {
                let w = args.word("sort setting (id or off)")?;
                sim.dumps[k].sort = match w.text.as_str() {
                    "id" => true,
                    "off" => false,
                    o => {
                        return Err(InputError::at(
                            w.span.clone(),
                            format!("dump_modify sort {o} is not supported: use id or off"),
                        ))
                    }
                };
            }
            "every" => sim.dumps[k].every = args.positive("dump interval")? as i64,
            "first" => sim.dumps[k].first = args.yes_no("first")?,
            "pad" => sim.dumps[k].pad = pad(args)?,
            "label" if vtk => {
                let w = args.word("label (header line of legacy VTK files)")?;
                if let Style::Vtk(v) = &mut sim.dumps[k].style {
                    v.label = w.text.clone();
                }
            }
            "binary" if vtk => {
                if args.yes_no("binary")? {
                    return Err(args.error_last(
                        "dump_modify binary yes is not supported yet by granroast: \
                         custom/vtk files are ASCII",
                    ));
                }
            }
            kw @ ("label" | "binary") => {
                return Err(
                    args.error_last(format!("dump_modify {kw} applies to custom/vtk dumps only"))
                )
            }
            kw => {
                return Err(args.error_last(format!(
                    "dump_modify {kw} is not supported yet by granroast"
                )))
            }
        }
        seen.given(args, at);
    }
    for text in seen.take_warnings() {
        sim.log.warn(&text);
    }
    Ok(())
}

/// `undump ID`.
pub fn undump(sim: &mut Simulation, args: &mut Args) -> Result<()> {
    let idw = args.word("dump ID")?;
    args.finish()?;
    let Some(k) = sim.dumps.iter().position(|d| d.id == idw.text) else {
        return Err(InputError::at(
            idw.span.clone(),
            format!("unknown dump ID '{}'", idw.text),
        ));
    };
    // every snapshot is written as its step ends: nothing is left to write
    sim.dumps.remove(k);
    Ok(())
}

/// `write_dump group custom FILE fields... [modify format "..." sort id]`
/// (or `custom/vtk FILE fields... [modify sort id pad N label L]`).
pub fn write_dump(sim: &mut Simulation, args: &mut Args) -> Result<()> {
    super::require_box(sim, args, "write_dump")?;
    let gw = args.word("group ID")?;
    let group = sim.world.groups.require(&gw.text, &gw.span)?;
    let sw = args.word("dump style (custom or custom/vtk)")?;
    if sw.text == "custom/vtk" {
        let fw = args.word("file name")?;
        let fields = read_fields(sim, args)?;
        let mut d = Dump::new_vtk("write_dump".into(), group, 1, fw.text.clone(), fields)
            .map_err(|m| InputError::at(fw.span.clone(), m))?;
        let mut seen = Seen::new();
        if args.eat("modify") {
            while !args.is_done() {
                let at = args.position();
                match args.choice("modify keyword", &["sort", "pad", "label"])? {
                    "sort" => d.sort = args.choice("sort", &["id", "off"])? == "id",
                    "pad" => d.pad = pad(args)?,
                    _ => {
                        let w = args.word("label")?;
                        if let Style::Vtk(v) = &mut d.style {
                            v.label = w.text.clone();
                        }
                    }
                }
                seen.given(args, at);
            }
        }
        args.finish()?;
        for text in seen.take_warnings() {
            sim.log.warn(&text);
        }
        return d.write(sim).map_err(|e| InputError::at(fw.span.clone(), e));
    }
    if sw.text != "custom" {
        return Err(InputError::at(
            sw.span.clone(),
            format!(
                "write_dump style {} is not supported yet by granroast: use custom or custom/vtk",
                sw.text
            ),
        ));
    }
    let file_word = args.word("file name")?;
    let file = file_word.text.clone();
    let fields = read_fields(sim, args)?;
    let mut d = Dump::new(
        "write_dump".into(),
        group,
        1,
        file.replace('*', &sim.world.step.to_string()),
        fields,
    );
    let mut seen = Seen::new();
    if args.eat("modify") {
        while !args.is_done() {
            let at = args.position();
            match args.choice("modify keyword", &["format", "sort"])? {
                "format" => {
                    let fw = args.word("format")?;
                    let parts: Vec<&str> = fw.text.split_whitespace().collect();
                    if parts.len() != d.fields.len() {
                        return Err(InputError::at(
                            fw.span.clone(),
                            format!(
                                "the format has {} conversions but the dump has {} columns",
                                parts.len(),
                                d.fields.len()
                            ),
                        ));
                    }
                    d.formats = dump_formats(fw, &parts, &d)?;
                }
                _ => d.sort = args.choice("sort", &["id", "off"])? == "id",
            }
            seen.given(args, at);
        }
    }
    args.finish()?;
    for text in seen.take_warnings() {
        sim.log.warn(&text);
    }
    let text = dump::snapshot(sim, d.group, &d.fields, &d.formats, d.sort)
        .map_err(|e| InputError::at(gw.span.clone(), e))?;
    std::fs::write(&d.file, text).map_err(|e| {
        InputError::at(
            file_word.span.clone(),
            format!("cannot write {}: {e}", d.file),
        )
    })?;
    Ok(())
}
