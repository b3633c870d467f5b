//! `fix ID group mesh/surface file F type T [keywords]` (and `mesh/surface/planar`): a
//! triangle mesh wall read from an STL file (see [`crate::mesh`] for how it is built and
//! checked, as LIGGGHTS 3.8.0 does).
//!
//! LIGGGHTS reads the keywords in three groups, each in any order within it, and a keyword
//! of an earlier group after a later one is an error there ("unknown keyword or wrong
//! keyword order"): first `type`, `precision`, `heal`, `verbose` (`type` is required:
//! "expecting keyword 'type'"), then `scale`, `move`, `rotate`, `temperature`, then
//! `curvature`, `curvature_tolerant`. granroast keeps the groups and says which keyword
//! must come first. `scale`, `move` and `rotate` apply in the order given and accumulate;
//! other keywords given twice keep the last value (with a warning).
//!
//! The mesh is built and checked when the fix is defined (LIGGGHTS builds it when the
//! first run sets up; its errors are the same) and put into the world's meshes under the
//! fix ID ([`crate::mesh::Meshes`]), where `fix wall/gran ... mesh` finds it and
//! `dump mesh/stl` writes it. The particles that touch it are those of the wall's group.

use super::{Fix, FixHeader, Hooks};
use crate::error::{InputError, Result};
use crate::mesh::{
    self, cross, dot, mag, normalised, sub, Mesh, MeshError, MeshWall, MeshWarning, Options, V3,
};
use crate::script::cursor::Seen;
use crate::script::{Args, Word};
use crate::world::World;

/// A mesh wall's mesh: the fix reads it into the world's meshes (`World::meshes`, under
/// the fix ID) and takes it out again when unfixed.
pub struct MeshSurface {
    header: FixHeader,
    /// `mesh/surface/stress` with `stress on` or `wear finnie`: the fix finishes each
    /// step's loads (stresses, wear) at `final_integrate`.
    loaded: bool,
}

/// Keywords of the first group.
const PREMESH: &[&str] = &["type", "precision", "heal", "verbose"];
/// Keywords of the second group.
const MESH: &[&str] = &["scale", "move", "rotate", "temperature"];
/// Keywords of `mesh/surface/stress`, after the third group.
const STRESS: &[&str] = &["reference_point", "stress", "wear"];

/// Keywords of the third group.
const SURFACE: &[&str] = &[
    "curvature",
    "curvature_tolerant",
    "surface_vel",
    "surface_ang_vel",
];
/// LIGGGHTS keywords granroast does not have yet, with what they are for.
const NOT_YET: &[(&str, &str)] = &[
    ("region", "filters the triangles read"),
    ("min_feature_length", "excludes small features"),
    ("element_exclusion_list", "excludes listed triangles"),
    ("mass_temperature", "is for heatable surfaces"),
    ("extrude_planar", "extrudes a planar mesh"),
];

/// One transformation, in the order given.
enum Transform {
    Scale(f64),
    Move(V3),
    Rotate(V3, f64),
}

