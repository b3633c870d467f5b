//! Triangle meshes (`fix mesh/surface`): the triangles, their surface properties and the
//! neighbour bookkeeping that LIGGGHTS derives from them, in structure-of-arrays form.
//!
//! A mesh is built in LIGGGHTS 3.8.0's order (all facts measured on 3.8.0 or read off its
//! headers `multi_node_mesh_I.h`, `surface_mesh_I.h`, `tri_mesh_I.h`):
//!
//! 1. **Reading** ([`stl`]): each triangle is added as read. A triangle with two nodes equal
//!    within `precision` (each coordinate `|a - b| < precision`, default `1e-8`) is dropped
//!    (LIGGGHTS drops it silently; granroast warns). With `heal auto_remove_duplicates` a
//!    triangle whose three nodes all equal nodes of an earlier triangle is dropped too.
//!    The centre is `(n0 + n1 + n2) * (1/3)`, the bounding radius the largest
//!    `|centre - n_k|`.
//! 2. **Transformations** ([`Mesh::scale`], [`Mesh::translate`], [`Mesh::rotate`]), in the
//!    order the keywords are given; repeated keywords accumulate (`scale 2 scale 0.5` is the
//!    identity, `move 1 0 0 move 0 1 0` moves by `(1, 1, 0)`, two rotations add up).
//!    `scale f`: `n *= f` per coordinate, centre and radius recomputed. `move d`: `n += d`,
//!    `centre += d`. `rotate axis a angle A`: the quaternion
//!    `q = (cos(φ/2), â sin(φ/2))`, `φ = A * 3.14159265 / 180` (LIGGGHTS's truncated π: a
//!    90° rotation of `(0, 1, 0)` gives `(-1, 1.7949e-09, 0)`), `â = a * (1/|a|)`, about
//!    an axis through the origin; each node becomes the vector part of `q (0, n) q*`;
//!    the centre is recomputed, the radius kept.
//! 3. **Surface properties** ([`Mesh::build`]), from the final nodes: unit edge vectors
//!    `e_k = (n_{k+1} - n_k) / |…|` and lengths, the unit normal `e_0 × e_1` normalised
//!    (LIGGGHTS's fall-backs for degenerate triangles kept), in-plane edge normals
//!    `e_k × n` normalised, the area `|e_0 × e_1| l_0 l_1 / 2`, and the "obtuse angle
//!    index": LIGGGHTS overwrites it for each node in turn, so it ends up as 2 when the
//!    angle at node 2 is obtuse (`e_2 · e_1 > 0`) and none otherwise (an obtuse angle at
//!    node 0 or 1 is not recorded) — kept as is, the contact algorithm depends on it.
//! 4. **Topology**: for each triangle `i` and each earlier triangle `j` whose bounding
//!    spheres overlap, if they share two nodes (within `precision`) they are neighbours
//!    (at most 5 per triangle: more is an error) and share an edge: the edge of a triangle
//!    with shared nodes `a < b` is 2 if `a + b == 2`, else `a`. The pair is coplanar when
//!    `|n_i · n_j| >= cos(curvature)` (default `1 - 1e-5`, i.e. 0.256235°). A coplanar
//!    pair whose third nodes lie on the same side of the edge overlaps (a warning) and is
//!    treated as not coplanar. Coplanar: the shared edge is inactive on both. Not
//!    coplanar: it stays active only on the triangle with the larger index.
//!    Corners: for node `k` of triangle `i`, the triangles holding that node and connected
//!    to `i` through neighbours are collected; the corner is inactive if two of their edges
//!    at the node are colinear (`|e·e'| > cos(curvature)`) with different far ends, or if
//!    none of those edges is active; otherwise it is active only on the triangle with the
//!    largest index. A node outside the box keeps its corner active.
//! 5. **Checks**: duplicate triangles (error, naming both lines), an angle smaller than
//!    the curvature (error unless `curvature_tolerant yes`), an angle below the hard limit
//!    (`cos > 0.9999995`, error), below 0.5° (warning), more than 5 neighbours (error),
//!    overlapping coplanar neighbours (warning), centres outside the box (error).
//!
//! LIGGGHTS visits the earlier triangles in the order of its bins; granroast visits them in
//! ascending order. Both give the same flags unless an edge is shared by three or more
//! triangles (a non-manifold mesh), where the last pair seen decides.

