//! `fix ID group insert/stream seed S distributiontemplate D nparticles N|INF | mass M|INF
//! particlerate R | massrate R insertion_face MESH extrude_length L | insert_every E
//! [duration D] ...`: a stream of particles poured through a planar face.
//!
//! As LIGGGHTS 3.8.0 does it (`FixInsertStream`, `FixInsert`; facts read off the source
//! and measured on reference runs, tests/data/liggghts/insert_stream):
//!
//! * **Face and direction.** The face is the mesh of a `fix mesh/surface` (planar: every
//!   pair of neighbouring triangles coplanar). Its normal `n` is the unit normal of its
//!   first triangle, turned so that `n · v > 0` for the mean insertion velocity `v`; the
//!   reference point `p` is the first node of the first triangle. The particles move
//!   with `v_n = (v · n) n` until they cross the face. `|v_n| >= 1e-3` and `|v| >= 1e-5`
//!   are required.
//! * **Volume and period.** The insertion volume is the face extruded upstream (along
//!   `-n`) by `L`. Either `extrude_length L` is given and
//!   `insert_every = floor((L + 1e-14) / (dt |v_n|))` (at least 1; `L >= 3 r_max` with
//!   `overlapcheck yes` or `all_in yes`), or `insert_every E` is given with `duration D`
//!   (default `E`, at most `E`) and `L = D dt |v_n|` (at least `2 r_max`): a pulsed
//!   stream when `D < E`. Both are fixed at the first run's set-up.
//! * **How many.** Every `insert_every` steps from the step after the fix line (or
//!   `start`): `floor(per + u)` particles, `per = rate * insert_every * dt` (a `massrate`
//!   is divided by the distribution's expected mass), `u` uniform in [0, 1), at most what
//!   is left of `nparticles` (`mass M` gives `floor((M + 1e-14) / m_expect)` particles),
//!   until that many have been inserted. The insertion stops early only when they are.
//! * **Where.** A point of the face is drawn (a triangle by area, then uniform in it;
//!   with `all_in yes` at least the radius away from every active edge of the face,
//!   up to 500 draws) and moved upstream by `r + u L` (`overlapcheck yes`) or
//!   `r + u (L - 2 r)` (`overlapcheck no`). A point outside the box is drawn again; with
//!   `overlapcheck yes` so is one less than `r` from a box face, or one whose sphere
//!   overlaps a particle inserted before it in the batch or an existing one whose centre
//!   lies at most `r_max` downstream and `L + 3 r_max` upstream of the face's plane and
//!   projects onto the face. A batch has `n * maxattempt` draws in all (the last draw
//!   is not tested for overlaps); what does not fit is left out with a warning.
//! * **Until the face.** An inserted particle moves with `v_n` and no rotation, whatever
//!   the forces: at the end of each step until its release step
//!   `i + floor(((p - x_0) · n + 1e-14) / (|v_n| dt))` (`i` the insertion step, `x_0`
//!   where it was put), its position is set to `x_0 + v_n (k dt)` (`k` steps after
//!   `i`), its velocity to `v_n`, its angular velocity, force and torque to zero. At the
//!   release step its velocity becomes the one drawn at insertion (`vel`), its angular
//!   velocity `omega`; from then on it moves freely. The release data live in the
//!   14-wide per-particle column `release_fix_insert_stream` (x_0, i, release step, v_n,
//!   velocity, omega), shared by all insert/stream fixes; the first of them moves the
//!   particles of its group, as in LIGGGHTS.
//!
//! The insertion volume must lie mostly in the box (LIGGGHTS samples `ntry_mc` points
//! of it at the first insertion and stops below 90 %; so does this fix, with its own
//! random numbers); a volume whose bounding box leaves the box gives a warning at each
//! insertion. Global vector: `f_ID[1]` particles inserted so far, `f_ID[2]` their mass.

use super::insertion::{self, Amount, Common, Kw, Rate, RateKeywords};
use super::{Fix, FixHeader, Hooks};
use crate::error::{InputError, Result, Span};
use crate::mesh::{dot, mag, sub, V3};
use crate::particles::{NewParticle, PropId, PropSpec};
use crate::random_park::RanPark;
use crate::script::cursor::Seen;
use crate::script::Args;
use crate::world::World;

/// The column of the release data.
pub const RELEASE: &str = "release_fix_insert_stream";
/// Its width: insertion position (3), insertion step, release step, velocity until the
/// release (3), velocity at the release (3), angular velocity at the release (3).
pub const RELEASE_WIDTH: usize = 14;
/// LIGGGHTS's `FIX_INSERT_STREAM_TINY`, added before the steps are rounded down.
const TINY: f64 = 1e-14;
/// LIGGGHTS's `SMALL_TRIMESH`: how far outside a triangle a point still projects onto it
/// (in barycentric coordinates).
const SMALL_TRIMESH: f64 = 1e-10;
/// Draws of a face point with `all_in yes` (LIGGGHTS's `MAXTRY_WITHIN`).
const MAXTRY_WITHIN: usize = 500;