/// `fix ID group mesh/surface[/planar] file F type T ...`.
pub fn create(w: &mut World, header: FixHeader, args: &mut Args) -> Result<Box<dyn Fix>> {
    let planar = header.style == "mesh/surface/planar";
    let stressed = header.style == "mesh/surface/stress";
    let mut reference = [0.0; 3];
    let mut stress = stressed;
    let mut wear = false;
    let kw = args.word("'file' (the STL file of the mesh)")?;
    match kw.text.as_str() {
        "file" => {}
        "fix" => {
            return Err(args.error_last(
                "fix mesh/surface fix ID (a mesh made by extrude_planar) is not supported yet by granroast: use file",
            ))
        }
        o => {
            return Err(args.error_last(format!(
                "expected 'file' (the STL file of the mesh), found '{o}'"
            )))
        }
    }
    let file = args.word("STL file name")?;
    let mut opt = Options::default();
    let mut atom_type: Option<usize> = None;
    let mut temperature = None;
    let mut transforms = Vec::new();
    let mut seen = Seen::new();
    let mut group = 0;
    let mut surface_motion: Option<(&Word, SurfaceMotion)> = None;
    while let Some(k) = args.peek() {
        let at = args.position();
        let g = group_of(&k.text)
            .filter(|&g| g < 3 || stressed)
            .ok_or_else(|| unknown(k))?;
        if g < group {
            let later = args.line().words[..at]
                .iter()
                .rev()
                .find(|w| group_of(&w.text) == Some(group))
                .map_or(String::new(), |w| w.text.clone());
            return Err(InputError::at(
                k.span.clone(),
                format!(
                    "{} must come before {later}: LIGGGHTS reads the keywords of fix mesh/surface in the order {} | {} | {} (and stops at one out of order)",
                    k.text,
                    PREMESH.join(" "),
                    MESH.join(" "),
                    SURFACE.join(" ")
                ),
            ));
        }
        if g > 0 && atom_type.is_none() {
            return Err(InputError::at(
                k.span.clone(),
                format!(
                    "expected keyword 'type' (the wall's material) before {}, as LIGGGHTS requires",
                    k.text
                ),
            ));
        }
        group = g;
        args.word("keyword")?;
        let mut noted = true;
        match k.text.as_str() {
            "type" => {
                let t = args.positive("wall atom type")?;
                if t > w.domain.ntypes {
                    return Err(args.error_last(format!(
                        "wall atom type {t} does not exist: the box has {} atom types",
                        w.domain.ntypes
                    )));
                }
                atom_type = Some(t);
            }
            "precision" => {
                opt.precision = args.f64_where("precision (length)", "positive", |v| v > 0.0)?
            }
            "heal" => {
                opt.remove_duplicates =
                    args.choice("heal", &["auto_remove_duplicates", "no"])? != "no"
            }
            "verbose" => opt.verbose = args.yes_no("verbose")?,
            "scale" => {
                let f = args.f64_where("scale factor", "non-zero", |v| v != 0.0)?;
                transforms.push(Transform::Scale(f));
                noted = false;
            }
            "move" => {
                let d = [
                    args.f64("move x")?,
                    args.f64("move y")?,
                    args.f64("move z")?,
                ];
                transforms.push(Transform::Move(d));
                noted = false;
            }
            "rotate" => {
                transforms.push(rotate(args)?);
                noted = false;
            }
            "temperature" => temperature = Some(args.f64("wall temperature")?),
            "curvature" => {
                let c = args.f64_where(
                    "curvature (degrees)",
                    "between 0 and 60 (exclusive), as in LIGGGHTS",
                    |v| v > 0.0 && v < 60.0,
                )?;
                opt.curvature_cos = (c * std::f64::consts::PI / 180.0).cos();
            }
            "reference_point" => {
                reference = [
                    args.f64("reference point x")?,
                    args.f64("reference point y")?,
                    args.f64("reference point z")?,
                ];
            }
            "stress" => {
                stress = args.choice("stress", &["on", "off"])? == "on";
            }
            "wear" => wear = args.choice("wear", &["finnie", "off"])? == "finnie",
            "surface_vel" | "surface_ang_vel" => {
                if let Some((first, _)) = &surface_motion {
                    return Err(InputError::at(
                        k.span.clone(),
                        format!(
                            "{} after {}: a mesh has one surface velocity (surface_vel or surface_ang_vel), as in LIGGGHTS",
                            k.text, first.text
                        ),
                    ));
                }
                let motion = if k.text == "surface_vel" {
                    SurfaceMotion::Velocity([
                        surface_number(args, "surface velocity x")?,
                        surface_number(args, "surface velocity y")?,
                        surface_number(args, "surface velocity z")?,
                    ])
                } else {
                    surface_rotation(args)?
                };
                surface_motion = Some((k, motion));
            }
            _ => opt.curvature_tolerant = args.yes_no("curvature_tolerant")?,
        }
        if noted {
            seen.given(args, at);
        }
    }
    if atom_type.is_none() {
        return Err(args.error_next(
            "missing argument: expected keyword 'type' (the wall's material), as LIGGGHTS requires",
        ));
    }
    w.warnings.extend(seen.take_warnings());
    let mesh = read_mesh(w, &header.id, file, &opt, &transforms, planar)?;
    let atom_type = atom_type.unwrap_or(1);
    let mut wall = MeshWall::new(&header.id, mesh, atom_type, temperature);
    wall.group = header.group;
    if wear && !stress {
        w.warnings.push(format!(
            "fix {} mesh/surface/stress: wear finnie with stress off stays zero: LIGGGHTS adds the contacts (forces and wear) only to meshes with stress on",
            header.id
        ));
    }
    let loaded = stress || wear;
    if loaded {
        let n = wall.mesh.len();
        wall.load = Some(crate::mesh::store::MeshLoad::new(
            n, reference, stress, wear,
        ));
    }
    if let Some((_, motion)) = surface_motion {
        wall.node_velocity = Some(motion.node_velocities(&wall.mesh));
        wall.surface_velocity = true;
    }
    // a mesh defined again starts a fresh generator for insertion, as in LIGGGHTS
    w.insertion.rngs.forget_mesh(&header.id);
    w.meshes.insert(wall);
    Ok(Box::new(MeshSurface { header, loaded }))
}