pub mod geometry;
pub mod near;
pub mod stl;
pub mod store;

pub use store::{MeshWall, Meshes};

/// A point or vector.
pub type V3 = [f64; 3];

/// Most neighbours a triangle may have (LIGGGHTS `SurfaceMesh<3,5>`).
pub const MAX_NEIGHBOURS: usize = 5;

/// LIGGGHTS's default `precision`: nodes this close (per coordinate) are the same node.
pub const DEFAULT_PRECISION: f64 = 1e-8;

/// LIGGGHTS's default curvature as the cosine of the angle (0.256235°).
pub const DEFAULT_CURVATURE_COS: f64 = 1.0 - 1e-5;

/// Cosine of the smallest angle allowed in a triangle (hard limit).
const HARD_LIMIT_COS: f64 = 0.9999995;

/// π as LIGGGHTS's `rotate` keyword has it (truncated to 9 digits): on purpose, to
/// match its round-off.
#[allow(clippy::approx_constant)]
pub const LIGGGHTS_PI: f64 = 3.14159265;

/// A triangle as read from a file: its nodes and where it was defined.
#[derive(Clone, Debug, PartialEq)]
pub struct RawTriangle {
    /// The three nodes, in the file's order.
    pub nodes: [V3; 3],
    /// Line of its `facet` keyword (ASCII STL) or its 1-based number (binary STL).
    pub line: usize,
}

/// How a mesh is read and checked (`fix mesh/surface` keywords).
#[derive(Clone, Debug)]
pub struct Options {
    /// `precision`: nodes closer than this in each coordinate are one node.
    pub precision: f64,
    /// `curvature`, as the cosine of the angle.
    pub curvature_cos: f64,
    /// `curvature_tolerant yes`: an angle below the curvature is a warning, not an error.
    pub curvature_tolerant: bool,
    /// `heal auto_remove_duplicates`.
    pub remove_duplicates: bool,
    /// `verbose yes`: warnings name every triangle concerned.
    pub verbose: bool,
}

impl Default for Options {
    fn default() -> Self {
        Options {
            precision: DEFAULT_PRECISION,
            curvature_cos: DEFAULT_CURVATURE_COS,
            curvature_tolerant: false,
            remove_duplicates: false,
            verbose: false,
        }
    }
}

/// A triangle mesh: one entry per triangle in each array (structure of arrays).
///
/// Triangle `i` has index (LIGGGHTS's element ID) `i`, in the order read, after dropped
/// triangles.
#[derive(Clone, Debug)]
pub struct Mesh {
    /// Mesh ID (the fix ID).
    pub id: String,
    /// Nodes of each triangle.
    pub nodes: Vec<[V3; 3]>,
    /// Where each triangle was defined (see [`RawTriangle::line`]).
    pub lines: Vec<usize>,
    /// Centre `(n0 + n1 + n2) / 3`.
    pub center: Vec<V3>,
    /// Bounding radius about the centre.
    pub r_bound: Vec<f64>,
    /// Unit edge vectors: edge `k` runs from node `k` to node `k+1 mod 3`.
    pub edge_vec: Vec<[V3; 3]>,
    /// Edge lengths.
    pub edge_len: Vec<V3>,
    /// Unit in-plane edge normals `e_k × n`.
    pub edge_norm: Vec<[V3; 3]>,
    /// Unit surface normal `e_0 × e_1`.
    pub normal: Vec<V3>,
    /// Area.
    pub area: Vec<f64>,
    /// LIGGGHTS's obtuse-angle index (only ever `Some(2)` or `None`, see the module docs).
    pub obtuse: Vec<Option<u8>>,
    /// Neighbours (triangles sharing an edge), in the order found, at most
    /// [`MAX_NEIGHBOURS`].
    pub neighbours: Vec<Vec<usize>>,
    /// How many neighbours each triangle has (may exceed [`MAX_NEIGHBOURS`] in a bad mesh,
    /// which is an error).
    pub neighbour_counts: Vec<usize>,
    /// Whether each edge takes part in edge contacts.
    pub edge_active: Vec<[bool; 3]>,
    /// Whether each corner takes part in corner contacts.
    pub corner_active: Vec<[bool; 3]>,
    /// `precision` the mesh was built with.
    pub precision: f64,
    /// `curvature` (cosine) the mesh was built with.
    pub curvature_cos: f64,
}