/// The face: what the insertion reads of the mesh.
#[derive(Clone, Debug)]
struct Face {
    /// The triangles' nodes.
    tris: Vec<[V3; 3]>,
    /// Accumulated areas (for drawing a triangle by area).
    area_acc: Vec<f64>,
    /// The active edges (segments), for `all_in yes`.
    edges: Vec<(V3, V3)>,
    /// Unit normal, along the insertion velocity.
    normal: V3,
    /// Reference point (first node of the first triangle).
    p_ref: V3,
    /// Bounding box of the face.
    lo: V3,
    hi: V3,
}

/// What the first run's set-up fixes (LIGGGHTS's `calc_insertion_properties`).
#[derive(Clone, Debug)]
struct Plan {
    every: i64,
    extrude: f64,
    /// Extrusion range used for the positions (`parallel yes` narrows it to the box).
    ext_min: f64,
    ext_max: f64,
    per: f64,
    prate: f64,
    /// Bounding box of the extruded face.
    lo: V3,
    hi: V3,
}

/// Inserts a stream of particles through a face.
pub struct InsertStream {
    c: Common,
    rng: RanPark,
    /// The mesh fix ID and the word that named it.
    face_id: String,
    face_span: Span,
    face: Face,
    /// The mean insertion velocity's part along the normal, and its length.
    v_normal: V3,
    vn: f64,
    extrude: Option<(f64, Span)>,
    every_span: Option<Span>,
    duration: Option<(i64, Span)>,
    parallel: bool,
    ntry_mc: usize,
    ntotal: Option<usize>,
    rate: Rate,
    plan: Option<Plan>,
    /// The share of the insertion volume in the box, measured at the first insertion.
    fraction: Option<f64>,
    release: PropId,
    next: Option<i64>,
    setup_pending: bool,
    announced: bool,
    integrator: bool,
    total: usize,
    total_mass: f64,
}

fn scaled(a: &V3, s: f64) -> V3 {
    [a[0] * s, a[1] * s, a[2] * s]
}
fn add(a: &V3, b: &V3) -> V3 {
    [a[0] + b[0], a[1] + b[1], a[2] + b[2]]
}

/// Distance from `p` to the segment `a`-`b`.
fn segment_distance(p: &V3, a: &V3, b: &V3) -> f64 {
    let ab = sub(b, a);
    let l2 = dot(&ab, &ab);
    let t = if l2 > 0.0 {
        (dot(&sub(p, a), &ab) / l2).clamp(0.0, 1.0)
    } else {
        0.0
    };
    mag(&sub(p, &add(a, &scaled(&ab, t))))
}

/// Whether `x` projects into triangle `t` (LIGGGHTS's `isInElement`).
fn in_triangle(x: &V3, t: &[V3; 3]) -> bool {
    let v0 = sub(&t[2], &t[0]);
    let v1 = sub(&t[1], &t[0]);
    let v2 = sub(x, &t[0]);
    let (d00, d01, d02) = (dot(&v0, &v0), dot(&v0, &v1), dot(&v0, &v2));
    let (d11, d12) = (dot(&v1, &v1), dot(&v1, &v2));
    let inv = 1.0 / (d00 * d11 - d01 * d01);
    let u = (d11 * d02 - d01 * d12) * inv;
    let v = (d00 * d12 - d01 * d02) * inv;
    u > -SMALL_TRIMESH && v > -SMALL_TRIMESH && u + v < 1.0 + SMALL_TRIMESH
}