/// `surface_vel` or `surface_ang_vel`: the surface moves within itself, the nodes stay.
enum SurfaceMotion {
    /// `surface_vel vx vy vz`.
    Velocity(V3),
    /// `surface_ang_vel origin O axis a omega W`: the unit axis and the angular velocity.
    Rotation { origin: V3, axis: V3, omega: f64 },
}

/// A number of `surface_vel`/`surface_ang_vel` (`v_name` is not supported yet).
fn surface_number(args: &mut Args, what: &str) -> Result<f64> {
    if let Some(w) = args.peek().filter(|w| w.text.starts_with("v_")) {
        return Err(InputError::at(
            w.span.clone(),
            format!(
                "a variable ({}) as a fix mesh/surface surface velocity is not supported yet by granroast: give a number",
                w.text
            ),
        ));
    }
    args.f64(what)
}

/// `KEYWORD x y z` of `surface_ang_vel`.
fn surface_vector(args: &mut Args, keyword: &str) -> Result<V3> {
    let w = args.word(&format!("'{keyword}'"))?;
    if w.text != keyword {
        return Err(args.error_last(format!(
            "expected '{keyword} x y z' in surface_ang_vel origin ... axis ... omega ..., found '{}'",
            w.text
        )));
    }
    Ok([
        surface_number(args, &format!("{keyword} x"))?,
        surface_number(args, &format!("{keyword} y"))?,
        surface_number(args, &format!("{keyword} z"))?,
    ])
}

/// `origin x y z axis x y z omega W` of `surface_ang_vel`.
fn surface_rotation(args: &mut Args) -> Result<SurfaceMotion> {
    let origin = surface_vector(args, "origin")?;
    let at = args.position();
    let axis = surface_vector(args, "axis")?;
    if axis == [0.0; 3] {
        let span = args.line().words[at + 1].span.clone();
        return Err(InputError::at(
            span,
            "the surface_ang_vel axis must not be the zero vector",
        ));
    }
    let w = args.word("'omega'")?;
    if w.text != "omega" {
        return Err(args.error_last(format!(
            "expected 'omega W' (angular velocity, rad/time) after the axis, found '{}'",
            w.text
        )));
    }
    let omega = surface_number(args, "angular velocity omega")?;
    Ok(SurfaceMotion::Rotation {
        origin,
        axis: normalised(&axis),
        omega,
    })
}

/// `v - (v·n) n`, the part of `v` in the plane of unit normal `n`.
fn in_plane(v: &V3, n: &V3) -> V3 {
    let d = dot(v, n);
    [v[0] - n[0] * d, v[1] - n[1] * d, v[2] - n[2] * d]
}

impl SurfaceMotion {
    /// The node velocities, as LIGGGHTS's `FixMeshSurface::setVel` / `setAngVel` set them
    /// once from the mesh as placed: the velocity's part in each triangle's plane, scaled
    /// back to the full speed (`surface_vel`: the same for the three nodes; zero where the
    /// velocity is normal to the triangle); for `surface_ang_vel` per node, from
    /// `U = -ω ((x - O) × â)`.
    fn node_velocities(&self, mesh: &Mesh) -> Vec<[V3; 3]> {
        let scaled = |t: V3, speed: f64| -> V3 {
            let len = mag(&t);
            if len > 0.0 {
                let inv = 1.0 / len;
                [t[0] * inv * speed, t[1] * inv * speed, t[2] * inv * speed]
            } else {
                [0.0; 3]
            }
        };
        (0..mesh.len())
            .map(|i| {
                let n = &mesh.normal[i];
                match self {
                    SurfaceMotion::Velocity(vs) => {
                        let v = scaled(in_plane(vs, n), mag(vs));
                        [v; 3]
                    }
                    SurfaceMotion::Rotation {
                        origin,
                        axis,
                        omega,
                    } => mesh.nodes[i].map(|x| {
                        let c = cross(&sub(&x, origin), axis);
                        let u = [-omega * c[0], -omega * c[1], -omega * c[2]];
                        scaled(in_plane(&u, n), mag(&u))
                    }),
                }
            })
            .collect()
    }
}

