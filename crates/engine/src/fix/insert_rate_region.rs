//! `fix ID group insert/rate/region seed S distributiontemplate D
//! nparticles N|INF | mass M|INF  particlerate R | massrate R
//! insert_every E ... region R`: inserts particles into a region at a rate.
//!
//! Every `insert_every` steps from the step after the fix line (or `start`)
//! the fix inserts `floor(R E dt + u)` particles, `u` uniform in [0, 1), so
//! the mean rate is exact (`massrate` is turned into a particle rate with the
//! distribution's expected mass), until `nparticles` (or `mass / m_expect`,
//! rounded) have been inserted; the last batch is what is left. Placement as
//! in [`super::insertion`]; the common keywords as there.
//!
//! Global vector: `f_ID[1]` particles inserted so far, `f_ID[2]` their mass.

use super::insertion::{self, Amount, Common, Kw, Rate, RateKeywords};
use super::{Fix, FixHeader, Hooks};
use crate::error::{InputError, Result, Span};
use crate::random_park::RanPark;
use crate::script::cursor::Seen;
use crate::script::Args;
use crate::world::World;

/// Inserts at a rate.
pub struct InsertRateRegion {
    c: Common,
    rng: RanPark,
    /// Whether the first run's set-up measured the region (LIGGGHTS draws its Monte
    /// Carlo volume though the rate does not need it).
    measured: bool,
    /// [`InsertRateRegion::per_insertion`] once the first set-up fixed it.
    per: Option<f64>,
    /// Particles to insert in all (`None`: no end).
    ntotal: Option<usize>,
    rate: Rate,
    rate_span: Span,
    next: Option<i64>,
    setup_pending: bool,
    announced: bool,
    total: usize,
    total_mass: f64,
}

/// Parse the fix line.
pub fn create(w: &mut World, header: FixHeader, args: &mut Args) -> Result<Box<dyn Fix>> {
    let mut counts = RateKeywords::default();
    let mut seen = Seen::new();
    let c = insertion::parse_common(
        w,
        header,
        args,
        false,
        "nparticles, mass, particlerate, massrate",
        &mut seen,
        |kw, args| {
            match kw {
                _ if counts.parse(kw, args)? => {}
                _ => return Ok(Kw::Unknown),
            }
            Ok(Kw::Taken)
        },
    )?;
    counts.check_pairs()?;
    let RateKeywords { amount, rate, .. } = counts;
    w.warnings.extend(seen.take_warnings());
    let style = c.header.style.clone();
    let amount = amount.ok_or_else(|| {
        args.error_next(format!(
            "fix {style} needs 'nparticles N' (or INF) or 'mass M' (or INF)"
        ))
    })?;
    let (rate, rate_span) = rate.ok_or_else(|| {
        args.error_next(format!(
            "fix {style} needs 'particlerate R' or 'massrate R'"
        ))
    })?;
    let ntotal = match amount {
        Amount::Particles(n) => n,
        Amount::Mass(m) => m.map(|m| (m / c.dist.mass_expect()) as usize),
    };
    let rng = RanPark::new(c.seed as i32);
    let next = Some(c.start);
    let f = InsertRateRegion {
        c,
        rng,
        measured: false,
        per: None,
        ntotal,
        rate,
        rate_span,
        next,
        setup_pending: false,
        announced: false,
        total: 0,
        total_mass: 0.0,
    };
    f.check_capacity(w)?;
    Ok(Box::new(f))
}

impl InsertRateRegion {
    /// Particles per second.
    fn particle_rate(&self) -> f64 {
        match self.rate {
            Rate::Particles(r) => r,
            Rate::Mass(m) => m / self.c.dist.mass_expect(),
        }
    }

    /// Particles per insertion (a real number).
    /// Particles per insertion: `rate * (every * dt)`, fixed at the first run's set-up as
    /// LIGGGHTS fixes it (a later `timestep` does not change it).
    fn per_insertion(&self, w: &World) -> f64 {
        self.per
            .unwrap_or_else(|| self.particle_rate() * (self.every() as f64 * w.dt))
    }