/// Parse the fix line.
pub fn create(w: &mut World, header: FixHeader, args: &mut Args) -> Result<Box<dyn Fix>> {
    let mut counts = RateKeywords::default();
    let mut face: Option<crate::script::Word> = None;
    let mut extrude: Option<(f64, Span)> = None;
    let mut duration: Option<(i64, Span)> = None;
    let mut parallel = false;
    let mut ntry_mc = 100_000;
    let mut every_span = None;
    let dt = w.dt;
    let mut seen = Seen::new();
    let opts = insertion::Opts {
        once_ok: false,
        region: false,
    };
    let c = insertion::parse_common_as(
        w,
        header,
        args,
        opts,
        "nparticles, mass, particlerate, massrate, insertion_face, extrude_length, duration, duration_time, parallel, ntry_mc",
        &mut seen,
        |kw, args| {
            match kw {
                _ if counts.parse(kw, args)? => {}
                "insertion_face" => {
                    face = Some(args.word("insertion_face (the ID of a fix mesh/surface)")?.clone());
                }
                "extrude_length" => {
                    let v = args.f64_where("extrude_length", "positive", |v| v > 0.0)?;
                    extrude = Some((v, args.last().span.clone()));
                }
                "duration" => {
                    let v = args.i64("duration (a number of steps)")?;
                    if v < 1 {
                        return Err(args.error_last(format!("duration must be at least 1 step, found {v}")));
                    }
                    duration = Some((v, args.last().span.clone()));
                }
                "duration_time" => {
                    let t = args.f64("duration_time (a time)")?;
                    // LIGGGHTS turns it into steps with the time step at the fix line
                    let v = (t / dt) as i64;
                    if v < 1 {
                        return Err(args.error_last(format!(
                            "duration_time {t} is {v} steps of {dt}: it must be at least 1 step"
                        )));
                    }
                    duration = Some((v, args.last().span.clone()));
                }
                "parallel" => parallel = args.yes_no("parallel")?,
                "ntry_mc" => {
                    let v = args.positive("ntry_mc")?;
                    if v < 1000 {
                        return Err(args.error_last(format!("ntry_mc must be at least 1000 (LIGGGHTS' floor), found {v}")));
                    }
                    ntry_mc = v;
                }
                "save_template" => {
                    args.yes_no("save_template")?;
                    return Err(args.error_last(
                        "save_template is not supported yet by granroast's fix insert/stream",
                    ));
                }
                _ => return Ok(Kw::Unknown),
            }
            Ok(Kw::Taken)
        },
    )?;
    counts.check_pairs()?;
    let RateKeywords { amount, rate, .. } = counts;
    if c.every.is_some() {
        every_span = seen.first("insert_every").cloned();
    }
    let vel_span = seen.first("vel").cloned();
    w.warnings.extend(seen.take_warnings());
    let style = c.header.style.clone();
    let end = args.end_span();
    let face = face.ok_or_else(|| {
        InputError::at(
            end.clone(),
            format!("fix {style} needs 'insertion_face ID' (a fix mesh/surface)"),
        )
    })?;
    let amount = amount.ok_or_else(|| {
        InputError::at(
            end.clone(),
            format!("fix {style} needs 'nparticles N' (or INF) or 'mass M' (or INF)"),
        )
    })?;
    let (rate, _) = rate.ok_or_else(|| {
        InputError::at(
            end.clone(),
            format!("fix {style} needs 'particlerate R' or 'massrate R'"),
        )
    })?;
    // insert_every or extrude_length, not both; duration only with insert_every
    match (&c.every, &extrude) {
        (None, None) => {
            return Err(InputError::at(
                end,
                format!("fix {style} needs 'extrude_length L' or 'insert_every N'"),
            ))
        }
        (Some(_), Some((_, span))) => {
            return Err(InputError::at(
                span.clone(),
                "give only one of insert_every and extrude_length",
            ))
        }
        _ => {}
    }
    if let (Some(_), Some((_, span))) = (&extrude, &duration) {
        return Err(InputError::at(
            span.clone(),
            "duration needs insert_every; with extrude_length the stream is continuous",
        ));
    }
    if let (Some(e), Some((d, span))) = (c.every, &duration) {
        if *d > e {
            return Err(InputError::at(
                span.clone(),
                format!("duration ({d}) must not exceed insert_every ({e})"),
            ));
        }
    }
    // the face
    let Some(mw) = w.meshes.get(&face.text) else {
        let known = insertion::known_ids(w.meshes.iter().map(|m| m.fix_id.as_str()));
        return Err(InputError::at(
            face.span.clone(),
            format!(
                "'{}' is not the ID of a fix mesh/surface ({known})",
                face.text
            ),
        ));
    };
    let mesh = &mw.mesh;
    if mesh.is_empty() {
        return Err(InputError::at(
            face.span.clone(),
            format!("insertion face {} has no triangles", face.text),
        ));
    }
    if let Err(crate::mesh::MeshError::NotPlanar(a, b)) = mesh.check_planar() {
        return Err(InputError::at(
            face.span.clone(),
            format!(
                "insertion face {} is not planar: the neighbouring triangles of lines {a} and {b} of its file are not coplanar (fix insert/stream needs a planar face)",
                face.text
            ),
        ));
    }
    let v_insert = match &c.vel {
        insertion::Velocity::Constant(v)
        | insertion::Velocity::Uniform(v, _)
        | insertion::Velocity::Gaussian(v, _) => *v,
    };
    let mut normal = mesh.normal[0];
    if dot(&v_insert, &normal) < 0.0 {
        normal = scaled(&normal, -1.0);
    }
    let v_normal = scaled(&normal, dot(&v_insert, &normal));
    let vn = mag(&v_normal);
    let vspan = vel_span.unwrap_or_else(|| end.clone());
    if vn < 1e-3 {
        return Err(InputError::at(
            vspan,
            format!(
                "the insertion velocity ({}, {}, {}) has {vn:e} along the normal ({}, {}, {}) of face {}: it must be at least 1e-3",
                v_insert[0], v_insert[1], v_insert[2], normal[0], normal[1], normal[2], face.text
            ),
        ));
    }
    let r_max = c.dist.r_max();
    if let Some((l, span)) = &extrude {
        if *l < 3.0 * r_max && (c.all_in || c.overlapcheck) {
            return Err(InputError::at(
                span.clone(),
                format!(
                    "extrude_length {l} is too small: with overlapcheck yes or all_in yes it must be at least 3 times the largest radius ({r_max})"
                ),
            ));
        }
    }
    let m_expect = c.dist.mass_expect();
    let ntotal = match amount {
        Amount::Particles(n) => n,
        Amount::Mass(None) => None,
        Amount::Mass(Some(m)) => {
            let n = m / m_expect;
            if n > 2e9 {
                return Err(InputError::at(
                    c.span.clone(),
                    format!("mass {m} is {n:e} particles: more than 2e9"),
                ));
            }
            Some(((m + TINY) / m_expect) as usize)
        }
    };
    if let Some(n) = ntotal {
        if let Some(msg) = crate::particles::capacity_error(n) {
            return Err(InputError::at(c.span.clone(), msg));
        }
    }
    let mut area_acc = Vec::with_capacity(mesh.len());
    let mut acc = 0.0;
    let mut edges = Vec::new();
    let (mut lo, mut hi) = ([f64::INFINITY; 3], [f64::NEG_INFINITY; 3]);
    for i in 0..mesh.len() {
        acc += mesh.area[i];
        area_acc.push(acc);
        let t = &mesh.nodes[i];
        for k in 0..3 {
            if mesh.edge_active[i][k] {
                edges.push((t[k], t[(k + 1) % 3]));
            }
            for d in 0..3 {
                lo[d] = lo[d].min(t[k][d]);
                hi[d] = hi[d].max(t[k][d]);
            }
        }
    }
    let face_geo = Face {
        tris: mesh.nodes.clone(),
        area_acc,
        edges,
        normal,
        p_ref: mesh.nodes[0][0],
        lo,
        hi,
    };
    // the release data (one column for all insert/stream fixes)
    let fresh = w.insertion.stream_fixes.is_empty()
        && w.insertion
            .stream_removed
            .as_ref()
            .is_some_and(|id| *id != c.header.id);
    let release = w.particles.register(PropSpec {
        name: RELEASE.to_string(),
        width: RELEASE_WIDTH,
        default: 0.0,
        forward: false,
        reverse: false,
    });
    if fresh {
        // LIGGGHTS makes the property anew when no insert/stream fix is left
        w.particles.values_mut(release).fill(0.0);
    }
    w.insertion.stream_fixes.push(c.header.id.clone());
    w.insertion.stream_removed = None;
    let rng = RanPark::new(c.seed as i32);
    let next = Some(c.start);
    Ok(Box::new(InsertStream {
        c,
        rng,
        face_id: face.text.clone(),
        face_span: face.span.clone(),
        face: face_geo,
        v_normal,
        vn,
        extrude,
        every_span,
        duration,
        parallel,
        ntry_mc,
        ntotal,
        rate,
        plan: None,
        fraction: None,
        release,
        next,
        setup_pending: false,
        announced: false,
        integrator: false,
        total: 0,
        total_mass: 0.0,
    }))
}