/// The group (0, 1, 2) of a keyword; None if it is not one.
fn group_of(k: &str) -> Option<usize> {
    [PREMESH, MESH, SURFACE, STRESS]
        .iter()
        .position(|g| g.contains(&k))
}

/// The error for a word that is not a keyword of the fix.
fn unknown(k: &Word) -> InputError {
    let msg = match NOT_YET.iter().find(|(n, _)| *n == k.text) {
        Some((n, what)) => {
            format!("fix mesh/surface keyword {n} ({what}) is not supported yet by granroast")
        }
        None if STRESS.contains(&k.text.as_str()) => format!(
            "keyword {} is for fix mesh/surface/stress (the force and torque on the mesh)",
            k.text
        ),
        None => format!(
            "unknown fix mesh/surface keyword '{}': expected one of {} {} {}",
            k.text,
            PREMESH.join(" "),
            MESH.join(" "),
            SURFACE.join(" ")
        ),
    };
    InputError::at(k.span.clone(), msg)
}

/// `rotate axis ax ay az angle A`.
fn rotate(args: &mut Args) -> Result<Transform> {
    let w = args.word("'axis'")?;
    if w.text != "axis" {
        return Err(args.error_last(format!("expected 'axis' after rotate, found '{}'", w.text)));
    }
    let at = args.position();
    let axis = [
        args.f64("rotation axis x")?,
        args.f64("rotation axis y")?,
        args.f64("rotation axis z")?,
    ];
    if axis == [0.0; 3] {
        let span = args.line().words[at].span.clone();
        return Err(InputError::at(
            span,
            "the rotation axis must not be the zero vector",
        ));
    }
    let w = args.word("'angle'")?;
    if w.text != "angle" {
        return Err(args.error_last(format!(
            "expected 'angle' after the rotation axis, found '{}'",
            w.text
        )));
    }
    let a = args.f64("rotation angle (degrees)")?;
    Ok(Transform::Rotate(axis, a))
}

/// Read, transform, build and check the mesh; errors at the file's word.
fn read_mesh(
    w: &mut World,
    id: &str,
    file: &Word,
    opt: &Options,
    transforms: &[Transform],
    planar: bool,
) -> Result<Mesh> {
    let err = |m: String| InputError::at(file.span.clone(), m);
    let bytes = std::fs::read(&file.text)
        .map_err(|e| err(format!("cannot open mesh file {}: {e}", file.text)))?;
    let tris = mesh::stl::parse(&file.text, &bytes).map_err(err)?;
    let (mut m, dropped) = Mesh::from_triangles(id, &tris, opt);
    let name = &file.text;
    if !dropped.degenerate.is_empty() {
        w.warnings.push(format!(
            "fix {id} (mesh/surface): {} triangle(s) of {name} have two equal nodes (within precision {:e}) and are left out, as LIGGGHTS does silently: {}",
            dropped.degenerate.len(),
            opt.precision,
            lines(name, &dropped.degenerate)
        ));
    }
    if !dropped.duplicates.is_empty() {
        let pairs: Vec<String> = dropped
            .duplicates
            .iter()
            .map(|(a, b)| format!("{name}:{a} (same as line {b})"))
            .collect();
        w.warnings.push(format!(
            "fix {id} (mesh/surface): heal auto_remove_duplicates left out {} duplicate triangle(s): {}",
            pairs.len(),
            pairs.join(", ")
        ));
    }
    for t in transforms {
        match *t {
            Transform::Scale(f) => m.scale(f),
            Transform::Move(d) => m.translate(d),
            Transform::Rotate(a, deg) => m.rotate(a, deg),
        }
    }
    let bounds = w.domain.bounds.as_ref().map(|b| {
        let checked = [0, 1, 2].map(|d| {
            w.domain.faces[d].iter().all(|f| {
                matches!(
                    f,
                    crate::domain::Face::Fixed | crate::domain::Face::Periodic
                )
            })
        });
        (b.lo, b.hi, checked)
    });
    let warnings = m
        .build(opt, bounds)
        .map_err(|e| err(describe(id, name, &e)))?;
    if planar {
        m.check_planar().map_err(|e| err(describe(id, name, &e)))?;
    }
    for wn in warnings {
        w.warnings.push(warning(id, name, opt, &wn));
    }
    Ok(m)
}

