//! `compute ID group coord/atom cutoff [mix yes|no | T1 T2 ...]`: coordination numbers,
//! the number of particles within `cutoff` of each particle of the group, a per-particle
//! vector (one count) or array (one column per type range).
//!
//! As LIGGGHTS 3.8.0 (`ComputeCoordAtom`, measured with the 3.8.0 binary): for a
//! particle `i` of the group, the count of column `m` is the number of particles `j != i`
//! (owned particles and the periodic images of all particles, of any group) with
//!
//! ```text
//! |x_i - x_j|^2 < cutoff^2     and     |x_i - x_j|^2 <= (r_i + r_j + skin)^2
//! lo_m <= type_j <= hi_m
//! ```
//!
//! at the current positions. The second condition is LIGGGHTS's: the compute reads an
//! occasional full neighbor list, which for granular particles holds only the pairs
//! within the sum of the radii plus the neighbor skin, so a cutoff larger than
//! `r_i + r_j + skin` does not count more (measured: the counts of 3.8.0 are those of both
//! conditions at every step, not those of the cutoff alone). Particles outside the group
//! get 0 (but are counted as neighbors of those in it).
//!
//! The arguments after the cutoff are exactly one of: nothing (one count over all
//! types); `mix yes` or `mix no` (one count; `yes` counts only partners of another type
//! than `i`); or one or more type ranges `T` (`n`, `*`, `*n`, `n*`, `m*n`, as for
//! `pair_coeff`), one column each; a single range gives a per-particle vector. The cutoff
//! may not exceed LIGGGHTS's neighbor cutoff, `2 r_max + skin` (`r_max` the largest radius
//! of the owned particles and of the defined particle templates, inserted or not, as
//! LIGGGHTS counts them), checked when the counts are evaluated.

use super::{Compute, ComputeHeader};
use crate::error::{InputError, Result};
use crate::neighbor::bins::Bins;
use crate::particles::Particles;
use crate::script::lexer::Word;
use crate::script::Args;
use crate::simulation::Simulation;
use std::ops::Range;

/// Coordination numbers.
pub struct CoordAtom {
    header: ComputeHeader,
    cutoff: f64,
    /// `mix yes`: only partners of another type count.
    mix: bool,
    /// The inclusive type range of each column.
    ranges: Vec<(usize, usize)>,
    /// Whether the values are a per-particle vector (`c_ID`) rather than an array.
    vector: bool,
}

/// `compute ID group coord/atom cutoff [mix yes|no | T1 T2 ...]`.
pub fn create(
    sim: &mut Simulation,
    header: ComputeHeader,
    args: &mut Args,
) -> Result<Box<dyn Compute>> {
    let cutoff = args.f64_where("coord/atom cutoff", "a positive number", |c| {
        c > 0.0 && c.is_finite()
    })?;
    let ntypes = sim.world.domain.ntypes.max(1);
    let mut mix = false;
    let mut ranges = Vec::new();
    if args.peek_str() == Some("mix") {
        args.word("mix")?;
        mix = args.yes_no("mix")?;
        if let Some(w) = args.peek() {
            return Err(InputError::at(
                w.span.clone(),
                format!(
                    "unexpected extra argument '{}': compute coord/atom takes either mix yes|no or type ranges, not both (as LIGGGHTS 3.8.0)",
                    w.text
                ),
            ));
        }
    }
    while !args.is_done() {
        let w = args.word("atom type range")?;
        ranges.push(type_range(w, ntypes)?);
    }
    if ranges.is_empty() {
        ranges.push((1, ntypes));
    }
    let vector = ranges.len() == 1;
    Ok(Box::new(CoordAtom {
        header,
        cutoff,
        mix,
        ranges,
        vector,
    }))
}