impl InsertStream {
    /// `orientation random`: the three numbers LIGGGHTS draws for a quaternion (spheres
    /// have no orientation).
    fn draw_orientation(&mut self) {
        if self.c.orientation_random {
            for _ in 0..3 {
                self.rng.uniform();
            }
        }
    }

    /// Particles per second.
    fn particle_rate(&self) -> f64 {
        match self.rate {
            Rate::Particles(r) => r,
            Rate::Mass(m) => m / self.c.dist.mass_expect(),
        }
    }

    /// The period, extrusion and batch size, at the first run's set-up.
    fn make_plan(&self, w: &World) -> Result<Plan> {
        let dt = w.dt;
        let r_max = self.c.dist.r_max();
        let (every, extrude) = match (&self.extrude, self.c.every) {
            (Some((l, span)), _) => {
                let e = ((l + TINY) / (dt * self.vn)) as i64;
                if e == 0 {
                    return Err(InputError::at(
                        span.clone(),
                        format!(
                            "extrude_length {l} is crossed in less than one step (|v_n| dt = {:e}): the insertion velocity is too high or extrude_length too low",
                            dt * self.vn
                        ),
                    ));
                }
                (e, *l)
            }
            (None, Some(e)) => {
                let d = self.duration.as_ref().map_or(e, |(d, _)| *d);
                let l = d as f64 * dt * self.vn;
                if l < 2.0 * r_max {
                    let span = self
                        .duration
                        .as_ref()
                        .map(|(_, s)| s.clone())
                        .or_else(|| self.every_span.clone())
                        .unwrap_or_else(|| self.c.span.clone());
                    return Err(InputError::at(
                        span,
                        format!(
                            "the particles move only {l:e} in {d} steps (the extrusion): less than the largest diameter {}; raise insert_every (or duration) or the velocity",
                            2.0 * r_max
                        ),
                    ));
                }
                (e, l)
            }
            (None, None) => unreachable!("checked at the fix line"),
        };
        let prate = self.particle_rate();
        let per = prate * (every as f64 * dt);
        let ext = scaled(&self.face.normal, -extrude);
        let mut lo = self.face.lo;
        let mut hi = self.face.hi;
        for k in 0..3 {
            lo[k] = lo[k].min(self.face.lo[k] + ext[k]);
            hi[k] = hi[k].max(self.face.hi[k] + ext[k]);
        }
        let (mut ext_min, mut ext_max) = (0.0, extrude);
        if self.parallel {
            // LIGGGHTS narrows the extrusion to its subdomain: here the box
            if let Some(b) = &w.domain.bounds {
                ext_min = extrude;
                ext_max = 0.0;
                for ix in 0..2 {
                    for iy in 0..2 {
                        for iz in 0..2 {
                            let corner = [
                                if ix == 0 { b.lo[0] } else { b.hi[0] },
                                if iy == 0 { b.lo[1] } else { b.hi[1] },
                                if iz == 0 { b.lo[2] } else { b.hi[2] },
                            ];
                            let d = -dot(&sub(&corner, &self.face.p_ref), &self.face.normal);
                            if d > 0.0 && d < extrude {
                                ext_max = f64::max(ext_max, d);
                                ext_min = f64::min(ext_min, d);
                            } else if d < 0.0 {
                                ext_min = 0.0;
                            } else if d >= extrude {
                                ext_max = extrude;
                            }
                        }
                    }
                }
                if ext_min == extrude {
                    ext_min = 0.0;
                }
                if ext_max == 0.0 {
                    ext_max = extrude;
                }
            }
        }
        Ok(Plan {
            every,
            extrude,
            ext_min,
            ext_max,
            per,
            prate,
            lo,
            hi,
        })
    }

