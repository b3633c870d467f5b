//! Box commands: region, create_box, read_data.

use crate::domain::{BoxBounds, Region};
use crate::error::{InputError, Result, Span};
use crate::particles::NewParticle;
use crate::script::cursor::Seen;
use crate::script::Args;
use crate::simulation::Simulation;
use std::sync::Arc;

/// `region ID style args [side in|out] [units box|lattice]`, or `region ID delete`.
pub fn region(sim: &mut Simulation, args: &mut Args) -> Result<()> {
    let id_word = args.peek().cloned();
    if let Some(w) = &id_word {
        super::check_id(w, "region ID")?;
    }
    let second = args.line().words.get(args.position() + 1);
    if second.is_some_and(|w| w.text == "delete") {
        return delete_region(sim, args);
    }
    let bounds = sim.world.domain.bounds.clone();
    let mut seen = Seen::new();
    let region = Region::parse(
        args,
        bounds.as_ref(),
        sim.world.lattice.scaling(),
        &sim.world.regions,
        &mut seen,
    )?;
    if sim.world.region(&region.id).is_some() {
        let span = id_word.map(|w| w.span).unwrap_or_else(|| args.end_span());
        return Err(InputError::at(
            span,
            format!("region {} is already defined", region.id),
        ));
    }
    for text in seen.take_warnings() {
        sim.log.warn(&text);
    }
    sim.world.insertion.rngs.forget_region(&region.id);
    sim.world.regions.push(region);
    Ok(())
}

/// Fix styles that keep a region's ID and need the region at every insertion.
const KEEPS_REGION: [&str; 2] = ["insert/pack", "insert/rate/region"];

/// `region ID delete`: remove the region (unions and intersections made of it keep
/// their own copy). Refused while an insertion fix exists, since granroast's
/// insertion fixes look their region up at each insertion.
fn delete_region(sim: &mut Simulation, args: &mut Args) -> Result<()> {
    let w = args.word("region ID")?;
    args.word("delete")?;
    args.finish()?;
    let Some(at) = sim.world.regions.iter().position(|r| r.id == w.text) else {
        return Err(InputError::at(
            w.span.clone(),
            format!(
                "cannot delete region {}: there is no region by that ID",
                w.text
            ),
        ));
    };
    let header = sim.fixes.iter().map(|f| f.header());
    if let Some(h) = header
        .into_iter()
        .find(|h| KEEPS_REGION.contains(&h.style.as_str()))
    {
        return Err(InputError::at(
            w.span.clone(),
            format!(
                "cannot delete region {} while fix {} ({}) exists: granroast does not track which region an insertion uses (unfix it first)",
                w.text, h.id, h.style
            ),
        ));
    }
    // a union or intersection keeps copies of its members, while LIGGGHTS looks them up
    // by ID whenever it is used: deleting a member (and defining another by its ID) would
    // make the two programs differ, so it is refused
    let user = sim.world.regions.iter().find(|r| r.made_of(&w.text));
    if let Some(u) = user {
        return Err(InputError::at(
            w.span.clone(),
            format!(
                "cannot delete region {}: region {} ({}) is made of it (delete region {} first)",
                w.text,
                u.id,
                u.style(),
                u.id
            ),
        ));
    }
    let gone = sim.world.regions.remove(at);
    sim.world.insertion.rngs.forget_region(&gone.id);
    Ok(())
}

/// Most atom types a box may have (per-type-pair tables grow as the square).
pub const MAX_TYPES: usize = 1000;

fn too_many_types(n: i64) -> Option<String> {
    (n > MAX_TYPES as i64)
        .then(|| format!("{n} atom types are too many: granroast allows at most {MAX_TYPES}"))
}

fn set_box(sim: &mut Simulation, bounds: BoxBounds, ntypes: usize, span: &Span) -> Result<()> {
    if sim.world.domain.bounds.is_some() {
        return Err(InputError::at(
            span.clone(),
            "the simulation box already exists (use clear to start again)",
        ));
    }
    for (d, x) in ["x", "y", "z"].iter().enumerate() {
        if bounds.hi[d] <= bounds.lo[d] {
            return Err(InputError::at(
                span.clone(),
                format!(
                    "the box must have {x}hi > {x}lo, found {x}lo = {} and {x}hi = {}",
                    bounds.lo[d], bounds.hi[d]
                ),
            ));
        }
    }
    sim.world.domain.bounds = Some(bounds.clone());
    sim.world.domain.initial = Some(bounds);
    sim.world.domain.ntypes = ntypes;
    Ok(())
}

