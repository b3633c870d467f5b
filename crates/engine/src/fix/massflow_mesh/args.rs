//! The line of `fix massflow/mesh`, read as LIGGGHTS 3.8.0 reads it
//! (`FixMassflowMesh::FixMassflowMesh`): keywords in any order, a keyword given again keeps
//! its last value (with a warning), then the checks in LIGGGHTS's order: `delete_atoms yes`
//! and `point_at_outlet` need `count once`, `vec_side` is needed unless `point_at_outlet`
//! is given, `mesh` is always needed. granroast also refuses what LIGGGHTS reads
//! silently: a number that is not one (LIGGGHTS's `atof` reads it as 0).

use crate::error::{InputError, Result};
use crate::mesh::V3;
use crate::script::cursor::Seen;
use crate::script::{Args, Word};
use crate::world::World;

/// What the line says.
#[derive(Clone, Debug)]
pub struct Settings {
    /// `mesh ID`: the mesh fix's ID, as written.
    pub mesh: Word,
    /// `vec_side vx vy vz`, as given (not normalised), and the word `vec_side`.
    pub side: Option<(V3, Word)>,
    /// `point_at_outlet x y z`.
    pub outlet: Option<V3>,
    /// `inside_out`.
    pub inside_out: bool,
    /// `count once` (default `multiple`).
    pub once: bool,
    /// `delete_atoms yes`, and the word `delete_atoms`.
    pub delete: Option<Word>,
    /// `screen yes`.
    pub screen: bool,
    /// `writeTime`.
    pub write_time: bool,
    /// `file F` or `append F`: the name and whether to append.
    pub file: Option<(Word, bool)>,
}

/// Keywords LIGGGHTS has that granroast does not, with what they are for.
const NOT_YET: &[(&str, &str)] = &[(
    "sum_property",
    "sums a fix property/atom over the counted particles (element 7 of the vector)",
)];

/// Read the keywords after the style name.
pub fn read(w: &mut World, id: &str, args: &mut Args) -> Result<Settings> {
    let mut mesh: Option<&Word> = None;
    let mut side = None;
    let mut outlet = None;
    let mut outlet_seen = false;
    let mut inside_out = false;
    let mut once = false;
    let mut delete: Option<Word> = None;
    let mut screen = false;
    let mut write_time = false;
    let mut file: Option<(Word, bool)> = None;
    let mut seen = Seen::new();
    while let Some(k) = args.peek() {
        let at = args.position();
        args.word("keyword")?;
        match k.text.as_str() {
            "mesh" => {
                let m = args.word("the ID of a fix mesh/surface")?;
                // as LIGGGHTS: checked as soon as it is read
                if w.meshes.get(&m.text).is_none() {
                    return Err(InputError::at(
                        m.span.clone(),
                        format!(
                            "there is no mesh '{}': mesh names the ID of a fix mesh/surface defined before this fix",
                            m.text
                        ),
                    ));
                }
                mesh = Some(m);
            }
            "vec_side" => {
                let v = vector(args, "vec_side")?;
                if v.iter().all(|&c| c == 0.0) {
                    return Err(InputError::at(
                        k.span.clone(),
                        "vec_side must not be the zero vector (LIGGGHTS: vec_side > 0 required)",
                    ));
                }
                side = Some((v, k.clone()));
            }
            "count" => once = args.choice("count", &["once", "multiple"])? == "once",
            "writeTime" => write_time = true,
            "point_at_outlet" => {
                outlet = Some(vector(args, "point_at_outlet")?);
                outlet_seen = true;
            }
            "inside_out" => {
                // as LIGGGHTS: only after point_at_outlet
                if !outlet_seen {
                    return Err(InputError::at(
                        k.span.clone(),
                        "inside_out has no meaning without point_at_outlet, which must come before it",
                    ));
                }
                inside_out = true;
            }
            kw @ ("file" | "append") => {
                let name = args.word("file name")?;
                if let Some((first, _)) = seen.repeat("file", &k.span) {
                    let msg = format!(
                        "{kw} names a second output file (the first at column {}): the fix writes to {} only (LIGGGHTS also creates or empties the first; granroast leaves it alone)",
                        first.col, name.text
                    );
                    seen.warn(&k.span, &msg);
                }
                file = Some((name.clone(), kw == "append"));
                continue;
            }
            "screen" => screen = args.yes_no("screen")?,
            "delete_atoms" => {
                delete = args.yes_no("delete_atoms")?.then(|| k.clone());
            }
            other => {
                if let Some((_, what)) = NOT_YET.iter().find(|(n, _)| *n == other) {
                    return Err(InputError::at(
                        k.span.clone(),
                        format!("fix massflow/mesh keyword {other} ({what}) is not supported yet by granroast"),
                    ));
                }
                return Err(InputError::at(
                    k.span.clone(),
                    format!(
                        "unknown fix massflow/mesh keyword '{other}': expected mesh, vec_side, count, point_at_outlet, inside_out, file, append, screen, writeTime or delete_atoms"
                    ),
                ));
            }
        }
        seen.given(args, at);
    }
    w.warnings.extend(seen.take_warnings());
    let end = args.end_span();
    if let (Some(d), false) = (&delete, once) {
        return Err(InputError::at(
            d.span.clone(),
            "delete_atoms yes requires count once",
        ));
    }
    if outlet.is_some() && !once {
        return Err(InputError::at(
            end,
            "point_at_outlet requires count once (the default is count multiple)",
        ));
    }
    if side.is_none() && outlet.is_none() {
        return Err(InputError::at(
            end,
            "expected keyword vec_side (the side the particles are counted on) or point_at_outlet",
        ));
    }
    let Some(mesh) = mesh else {
        return Err(InputError::at(
            end,
            format!(
                "fix {id} (massflow/mesh): expected keyword mesh (the ID of a fix mesh/surface)"
            ),
        ));
    };
    Ok(Settings {
        mesh: mesh.clone(),
        side,
        outlet,
        inside_out,
        once,
        delete,
        screen,
        write_time,
        file,
    })
}

/// Three numbers after `keyword`.
fn vector(args: &mut Args, keyword: &str) -> Result<V3> {
    Ok([
        args.f64(&format!("{keyword} x"))?,
        args.f64(&format!("{keyword} y"))?,
        args.f64(&format!("{keyword} z"))?,
    ])
}