    fn announce(&self, p: &Plan) -> Vec<String> {
        let m = self.c.dist.mass_expect();
        let mut out = vec![format!(
            "INFO: Particle insertion {}: {} particles every {} steps - particle rate {}  (mass rate {})",
            self.c.header.id,
            insertion::fmt_f(p.per),
            p.every,
            insertion::fmt_f(p.prate),
            insertion::fmt_e(p.prate * m)
        )];
        if let Some(n) = self.ntotal {
            let within = if n as f64 <= p.per {
                0
            } else {
                (n as f64 / p.per) as i64 * p.every
            };
            out.push(format!(
                "      {n} particles (mass {}) within {within} steps",
                insertion::fmt_e(n as f64 * m)
            ));
        }
        out
    }

    /// A random point of the face (with `all_in`, at least `r` from its active edges),
    /// from the face mesh's generator `mesh_rng` as LIGGGHTS' `generateRandomOwnedGhost`
    /// draws it: a triangle by area (`u A` on the running sums of the areas), then
    /// barycentric `(u, v)` pairs until `u + v <= 1`.
    fn face_point(&self, r: f64, mesh_rng: &mut RanPark, warnings: &mut Vec<String>) -> V3 {
        let mut tries = 0;
        loop {
            tries += 1;
            let f = &self.face;
            let total = *f.area_acc.last().expect("a triangle");
            let a = mesh_rng.uniform() * total;
            let t = f.area_acc.partition_point(|&s| s < a).min(f.tris.len() - 1);
            let (u, v) = loop {
                let u = mesh_rng.uniform();
                let v = mesh_rng.uniform();
                if u + v <= 1.0 {
                    break (u, v);
                }
            };
            let n = &f.tris[t];
            let b0 = 1.0 - u - v;
            let x = [0, 1, 2].map(|k| b0 * n[0][k] + v * n[1][k] + u * n[2][k]);
            if !self.c.all_in || f.edges.iter().all(|(a, b)| segment_distance(&x, a, b) >= r) {
                return x;
            }
            if tries == MAXTRY_WITHIN {
                warnings.push(format!(
                    "Particle insertion {}: all_in yes: no point of face {} at least {r} from its edges in {MAXTRY_WITHIN} draws (the face is too small for the particles)",
                    self.c.header.id, self.face_id
                ));
                return x;
            }
        }
    }

    /// A random position in the insertion volume for a sphere of radius `r`: a point of
    /// the face moved upstream by a length from the fix's generator.
    fn position(
        &mut self,
        plan: &Plan,
        r: f64,
        mesh_rng: &mut RanPark,
        warnings: &mut Vec<String>,
    ) -> V3 {
        let x = self.face_point(r, mesh_rng, warnings);
        let u = self.rng.uniform();
        let d = if self.c.overlapcheck {
            -(u * plan.ext_max + r + plan.ext_min)
        } else {
            -(u * (plan.ext_max - 2.0 * r) + r + plan.ext_min)
        };
        add(&x, &scaled(&self.face.normal, d))
    }

    /// Whether an existing particle at `x` counts for the overlap test
    /// (LIGGGHTS's `is_nearby`).
    fn nearby(&self, plan: &Plan, x: &V3, r_max: f64) -> bool {
        let d = dot(&sub(x, &self.face.p_ref), &self.face.normal);
        if d > r_max || d < -(plan.extrude + 3.0 * r_max) {
            return false;
        }
        let proj = add(x, &scaled(&self.face.normal, -d));
        self.face.tris.iter().any(|t| in_triangle(&proj, t))
    }

