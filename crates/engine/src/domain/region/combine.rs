//! `region ID union N id1 ... idN` and `region ID intersect N id1 ... idN`.
//!
//! A union holds the points in any of the listed regions, an intersection the
//! points in all of them, each member with its own `side` (LIGGGHTS 3.8.0's
//! `RegUnion`/`RegIntersect::inside`). `N` must be at least 2 and the IDs must
//! name regions defined before. granroast copies the members when the union is
//! defined, so deleting or redefining a member later does not change it
//! (LIGGGHTS looks the IDs up again at each run and stops when one is gone).
//!
//! Bounding box, as LIGGGHTS: a union has one when every member has one (their
//! hull); an intersection when any member has one (the overlap of those).
//!
//! Distances (for `all_in` insertion): a union's depth at an inside point is
//! the largest depth among the members that hold it, its distance outside the
//! least member distance; an intersection's depth is the least member depth,
//! its distance outside the largest distance to a member not holding the
//! point. Union outside and intersection inside are exact; the other two are
//! lower bounds, so a sphere near a seam between members may be refused where
//! LIGGGHTS (which tests the members' nearest surface points) takes it.
//!
//! Volume: LIGGGHTS's `fix insert/pack` estimates every region's volume by Monte
//! Carlo (100000 random points in the bounding box, seeded by the fix). granroast
//! uses no random numbers: the midpoint rule on a grid of about 2^18 cells over
//! the bounding box, computed once, when first needed.

use super::{region_word, BoxBounds, Region};
use crate::error::Result;
use crate::script::Args;
use std::sync::OnceLock;

/// Which combination.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Kind {
    /// Points in any member.
    Union,
    /// Points in every member.
    Intersect,
}

/// A union or intersection of regions.
#[derive(Clone, Debug, PartialEq)]
pub struct Combination {
    /// Union or intersection.
    pub kind: Kind,
    /// Copies of the member regions, in the order given.
    pub members: Vec<Region>,
    volume: OnceLock<f64>,
}

/// Cells of the volume grid.
const VOLUME_CELLS: f64 = 262_144.0;

impl Combination {
    /// Parse `N id1 ... idN` after `union` or `intersect`.
    pub fn parse(args: &mut Args, kind: Kind, regions: &[Region]) -> Result<Combination> {
        let style = match kind {
            Kind::Union => "union",
            Kind::Intersect => "intersect",
        };
        let n = args.positive(&format!("number of regions of the {style}"))?;
        if n < 2 {
            return Err(args.error_last(format!(
                "region {style} needs at least 2 regions, found N = {n}"
            )));
        }
        let mut members = Vec::with_capacity(n);
        for _ in 0..n {
            if args.is_done() {
                let msg = format!("N is {n} but only {} region IDs follow", members.len());
                return Err(crate::error::InputError::at(args.end_span(), msg));
            }
            let w = region_word(args, regions, None)?;
            let r = regions.iter().find(|r| r.id == w.text).expect("checked");
            members.push(r.clone());
        }
        Ok(Combination {
            kind,
            members,
            volume: OnceLock::new(),
        })
    }

    /// Whether `p` is in the union or intersection.
    pub fn contains(&self, p: [f64; 3]) -> bool {
        match self.kind {
            Kind::Union => self.members.iter().any(|r| r.contains(p)),
            Kind::Intersect => self.members.iter().all(|r| r.contains(p)),
        }
    }

    /// Distance to the surface, negative inside (see the module doc).
    pub fn signed_distance(&self, p: [f64; 3]) -> f64 {
        let inside = self.contains(p);
        let each = self
            .members
            .iter()
            .map(|r| (r.contains(p), r.signed_distance(p)));
        match (self.kind, inside) {
            (Kind::Union, true) => each.filter(|m| m.0).map(|m| m.1).fold(-0.0, f64::min),
            (Kind::Union, false) => each.map(|m| m.1).fold(f64::INFINITY, f64::min),
            (Kind::Intersect, true) => each.map(|m| m.1).fold(-f64::INFINITY, f64::max).min(-0.0),
            (Kind::Intersect, false) => each.filter(|m| !m.0).map(|m| m.1).fold(0.0, f64::max),
        }
    }

    /// Bounding box (infinite where there is none).
    pub fn bounds(&self) -> BoxBounds {
        let all = BoxBounds::new([-f64::INFINITY; 3], [f64::INFINITY; 3]);
        let boxes: Vec<BoxBounds> = self
            .members
            .iter()
            .filter_map(Region::bounding_box)
            .collect();
        match self.kind {
            Kind::Union if boxes.len() < self.members.len() => all,
            Kind::Union => boxes.iter().fold(
                BoxBounds::new([f64::INFINITY; 3], [-f64::INFINITY; 3]),
                |a, b| {
                    BoxBounds::new(
                        [0, 1, 2].map(|k| a.lo[k].min(b.lo[k])),
                        [0, 1, 2].map(|k| a.hi[k].max(b.hi[k])),
                    )
                },
            ),
            Kind::Intersect => boxes.iter().fold(all, |a, b| {
                BoxBounds::new(
                    [0, 1, 2].map(|k| a.lo[k].max(b.lo[k])),
                    [0, 1, 2].map(|k| a.hi[k].min(b.hi[k])),
                )
            }),
        }
    }

    /// Volume by the midpoint rule over the bounding box (infinite if it has none).
    pub fn volume(&self) -> f64 {
        *self.volume.get_or_init(|| {
            let b = self.bounds();
            if !b.is_finite() {
                return f64::INFINITY;
            }
            let size = b.size();
            if size.iter().any(|&s| s <= 0.0) {
                return 0.0;
            }
            let h = (b.volume() / VOLUME_CELLS).cbrt();
            let n = size.map(|s| ((s / h).round() as usize).clamp(1, 4096));
            let mut inside = 0usize;
            for k in 0..n[2] {
                for j in 0..n[1] {
                    for i in 0..n[0] {
                        let c = [i, j, k];
                        let p = [0, 1, 2]
                            .map(|d| b.lo[d] + (c[d] as f64 + 0.5) * size[d] / n[d] as f64);
                        inside += usize::from(self.contains(p));
                    }
                }
            }
            b.volume() * inside as f64 / (n[0] * n[1] * n[2]) as f64
        })
    }
}