/// `a == b` within `prec` (LIGGGHTS `compDouble`).
fn comp_double(a: f64, b: f64, prec: f64) -> bool {
    if a == b {
        return true;
    }
    if b == 0.0 {
        return a < prec && a > -prec;
    }
    let x = a - b;
    x < prec && x > -prec
}

/// Two nodes are the same within `prec` in each coordinate.
pub fn nodes_equal(a: &V3, b: &V3, prec: f64) -> bool {
    (0..3).all(|d| comp_double(a[d], b[d], prec))
}

/// `a - b`. (The vector helpers of the mesh code, its walls and movers: each in LIGGGHTS's
/// order of operations, which the bit-identical results rely on.)
pub(crate) fn sub(a: &V3, b: &V3) -> V3 {
    [a[0] - b[0], a[1] - b[1], a[2] - b[2]]
}

/// `a · b`, summed from the left.
pub(crate) fn dot(a: &V3, b: &V3) -> f64 {
    a[0] * b[0] + a[1] * b[1] + a[2] * b[2]
}

/// `a × b`.
pub(crate) fn cross(a: &V3, b: &V3) -> V3 {
    [
        a[1] * b[2] - a[2] * b[1],
        a[2] * b[0] - a[0] * b[2],
        a[0] * b[1] - a[1] * b[0],
    ]
}

/// `|a|`.
pub(crate) fn mag(a: &V3) -> f64 {
    dot(a, a).sqrt()
}

/// `a (1/|a|)` (LIGGGHTS `vectorNormalize3D`).
pub(crate) fn normalised(a: &V3) -> V3 {
    div(a, mag(a))
}

/// `v * (1/s)` (LIGGGHTS `vectorScalarDiv3D`).
fn div(v: &V3, s: f64) -> V3 {
    let inv = 1.0 / s;
    [inv * v[0], inv * v[1], inv * v[2]]
}

/// Quaternion product (LAMMPS `MathExtra::quatquat`).
fn quat_mul(a: &[f64; 4], b: &[f64; 4]) -> [f64; 4] {
    [
        a[0] * b[0] - a[1] * b[1] - a[2] * b[2] - a[3] * b[3],
        a[0] * b[1] + b[0] * a[1] + a[2] * b[3] - a[3] * b[2],
        a[0] * b[2] + b[0] * a[2] + a[3] * b[1] - a[1] * b[3],
        a[0] * b[3] + b[0] * a[3] + a[1] * b[2] - a[2] * b[1],
    ]
}

/// `v` rotated by the unit quaternion `q`: the vector part of `q (0, v) q*`.
pub fn quat_rotate(v: &V3, q: &[f64; 4]) -> V3 {
    let t = quat_mul(q, &[0.0, v[0], v[1], v[2]]);
    let r = quat_mul(&t, &[q[0], -q[1], -q[2], -q[3]]);
    [r[1], r[2], r[3]]
}

/// Centre of three nodes as LIGGGHTS sums them.
pub(crate) fn centre_of(n: &[V3; 3]) -> V3 {
    let mut c = [0.0; 3];
    for node in n {
        for d in 0..3 {
            c[d] += node[d];
        }
    }
    div(&c, 3.0)
}