    /// The fraction of the insertion volume in the box, by LIGGGHTS' sampling at the
    /// first insertion (`calc_ins_fraction`): `ntry_mc` points of the face (the mesh's
    /// generator) moved upstream by `u L` (the fix's); the fraction in the box. An error
    /// below 90 %.
    fn ins_fraction(&mut self, w: &mut World, plan: &Plan) -> Result<f64> {
        let Some(b) = w.domain.bounds.clone() else {
            return Ok(1.0);
        };
        let all_in = std::mem::replace(&mut self.c.all_in, false);
        let mut mesh_rng = w.insertion.rngs.mesh(&self.face_id).clone();
        let mut inside = 0usize;
        let mut sink = Vec::new();
        for _ in 0..self.ntry_mc {
            let x = self.face_point(0.0, &mut mesh_rng, &mut sink);
            let u = self.rng.uniform();
            let x = add(&x, &scaled(&self.face.normal, -(u * plan.extrude)));
            if (0..3).all(|k| x[k] >= b.lo[k] && x[k] < b.hi[k]) {
                inside += 1;
            }
        }
        *w.insertion.rngs.mesh(&self.face_id) = mesh_rng;
        self.c.all_in = all_in;
        let f = inside as f64 / self.ntry_mc as f64;
        if f < 0.9 {
            return Err(InputError::at(
                self.face_span.clone(),
                format!(
                    "only {:.1} % of the insertion volume (face {} extruded by {} against the insertion velocity) lies in the simulation box: at least 90 % must",
                    100.0 * f,
                    self.face_id,
                    plan.extrude
                ),
            ));
        }
        Ok(f)
    }

    /// Place `n` particles; returns (requested, inserted, mass).
    fn insert(&mut self, w: &mut World, plan: &Plan, n: usize) -> Result<insertion::Batch> {
        let mut batch = insertion::Batch {
            requested: n,
            ..Default::default()
        };
        let Some(bounds) = w.domain.bounds.clone() else {
            return Err(InputError::at(
                self.c.span.clone(),
                "insertion needs the simulation box",
            ));
        };
        if let Some(msg) = crate::particles::capacity_error(w.particles.nlocal.saturating_add(n)) {
            return Err(InputError::at(
                self.c.span.clone(),
                format!("inserting {n} particles: {msg}"),
            ));
        }
        let props = insertion::property_columns(&self.c, w)?;
        let drawn = self.c.dist.draw(n, self.c.exact, &mut w.insertion.rngs);
        batch.requested = drawn.len();
        let n = drawn.len();
        if n == 0 {
            return Ok(batch);
        }
        let mut mesh_rng = w.insertion.rngs.mesh(&self.face_id).clone();
        let r_new = drawn.iter().map(|d| d.radius).fold(0.0, f64::max);
        let r_max = self.c.dist.r_max();
        let in_box = |x: &V3| (0..3).all(|k| x[k] >= bounds.lo[k] && x[k] < bounds.hi[k]);
        // existing particles near the volume (and their periodic images)
        let mut grid = None;
        if self.c.overlapcheck {
            let p = &w.particles;
            let mut g = insertion::Grid::new(2.0 * r_new.max(p.max_radius()).max(r_max));
            let shifts = |k: usize| -> Vec<f64> {
                if w.domain.periodic(k) {
                    let l = bounds.hi[k] - bounds.lo[k];
                    vec![0.0, -l, l]
                } else {
                    vec![0.0]
                }
            };
            let (sx, sy, sz) = (shifts(0), shifts(1), shifts(2));
            for i in 0..p.nlocal {
                for a in &sx {
                    for b in &sy {
                        for c in &sz {
                            let x = [p.x[i][0] + a, p.x[i][1] + b, p.x[i][2] + c];
                            if self.nearby(plan, &x, r_max) {
                                g.insert(x, p.radius[i]);
                            }
                        }
                    }
                }
            }
            grid = Some(g);
        }
        let mut warnings = Vec::new();
        let maxtry = n.saturating_mul(self.c.maxattempt);
        let mut ntry = 0usize;
        let mut placed: Vec<(usize, V3)> = Vec::new();
        if let Some(g) = grid.as_mut() {
            while ntry < maxtry && placed.len() < n {
                let k = placed.len();
                let r = drawn[k].radius;
                let mut ok = None;
                while ok.is_none() && ntry < maxtry {
                    let mut x;
                    loop {
                        x = self.position(plan, r, &mut mesh_rng, &mut warnings);
                        ntry += 1;
                        if ntry >= maxtry
                            || (in_box(&x) && insertion::distance_to_faces(x, &bounds) >= r)
                        {
                            break;
                        }
                    }
                    if ntry < maxtry {
                        self.draw_orientation();
                        if !g.overlaps(x, r) {
                            ok = Some(x);
                        }
                    }
                }
                if let Some(x) = ok {
                    g.insert(x, r);
                    placed.push((k, x));
                }
            }
        } else {
            for _ in 0..n {
                let k = placed.len();
                let r = drawn[k].radius;
                let mut x;
                loop {
                    x = self.position(plan, r, &mut mesh_rng, &mut warnings);
                    ntry += 1;
                    if ntry >= maxtry || in_box(&x) {
                        break;
                    }
                }
                if ntry < maxtry {
                    self.draw_orientation();
                    placed.push((k, x));
                }
            }
        }
        *w.insertion.rngs.mesh(&self.face_id) = mesh_rng;
        w.warnings.extend(warnings);
        // the particles, then their release data (velocities drawn after all positions)
        let mut first = None;
        let tags = w.particles.max_tag() + 1..;
        for (tag, &(k, x)) in tags.zip(&placed) {
            let d = &drawn[k];
            let idx = w.add_particle(
                NewParticle {
                    tag,
                    kind: d.atom_type,
                    radius: d.radius,
                    density: d.density,
                    x,
                    v: self.v_normal,
                    omega: [0.0; 3],
                },
                self.c.header.group | d.groups,
            );
            first.get_or_insert(idx);
            // the mass as LIGGGHTS's sphere template computes it (the same bits)
            w.particles.rmass[idx] = d.mass;
            for &(id, v) in &props {
                w.particles.values_mut(id)[idx] = v;
            }
            batch.inserted += 1;
            batch.mass += w.particles.rmass[idx];
        }
        if let Some(first) = first {
            let step = w.step;
            let dt = w.dt;
            for i in first..w.particles.nlocal {
                let x = w.particles.x[i];
                let dist = dot(&sub(&self.face.p_ref, &x), &self.face.normal);
                let n_steps = ((dist + TINY) / (self.vn * dt)) as i64;
                let v = self.c.vel.sample(&mut self.rng);
                let row = &mut w.particles.values_mut(self.release)
                    [i * RELEASE_WIDTH..(i + 1) * RELEASE_WIDTH];
                row[..3].copy_from_slice(&x);
                row[3] = step as f64;
                row[4] = (step + n_steps) as f64;
                row[5..8].copy_from_slice(&self.v_normal);
                row[8..11].copy_from_slice(&v);
                row[11..14].copy_from_slice(&self.c.omega);
            }
        }
        Ok(batch)
    }
}