/// `file:line` for each line, at most 10 (then how many more).
fn lines(name: &str, ls: &[usize]) -> String {
    let mut s: Vec<String> = ls.iter().take(10).map(|l| format!("{name}:{l}")).collect();
    if ls.len() > 10 {
        s.push(format!("and {} more", ls.len() - 10));
    }
    s.join(", ")
}

/// The message of a mesh error.
fn describe(id: &str, name: &str, e: &MeshError) -> String {
    let head = format!("fix {id} (mesh/surface): mesh {name}");
    match e {
        MeshError::Empty => format!("{head} holds no triangles"),
        MeshError::Duplicate(a, b) => format!(
            "{head}: the triangles at {name}:{a} and {name}:{b} are duplicates: remove one, or give heal auto_remove_duplicates"
        ),
        MeshError::BelowCurvature(l) => format!(
            "{head}: the triangle at {name}:{l} has an angle smaller than the curvature: improve the mesh, give a smaller curvature, or curvature_tolerant yes"
        ),
        MeshError::HardLimit(l) => format!(
            "{head}: the triangle at {name}:{l} has an angle below LIGGGHTS's hard limit (cos > 0.9999995): fix or remove it"
        ),
        MeshError::TooManyNeighbours(l, n) => format!(
            "{head}: the triangle at {name}:{l} has {n} neighbours, at most {} allowed (a corrupt mesh?)",
            mesh::MAX_NEIGHBOURS
        ),
        MeshError::OutsideBox(n) => format!(
            "{head}: {n} triangle(s) have their centre outside the box (LIGGGHTS: mesh elements have been lost / left the domain): check scale, move and rotate, or enlarge the box"
        ),
        MeshError::NotPlanar(a, b) => format!(
            "{head} is not planar (mesh/surface/planar): the neighbouring triangles at {name}:{a} and {name}:{b} are not coplanar within the curvature"
        ),
    }
}

/// The text of a mesh warning.
fn warning(id: &str, name: &str, opt: &Options, wn: &MeshWarning) -> String {
    let head = format!("fix {id} (mesh/surface): mesh {name}");
    let detail = |ls: &[usize]| {
        if opt.verbose {
            format!(": {}", lines(name, ls))
        } else {
            " (verbose yes lists them)".to_string()
        }
    };
    match wn {
        MeshWarning::Skewed(ls) => format!(
            "{head}: {} triangle(s) have an angle below 0.5° (highly skewed){}",
            ls.len(),
            detail(ls)
        ),
        MeshWarning::BelowCurvature(ls) => format!(
            "{head}: {} triangle(s) have an angle smaller than the curvature (accepted: curvature_tolerant yes){}",
            ls.len(),
            detail(ls)
        ),
        MeshWarning::Overlapping(pairs) => {
            let list: Vec<String> = pairs
                .iter()
                .map(|(a, b)| format!("{name}:{a} and {name}:{b}"))
                .collect();
            format!(
                "{head}: {} pair(s) of triangles are coplanar, share an edge and overlap (but are not duplicates): {}",
                pairs.len(),
                list.join(", ")
            )
        }
    }
}