/// Whether a node of `now` lies farther than `dist` from where it was in `then` (the same
/// triangles): `|x_now - x_then|² > dist²`.
pub fn moved_beyond(then: &[[V3; 3]], now: &[[V3; 3]], dist: f64) -> bool {
    let limit = dist * dist;
    now.iter().zip(then).any(|(now, then)| {
        now.iter().zip(then).any(|(a, b)| {
            let d = sub(a, b);
            dot(&d, &d) > limit
        })
    })
}

/// Largest distance of a node from the centre.
fn radius_of(n: &[V3; 3], c: &V3) -> f64 {
    n.iter().fold(0.0, |r: f64, node| r.max(mag(&sub(c, node))))
}

/// How many nodes two triangles share (within `prec`; 0 if their bounding spheres miss).
fn shared_nodes(a: &[V3; 3], ca: &V3, ra: f64, b: &[V3; 3], cb: &V3, rb: f64, prec: f64) -> usize {
    let d = sub(ca, cb);
    let rs = ra + rb;
    if dot(&d, &d) > rs * rs {
        return 0;
    }
    let mut n = 0;
    for p in a {
        for q in b {
            if nodes_equal(p, q, prec) {
                n += 1;
            }
        }
    }
    n
}

/// What was dropped while reading, for the fix's warnings.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct Dropped {
    /// Lines of triangles with two equal nodes.
    pub degenerate: Vec<usize>,
    /// `(line, line of the earlier copy)` of duplicates removed by `heal`.
    pub duplicates: Vec<(usize, usize)>,
}

/// Why a mesh cannot be used (each names the triangles by their file lines).
#[derive(Clone, Debug, PartialEq)]
pub enum MeshError {
    /// No triangle is left.
    Empty,
    /// Two triangles have the same three nodes: lines of the later and the earlier.
    Duplicate(usize, usize),
    /// An angle of the triangle (its line) is smaller than the curvature.
    BelowCurvature(usize),
    /// An angle of the triangle (its line) is below the hard limit.
    HardLimit(usize),
    /// The triangle (its line) has more than [`MAX_NEIGHBOURS`] neighbours.
    TooManyNeighbours(usize, usize),
    /// Triangles (count) whose centre lies outside the box.
    OutsideBox(usize),
    /// `mesh/surface/planar`: two neighbours (lines) are not coplanar.
    NotPlanar(usize, usize),
}

/// Something about the mesh worth a warning.
#[derive(Clone, Debug, PartialEq)]
pub enum MeshWarning {
    /// Triangles (lines) with an angle below 0.5°.
    Skewed(Vec<usize>),
    /// Coplanar neighbours sharing an edge that overlap: pairs of lines.
    Overlapping(Vec<(usize, usize)>),
    /// Triangles (lines) with an angle below the curvature, with `curvature_tolerant yes`.
    BelowCurvature(Vec<usize>),
}

impl Mesh {
    /// A mesh of `tris` as read (LIGGGHTS's `addElement`): triangles with two equal
    /// nodes, and duplicates with `remove_duplicates`, are dropped and listed. The
    /// surface properties are not computed yet: transform, then [`Mesh::build`].
    pub fn from_triangles(id: &str, tris: &[RawTriangle], opt: &Options) -> (Mesh, Dropped) {
        let mut m = Mesh {
            id: id.to_string(),
            nodes: Vec::with_capacity(tris.len()),
            lines: Vec::with_capacity(tris.len()),
            center: Vec::with_capacity(tris.len()),
            r_bound: Vec::with_capacity(tris.len()),
            edge_vec: Vec::new(),
            edge_len: Vec::new(),
            edge_norm: Vec::new(),
            normal: Vec::new(),
            area: Vec::new(),
            obtuse: Vec::new(),
            neighbours: Vec::new(),
            neighbour_counts: Vec::new(),
            edge_active: Vec::new(),
            corner_active: Vec::new(),
            precision: opt.precision,
            curvature_cos: opt.curvature_cos,
        };
        let mut dropped = Dropped::default();
        let prec = opt.precision;
        for t in tris {
            let n = &t.nodes;
            if nodes_equal(&n[0], &n[1], prec)
                || nodes_equal(&n[1], &n[2], prec)
                || nodes_equal(&n[0], &n[2], prec)
            {
                dropped.degenerate.push(t.line);
                continue;
            }
            let c = centre_of(n);
            let r = radius_of(n, &c);
            if opt.remove_duplicates {
                let dup = (0..m.nodes.len()).find(|&i| {
                    shared_nodes(&m.nodes[i], &m.center[i], m.r_bound[i], n, &c, r, prec) == 3
                });
                if let Some(i) = dup {
                    dropped.duplicates.push((t.line, m.lines[i]));
                    continue;
                }
            }
            m.nodes.push(*n);
            m.lines.push(t.line);
            m.center.push(c);
            m.r_bound.push(r);
        }
        (m, dropped)
    }

