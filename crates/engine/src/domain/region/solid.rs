//! The region styles beyond the four of [`super::Shape`]: cone, prism, wedge,
//! mesh/tet, union and intersect, behind one interface (membership, signed
//! distance, bounding box and volume, all before `side` is applied).

use super::combine::{Combination, Kind};
use super::cone::Cone;
use super::prism::Prism;
use super::tet_mesh::TetMesh;
use super::wedge::Wedge;
use super::BoxBounds;
use std::sync::Arc;

/// A region geometry of the styles added to the basic four.
#[derive(Clone, Debug, PartialEq)]
pub enum Solid {
    /// `cone`.
    Cone(Cone),
    /// `prism`.
    Prism(Box<Prism>),
    /// `wedge`.
    Wedge(Wedge),
    /// `mesh/tet` (shared: the mesh may be large).
    TetMesh(Arc<TetMesh>),
    /// `union` or `intersect`.
    Combination(Combination),
}

impl Solid {
    /// The style name as written in scripts.
    pub fn style(&self) -> &'static str {
        match self {
            Solid::Cone(_) => "cone",
            Solid::Prism(_) => "prism",
            Solid::Wedge(_) => "wedge",
            Solid::TetMesh(_) => "mesh/tet",
            Solid::Combination(c) if c.kind == Kind::Union => "union",
            Solid::Combination(_) => "intersect",
        }
    }

    /// Whether `p` is in the shape (surface points as the style counts them).
    pub fn contains(&self, p: [f64; 3]) -> bool {
        match self {
            Solid::Cone(s) => s.contains(p),
            Solid::Prism(s) => s.contains(p),
            Solid::Wedge(s) => s.contains(p),
            Solid::TetMesh(s) => s.contains(p),
            Solid::Combination(s) => s.contains(p),
        }
    }

    /// Distance to the surface, negative inside (see each style for exactness).
    pub fn signed_distance(&self, p: [f64; 3]) -> f64 {
        match self {
            Solid::Cone(s) => s.signed_distance(p),
            Solid::Prism(s) => s.signed_distance(p),
            Solid::Wedge(s) => s.signed_distance(p),
            Solid::TetMesh(s) => s.signed_distance(p),
            Solid::Combination(s) => s.signed_distance(p),
        }
    }

    /// Bounding box (infinite bounds where there is none).
    pub fn bounds(&self) -> BoxBounds {
        match self {
            Solid::Cone(s) => s.bounds(),
            Solid::Prism(s) => s.bounds(),
            Solid::Wedge(s) => s.bounds(),
            Solid::TetMesh(s) => s.bounds.clone(),
            Solid::Combination(s) => s.bounds(),
        }
    }

    /// Volume (infinite if unbounded).
    pub fn volume(&self) -> f64 {
        match self {
            Solid::Cone(s) => s.volume(),
            Solid::Prism(s) => s.volume(),
            Solid::Wedge(s) => s.volume(),
            Solid::TetMesh(s) => s.volume,
            Solid::Combination(s) => s.volume(),
        }
    }
}
