//! The point of a mesh triangle closest to a sphere centre, classified as LIGGGHTS 3.8.0's
//! `TriMesh::resolveTriSphereContactBary` does (`tri_mesh_I.h`), for the wall contacts.
//!
//! With `p` the centre and `n_0, n_1, n_2` the nodes, the barycentric coordinates of `p`
//! (projected on the plane) are, with `a = (p - n_0)·e_0`, `b = (p - n_0)·e_2`,
//! `c = e_0·e_2`:
//!
//! ```text
//! β1 = (a - b c) / (l_0 (1 - c²)),   β2 = (a c - b) / (l_2 (1 - c²)),   β0 = 1 - β1 - β2
//! ```
//!
//! Each `β_k > -precision / (2 r_bound)` counts as inside; the three signs pick the region:
//! all inside: the face (closest point `p - ((p - n_0)·n) n`); one outside: the edge
//! opposite (β0 outside: edge 1, β1: edge 2, β2: edge 0), where the projection on the edge
//! line falls before its start (`< -1e-10`) or past its end (`> l + 1e-10`) moves to that
//! corner; two outside: the corner of the one inside. At a corner whose angle LIGGGHTS marks
//! obtuse (only node 2 can be, see [`super`]) the two edges from it are tried first. A
//! region that is an inactive edge or corner ([`Mesh::edge_active`],
//! [`Mesh::corner_active`]) gives no contact when inactive ones are skipped (LIGGGHTS
//! returns a large distance, 10⁶).
//!
//! The result: the region, `delta = closest - p`, the distance `|delta|`, and the
//! barycentric coordinates of the closest point. The overlap with a sphere of radius `r`
//! is `r - distance` (a contact when positive), the contact normal from the wall to the
//! centre `-delta / distance`.

use super::{dot, sub, Mesh, V3};

/// LIGGGHTS `SMALL_TRIMESH`: tolerance of the edge projections.
const SMALL: f64 = 1e-10;

/// Which part of the triangle is closest.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Region {
    /// The inside of the face.
    Face,
    /// Edge `k` (from node `k` to node `k+1 mod 3`).
    Edge(u8),
    /// Node `k`.
    Corner(u8),
}

/// The closest point of a triangle to a sphere centre.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Closest {
    /// Where on the triangle it lies.
    pub region: Region,
    /// `closest point - centre`.
    pub delta: V3,
    /// `|delta|`.
    pub distance: f64,
    /// Barycentric coordinates of the closest point (of the centre for the face, as in
    /// LIGGGHTS).
    pub bary: V3,
}

impl Closest {
    /// Overlap with a sphere of radius `r` (positive in contact).
    pub fn overlap(&self, r: f64) -> f64 {
        r - self.distance
    }

    /// Unit contact normal from the wall towards the centre, `-delta / distance` (None
    /// when the centre lies on the triangle).
    pub fn normal(&self) -> Option<V3> {
        if self.distance > 0.0 {
            let inv = 1.0 / self.distance;
            Some([
                -self.delta[0] * inv,
                -self.delta[1] * inv,
                -self.delta[2] * inv,
            ])
        } else {
            None
        }
    }
}

/// `a + s b`.
fn add_multiple(a: &V3, s: f64, b: &V3) -> V3 {
    [a[0] + s * b[0], a[1] + s * b[1], a[2] + s * b[2]]
}

/// `(delta, distance)` from `p` to `q` (LIGGGHTS `calcDist`).
fn to_point(p: &V3, q: &V3) -> (V3, f64) {
    let d = sub(q, p);
    let dist = ((p[0] - q[0]) * (p[0] - q[0])
        + (p[1] - q[1]) * (p[1] - q[1])
        + (p[2] - q[2]) * (p[2] - q[2]))
        .sqrt();
    (d, dist)
}

/// The closest point of triangle `tri` of `mesh` to `p`; None if it lies on an inactive
/// edge or corner and `skip_inactive`.
pub fn closest_point(mesh: &Mesh, tri: usize, p: &V3, skip_inactive: bool) -> Option<Closest> {
    let n = &mesh.nodes[tri];
    let ev = &mesh.edge_vec[tri];
    let el = &mesh.edge_len[tri];
    let ap = sub(p, &n[0]);
    let a = dot(&ap, &ev[0]);
    let b = dot(&ap, &ev[2]);
    let c = dot(&ev[0], &ev[2]);
    let one_min_c2 = 1.0 - c * c;
    let b1 = (a - b * c) / (el[0] * one_min_c2);
    let b2 = (a * c - b) / (el[2] * one_min_c2);
    let bary = [1.0 - b1 - b2, b1, b2];
    let invlen = 1.0 / (2.0 * mesh.r_bound[tri]);
    let tol = -mesh.precision * invlen;
    let sign = (bary[0] > tol) as u8 + 2 * (bary[1] > tol) as u8 + 4 * (bary[2] > tol) as u8;
    let obtuse = mesh.obtuse[tri];
    let corner = |k: u8| corner_contact(mesh, tri, k as usize, obtuse == Some(k), p, skip_inactive);
    match sign {
        1 => corner(0),
        2 => corner(1),
        3 => edge_contact(mesh, tri, 0, p, skip_inactive),
        4 => corner(2),
        5 => edge_contact(mesh, tri, 2, p, skip_inactive),
        6 => edge_contact(mesh, tri, 1, p, skip_inactive),
        7 => {
            let nrm = &mesh.normal[tri];
            let dn = dot(nrm, &ap);
            let tmp = [nrm[0] * dn, nrm[1] * dn, nrm[2] * dn];
            let plane = sub(p, &tmp);
            let (delta, distance) = to_point(p, &plane);
            Some(Closest {
                region: Region::Face,
                delta,
                distance,
                bary,
            })
        }
        // all three outside cannot happen (they sum to 1): LIGGGHTS stops with an internal
        // error; the nearest node is the answer here
        _ => corner(0),
    }
}