    /// Number of triangles.
    pub fn len(&self) -> usize {
        self.nodes.len()
    }

    /// True if the mesh has no triangle.
    pub fn is_empty(&self) -> bool {
        self.nodes.is_empty()
    }

    /// `scale f`: every coordinate times `f`; centres and radii recomputed.
    pub fn scale(&mut self, f: f64) {
        for i in 0..self.len() {
            for node in &mut self.nodes[i] {
                for x in node.iter_mut() {
                    *x *= f;
                }
            }
            self.center[i] = centre_of(&self.nodes[i]);
            self.r_bound[i] = radius_of(&self.nodes[i], &self.center[i]);
        }
    }

    /// `move dx dy dz`: nodes and centres shifted by `d`.
    pub fn translate(&mut self, d: V3) {
        for i in 0..self.len() {
            for node in &mut self.nodes[i] {
                for k in 0..3 {
                    node[k] += d[k];
                }
            }
            for k in 0..3 {
                self.center[i][k] += d[k];
            }
        }
    }

    /// `rotate axis a angle A` (degrees, about an axis through the origin); `axis` must
    /// not be the zero vector.
    pub fn rotate(&mut self, axis: V3, degrees: f64) {
        let phi = degrees * LIGGGHTS_PI / 180.0;
        let a = div(&axis, mag(&axis));
        let (s, c) = ((phi * 0.5).sin(), (phi * 0.5).cos());
        let q = [c, a[0] * s, a[1] * s, a[2] * s];
        for i in 0..self.len() {
            for node in &mut self.nodes[i] {
                *node = quat_rotate(node, &q);
            }
            self.center[i] = centre_of(&self.nodes[i]);
        }
    }

    /// Compute the surface properties and the topology, and check the mesh (steps 3 to 5
    /// of the module docs). `bounds`: the box `(lo, hi)` and, per dimension, whether its
    /// faces are checked (centres outside a checked face are an error; nodes outside the
    /// box keep their corners active, as LIGGGHTS does for nodes outside its sub-domain).
    pub fn build(
        &mut self,
        opt: &Options,
        bounds: Option<(V3, V3, [bool; 3])>,
    ) -> Result<Vec<MeshWarning>, MeshError> {
        if self.is_empty() {
            return Err(MeshError::Empty);
        }
        self.surface_properties();
        if let Some((lo, hi, checked)) = bounds {
            let outside = self
                .center
                .iter()
                .filter(|c| (0..3).any(|d| checked[d] && (c[d] < lo[d] || c[d] >= hi[d])))
                .count();
            if outside > 0 {
                return Err(MeshError::OutsideBox(outside));
            }
        }
        let overlapping = self.topology(opt);
        let inside = |p: &V3| match bounds {
            Some((lo, hi, _)) => (0..3).all(|d| p[d] >= lo[d] && p[d] < hi[d]),
            None => true,
        };
        self.corners(&inside);
        self.quality(opt, overlapping)
    }

    /// The surface properties again from the nodes (a moving mesh at a neighbor build:
    /// LIGGGHTS's `refreshOwned`), the centres and bounding radii kept.
    pub fn refresh_surface(&mut self) {
        self.surface_properties();
    }

