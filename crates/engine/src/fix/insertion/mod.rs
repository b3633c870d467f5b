//! What the particle insertion fixes share: particle templates and
//! distributions (kept in [`Registry`], one field of the world, so an insert
//! fix finds its distribution by ID), random numbers, the keywords common to
//! `insert/pack` and `insert/rate/region`, and the placement of one batch of
//! particles without overlaps.
//!
//! Random numbers come from ChaCha8 generators seeded from the script seeds.
//! An insert fix takes a private copy of its distribution when it is created
//! and re-seeds every generator of the copy from the pair (its own seed, the
//! component's seed), each on its own stream. So the same script gives the
//! same particles on every run and any thread count (insertion is serial),
//! and two insert fixes that share a distribution still draw independently.
//!
//! Placement of a batch of `n` particles (as LIGGGHTS does it):
//!
//! 1. the distribution draws `n` particles (template, radius), largest first;
//! 2. each is tried at uniformly random positions inside the region (with
//!    `all_in yes` the whole sphere must be inside) and, with `overlapcheck
//!    yes`, at least one radius away from non-periodic box faces;
//! 3. with `overlapcheck yes` a position is taken only if the sphere overlaps
//!    neither an existing particle (periodic images included) nor one
//!    inserted before it in the batch; touching is allowed;
//! 4. the batch has `n * maxattempt` positions to try in total; when they are
//!    used up the rest of the batch is not inserted and the fix warns.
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
use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;

/// The random number generator of the insertion fixes.
pub type Rand = ChaCha8Rng;

/// A generator for `seed` on stream `stream`.
pub fn rng(seed: u64, stream: u64) -> Rand {
    let mut r = ChaCha8Rng::seed_from_u64(seed);
    r.set_stream(stream);
    r
}

/// Mixes two seeds into one (SplitMix64 finaliser), so (insert seed, template
/// seed) pairs give unrelated generators.
pub fn mix(a: u64, b: u64) -> u64 {
    let mut z = a ^ b.rotate_left(32) ^ 0x9e37_79b9_7f4a_7c15;
    z = (z ^ (z >> 30)).wrapping_mul(0xbf58_476d_1ce4_e5b9);
    z = (z ^ (z >> 27)).wrapping_mul(0x94d0_49bb_1331_11eb);
    z ^ (z >> 31)
}

/// Uniform in `[0, 1)`.
pub fn uniform(r: &mut Rand) -> f64 {
    r.random::<f64>()
}

/// Standard normal deviate (Marsaglia's polar method).
pub fn normal(r: &mut Rand) -> f64 {
    loop {
        let u = 2.0 * uniform(r) - 1.0;
        let v = 2.0 * uniform(r) - 1.0;
        let s = u * u + v * v;
        if s > 0.0 && s < 1.0 {
            return u * (-2.0 * s.ln() / s).sqrt();
        }
    }
}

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