/// A type range `n`, `*`, `*n`, `n*` or `m*n` of types 1 to `ntypes` (LAMMPS's
/// `force->bounds`), inclusive.
fn type_range(w: &Word, ntypes: usize) -> Result<(usize, usize)> {
    let bad = || {
        InputError::at(
            w.span.clone(),
            format!(
                "expected an atom type range (n, *, *n, n* or m*n) for compute coord/atom, found '{}'",
                w.text
            ),
        )
    };
    let number = |s: &str, default: usize| -> Result<usize> {
        if s.is_empty() {
            return Ok(default);
        }
        s.parse::<usize>().map_err(|_| bad())
    };
    let (lo, hi) = match w.text.split_once('*') {
        None => {
            let t = number(&w.text, 0)?;
            (t, t)
        }
        Some((a, b)) => (number(a, 1)?, number(b, ntypes)?),
    };
    if lo < 1 || hi > ntypes {
        return Err(InputError::at(
            w.span.clone(),
            format!(
                "atom type range '{}' is out of bounds: the box has {ntypes} atom type(s)",
                w.text
            ),
        ));
    }
    if lo > hi {
        return Err(InputError::at(
            w.span.clone(),
            format!(
                "empty atom type range '{}': its first type is above its last",
                w.text
            ),
        ));
    }
    Ok((lo, hi))
}

impl CoordAtom {
    /// The counts of every owned particle, `ranges.len()` per particle.
    fn counts(&self, sim: &Simulation) -> std::result::Result<Vec<f64>, String> {
        let w = &sim.world;
        let who = || format!("compute {} (coord/atom)", self.header.id);
        if w.pair.is_none() {
            return Err(format!(
                "{} needs a pair style (pair_style gran ...), as in LIGGGHTS",
                who()
            ));
        }
        let p = &w.particles;
        let skin = w.neighbor.settings.skin;
        // LIGGGHTS's neighbor cutoff counts the radii every defined particle template can
        // give, inserted or not
        let r_max = w
            .insertion
            .templates
            .iter()
            .map(|t| t.r_max())
            .fold(p.max_radius(), f64::max);
        let reach = 2.0 * r_max + skin;
        if p.nlocal > 0 && self.cutoff > reach {
            return Err(format!(
                "{}: the cutoff {} is longer than the neighbor cutoff {reach} (twice the largest radius plus the skin), as LIGGGHTS refuses it",
                who(),
                self.cutoff
            ));
        }
        let ncol = self.ranges.len();
        let mut out = vec![0.0; p.nlocal * ncol];
        if p.nlocal == 0 {
            return Ok(out);
        }
        let mut bins = Bins::default();
        bins.setup(p, self.cutoff);
        let members = bins.members();
        let cutsq = self.cutoff * self.cutoff;
        let mut runs: [Range<usize>; 9] = Default::default();
        for i in 0..p.nlocal {
            if p.mask[i] & self.header.group == 0 {
                continue;
            }
            let row = &mut out[i * ncol..(i + 1) * ncol];
            let used = bins.stencil_runs(&p.x[i], &mut runs);
            for run in &runs[..used] {
                for &j in &members[run.clone()] {
                    let j = j as usize;
                    if j != i && self.counts_pair(p, i, j, cutsq, skin) {
                        self.add(p.kind[j], p.kind[i], row);
                    }
                }
            }
        }
        Ok(out)
    }

    /// Whether `j` is within the cutoff of `i` and in LIGGGHTS's granular neighbor list.
    #[inline]
    fn counts_pair(&self, p: &Particles, i: usize, j: usize, cutsq: f64, skin: f64) -> bool {
        let (a, b) = (p.x[i], p.x[j]);
        let d = [a[0] - b[0], a[1] - b[1], a[2] - b[2]];
        let rsq = d[0] * d[0] + d[1] * d[1] + d[2] * d[2];
        let reach = p.radius[i] + p.radius[j] + skin;
        rsq < cutsq && rsq <= reach * reach
    }

    /// Count a partner of type `tj` (of a particle of type `ti`) in the columns of `row`.
    #[inline]
    fn add(&self, tj: usize, ti: usize, row: &mut [f64]) {
        if self.mix && tj == ti {
            return;
        }
        for (c, &(lo, hi)) in row.iter_mut().zip(&self.ranges) {
            if (lo..=hi).contains(&tj) {
                *c += 1.0;
            }
        }
    }
}

impl Compute for CoordAtom {
    fn header(&self) -> &ComputeHeader {
        &self.header
    }
    fn per_particle(
        &self,
        sim: &Simulation,
        col: usize,
    ) -> Option<std::result::Result<Vec<f64>, String>> {
        let ncol = self.ranges.len();
        let k = match (self.vector, col) {
            (true, 0) => 0,
            (false, c) if (1..=ncol).contains(&c) => c - 1,
            _ => return None,
        };
        Some(
            self.counts(sim)
                .map(|all| all.iter().skip(k).step_by(ncol).copied().collect()),
        )
    }
}
