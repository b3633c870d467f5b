//! `fix ID group insert/pack seed S distributiontemplate D ... region R
//! volumefraction_region F | particles_in_region N | mass_in_region M`:
//! fills a region up to a target, once or every N steps.
//!
//! At each insertion step (the step after the fix line, or `start`, then
//! every `insert_every` steps) the fix counts the particles whose centre is
//! in the region and inserts what is missing: `N - n_region` particles, or
//! `(F V - V_region) / v_expect` (resp. `(M - m_region) / m_expect`) rounded
//! down after adding a uniform random number in [0, 1), so the expectation is
//! exact. `V` is the region's volume by LIGGGHTS' Monte Carlo, measured at the first
//! run's set-up ([`insertion::setup_region`]), so the counts are LIGGGHTS'. Particles are
//! placed as described in [`super::insertion`]. The common keywords are parsed by
//! [`super::insertion::parse_common`].
//!
//! Global vector: `f_ID[1]` particles inserted so far, `f_ID[2]` their mass.

use super::insertion::{self, Common, Kw};
use super::{Fix, FixHeader, Hooks};
use crate::error::{InputError, Result};
use crate::random_park::RanPark;
use crate::script::cursor::Seen;
use crate::script::Args;
use crate::world::World;

/// What the region is filled to.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Target {
    /// `volumefraction_region F`
    VolumeFraction(f64),
    /// `particles_in_region N`
    Particles(usize),
    /// `mass_in_region M`
    Mass(f64),
}

/// Fills a region.
pub struct InsertPack {
    c: Common,
    target: Target,
    rng: RanPark,
    /// The region's Monte Carlo volume, once the first run's set-up measured it.
    volume: Option<f64>,
    next: Option<i64>,
    setup_pending: bool,
    announced: bool,
    total: usize,
    total_mass: f64,
}

/// Parse the fix line.
pub fn create(w: &mut World, header: FixHeader, args: &mut Args) -> Result<Box<dyn Fix>> {
    let mut target: Option<(Target, crate::error::Span)> = None;
    let mut dup = None;
    let mut seen = Seen::new();
    let c = insertion::parse_common(
        w,
        header,
        args,
        true,
        "volumefraction_region, particles_in_region, mass_in_region",
        &mut seen,
        |kw, args| {
            let t = match kw {
                "volumefraction_region" => Target::VolumeFraction(args.f64_where(
                    "volumefraction_region",
                    "between 0 and 1 (exclusive)",
                    |v| v > 0.0 && v < 1.0,
                )?),
                "particles_in_region" => Target::Particles(args.positive("particles_in_region")?),
                "mass_in_region" => {
                    Target::Mass(args.f64_where("mass_in_region", "positive", |v| v > 0.0)?)
                }
                _ => return Ok(Kw::Unknown),
            };
            // another target is an error; the same one again keeps its last value (Seen)
            let other = |(prev, _): &(Target, crate::error::Span)| {
                std::mem::discriminant(prev) != std::mem::discriminant(&t)
            };
            if target.as_ref().is_some_and(other) && dup.is_none() {
                dup = Some(args.last().span.clone());
            }
            target = Some((t, args.last().span.clone()));
            Ok(Kw::Taken)
        },
    )?;
    if let Some(span) = dup {
        return Err(InputError::at(
            span,
            "give exactly one of volumefraction_region, particles_in_region and mass_in_region",
        ));
    }
    w.warnings.extend(seen.take_warnings());
    let Some((target, tspan)) = target else {
        return Err(args.error_next(format!(
            "fix {} needs one of volumefraction_region F, particles_in_region N and mass_in_region M",
            c.header.style
        )));
    };
    if let Target::Particles(n) = &target {
        if let Some(msg) = crate::particles::capacity_error(*n) {
            return Err(InputError::at(tspan, msg));
        }
    }
    // a target no packing without overlaps can reach is an error
    let region = w.region(&c.region).expect("checked by parse_common");
    let space = insertion::space(&c, region);
    let wanted = match target {
        Target::VolumeFraction(_) => 0.0,
        Target::Particles(n) => n as f64 * c.dist.volume_expect(),
        Target::Mass(m) => m / c.dist.mass_expect() * c.dist.volume_expect(),
    };
    if c.overlapcheck && wanted >= space {
        let what = if c.all_in {
            format!("the volume of region {}", c.region)
        } else {
            format!(
                "the volume that spheres centred in region {} can fill",
                c.region
            )
        };
        return Err(InputError::at(
            tspan,
            format!(
                "region {} cannot hold the requested particles: they need a volume of {}, more than {what} ({})",
                c.region,
                insertion::fmt_e(wanted),
                insertion::fmt_e(space)
            ),
        ));
    }
    let rng = RanPark::new(c.seed as i32);
    let next = Some(c.start);
    Ok(Box::new(InsertPack {
        c,
        target,
        rng,
        volume: None,
        next,
        setup_pending: false,
        announced: false,
        total: 0,
        total_mass: 0.0,
    }))
}