    fn every(&self) -> i64 {
        self.c.every.unwrap_or(1)
    }

    /// One batch that cannot fit in the region at all is an error.
    fn check_capacity(&self, w: &World) -> Result<()> {
        let region = w.region(&self.c.region).expect("checked");
        let space = insertion::space(&self.c, region);
        let per = self.per_insertion(w).ceil();
        let per = self.ntotal.map_or(per, |n| per.min(n as f64));
        let wanted = per * self.c.dist.volume_expect();
        if self.c.overlapcheck && wanted >= space {
            let what = if self.c.all_in {
                "the region's"
            } else {
                "what spheres centred in the region can fill,"
            };
            return Err(InputError::at(
                self.rate_span.clone(),
                format!(
                    "region {} cannot hold one batch: {per} particles every {} steps need a volume of {}, more than {what} {}",
                    self.c.region,
                    self.every(),
                    insertion::fmt_e(wanted),
                    insertion::fmt_e(space)
                ),
            ));
        }
        if let Some(msg) = crate::particles::capacity_error(per.min(usize::MAX as f64) as usize) {
            return Err(InputError::at(
                self.rate_span.clone(),
                format!("one batch of {per} particles: {msg}"),
            ));
        }
        Ok(())
    }

    fn announce(&self, w: &World) -> Vec<String> {
        let per = self.per_insertion(w);
        let prate = self.particle_rate();
        let m = self.c.dist.mass_expect();
        let mut out = vec![format!(
            "INFO: Particle insertion {}: {} particles every {} steps - particle rate {}  (mass rate {})",
            self.c.header.id,
            insertion::fmt_f(per),
            self.every(),
            insertion::fmt_f(prate),
            insertion::fmt_e(prate * m)
        )];
        if let Some(n) = self.ntotal {
            // as LIGGGHTS counts it: whole batches of the mean size
            let batches = if per > 0.0 {
                (n as f64 / per).floor() as i64
            } else {
                0
            };
            out.push(format!(
                "      {n} particles (mass {}) within {} steps",
                insertion::fmt_e(n as f64 * m),
                batches * self.every()
            ));
        }
        out
    }
}