/// Closest point on edge `e` or its end corners.
fn edge_contact(mesh: &Mesh, tri: usize, e: usize, p: &V3, skip: bool) -> Option<Closest> {
    let (ip, ipp) = ((e + 1) % 3, (e + 2) % 3);
    let n = &mesh.nodes[tri];
    let ev = &mesh.edge_vec[tri][e];
    let len = mesh.edge_len[tri][e];
    let from = dot(&sub(p, &n[e]), ev);
    let mut bary = [0.0; 3];
    if from < -SMALL {
        if skip && !mesh.corner_active[tri][e] {
            return None;
        }
        bary[e] = 1.0;
        return Some(at(p, &n[e], Region::Corner(e as u8), bary));
    }
    if from > len + SMALL {
        if skip && !mesh.corner_active[tri][ip] {
            return None;
        }
        bary[ip] = 1.0;
        return Some(at(p, &n[ip], Region::Corner(ip as u8), bary));
    }
    if skip && !mesh.edge_active[tri][e] {
        return None;
    }
    let q = add_multiple(&n[e], from, ev);
    bary[ipp] = 0.0;
    bary[e] = 1.0 - from / len;
    bary[ip] = 1.0 - bary[e];
    Some(at(p, &q, Region::Edge(e as u8), bary))
}

/// Closest point near corner `k` (trying its two edges first if the angle is obtuse).
fn corner_contact(
    mesh: &Mesh,
    tri: usize,
    k: usize,
    obtuse: bool,
    p: &V3,
    skip: bool,
) -> Option<Closest> {
    let (ip, ipp) = ((k + 1) % 3, (k + 2) % 3);
    let nodes = &mesh.nodes[tri];
    let n = &nodes[k];
    let mut bary = [0.0; 3];
    if obtuse {
        let edge = &mesh.edge_vec[tri];
        let len = &mesh.edge_len[tri];
        let np = sub(p, n);
        let from = dot(&np, &edge[ipp]);
        if from < SMALL {
            if from > -len[ipp] {
                if skip && !mesh.edge_active[tri][ipp] {
                    return None;
                }
                let q = add_multiple(n, from, &edge[ipp]);
                bary[ip] = 0.0;
                bary[k] = 1.0 + from / len[ipp];
                bary[ipp] = 1.0 - bary[k];
                return Some(at(p, &q, Region::Edge(ipp as u8), bary));
            }
            if skip && !mesh.corner_active[tri][ipp] {
                return None;
            }
            bary[ipp] = 1.0;
            return Some(at(p, &nodes[ipp], Region::Corner(ipp as u8), bary));
        }
        let from = dot(&np, &edge[k]);
        if from > -SMALL {
            if from < len[k] {
                if skip && !mesh.edge_active[tri][k] {
                    return None;
                }
                let q = add_multiple(n, from, &edge[k]);
                bary[ipp] = 0.0;
                bary[k] = 1.0 - from / len[k];
                bary[ip] = 1.0 - bary[k];
                return Some(at(p, &q, Region::Edge(k as u8), bary));
            }
            if skip && !mesh.corner_active[tri][ip] {
                return None;
            }
            bary[ip] = 1.0;
            return Some(at(p, &nodes[ip], Region::Corner(ip as u8), bary));
        }
    }
    if skip && !mesh.corner_active[tri][k] {
        return None;
    }
    bary[k] = 1.0;
    Some(at(p, n, Region::Corner(k as u8), bary))
}