/// `create_box N REGION`.
pub fn create_box(sim: &mut Simulation, args: &mut Args) -> Result<()> {
    let ntypes = args.positive("number of atom types")?;
    if let Some(msg) = too_many_types(ntypes as i64) {
        return Err(args.error_last(msg));
    }
    let w = args.word("region ID")?;
    let region = sim
        .world
        .region(&w.text)
        .ok_or_else(|| InputError::at(w.span.clone(), format!("unknown region '{}'", w.text)))?;
    let b = region.bounding_box().ok_or_else(|| {
        InputError::at(
            w.span.clone(),
            format!(
                "region {} is unbounded and cannot define the box: use a block",
                w.text
            ),
        )
    })?;
    args.finish()?;
    set_box(sim, b, ntypes, &w.span)
}

/// The lines of a data file; each is split into words (with their spans) only when read,
/// so a million-particle file is never held as words all at once.
struct DataLines<'a> {
    file: Arc<str>,
    lines: Vec<&'a str>,
}

impl<'a> DataLines<'a> {
    fn new(file: &str, text: &'a str) -> Self {
        DataLines {
            file: file.into(),
            // a byte-order mark is not part of the title line
            lines: text
                .strip_prefix('\u{feff}')
                .unwrap_or(text)
                .lines()
                .collect(),
        }
    }

    fn len(&self) -> usize {
        self.lines.len()
    }

    /// The words of line `i` (0-based), comments removed.
    fn words(&self, i: usize) -> Vec<(String, Span)> {
        let raw = self.lines[i];
        let body = raw.split('#').next().unwrap_or("");
        let text: Arc<str> = raw.into();
        let mut words = Vec::new();
        let mut col = 0;
        for part in body.split(|c: char| c.is_whitespace()) {
            if !part.is_empty() {
                words.push((
                    part.to_string(),
                    Span {
                        file: self.file.clone(),
                        line: i + 1,
                        col: col + 1,
                        len: part.chars().count(),
                        text: text.clone(),
                    },
                ));
            }
            col += part.chars().count() + 1;
        }
        words
    }
}

fn num(w: &(String, Span), what: &str) -> Result<f64> {
    w.0.parse::<f64>()
        .ok()
        .filter(|v| v.is_finite())
        .ok_or_else(|| {
            InputError::at(
                w.1.clone(),
                format!("expected a number for {what}, found '{}'", w.0),
            )
        })
}

fn int(w: &(String, Span), what: &str) -> Result<i64> {
    w.0.parse::<i64>().map_err(|_| {
        InputError::at(
            w.1.clone(),
            format!("expected an integer for {what}, found '{}'", w.0),
        )
    })
}

/// Where a particle at `x` lies outside a fixed (`f`) face of the box, as the end of an
/// error message; None when it is inside, or beyond only periodic or shrink-wrapped faces
/// (a periodic position is wrapped, a shrink-wrapped face moves to it).
fn outside_fixed_face(dom: &crate::domain::Domain, x: [f64; 3]) -> Option<String> {
    let b = dom.bounds.as_ref()?;
    let (d, side) = dom.fixed_face_crossed(b, &x)?;
    let name = ["x", "y", "z"][d];
    let (how, face, at) = if side == 0 {
        ("below", "lo", b.lo[d])
    } else {
        ("above", "hi", b.hi[d])
    };
    Some(format!(
        "lies outside the box: {name} = {} is {how} {name}{face} = {at} of a fixed boundary (boundary f)",
        x[d]
    ))
}

/// The span from the first to the last of `ws` (for an error about several words).
fn words_span(ws: &[(String, Span)]) -> Span {
    let mut span = ws[0].1.clone();
    let last = &ws[ws.len() - 1].1;
    span.len = last.col + last.len - span.col;
    span
}

