//! What the particle insertion fixes share: particle templates and
//! distributions (kept in [`Registry`], one field of the world, so an insert
//! fix finds its distribution by ID), random numbers, the keywords common to
//! `insert/pack` and `insert/rate/region`, and the placement of one batch of
//! particles without overlaps.
//!
//! **Random numbers** are LIGGGHTS 3.8.0's, drawn in its order, so a script inserts the
//! particles it inserts in LIGGGHTS, to the bit ([`crate::random_park::RanPark`]
//! generators; source: `fix_insert.cpp`, `fix_insert_pack.cpp`, `region.cpp`,
//! `fix_particledistribution_discrete.cpp`, checked against its runs in
//! tests/data/liggghts/insert_random). Each insert fix has a generator seeded with its
//! `seed`; each distribution, template and region has one too ([`Rngs`], shared by all
//! the fixes that use it; a region's seed is its `seed` keyword, 3012211 without).
//!
//! * At its first run's set-up an insert/pack or insert/rate/region fix re-seeds its
//!   region's generator with `seed + 12` and measures the region's volume by
//!   LIGGGHTS' Monte Carlo: `ntry_mc` points (default 100000) uniform in the region's
//!   bounding box, `x`, `y`, `z` drawn in turn; those in the box and the region count,
//!   and `V = n_in / ntry_mc * V_box`. insert/pack fills `volumefraction_region` of
//!   that volume.
//!
//! Placement of a batch of `n` particles ([`insert_batch`]):
//!
//! 1. with `random_distribute uncorrelated` the fix's generator draws one number (the
//!    share of the one process); the distribution's generator then gives each template
//!    its count ([`Distribution::counts`]) and the particles are listed template by
//!    template, largest expected volume first;
//! 2. for each particle, positions are drawn from the region's generator, uniform in
//!    the region's bounding box cut to the simulation box, until one lies in the region
//!    (with `all_in yes` until the whole sphere does); each such draw is one try;
//! 3. with `overlapcheck yes`, a position less than the radius from a face of the box is
//!    drawn again (`check_dist_from_subdomain_border`, default yes), then the velocity
//!    (`vel uniform`: `v + dv 2 (u - 1/2)`, `vel gaussian`: `v + s g`, from the fix's
//!    generator; `orientation random` draws three numbers more) and the position is
//!    taken unless the sphere overlaps or touches an existing particle (periodic images
//!    included) or one placed before it in the batch;
//! 4. the batch has `n * maxattempt` tries in all (insert/pack divides them by
//!    `1 - f`, `f` how full the region is already); when they are used up the rest of
//!    the batch is not inserted and the fix warns. The try that uses up the last one is
//!    not tested;
//! 5. the particles get the next IDs in that order, mass `rho (r r r 4 pi / 3)`.
//!
//! Walls are not checked (neither does LIGGGHTS): keep the region inside the
//! walls, or use `all_in yes`.

mod common;
mod distribution;
mod place;
mod rate;
mod stale;
#[cfg(test)]
mod tests;

pub use common::*;
pub use distribution::*;
pub use place::*;
pub use rate::{Amount, Rate, RateKeywords};
pub use stale::{check_at_definition, check_before_run};

use crate::output::cformat::{format_one, Arg};

/// Where random radius distributions are cut: this many standard deviations.
pub const CUT_SIGMAS: f64 = 3.0;

/// `%e` as C prints it.
pub fn fmt_e(v: f64) -> String {
    format_one("%e", Arg::Float(v)).unwrap_or_else(|_| v.to_string())
}

/// `%f` as C prints it.
pub fn fmt_f(v: f64) -> String {
    format_one("%f", Arg::Float(v)).unwrap_or_else(|_| v.to_string())
}

/// The box, materials and contact model the insertion fixes' unit tests start from.
#[cfg(test)]
macro_rules! test_box {
    () => {
        "
units si
region reg block 0 0.1 0 0.1 0 0.1 units box
create_box 1 reg
neighbor 0.002 bin
fix m1 all property/global youngsModulus peratomtype 5.e6
fix m2 all property/global poissonsRatio peratomtype 0.45
fix m3 all property/global coefficientRestitution peratomtypepair 1 0.7
fix m4 all property/global coefficientFriction peratomtypepair 1 0.05
pair_style gran model hertz tangential history
pair_coeff * *
timestep 1e-5
"
    };
}
#[cfg(test)]
pub(crate) use test_box as TEST_BOX;