impl InsertPack {
    /// How many particles this insertion step should add; notes how full the region is
    /// already (`Common::filled`, which sets the batch's tries as LIGGGHTS's `calc_maxtry`).
    fn missing(&mut self, w: &World) -> usize {
        let region = w.region(&self.c.region).expect("region exists");
        let p = &w.particles;
        let four_pi_3 = 4.0 * std::f64::consts::PI / 3.0;
        let (mut n, mut vol, mut mass) = (0usize, 0.0, 0.0);
        for i in 0..p.nlocal {
            if region.contains(p.x[i]) {
                n += 1;
                let r = p.radius[i];
                vol += four_pi_3 * r * r * r;
                mass += p.rmass[i];
            }
        }
        // C's cast: toward zero, negative counts are none
        let count = |x: f64| -> usize { x.max(0.0) as usize };
        let (missing, filled) = match self.target {
            Target::Particles(t) => (t.saturating_sub(n), n as f64 / t as f64),
            Target::VolumeFraction(f) => {
                let v = self.volume.expect("measured at the set-up");
                let n = count((f * v - vol) / self.c.dist.volume_expect() + self.rng.uniform());
                (n, vol / (f * v))
            }
            Target::Mass(m) => (
                count((m - mass) / self.c.dist.mass_expect() + self.rng.uniform()),
                mass / m,
            ),
        };
        self.c.filled = filled.clamp(0.0, 1.0);
        missing
    }
}

impl Fix for InsertPack {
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
            if self.volume.is_none() {
                self.volume = Some(insertion::setup_region(&self.c, w)?);
            }
            if !self.announced {
                self.announced = true;
                w.notes.push(format!(
                    "INFO: Particle insertion {}: inserting every {} steps",
                    self.c.header.id,
                    self.c.every.unwrap_or(0)
                ));
            }
            return Ok(());
        }
        let Some(next) = self.next else {
            return Ok(());
        };
        if w.step < next {
            return Ok(());
        }
        self.next = self.c.every.map(|e| w.step + e);
        insertion::warn_region_outside(&mut self.c, w);
        let n = self.missing(w);
        if insertion::box_changes(w) {
            self.volume = Some(insertion::remeasure_region(&self.c, w)?);
        }
        let totals = (&mut self.total, &mut self.total_mass);
        insertion::insert_counted(&mut self.c, &mut self.rng, w, n, totals)?;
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
        "fix pts1 all particletemplate/sphere 15485863 atom_type 1 density constant 2500 radius constant 0.01