/// Whether a data line starts a section (`Atoms`, `Velocities`, ...: a capitalised word),
/// which ends the section before it.
fn is_section_name(ws: &[(String, Span)]) -> bool {
    ws.first()
        .is_some_and(|w| w.0.starts_with(|c: char| c.is_ascii_uppercase()))
}

/// `read_data FILE`: granular data file (header counts and box, `Atoms` as
/// `id type diameter density x y z [ix iy iz]`, optional `Velocities` as
/// `id vx vy vz wx wy wz`).
pub fn read_data(sim: &mut Simulation, args: &mut Args) -> Result<()> {
    let fw = args.word("data file name")?;
    if let Some(k) = args.peek() {
        return Err(InputError::at(
            k.span.clone(),
            format!(
                "read_data keyword '{}' is not supported yet by granroast",
                k.text
            ),
        ));
    }
    let bytes = std::fs::read(&fw.text).map_err(|e| {
        InputError::at(
            fw.span.clone(),
            format!("cannot read data file {}: {e}", fw.text),
        )
    })?;
    // a byte that is not UTF-8 is named where it is in the data file
    let text = crate::script::lexer::script_text(&fw.text, bytes)?;
    if sim.world.domain.bounds.is_some() {
        return Err(InputError::at(
            args.line().words[0].span.clone(),
            "the simulation box already exists: read_data must create it (use clear to start again)",
        ));
    }
    let lines = DataLines::new(&fw.text, &text);
    let mut natoms: Option<i64> = None;
    let mut ntypes: Option<usize> = None;
    let mut lo = [-0.5; 3];
    let mut hi = [0.5; 3];
    let mut k = 1; // first line is the title
                   // header: each item at most once (the line of each, for the error)
    let mut header_lines: Vec<(String, usize)> = Vec::new();
    while k < lines.len() {
        let ws = &lines.words(k);
        if ws.is_empty() {
            k += 1;
            continue;
        }
        let kw: Vec<&str> = ws.iter().skip(1).map(|w| w.0.as_str()).collect();
        if !is_section_name(ws) {
            let item = kw.iter().filter(|w| w.parse::<f64>().is_err()).copied();
            let item = item.collect::<Vec<_>>().join(" ");
            if let Some((_, first)) = header_lines.iter().find(|(i, _)| *i == item) {
                return Err(InputError::at(
                    words_span(ws),
                    format!("a second '{item}' header line: the first is line {first}; give each header item once"),
                ));
            }
            header_lines.push((item, ws[0].1.line));
        }
        match kw.as_slice() {
            ["atoms"] => {
                let n = int(&ws[0], "number of atoms")?;
                if n < 0 {
                    return Err(InputError::at(
                        ws[0].1.clone(),
                        format!("the number of atoms must not be negative, found {n}"),
                    ));
                }
                if let Some(msg) = crate::particles::capacity_error(n as usize) {
                    return Err(InputError::at(ws[0].1.clone(), msg));
                }
                natoms = Some(n);
            }
            ["atom", "types"] => {
                let n = int(&ws[0], "number of atom types")?;
                if n < 1 {
                    return Err(InputError::at(
                        ws[0].1.clone(),
                        "the number of atom types must be at least 1",
                    ));
                }
                if let Some(msg) = too_many_types(n) {
                    return Err(InputError::at(ws[0].1.clone(), msg));
                }
                ntypes = Some(n as usize);
            }
            [_, "xlo", "xhi"] | [_, "ylo", "yhi"] | [_, "zlo", "zhi"] => {
                let d = (ws[2].0.as_bytes()[0] - b'x') as usize;
                let name = &ws[2].0[..1];
                lo[d] = num(&ws[0], &format!("{name}lo"))?;
                hi[d] = num(&ws[1], &format!("{name}hi"))?;
                if hi[d] <= lo[d] {
                    return Err(InputError::at(
                        ws[1].1.clone(),
                        format!(
                            "the box must have {name}hi > {name}lo, found {name}lo = {} and {name}hi = {}",
                            lo[d], hi[d]
                        ),
                    ));
                }
            }
            ["bonds"]
            | ["angles"]
            | ["dihedrals"]
            | ["impropers"]
            | ["bond", "types"]
            | ["angle", "types"]
            | ["dihedral", "types"]
            | ["improper", "types"]
            | ["extra", "bond", "per", "atom"] => {
                if int(&ws[0], "count")? != 0 {
                    return Err(InputError::at(
                        ws[1].1.clone(),
                        "bonds and angles are not supported by granroast",
                    ));
                }
            }
            [_, _, "xy", "xz", "yz"] => {
                return Err(InputError::at(
                    ws[3].1.clone(),
                    "triclinic boxes are not supported yet by granroast",
                ));
            }
            _ if is_section_name(ws) => break,
            _ => {
                return Err(InputError::at(
                    words_span(ws),
                    "unrecognised data file header line: expected 'N atoms', 'N atom types', 'LO HI xlo xhi' (ylo yhi, zlo zhi) or a section name (Atoms, Velocities)",
                ));
            }
        }
        k += 1;
    }
    let Some(natoms) = natoms else {
        return Err(InputError::at(
            fw.span.clone(),
            format!("data file {}: missing the 'N atoms' header line", fw.text),
        ));
    };
    let Some(ntypes) = ntypes else {
        return Err(InputError::at(
            fw.span.clone(),
            format!(
                "data file {}: missing the 'N atom types' header line",
                fw.text
            ),
        ));
    };
    set_box(sim, BoxBounds { lo, hi }, ntypes, &fw.span)?;
    let first_new = sim.world.particles.nlocal;
    let mut seen_ids: std::collections::HashSet<i64> = sim.world.particles.tag[..first_new]
        .iter()
        .copied()
        .collect();
    let mut read_atoms = 0i64;
    let mut velocities: Vec<(usize, Span)> = Vec::new();
    let mut index_of: std::collections::HashMap<i64, usize> = std::collections::HashMap::new();
    let mut seen: Vec<String> = Vec::new();
    let mut atoms_span: Option<Span> = None;
    while k < lines.len() {
        let ws = &lines.words(k);
        if ws.is_empty() {
            k += 1;
            continue;
        }
        let section = ws[0].0.as_str();
        let span = ws[0].1.clone();
        k += 1;
        if matches!(section, "Atoms" | "Velocities") {
            if seen.iter().any(|s| s == section) {
                return Err(InputError::at(
                    span,
                    format!("a second {section} section: the data file may have only one"),
                ));
            }
            seen.push(section.to_string());
        }
        match section {
            "Atoms" => {
                atoms_span = Some(span.clone());
                while k < lines.len() && read_atoms < natoms {
                    let ws = &lines.words(k);
                    if is_section_name(ws) {
                        break;
                    }
                    k += 1;
                    if ws.is_empty() {
                        continue;
                    }
                    if ws.len() != 7 && ws.len() != 10 {
                        return Err(InputError::at(
                            ws[0].1.clone(),
                            format!(
                                "Atoms line has {} values: atom_style granular expects 'id type diameter density x y z' (optionally ix iy iz)",
                                ws.len()
                            ),
                        ));
                    }
                    let tag = int(&ws[0], "atom ID")?;
                    if tag < 1 {
                        return Err(InputError::at(ws[0].1.clone(), "atom IDs must be positive"));
                    }
                    let kind = int(&ws[1], "atom type")?;
                    if kind < 1 || kind as usize > ntypes {
                        return Err(InputError::at(
                            ws[1].1.clone(),
                            format!("atom type {kind} is out of range: the file declares {ntypes} atom type(s)"),
                        ));
                    }
                    let diameter = num(&ws[2], "diameter")?;
                    if diameter <= 0.0 {
                        return Err(InputError::at(ws[2].1.clone(), "diameter must be positive"));
                    }
                    let density = num(&ws[3], "density")?;
                    if density <= 0.0 {
                        return Err(InputError::at(ws[3].1.clone(), "density must be positive"));
                    }
                    if let Some(msg) =
                        crate::particles::sphere_mass_problem(0.5 * diameter, density)
                    {
                        return Err(InputError::at(
                            words_span(&ws[2..4]),
                            format!("atom {tag}: {msg}"),
                        ));
                    }
                    let x = [num(&ws[4], "x")?, num(&ws[5], "y")?, num(&ws[6], "z")?];
                    if let Some(msg) = outside_fixed_face(&sim.world.domain, x) {
                        let span = words_span(&ws[4..7]);
                        return Err(InputError::at(span, format!("atom {tag} {msg}")));
                    }
                    let mut image = [0i32; 3];
                    if ws.len() == 10 {
                        for d in 0..3 {
                            image[d] = int(&ws[7 + d], "image flag")? as i32;
                        }
                    }
                    let p = &mut sim.world.particles;
                    if !seen_ids.insert(tag) {
                        return Err(InputError::at(
                            ws[0].1.clone(),
                            format!("duplicate atom ID {tag}"),
                        ));
                    }
                    p.push_local(
                        NewParticle {
                            tag,
                            kind: kind as usize,
                            radius: 0.5 * diameter,
                            density,
                            x,
                            v: [0.0; 3],
                            omega: [0.0; 3],
                        },
                        1,
                    );
                    let n = p.nlocal - 1;
                    p.image[n] = image;
                    read_atoms += 1;
                }
                if read_atoms < natoms {
                    return Err(InputError::at(
                        span,
                        format!("the Atoms section has {read_atoms} lines but the header says {natoms} atoms"),
                    ));
                }
            }
            "Velocities" => {
                let mut count = 0;
                let mut velocity_line: std::collections::HashMap<i64, usize> =
                    std::collections::HashMap::new();
                while k < lines.len() && count < natoms {
                    let ws = &lines.words(k);
                    if is_section_name(ws) {
                        break;
                    }
                    k += 1;
                    if ws.is_empty() {
                        continue;
                    }
                    if ws.len() != 7 {
                        return Err(InputError::at(
                            ws[0].1.clone(),
                            format!(
                                "Velocities line has {} values: expected 'id vx vy vz wx wy wz'",
                                ws.len()
                            ),
                        ));
                    }
                    let tag = int(&ws[0], "atom ID")?;
                    let p = &mut sim.world.particles;
                    if index_of.is_empty() {
                        index_of = (first_new..p.nlocal).map(|i| (p.tag[i], i)).collect();
                    }
                    let Some(&i) = index_of.get(&tag) else {
                        return Err(InputError::at(
                            ws[0].1.clone(),
                            format!("Velocities for unknown atom ID {tag}"),
                        ));
                    };
                    if let Some(first) = velocity_line.insert(tag, ws[0].1.line) {
                        return Err(InputError::at(
                            ws[0].1.clone(),
                            format!("duplicate atom ID {tag} in the Velocities section (its first line is line {first}): give one line per atom"),
                        ));
                    }
                    for d in 0..3 {
                        p.v[i][d] = num(&ws[1 + d], "velocity")?;
                        p.omega[i][d] = num(&ws[4 + d], "angular velocity")?;
                    }
                    velocities.push((i, ws[0].1.clone()));
                    count += 1;
                }
                if count < natoms {
                    return Err(InputError::at(
                        span,
                        format!("the Velocities section has {count} lines but the header says {natoms} atoms: give one line per atom"),
                    ));
                }
            }
            "Masses" | "Bonds" | "Angles" | "Dihedrals" | "Impropers" | "Pair" => {
                return Err(InputError::at(
                    span,
                    format!("data file section '{section}' is not supported by granroast"),
                ));
            }
            _ if section.parse::<f64>().is_ok() => {
                let prev = seen.last().map(String::as_str).unwrap_or("Atoms");
                return Err(InputError::at(
                    span,
                    format!("a line of numbers after the {prev} section ended: it already has the {natoms} lines the header's '{natoms} atoms' asks for"),
                ));
            }
            _ => {
                return Err(InputError::at(
                    span,
                    format!("unknown data file section '{section}': expected Atoms or Velocities"),
                ));
            }
        }
    }
    if read_atoms < natoms && atoms_span.is_none() {
        return Err(InputError::at(
            fw.span.clone(),
            format!(
                "data file {}: the header says {natoms} atoms but there is no Atoms section",
                fw.text
            ),
        ));
    }
    let msg = format!(
        "  read_data {}: {} atoms, {} velocities, {} atom types",
        fw.text,
        read_atoms,
        velocities.len(),
        ntypes
    );
    sim.log.line(&msg);
    sim.world.neighbor.force_rebuild = true;
    Ok(())
}