impl Fix for MeshSurface {
    fn header(&self) -> &FixHeader {
        &self.header
    }
    fn hooks(&self) -> Hooks {
        if self.loaded {
            Hooks::FINAL_INTEGRATE
        } else {
            Hooks::NONE
        }
    }
    fn mesh_id(&self) -> Option<&str> {
        Some(&self.header.id)
    }
    /// `wear finnie`: `k_finnie` (`fix property/global k_finnie peratomtypepair N ...`).
    fn init(&mut self, w: &mut World) -> Result<()> {
        let ntypes = w.domain.ntypes;
        let has_wear = w
            .meshes
            .get(&self.header.id)
            .and_then(|m| m.load.as_ref())
            .is_some_and(|l| l.wear.is_some());
        if !has_wear {
            return Ok(());
        }
        let who = format!("fix {} mesh/surface/stress wear finnie", self.header.id);
        let table = w.props.per_type_pair("k_finnie", ntypes, &who)?;
        if let Some(wear) = w
            .meshes
            .get_mut(&self.header.id)
            .and_then(|m| m.load.as_mut())
            .and_then(|l| l.wear.as_mut())
        {
            wear.k_finnie = table;
            wear.ntypes = ntypes;
        }
        Ok(())
    }
    /// Reads and changes no particle: only the mesh's stresses and wear.
    fn leaves_motion_alone(&self) -> bool {
        true
    }
    /// The step's wear into the total, the stresses from the triangle forces.
    fn final_integrate(&mut self, w: &mut World) {
        if let Some(m) = w.meshes.get_mut(&self.header.id) {
            if let Some(l) = m.load.as_mut() {
                l.finish_step(&m.mesh);
            }
        }
    }
    /// `mesh/surface/stress`: 1-3 the force the particles exert on the mesh, 4-6 its torque
    /// about the reference point, 7-9 the reference point (moving with the mesh).
    fn vector(&self, w: &World, index: usize) -> Option<f64> {
        let l = w.meshes.get(&self.header.id)?.load.as_ref()?;
        if !l.stress {
            return None;
        }
        match index {
            1..=3 => Some(l.force[index - 1]),
            4..=6 => Some(l.torque[index - 4]),
            7..=9 => Some(l.reference[index - 7]),
            _ => None,
        }
    }
    fn remove(&mut self, w: &mut World) {
        w.meshes.remove(&self.header.id);
        w.insertion.rngs.forget_mesh(&self.header.id);
    }
    /// A mesh that has moved: its nodes and centres (as LIGGGHTS, whose mesh restart holds
    /// the moved nodes; the surface properties follow from the nodes at the run set-up):
    /// `[n, nodes and centre (12 values) per triangle]`. A mesh with `wear finnie` also
    /// keeps its wear (as LIGGGHTS): `[-n, moved (0 or 1), the nodes and centres if moved,
    /// the wear per triangle]`.
    fn restart_state(&self, w: &World) -> Option<Vec<f64>> {
        let m = w.meshes.get(&self.header.id)?;
        let wear = m.load.as_ref().and_then(|l| l.wear.as_ref());
        let moved = m.generation != 0;
        if !moved && wear.is_none() {
            return None;
        }
        let n = m.mesh.len() as f64;
        let mut out = match wear {
            Some(_) => vec![-n, f64::from(u8::from(moved))],
            None => vec![n],
        };
        if moved {
            for (nodes, c) in m.mesh.nodes.iter().zip(&m.mesh.center) {
                out.extend(nodes.iter().flatten());
                out.extend(c);
            }
        }
        if let Some(wear) = wear {
            out.extend(&wear.total);
        }
        Some(out)
    }
    fn restore_state(&mut self, w: &mut World, state: &[f64]) {
        let Some(m) = w.meshes.get_mut(&self.header.id) else {
            return;
        };
        let n = m.mesh.len();
        let (moved, nodes, wear) = match state {
            [first, rest @ ..] if *first == n as f64 && rest.len() == 12 * n => {
                (true, rest, &[][..])
            }
            [first, flag, rest @ ..] if *first == -(n as f64) && n > 0 => {
                let moved = *flag == 1.0;
                let k = if moved { 12 * n } else { 0 };
                if rest.len() != k + n {
                    return;
                }
                (moved, &rest[..k], &rest[k..])
            }
            // another mesh under this ID: it stays as read
            _ => return,
        };
        if let Some(total) = m
            .load
            .as_mut()
            .and_then(|l| l.wear.as_mut())
            .map(|wr| &mut wr.total)
        {
            if wear.len() == total.len() {
                total.copy_from_slice(wear);
            }
        }
        if !moved {
            return;
        }
        for (i, v) in nodes.chunks(12).enumerate() {
            m.mesh.nodes[i] = [[v[0], v[1], v[2]], [v[3], v[4], v[5]], [v[6], v[7], v[8]]];
            m.mesh.center[i] = [v[9], v[10], v[11]];
        }
        m.mesh.refresh_surface();
        m.generation += 1;
    }
}