fix pts2 all particletemplate/sphere 15485867 atom_type 1 density constant 2500 radius constant 0.005
fix pdd1 all particledistribution/discrete 15485867 2 pts1 0.5 pts2 0.5
region ins block 0 0.1 0 0.1 0 0.1
"
    );

    fn sim(extra: &str) -> Result<Simulation, crate::InputError> {
        let mut s = Simulation::new(1, Log::capture());
        s.run_script("in.t", &format!("{SETUP}{extra}"))?;
        Ok(s)
    }

    fn no_overlaps(s: &Simulation) {
        let p = &s.world.particles;
        for i in 0..p.nlocal {
            for j in 0..i {
                let d = (0..3)
                    .map(|k| (p.x[i][k] - p.x[j][k]).powi(2))
                    .sum::<f64>()
                    .sqrt();
                assert!(d >= p.radius[i] + p.radius[j] - 1e-15, "{i} {j} overlap");
            }
        }
    }

    #[test]
    fn fills_to_the_volume_fraction_without_overlaps() {
        let s = sim("fix ins all insert/pack seed 32452843 distributiontemplate pdd1 insert_every once overlapcheck yes all_in yes volumefraction_region 0.3 region ins\nrun 1\n").unwrap();
        let p = &s.world.particles;
        let vol: f64 = (0..p.nlocal)
            .map(|i| 4.0 / 3.0 * std::f64::consts::PI * p.radius[i].powi(3))
            .sum();
        // one particle of the largest kind at most off the target
        assert!((vol / 1e-3 - 0.3).abs() < 4.2e-6 / 1e-3, "{}", vol / 1e-3);
        no_overlaps(&s);
        let r = s.world.region("ins").unwrap();
        assert!((0..p.nlocal).all(|i| r.contains_sphere(p.x[i], p.radius[i])));
        // tags 1..n
        let mut tags: Vec<i64> = p.tag[..p.nlocal].to_vec();
        tags.sort();
        assert_eq!(tags, (1..=p.nlocal as i64).collect::<Vec<_>>());
        let log = s.log.captured.as_deref().unwrap();
        assert!(
            log.contains("INFO: Particle insertion ins: inserting every 0 steps"),
            "{log}"
        );
        assert!(
            log.contains(&format!("inserted {} particle templates", p.nlocal)),
            "{log}"
        );
    }

    #[test]
    fn tops_up_and_warns_when_full() {
        let s = sim("fix ins all insert/pack seed 32452843 distributiontemplate pdd1 insert_every 5 particles_in_region 20 region ins\nthermo 1\nrun 12\n").unwrap();
        assert_eq!(s.world.particles.nlocal, 20);
        let s = sim("fix ins all insert/pack seed 32452843 distributiontemplate pdd1 insert_every once maxattempt 5 all_in yes volumefraction_region 0.6 region ins\nrun 1\n").unwrap();
        let log = s.log.captured.as_deref().unwrap();
        assert!(
            log.contains("WARNING: Particle insertion ins: less insertions than requested"),
            "{log}"
        );
        no_overlaps(&s);
    }

    #[test]
    fn a_region_leaving_a_fixed_box_is_warned_about_once() {
        let run = |extra: &str| {
            let mut s = Simulation::new(1, Log::capture());
            let src = format!("boundary f f f\n{SETUP}region out block 0.05 0.15 0 0.1 0 0.1\nfix ins all insert/pack seed 32452843 distributiontemplate pdd1 insert_every 5 particles_in_region 5 region out{extra}\nrun 12\n");
            s.run_script("in.t", &src).unwrap();
            s.log.captured.clone().unwrap()
        };
        let log = run("");
        let n = log.matches("extends outside the simulation box").count();
        assert_eq!(n, 1, "{log}");
        assert!(!run(" warn_region no").contains("extends outside the simulation box"));
    }

    /// Message part ; lines, with `@` before the word the error must point at
    /// (`|` separates lines; the error is on the last).
    const ERRORS: &str = "
        'pddx' is not the ID of a fix particledistribution/discrete (defined: pdd1) ; fix ins all insert/pack seed 5 distributiontemplate @pddx insert_every once region ins volumefraction_region 0.3
        volumefraction_region must be between 0 and 1 ; fix ins all insert/pack seed 5 distributiontemplate pdd1 insert_every once region ins volumefraction_region @1.2
        volumefraction_region must be between 0 and 1 ; fix ins all insert/pack seed 5 distributiontemplate pdd1 insert_every once region ins volumefraction_region @0
        give exactly one of ; fix ins all insert/pack seed 5 distributiontemplate pdd1 insert_every once region ins mass_in_region 1 particles_in_region @3
        needs one of volumefraction_region ; fix ins all insert/pack seed 5 distributiontemplate pdd1 insert_every once region ins @
        unknown fix insert/pack keyword 'foo' ; fix ins all insert/pack seed 5 distributiontemplate pdd1 insert_every once region ins @foo 3
        unknown region ID 'nowhere' ; fix ins all insert/pack seed 5 distributiontemplate pdd1 insert_every once region @nowhere volumefraction_region 0.3
        region ins cannot hold the requested particles ; fix ins all insert/pack seed 5 distributiontemplate pdd1 insert_every once all_in yes region ins particles_in_region @5000
        needs 'insert_every once or N' ; fix ins all insert/pack seed 5 distributiontemplate pdd1 region ins volumefraction_region 0.3 @
        needs 'seed S' ; fix ins all insert/pack distributiontemplate pdd1 insert_every once region ins volumefraction_region 0.3 @
        start (0) must be after the current step ; fix ins all insert/pack seed 5 distributiontemplate pdd1 insert_every once start @0 region ins volumefraction_region 0.3
        unknown vel style 'random' ; fix ins all insert/pack seed 5 distributiontemplate pdd1 insert_every once vel @random 0 0 0 region ins volumefraction_region 0.3
        insert_every must be positive ; fix ins all insert/pack seed 5 distributiontemplate pdd1 insert_every @-3 region ins volumefraction_region 0.3
        region tiny cannot hold ; region tiny block 0 0.02 0 0.02 0 0.02|fix ins all insert/pack seed 5 distributiontemplate pdd1 insert_every once region tiny particles_in_region @300
        with all_in yes no particle of radius 0.01 fits in region tiny ; region tiny block 0 0.015 0 0.1 0 0.1|fix ins all insert/pack seed 5 distributiontemplate pdd1 insert_every once region @tiny all_in yes particles_in_region 3
        region out is unbounded ; region out block 0 0.015 0 0.1 0 0.1 side out|fix ins all insert/pack seed 5 distributiontemplate pdd1 insert_every once region @out particles_in_region 3";

    #[test]
    fn errors_point_at_the_word() {
        for row in ERRORS.lines().filter(|l| !l.trim().is_empty()) {
            let (msg, src) = row.trim().split_once(" ; ").unwrap();
            let last = src.rsplit('|').next().unwrap();
            let col = last.find('@').unwrap() + 1;
            let e = sim(&src.replace('@', "").replace('|', "\n")).err().unwrap();
            assert!(e.message.contains(msg), "{row}: {}", e.message);
            assert_eq!(e.span.unwrap().col, col, "{row}: {}", e.message);
        }
    }
}