impl Fix for InsertStream {
    fn header(&self) -> &FixHeader {
        &self.c.header
    }
    fn hooks(&self) -> Hooks {
        Hooks::PRE_EXCHANGE | Hooks::END_OF_STEP
    }
    fn init(&mut self, w: &mut World) -> Result<()> {
        insertion::check_types(&self.c, w)?;
        let Some(mw) = w.meshes.get(&self.face_id) else {
            return Err(InputError::at(
                self.face_span.clone(),
                format!(
                    "insertion face {} no longer exists (its fix mesh/surface was unfixed)",
                    self.face_id
                ),
            ));
        };
        if !mw.movers.is_empty() || mw.generation != 0 {
            return Err(InputError::at(
                self.face_span.clone(),
                format!(
                    "insertion face {} is moved by fix move/mesh: an insertion face cannot move",
                    self.face_id
                ),
            ));
        }
        if self.next.is_some() {
            let c = &self.c;
            insertion::check_before_run(&c.dist, &w.insertion, &c.header.id, &c.span)?;
        }
        if self.plan.is_none() {
            self.plan = Some(self.make_plan(w)?);
        }
        if let Some(plan) = &self.plan {
            w.insertion.set_stream_period(&self.c.header.id, plan.every);
        }
        self.integrator = w.insertion.stream_fixes.first() == Some(&self.c.header.id);
        self.release = w
            .particles
            .find(RELEASE)
            .expect("registered at the fix line");
        self.setup_pending = true;
        Ok(())
    }
    fn pre_exchange_keeps_particles(&self, w: &World) -> bool {
        // inserts only at the steps of its schedule, not in the set-up's call
        self.setup_pending || self.next.is_none_or(|next| w.step < next)
    }
    fn pre_exchange(&mut self, w: &mut World) -> Result<()> {
        let plan = self.plan.clone().expect("made in init");
        if self.setup_pending {
            self.setup_pending = false;
            if !self.announced {
                self.announced = true;
                let lines = self.announce(&plan);
                w.notes.extend(lines);
            }
            return Ok(());
        }
        let Some(next) = self.next else {
            return Ok(());
        };
        if w.step < next {
            return Ok(());
        }
        if let Some(b) = &w.domain.bounds {
            let inside = |x: &V3| (0..3).all(|k| x[k] >= b.lo[k] && x[k] <= b.hi[k]);
            if !inside(&plan.lo) || !inside(&plan.hi) {
                w.warnings.push(format!(
                    "Particle insertion {}: the extruded insertion face extends outside the box, not all particles may be inserted",
                    self.c.header.id
                ));
            }
        }
        let mut n = (plan.per + self.rng.uniform()) as usize;
        if let Some(t) = self.ntotal {
            let left = t.saturating_sub(self.total);
            if n >= left {
                // the last batch: LIGGGHTS distributes it exactly from then on
                n = left;
                self.c.exact = true;
            }
        }
        let more = |s: &Self| s.ntotal.is_none_or(|t| s.total < t);
        // the share of the one process (measured at the first insertion)
        let fraction = match self.fraction.filter(|_| !insertion::box_changes(w)) {
            Some(f) => f,
            None => {
                let f = self.ins_fraction(w, &plan)?;
                self.fraction = Some(f);
                f
            }
        };
        if !self.c.exact {
            n = (fraction * n as f64 + self.rng.uniform()) as usize;
        }
        if n == 0 {
            // the distribution draws its numbers for the empty batch all the same
            self.c.dist.draw(0, self.c.exact, &mut w.insertion.rngs);
            w.warnings.push(format!(
                "Particle insertion {}: inserting no particle at step {} ({} expected per insertion): check the insertion settings",
                self.c.header.id,
                w.step,
                insertion::fmt_f(plan.per)
            ));
            self.next = more(self).then_some(w.step + plan.every);
            return Ok(());
        }
        let b = self.insert(w, &plan, n)?;
        self.total += b.inserted;
        self.total_mass += b.mass;
        if self.c.verbose && b.requested > 0 {
            let lines =
                insertion::report(&self.c.header.id, &b, w.step, self.total, self.total_mass);
            w.notes.extend(lines);
        }
        if b.inserted < b.requested {
            let msg = insertion::short_warning(&self.c.header.id, &b, w.step, self.c.maxattempt);
            w.warnings.push(msg);
        }
        self.next = more(self).then_some(w.step + plan.every);
        Ok(())
    }
    fn end_of_step(&mut self, w: &mut World) {
        if !self.integrator {
            return;
        }
        let step = w.step;
        let dt = w.dt;
        let group = self.c.header.group;
        let p = &mut w.particles;
        let nlocal = p.nlocal;
        for i in 0..nlocal {
            if p.mask[i] & group == 0 {
                continue;
            }
            let row: [f64; RELEASE_WIDTH] = p.values(self.release)
                [i * RELEASE_WIDTH..(i + 1) * RELEASE_WIDTH]
                .try_into()
                .expect("width");
            if row[3].abs() < 1e-13 {
                continue;
            }
            let i_step = (row[3] + TINY) as i64;
            let r_step = (row[4] + TINY) as i64;
            if step > r_step {
                continue;
            }
            let t = (step - i_step) as f64 * dt;
            p.x[i] = [0, 1, 2].map(|k| row[k] + row[5 + k] * t);
            p.f[i] = [0.0; 3];
            p.torque[i] = [0.0; 3];
            if step == r_step {
                p.v[i] = [row[8], row[9], row[10]];
                p.omega[i] = [row[11], row[12], row[13]];
            } else {
                p.v[i] = [row[5], row[6], row[7]];
                p.omega[i] = [0.0; 3];
            }
        }
    }
    fn vector(&self, _w: &World, index: usize) -> Option<f64> {
        insertion::totals_vector(self.total, self.total_mass, index)
    }
    fn timestep_reset(&mut self, w: &mut World, old: i64, new: i64) {
        // as LIGGGHTS: the next insertion and the insertion and release steps of the
        // particles on their way move with the step (LIGGGHTS also restarts their paths
        // from where they are, which makes them jump: granroast keeps the paths)
        let shift = (new - old) as f64;
        self.next = self.next.map(|s| s + (new - old));
        // the release data are shared: the first insert/stream fix shifts them (once)
        if w.insertion.stream_fixes.first() != Some(&self.c.header.id) {
            return;
        }
        let Some(col) = w.particles.find(RELEASE) else {
            return;
        };
        let p = &mut w.particles;
        let n = p.nlocal;
        let rows = p.values_mut(col);
        for i in 0..n {
            let row = &mut rows[i * RELEASE_WIDTH..(i + 1) * RELEASE_WIDTH];
            if row[3].abs() >= 1e-13 {
                row[3] += shift;
                row[4] += shift;
            }
        }
    }
    fn restart_state(&self, _w: &World) -> Option<Vec<f64>> {
        Some(insertion::restart_list(
            self.total,
            self.total_mass,
            self.next,
            &self.rng,
        ))
    }
    fn restore_state(&mut self, _w: &mut World, state: &[f64]) {
        insertion::restore_list(
            state,
            (&mut self.total, &mut self.total_mass),
            &mut self.next,
            (&mut self.rng, &mut self.c.seed),
        );
    }
    fn remove(&mut self, w: &mut World) {
        let reg = &mut w.insertion;
        reg.stream_fixes.retain(|id| *id != self.c.header.id);
        if reg.stream_fixes.is_empty() {
            reg.stream_removed = Some(self.c.header.id.clone());
        }
    }
}