impl Fix for InsertRateRegion {
    fn header(&self) -> &FixHeader {
        &self.c.header
    }
    fn hooks(&self) -> Hooks {
        Hooks::PRE_EXCHANGE
    }
    fn init(&mut self, w: &mut World) -> Result<()> {
        insertion::check_types(&self.c, w)?;
        if self.next.is_some() {
            let c = &self.c;
            insertion::check_before_run(&c.dist, &w.insertion, &c.header.id, &c.span)?;
        }
        self.check_capacity(w)?;
        self.setup_pending = true;
        Ok(())
    }
    fn pre_exchange_keeps_particles(&self, w: &World) -> bool {
        // inserts only at the steps of its schedule, not in the set-up's call
        self.setup_pending || self.next.is_none_or(|next| w.step < next)
    }
    fn pre_exchange(&mut self, w: &mut World) -> Result<()> {
        if self.setup_pending {
            self.setup_pending = false;
            if !self.measured {
                self.measured = true;
                insertion::setup_region(&self.c, w)?;
                self.per = Some(self.per_insertion(w));
            }
            if !self.announced {
                self.announced = true;
                let lines = self.announce(w);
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
        self.next = Some(w.step + self.every());
        insertion::warn_region_outside(&mut self.c, w);
        let per = self.per_insertion(w);
        let mut n = (per + self.rng.uniform()) as usize;
        if let Some(t) = self.ntotal {
            let left = t.saturating_sub(self.total);
            if n >= left {
                // the last batch: LIGGGHTS distributes it exactly from then on
                n = left;
                self.c.exact = true;
            }
        }
        if insertion::box_changes(w) {
            insertion::remeasure_region(&self.c, w)?;
        }
        if n == 0 {
            w.warnings.push(format!(
                "Particle insertion {}: inserting no particle at step {} ({} expected per insertion): check the insertion settings",
                self.c.header.id,
                w.step,
                insertion::fmt_f(per)
            ));
        }
        let totals = (&mut self.total, &mut self.total_mass);
        insertion::insert_counted(&mut self.c, &mut self.rng, w, n, totals)?;
        if self.ntotal.is_some_and(|t| self.total >= t) {
            self.next = None;
        }
        Ok(())
    }
    fn vector(&self, _w: &World, index: usize) -> Option<f64> {
        insertion::totals_vector(self.total, self.total_mass, index)
    }
    fn timestep_reset(&mut self, _w: &mut World, old: i64, new: i64) {
        // as LIGGGHTS: the next insertion moves with the step
        self.next = self.next.map(|s| s + (new - old));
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
}

#[cfg(test)]
mod tests {
    use crate::output::Log;
    use crate::Simulation;

    const SETUP: &str = concat!(
        crate::fix::insertion::TEST_BOX!(),
        "fix pts1 all particletemplate/sphere 15485863 atom_type 1 density constant 2500 radius constant 0.005
fix pdd1 all particledistribution/discrete 15485867 1 pts1 1.0
region ins block 0 0.1 0 0.1 0.05 0.1
fix integr all nve/sphere
"
    );

    fn sim(extra: &str) -> Result<Simulation, crate::InputError> {
        let mut s = Simulation::new(1, Log::capture());
        s.run_script("in.t", &format!("{SETUP}{extra}"))?;
        Ok(s)
    }

    #[test]
    fn inserts_at_the_rate_until_the_total() {
        let s = sim("fix ins all insert/rate/region seed 32452843 distributiontemplate pdd1 nparticles 105 particlerate 12345 insert_every 100 overlapcheck yes all_in yes vel constant 0 0 -1 region ins\nthermo 100\nrun 1500\n").unwrap();
        assert_eq!(s.world.particles.nlocal, 105);
        let log = s.log.captured.as_deref().unwrap();
        // the LIGGGHTS announcement
        assert!(log.contains("INFO: Particle insertion ins: 12.345000 particles every 100 steps - particle rate 12345.000000  (mass rate 1.615957e+01)"), "{log}");
        assert!(
            log.contains("      105 particles (mass 1.374447e-01) within 800 steps"),
            "{log}"
        );
        // 12 or 13 per batch, the last one the rest
        let batches: Vec<usize> = log
            .lines()
            .filter_map(|l| l.strip_prefix("INFO: Particle insertion ins: inserted "))
            .map(|l| l.split(' ').next().unwrap().parse().unwrap())
            .collect();
        assert_eq!(batches.len(), 9, "{log}");
        assert!(
            batches[..8].iter().all(|&b| b == 12 || b == 13),
            "{batches:?}"
        );
        assert_eq!(batches.iter().sum::<usize>(), 105);
    }

    /// Message part ; the line, with `@` before the word the error must point at.
    const ERRORS: &str = "
        needs 'nparticles N' ; fix ins all insert/rate/region seed 5 distributiontemplate pdd1 particlerate 10 insert_every 100 region ins @
        needs 'particlerate R' ; fix ins all insert/rate/region seed 5 distributiontemplate pdd1 nparticles 10 insert_every 100 region ins @
        expected an integer for insert_every (a number of steps) ; fix ins all insert/rate/region seed 5 distributiontemplate pdd1 nparticles 10 particlerate 10 insert_every @once region ins
        give only one of nparticles and mass ; fix ins all insert/rate/region seed 5 distributiontemplate pdd1 nparticles 10 mass @1 particlerate 10 insert_every 100 region ins
        region ins cannot hold one batch ; fix ins all insert/rate/region seed 5 distributiontemplate pdd1 nparticles INF particlerate @1e9 insert_every 100 all_in yes region ins";

    #[test]
    fn errors_point_at_the_word() {
        for row in ERRORS.lines().filter(|l| !l.trim().is_empty()) {
            let (msg, src) = row.trim().split_once(" ; ").unwrap();
            let col = src.find('@').unwrap() + 1;
            let e = sim(&src.replace('@', "")).err().unwrap();
            assert!(e.message.contains(msg), "{row}: {}", e.message);
            assert_eq!(e.span.unwrap().col, col, "{row}: {}", e.message);
        }
    }
}