    /// Edge vectors and lengths, normals, edge normals, obtuse index and area of every
    /// triangle.
    fn surface_properties(&mut self) {
        let n = self.len();
        self.edge_vec = Vec::with_capacity(n);
        self.edge_len = Vec::with_capacity(n);
        self.edge_norm = Vec::with_capacity(n);
        self.normal = Vec::with_capacity(n);
        self.area = Vec::with_capacity(n);
        self.obtuse = Vec::with_capacity(n);
        for nodes in &self.nodes {
            let mut ev = [[0.0; 3]; 3];
            let mut el = [0.0; 3];
            for k in 0..3 {
                let v = sub(&nodes[(k + 1) % 3], &nodes[k]);
                el[k] = mag(&v);
                ev[k] = div(&v, el[k]);
            }
            let normal = surface_normal(&ev);
            let mut en = [[0.0; 3]; 3];
            for k in 0..3 {
                let v = cross(&ev[k], &normal);
                en[k] = if mag(&v) < 1e-15 {
                    ev[(k + 1) % 3]
                } else {
                    div(&v, mag(&v))
                };
            }
            // LIGGGHTS sets the index for each node in turn: the last (node 2) decides
            let obtuse = if dot(&ev[2], &ev[1]) > 0.0 {
                Some(2)
            } else {
                None
            };
            let area = 0.5 * mag(&cross(&ev[0], &ev[1])) * el[0] * el[1];
            self.edge_vec.push(ev);
            self.edge_len.push(el);
            self.edge_norm.push(en);
            self.normal.push(normal);
            self.area.push(area);
            self.obtuse.push(obtuse);
        }
    }

    /// `-cos` of the angle at node `k` of triangle `i`, as LIGGGHTS compares it
    /// (`e_k · e_{k-1}`; the angle is below `A` when `-dot > cos A`).
    fn corner_dot(&self, i: usize, k: usize) -> f64 {
        dot(&self.edge_vec[i][k], &self.edge_vec[i][(k + 2) % 3])
    }

    /// Neighbours and edge activity; returns the overlapping coplanar pairs (lines).
    fn topology(&mut self, opt: &Options) -> Vec<(usize, usize)> {
        let n = self.len();
        let prec = self.precision;
        self.neighbours = vec![Vec::new(); n];
        self.edge_active = vec![[true; 3]; n];
        self.corner_active = vec![[true; 3]; n];
        let mut count = vec![0usize; n];
        let mut overlapping = Vec::new();
        for i in 0..n {
            for j in 0..i {
                let Some((ie, je)) = self.shared_edge(i, j, prec) else {
                    continue;
                };
                for (a, b) in [(i, j), (j, i)] {
                    if count[a] < MAX_NEIGHBOURS {
                        self.neighbours[a].push(b);
                    }
                    count[a] += 1;
                }
                let coplanar = dot(&self.normal[i], &self.normal[j]).abs() >= opt.curvature_cos;
                let overlap = coplanar && self.coplanar_overlap(i, ie, j, je);
                if overlap {
                    overlapping.push((self.lines[i], self.lines[j]));
                }
                if !coplanar || overlap {
                    // the edge stays active on the triangle with the larger index (i > j)
                    self.edge_active[j][je] = false;
                    self.edge_active[i][ie] = true;
                } else {
                    self.edge_active[i][ie] = false;
                    self.edge_active[j][je] = false;
                }
            }
        }
        self.neighbour_counts = count;
        overlapping
    }

    /// The edges by which triangles `i` and `j` touch, if they share two nodes.
    fn shared_edge(&self, i: usize, j: usize, prec: f64) -> Option<(usize, usize)> {
        let d = sub(&self.center[i], &self.center[j]);
        let rs = self.r_bound[i] + self.r_bound[j];
        if dot(&d, &d) > rs * rs {
            return None;
        }
        let mut first = None;
        for a in 0..3 {
            for b in 0..3 {
                if nodes_equal(&self.nodes[i][a], &self.nodes[j][b], prec) {
                    match first {
                        None => first = Some((a, b)),
                        Some((a1, b1)) => {
                            let edge = |x: usize, y: usize| if x + y == 2 { 2 } else { x.min(y) };
                            return Some((edge(a1, a), edge(b1, b)));
                        }
                    }
                }
            }
        }
        None
    }