/// The result for closest point `q`.
fn at(p: &V3, q: &V3, region: Region, bary: V3) -> Closest {
    let (delta, distance) = to_point(p, q);
    Closest {
        region,
        delta,
        distance,
        bary,
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::mesh::{Mesh, Options, RawTriangle};

    /// One right triangle (0,0,0), (2,0,0), (0,2,0) in z = 0, all edges and corners active.
    fn right() -> Mesh {
        let t = RawTriangle {
            nodes: [[0.0, 0.0, 0.0], [2.0, 0.0, 0.0], [0.0, 2.0, 0.0]],
            line: 1,
        };
        let opt = Options::default();
        let (mut m, _) = Mesh::from_triangles("t", &[t], &opt);
        m.build(&opt, None).unwrap();
        m
    }

    #[test]
    fn face_contact_projects_on_the_plane() {
        let m = right();
        let c = closest_point(&m, 0, &[0.5, 0.5, 0.3], true).unwrap();
        assert_eq!(c.region, Region::Face);
        assert_eq!(c.delta, [0.0, 0.0, -0.3]);
        assert_eq!(c.distance, 0.3);
        assert!((c.overlap(0.4) - 0.1).abs() < 1e-15);
        assert_eq!(c.normal(), Some([-0.0, -0.0, 1.0]));
        assert!((c.bary[1] - 0.25).abs() < 1e-15 && (c.bary[2] - 0.25).abs() < 1e-15);
    }

    #[test]
    fn edges_by_their_opposite_coordinate() {
        let m = right();
        // below edge 0 (y < 0): beta2 < 0
        let c = closest_point(&m, 0, &[1.0, -0.5, 0.0], true).unwrap();
        assert_eq!(c.region, Region::Edge(0));
        assert_eq!(c.delta, [0.0, 0.5, 0.0]);
        assert_eq!(c.bary, [0.5, 0.5, 0.0]);
        // beyond the hypotenuse (edge 1): beta0 < 0
        let c = closest_point(&m, 0, &[2.0, 2.0, 0.0], true).unwrap();
        assert_eq!(c.region, Region::Edge(1));
        assert!((c.distance - 2f64.sqrt()).abs() < 1e-15);
        // left of edge 2 (x < 0): beta1 < 0
        let c = closest_point(&m, 0, &[-1.0, 1.0, 1.0], true).unwrap();
        assert_eq!(c.region, Region::Edge(2));
        assert!((c.distance - 2f64.sqrt()).abs() < 1e-15);
    }

    #[test]
    fn corners_by_two_negative_coordinates() {
        let m = right();
        let c = closest_point(&m, 0, &[-1.0, -1.0, 0.0], true).unwrap();
        assert_eq!(c.region, Region::Corner(0));
        assert_eq!(c.delta, [1.0, 1.0, 0.0]);
        let c = closest_point(&m, 0, &[3.0, -1.0, 0.0], true).unwrap();
        assert_eq!(c.region, Region::Corner(1));
        let c = closest_point(&m, 0, &[-1.0, 3.0, 0.0], true).unwrap();
        assert_eq!(c.region, Region::Corner(2));
        assert_eq!(c.bary, [0.0, 0.0, 1.0]);
        // an edge region whose projection passes the end goes to the corner
        let c = closest_point(&m, 0, &[3.0, -0.1, 0.0], true).unwrap();
        assert_eq!(c.region, Region::Corner(1));
    }

    #[test]
    fn inactive_edges_and_corners_give_no_contact() {
        let mut m = right();
        m.edge_active[0][0] = false;
        m.corner_active[0][2] = false;
        assert_eq!(closest_point(&m, 0, &[1.0, -0.5, 0.0], true), None);
        assert!(closest_point(&m, 0, &[1.0, -0.5, 0.0], false).is_some());
        assert_eq!(closest_point(&m, 0, &[-1.0, 3.0, 0.0], true), None);
    }

    #[test]
    fn an_obtuse_corner_2_tries_its_edges() {
        // angle at node 2 is obtuse: nodes (0,0,0), (4,0,0), (2,1,0)
        let t = RawTriangle {
            nodes: [[0.0, 0.0, 0.0], [4.0, 0.0, 0.0], [2.0, 1.0, 0.0]],
            line: 1,
        };
        let opt = Options::default();
        let (mut m, _) = Mesh::from_triangles("t", &[t], &opt);
        m.build(&opt, None).unwrap();
        assert_eq!(m.obtuse[0], Some(2));
        // outside edges 1 and 2 (beta0, beta1 < 0: corner 2), but projecting on edge 1
        let p = [2.5, 1.5, 0.0];
        let c = closest_point(&m, 0, &p, true).unwrap();
        assert_eq!(c.region, Region::Edge(1));
        // the hand-computed foot of the perpendicular on the line (4,0)-(2,1)
        let (dx, dy) = (-2.0 / 5f64.sqrt(), 1.0 / 5f64.sqrt());
        let s = (p[0] - 4.0) * dx + p[1] * dy;
        let foot = [4.0 + s * dx, s * dy];
        assert!((c.delta[0] - (foot[0] - p[0])).abs() < 1e-14);
        assert!((c.delta[1] - (foot[1] - p[1])).abs() < 1e-14);
    }
}