    /// Coplanar neighbours `i`, `j` sharing edges `ie`, `je` overlap: their third nodes
    /// lie on the same side of the edge.
    fn coplanar_overlap(&self, i: usize, ie: usize, j: usize, je: usize) -> bool {
        let p = self.nodes[i][ie];
        let en = self.edge_norm[i][ie];
        let vi = sub(&self.nodes[i][(ie + 2) % 3], &p);
        let vj = sub(&self.nodes[j][(je + 2) % 3], &p);
        dot(&vi, &en) * dot(&vj, &en) > 0.0
    }

    /// Corner activity of every node of every triangle.
    fn corners(&mut self, inside: &dyn Fn(&V3) -> bool) {
        let n = self.len();
        let mut visited = vec![false; n];
        for i in 0..n {
            for k in 0..3 {
                let node = self.nodes[i][k];
                let mut fan = Vec::new();
                let mut seen = Vec::new();
                self.collect_fan(i, &node, &mut visited, &mut seen, &mut fan);
                for &s in &seen {
                    visited[s] = false;
                }
                if !inside(&node) {
                    continue;
                }
                let any_active = fan
                    .iter()
                    .any(|&(t, kk)| self.edge_active[t][kk] || self.edge_active[t][(kk + 2) % 3]);
                let mut edges = Vec::with_capacity(2 * fan.len());
                for &(t, kk) in &fan {
                    edges.push((self.edge_vec[t][kk], self.nodes[t][(kk + 1) % 3]));
                    edges.push((self.edge_vec[t][(kk + 2) % 3], self.nodes[t][(kk + 2) % 3]));
                }
                let colinear = (0..edges.len()).any(|a| {
                    (a + 1..edges.len()).any(|b| {
                        dot(&edges[a].0, &edges[b].0).abs() > self.curvature_cos
                            && !nodes_equal(&edges[a].1, &edges[b].1, self.precision)
                    })
                });
                let max_id = fan.iter().map(|&(t, _)| t).max();
                self.corner_active[i][k] = !colinear && any_active && max_id == Some(i);
            }
        }
    }

    /// The triangles holding `node` reachable from `t` through neighbours that hold it
    /// too, each with the index of the node in it.
    fn collect_fan(
        &self,
        t: usize,
        node: &V3,
        visited: &mut [bool],
        seen: &mut Vec<usize>,
        fan: &mut Vec<(usize, usize)>,
    ) {
        if visited[t] {
            return;
        }
        visited[t] = true;
        seen.push(t);
        let Some(k) = (0..3).find(|&k| nodes_equal(&self.nodes[t][k], node, self.precision)) else {
            return;
        };
        fan.push((t, k));
        for &nb in &self.neighbours[t] {
            self.collect_fan(nb, node, visited, seen, fan);
        }
    }

    /// The checks of LIGGGHTS's quality check, in its order.
    fn quality(
        &self,
        opt: &Options,
        overlapping: Vec<(usize, usize)>,
    ) -> Result<Vec<MeshWarning>, MeshError> {
        let n = self.len();
        // duplicates: all three nodes shared with an earlier triangle
        for i in 0..n {
            for j in 0..i {
                if shared_nodes(
                    &self.nodes[i],
                    &self.center[i],
                    self.r_bound[i],
                    &self.nodes[j],
                    &self.center[j],
                    self.r_bound[j],
                    self.precision,
                ) == 3
                {
                    return Err(MeshError::Duplicate(self.lines[i], self.lines[j]));
                }
            }
        }
        let mut warnings = Vec::new();
        let below: Vec<usize> = (0..n)
            .filter(|&i| (0..3).any(|k| -self.corner_dot(i, k) > opt.curvature_cos))
            .map(|i| self.lines[i])
            .collect();
        if let Some(&first) = below.first() {
            if !opt.curvature_tolerant {
                return Err(MeshError::BelowCurvature(first));
            }
            warnings.push(MeshWarning::BelowCurvature(below));
        }
        let soft = (0.5 * std::f64::consts::PI / 180.0).cos();
        let skewed: Vec<usize> = (0..n)
            .filter(|&i| (0..3).any(|k| -self.corner_dot(i, k) > soft))
            .map(|i| self.lines[i])
            .collect();
        if !skewed.is_empty() {
            warnings.push(MeshWarning::Skewed(skewed));
        }
        if let Some(i) = (0..n).find(|&i| (0..3).any(|k| -self.corner_dot(i, k) > HARD_LIMIT_COS)) {
            return Err(MeshError::HardLimit(self.lines[i]));
        }
        if let Some(i) = (0..n).find(|&i| self.neighbour_counts[i] > MAX_NEIGHBOURS) {
            return Err(MeshError::TooManyNeighbours(
                self.lines[i],
                self.neighbour_counts[i],
            ));
        }
        if !overlapping.is_empty() {
            warnings.push(MeshWarning::Overlapping(overlapping));
        }
        Ok(warnings)
    }

    /// `mesh/surface/planar`: every pair of neighbours is coplanar
    /// (`|n_i · n_j| > cos(curvature)`); the first pair that is not, by lines.
    pub fn check_planar(&self) -> Result<(), MeshError> {
        for i in 0..self.len() {
            for &j in &self.neighbours[i] {
                if dot(&self.normal[i], &self.normal[j]).abs() <= self.curvature_cos {
                    return Err(MeshError::NotPlanar(self.lines[i], self.lines[j]));
                }
            }
        }
        Ok(())
    }

    /// Number of active edges of triangle `i` (LIGGGHTS `dump mesh/vtk aedges`).
    pub fn active_edges(&self, i: usize) -> usize {
        self.edge_active[i].iter().filter(|&&a| a).count()
    }

    /// Whether triangles `a` and `b` are coplanar neighbours in the sense of LIGGGHTS's
    /// `SurfaceMesh::areCoplanarNodeNeighs` (the mesh contact history asks it): they share
    /// an edge or at least one node (within `precision`), and `|n_a · n_b| > cos(curvature)`
    /// (strictly, unlike the topology's `>=`).
    pub fn coplanar_node_neighbours(&self, a: usize, b: usize) -> bool {
        let linked = self.neighbours[a].contains(&b)
            || shared_nodes(
                &self.nodes[a],
                &self.center[a],
                self.r_bound[a],
                &self.nodes[b],
                &self.center[b],
                self.r_bound[b],
                self.precision,
            ) > 0;
        linked && dot(&self.normal[a], &self.normal[b]).abs() > self.curvature_cos
    }

    /// Number of active corners of triangle `i` (`dump mesh/vtk acorners`).
    pub fn active_corners(&self, i: usize) -> usize {
        self.corner_active[i].iter().filter(|&&a| a).count()
    }
}

/// Unit normal from the unit edge vectors, with LIGGGHTS's fall-backs when `e_0 × e_1`
/// vanishes (a degenerate triangle).
fn surface_normal(ev: &[V3; 3]) -> V3 {
    let t1 = [1.1233, 2.123231, -3.3343434];
    let t2 = [1.1233, -2.123231, 3.3343434];
    let tries = [
        (ev[0], ev[1]),
        (ev[1], ev[2]),
        (ev[2], ev[0]),
        (ev[0], t1),
        (ev[1], t1),
        (ev[0], t2),
        (ev[1], t2),
    ];
    let mut n = [0.0; 3];
    for (a, b) in tries {
        n = cross(&a, &b);
        if mag(&n) >= 1e-15 {
            break;
        }
    }
    div(&n, mag(&n))
}

#[cfg(test)]
mod tests;
