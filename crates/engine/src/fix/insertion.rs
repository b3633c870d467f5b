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

use crate::error::{InputError, Result, Span};
use crate::fix::FixHeader;
use crate::output::cformat::{format_one, Arg};
use crate::particles::NewParticle;
use crate::script::Args;
use crate::world::World;
use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;
use std::collections::HashMap;
use std::f64::consts::PI;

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

/// How a template's radius is drawn.
#[derive(Clone, Debug, PartialEq)]
pub enum RadiusDist {
    /// Always this radius.
    Constant(f64),
    /// Normal with mean `mu` and standard deviation `sigma`, cut at
    /// `mu ± 3 sigma` (and `mu - 3 sigma > 0` is required).
    Gaussian {
        /// Mean radius.
        mu: f64,
        /// Standard deviation of the radius.
        sigma: f64,
    },
    /// Log-normal whose (uncut) mean is `mu` and standard deviation `sigma`:
    /// `ln r` is normal with `s² = ln(1 + (sigma/mu)²)` and mean `ln mu - s²/2`,
    /// cut at ± 3 s.
    Lognormal {
        /// Mean radius.
        mu: f64,
        /// Standard deviation of the radius.
        sigma: f64,
    },
}

impl RadiusDist {
    /// Radius for a standard normal deviate `z` (|z| <= 3).
    fn at(&self, z: f64) -> f64 {
        match *self {
            RadiusDist::Constant(r) => r,
            RadiusDist::Gaussian { mu, sigma } => mu + sigma * z,
            RadiusDist::Lognormal { mu, sigma } => {
                let s2 = (1.0 + (sigma / mu).powi(2)).ln();
                (mu.ln() - 0.5 * s2 + s2.sqrt() * z).exp()
            }
        }
    }

    /// Smallest radius it can give.
    pub fn min(&self) -> f64 {
        self.at(-CUT_SIGMAS)
    }

    /// Largest radius it can give.
    pub fn max(&self) -> f64 {
        self.at(CUT_SIGMAS)
    }

    /// One radius.
    pub fn sample(&self, r: &mut Rand) -> f64 {
        if let RadiusDist::Constant(v) = *self {
            return v;
        }
        loop {
            let z = normal(r);
            if z.abs() <= CUT_SIGMAS {
                return self.at(z);
            }
        }
    }

    /// Expectation of `r^k` under the cut distribution.
    pub fn moment(&self, k: i32) -> f64 {
        if let RadiusDist::Constant(v) = *self {
            return v.powi(k);
        }
        // Simpson's rule over z in [-3, 3] with the normal weight.
        let n = 2000;
        let h = 2.0 * CUT_SIGMAS / n as f64;
        let (mut num, mut den) = (0.0, 0.0);
        for i in 0..=n {
            let z = -CUT_SIGMAS + i as f64 * h;
            let c = if i == 0 || i == n {
                1.0
            } else if i % 2 == 1 {
                4.0
            } else {
                2.0
            };
            let wgt = c * (-0.5 * z * z).exp();
            num += wgt * self.at(z).powi(k);
            den += wgt;
        }
        num / den
    }
}

/// A particle template (`fix particletemplate/sphere`).
#[derive(Clone, Debug)]
pub struct Template {
    /// Fix ID.
    pub id: String,
    /// Group bit of the fix (inserted particles join it).
    pub group: u32,
    /// Its seed.
    pub seed: u64,
    /// Atom type.
    pub atom_type: usize,
    /// Density.
    pub density: f64,
    /// Radius distribution.
    pub radius: RadiusDist,
    /// `relative yes` (kept for other commands; insertion ignores it).
    pub relative: bool,
    /// Draws the radii.
    pub rng: Rand,
}

impl Template {
    /// Expected particle volume.
    pub fn volume_expect(&self) -> f64 {
        4.0 / 3.0 * PI * self.radius.moment(3)
    }

    /// Expected particle mass.
    pub fn mass_expect(&self) -> f64 {
        // as sphere_mass does it for a constant radius
        match self.radius {
            RadiusDist::Constant(r) => crate::particles::sphere_mass(r, self.density),
            _ => self.density * self.volume_expect(),
        }
    }

    /// Largest radius it can give (the bounding radius).
    pub fn r_max(&self) -> f64 {
        self.radius.max()
    }
}

/// One template of a distribution with its weights.
#[derive(Clone, Debug)]
pub struct Component {
    /// The template (a private copy).
    pub template: Template,
    /// Fraction of the mass (sums to 1).
    pub mass_frac: f64,
    /// Fraction of the number of particles (sums to 1).
    pub number_frac: f64,
}

/// A discrete distribution of templates (`fix particledistribution/discrete`).
#[derive(Clone, Debug)]
pub struct Distribution {
    /// Fix ID.
    pub id: String,
    /// Group bit of the fix (inserted particles join it).
    pub group: u32,
    /// Its seed.
    pub seed: u64,
    /// Templates and weights.
    pub components: Vec<Component>,
    /// Picks templates.
    pub rng: Rand,
}

/// A particle drawn from a distribution, to be placed.
#[derive(Clone, Debug, PartialEq)]
pub struct Drawn {
    /// Index of the component it came from.
    pub component: usize,
    /// Radius.
    pub radius: f64,
    /// Density.
    pub density: f64,
    /// Atom type.
    pub atom_type: usize,
    /// Group bits (template's and distribution's).
    pub groups: u32,
}

impl Distribution {
    /// Expected particle volume.
    pub fn volume_expect(&self) -> f64 {
        self.components
            .iter()
            .map(|c| c.number_frac * c.template.volume_expect())
            .sum()
    }

    /// Expected particle mass.
    pub fn mass_expect(&self) -> f64 {
        self.components
            .iter()
            .map(|c| c.number_frac * c.template.mass_expect())
            .sum()
    }

    /// Largest radius any template can give.
    pub fn r_max(&self) -> f64 {
        self.components
            .iter()
            .map(|c| c.template.r_max())
            .fold(0.0, f64::max)
    }

    /// A copy for an insert fix: every generator re-seeded from `owner_seed`.
    pub fn copy_for(&self, owner_seed: u64) -> Distribution {
        let mut d = self.clone();
        d.rng = rng(mix(owner_seed, d.seed), 1);
        for (k, c) in d.components.iter_mut().enumerate() {
            c.template.rng = rng(mix(owner_seed, c.template.seed), 2 + k as u64);
        }
        d
    }

    /// How many particles of each component a batch of `n` gets. `exact`:
    /// `floor(n p_i)` each, and the remainder spread by systematic sampling
    /// over the fractional parts (so the expectation is exactly `n p_i` and
    /// the total is `n`); otherwise each particle picks its template alone.
    pub fn counts(&mut self, n: usize, exact: bool) -> Vec<usize> {
        let k = self.components.len();
        let mut counts = vec![0usize; k];
        if exact {
            let mut fracs = Vec::with_capacity(k);
            for (i, c) in self.components.iter().enumerate() {
                let x = n as f64 * c.number_frac;
                counts[i] = x.floor() as usize;
                fracs.push(x - x.floor());
            }
            let rest = n.saturating_sub(counts.iter().sum());
            if rest > 0 {
                let total: f64 = fracs.iter().sum();
                // systematic sampling: points u, u+1, ... on the cumulative sums
                let scale = rest as f64 / total.max(f64::MIN_POSITIVE);
                let u = uniform(&mut self.rng);
                let mut cum = 0.0;
                let mut next = u;
                let mut given = 0;
                for (i, f) in fracs.iter().enumerate() {
                    cum += f * scale;
                    while given < rest && next < cum {
                        counts[i] += 1;
                        given += 1;
                        next += 1.0;
                    }
                }
                // round-off: whatever is left goes to the largest fractions
                while given < rest {
                    let i = (0..k)
                        .max_by(|&a, &b| fracs[a].total_cmp(&fracs[b]))
                        .unwrap_or(0);
                    counts[i] += 1;
                    fracs[i] = -1.0;
                    given += 1;
                }
            }
        } else {
            for _ in 0..n {
                let u = uniform(&mut self.rng);
                let mut cum = 0.0;
                let mut pick = k - 1;
                for (i, c) in self.components.iter().enumerate() {
                    cum += c.number_frac;
                    if u < cum {
                        pick = i;
                        break;
                    }
                }
                counts[pick] += 1;
            }
        }
        counts
    }

    /// Draw a batch of `n` particles, largest first.
    pub fn draw(&mut self, n: usize, exact: bool) -> Vec<Drawn> {
        let counts = self.counts(n, exact);
        let group = self.group;
        let mut out = Vec::with_capacity(n);
        for (i, (c, &m)) in self.components.iter_mut().zip(&counts).enumerate() {
            let t = &mut c.template;
            for _ in 0..m {
                let radius = t.radius.sample(&mut t.rng);
                out.push(Drawn {
                    component: i,
                    radius,
                    density: t.density,
                    atom_type: t.atom_type,
                    groups: t.group | group,
                });
            }
        }
        // largest first; equal radii keep the component order (stable sort)
        out.sort_by(|a, b| b.radius.total_cmp(&a.radius));
        out
    }
}

/// Templates and distributions by fix ID (a field of the world).
#[derive(Clone, Debug, Default)]
pub struct Registry {
    /// `fix particletemplate/sphere` definitions.
    pub templates: Vec<Template>,
    /// `fix particledistribution/discrete` definitions.
    pub distributions: Vec<Distribution>,
}

impl Registry {
    /// A template by fix ID.
    pub fn template(&self, id: &str) -> Option<&Template> {
        self.templates.iter().find(|t| t.id == id)
    }

    /// A distribution by fix ID.
    pub fn distribution(&self, id: &str) -> Option<&Distribution> {
        self.distributions.iter().find(|d| d.id == id)
    }

    /// Define or replace a template.
    pub fn put_template(&mut self, t: Template) {
        self.templates.retain(|o| o.id != t.id);
        self.templates.push(t);
    }

    /// Define or replace a distribution.
    pub fn put_distribution(&mut self, d: Distribution) {
        self.distributions.retain(|o| o.id != d.id);
        self.distributions.push(d);
    }

    /// Forget what fix `id` defined (on `unfix`).
    pub fn remove(&mut self, id: &str) {
        self.templates.retain(|t| t.id != id);
        self.distributions.retain(|d| d.id != id);
    }
}

/// A random seed: a positive integer.
pub fn seed(args: &mut Args, what: &str) -> Result<u64> {
    let v = args.i64(what)?;
    if v <= 0 {
        return Err(args.error_last(format!("{what} must be a positive integer, found {v}")));
    }
    Ok(v as u64)
}

/// Initial velocity of inserted particles.
#[derive(Clone, Debug, PartialEq)]
pub enum Velocity {
    /// `vel constant VX VY VZ`
    Constant([f64; 3]),
    /// `vel uniform VX VY VZ DVX DVY DVZ`: `v ± dv`, uniform.
    Uniform([f64; 3], [f64; 3]),
    /// `vel gaussian VX VY VZ SX SY SZ`: normal with mean `v`, deviation `s`.
    Gaussian([f64; 3], [f64; 3]),
}

impl Velocity {
    fn sample(&self, r: &mut Rand) -> [f64; 3] {
        match self {
            Velocity::Constant(v) => *v,
            Velocity::Uniform(v, dv) => [0, 1, 2].map(|k| v[k] + dv[k] * (2.0 * uniform(r) - 1.0)),
            Velocity::Gaussian(v, s) => [0, 1, 2].map(|k| v[k] + s[k] * normal(r)),
        }
    }
}

/// Settings common to the insert fixes.
#[derive(Clone, Debug)]
pub struct Common {
    /// The fix header.
    pub header: FixHeader,
    /// `seed`.
    pub seed: u64,
    /// The fix's copy of its distribution.
    pub dist: Distribution,
    /// `maxattempt` (default 50).
    pub maxattempt: usize,
    /// `insert_every`: `None` for `once`.
    pub every: Option<i64>,
    /// `start`: first insertion step (default: the step after the fix line).
    pub start: i64,
    /// `overlapcheck` (default yes).
    pub overlapcheck: bool,
    /// `all_in` (default no).
    pub all_in: bool,
    /// `random_distribute exact` (default) or `uncorrelated`.
    pub exact: bool,
    /// `vel` (default constant 0 0 0).
    pub vel: Velocity,
    /// `omega constant` (default 0 0 0).
    pub omega: [f64; 3],
    /// `set_property NAME VALUE` pairs, with the span of NAME.
    pub set_property: Vec<(String, f64, Span)>,
    /// `region` ID.
    pub region: String,
    /// `verbose` (default yes): print each insertion.
    pub verbose: bool,
    /// `check_dist_from_subdomain_border` (default yes).
    pub check_border: bool,
    /// Span of the style word (for errors at run time).
    pub span: Span,
}

/// What the style-specific keyword reader says about a keyword.
pub enum Kw {
    /// Read (with its values).
    Taken,
    /// Not a keyword of the style.
    Unknown,
}

const COMMON_KEYWORDS: &str = "seed, distributiontemplate, maxattempt, insert_every, start, overlapcheck, all_in, random_distribute, vel, omega, set_property, region, verbose, check_dist_from_subdomain_border, ntry_mc, compress_tags, orientation";

fn xyz(args: &mut Args, what: &str) -> Result<[f64; 3]> {
    let mut v = [0.0; 3];
    for (k, d) in ["x", "y", "z"].iter().enumerate() {
        v[k] = args.f64(&format!("{what} {d}"))?;
    }
    Ok(v)
}

/// Read the words of an insert fix: the common keywords here, the style's
/// own through `style_kw` (which gets the keyword just read), in any order.
/// `insert_every` may be `once` only when `once_ok`.
pub fn parse_common(
    w: &World,
    header: FixHeader,
    args: &mut Args,
    once_ok: bool,
    style_keywords: &str,
    mut style_kw: impl FnMut(&str, &mut Args) -> Result<Kw>,
) -> Result<Common> {
    let span = args.last().span.clone();
    let style = header.style.clone();
    let mut seed_v = None;
    let mut dist_id: Option<&crate::script::Word> = None;
    let mut every = None;
    let mut every_given = false;
    let mut c = Common {
        header,
        seed: 0,
        dist: Distribution {
            id: String::new(),
            group: 0,
            seed: 0,
            components: Vec::new(),
            rng: rng(0, 0),
        },
        maxattempt: 50,
        every: None,
        start: w.step + 1,
        overlapcheck: true,
        all_in: false,
        exact: true,
        vel: Velocity::Constant([0.0; 3]),
        omega: [0.0; 3],
        set_property: Vec::new(),
        region: String::new(),
        verbose: true,
        check_border: true,
        span,
    };
    let mut region_word = None;
    while let Some(word) = args.peek() {
        let kw = args.word("keyword")?.text.as_str();
        match kw {
            "seed" => seed_v = Some(seed(args, "seed")?),
            "distributiontemplate" => {
                dist_id = Some(args.word("distributiontemplate ID")?);
            }
            "maxattempt" => c.maxattempt = args.positive("maxattempt")?,
            "insert_every" => {
                every_given = true;
                if args.peek_str() == Some("once") && once_ok {
                    args.word("insert_every")?;
                    every = None;
                } else {
                    let what = if once_ok {
                        "insert_every (once or a number of steps)"
                    } else {
                        "insert_every (a number of steps)"
                    };
                    let v = args.i64(what)?;
                    // LIGGGHTS takes 0 as once for insert/pack
                    if v == 0 && once_ok {
                        every = None;
                    } else if v <= 0 {
                        return Err(args.error_last(format!("insert_every must be positive, found {v}")));
                    } else {
                        every = Some(v);
                    }
                }
            }
            "start" => {
                let v = args.i64("start step")?;
                if v <= w.step {
                    return Err(args.error_last(format!(
                        "start ({v}) must be after the current step ({})",
                        w.step
                    )));
                }
                c.start = v;
            }
            "overlapcheck" => c.overlapcheck = args.yes_no("overlapcheck")?,
            "all_in" => c.all_in = args.yes_no("all_in")?,
            "random_distribute" => {
                c.exact = args.choice("random_distribute", &["exact", "uncorrelated"])? == "exact"
            }
            "verbose" => c.verbose = args.yes_no("verbose")?,
            "check_dist_from_subdomain_border" => {
                c.check_border = args.yes_no("check_dist_from_subdomain_border")?
            }
            "ntry_mc" => {
                // region volumes are exact here; the Monte Carlo count is not needed
                args.positive("ntry_mc")?;
            }
            "compress_tags" => {
                if args.yes_no("compress_tags")? {
                    return Err(args.error_last("compress_tags yes is not supported yet by granroast"));
                }
            }
            "orientation" => {
                // spheres have no orientation
                let o = args.choice("orientation", &["random", "template", "constant"])?;
                if o == "constant" {
                    for q in 1..=4 {
                        args.f64(&format!("orientation quaternion component {q}"))?;
                    }
                }
            }
            "vel" => {
                let style = args.choice("vel style", &["constant", "uniform", "gaussian"])?;
                let v = xyz(args, "vel")?;
                c.vel = match style {
                    "constant" => Velocity::Constant(v),
                    s => {
                        let what = if s == "uniform" { "vel amplitude" } else { "vel deviation" };
                        let dv = xyz(args, what)?;
                        if dv.iter().any(|&x| x < 0.0) {
                            return Err(args.error_last(format!("{what}s must not be negative")));
                        }
                        if s == "uniform" {
                            Velocity::Uniform(v, dv)
                        } else {
                            Velocity::Gaussian(v, dv)
                        }
                    }
                };
            }
            "omega" => {
                args.choice("omega style", &["constant"])?;
                c.omega = xyz(args, "omega")?;
            }
            "set_property" => {
                let name = args.word("set_property name (a per-particle property such as Temp)")?;
                let v = args.f64(&format!("value of {}", name.text))?;
                if let Some(msg) =
                    crate::commands::particle_cmds::property_range_error(&name.text, v)
                {
                    return Err(args.error_last(format!("set_property: {msg}")));
                }
                c.set_property.push((name.text.clone(), v, name.span.clone()));
            }
            "region" => {
                let r = args.word("region ID")?;
                if w.region(&r.text).is_none() {
                    return Err(InputError::at(
                        r.span.clone(),
                        format!("unknown region ID '{}'", r.text),
                    ));
                }
                c.region = r.text.clone();
                region_word = Some(r);
            }
            other => match style_kw(other, args)? {
                Kw::Taken => {}
                Kw::Unknown => {
                    return Err(InputError::at(
                        word.span.clone(),
                        format!(
                            "unknown fix {style} keyword '{other}': expected {COMMON_KEYWORDS}, {style_keywords}"
                        ),
                    ))
                }
            },
        }
    }
    let end = args.end_span();
    c.seed = seed_v.ok_or_else(|| {
        InputError::at(
            end.clone(),
            format!("fix {style} needs 'seed S' (a positive integer)"),
        )
    })?;
    let dw = dist_id.ok_or_else(|| {
        InputError::at(
            end.clone(),
            format!(
                "fix {style} needs 'distributiontemplate ID' (a fix particledistribution/discrete)"
            ),
        )
    })?;
    let dist = w.insertion.distribution(&dw.text).ok_or_else(|| {
        let hint = known_ids(w.insertion.distributions.iter().map(|d| d.id.as_str()));
        InputError::at(
            dw.span.clone(),
            format!(
                "'{}' is not the ID of a fix particledistribution/discrete ({hint})",
                dw.text
            ),
        )
    })?;
    c.dist = dist.copy_for(c.seed);
    if !every_given {
        let what = if once_ok { "once or N" } else { "N" };
        return Err(InputError::at(
            end.clone(),
            format!("fix {style} needs 'insert_every {what}'"),
        ));
    }
    c.every = every;
    let Some(rw) = region_word else {
        return Err(InputError::at(
            end,
            format!("fix {style} needs 'region ID'"),
        ));
    };
    let region = w.region(&c.region).expect("checked");
    if region.bounding_box().is_none() || region.volume().is_none() {
        return Err(InputError::at(
            rw.span.clone(),
            format!(
                "region {} is unbounded (side out, a plane or INF bounds): insertion needs a finite region",
                c.region
            ),
        ));
    }
    if let Some(msg) = outside_box(region, &w.domain) {
        return Err(InputError::at(
            rw.span.clone(),
            format!(
                "region {} {msg}: no particle can be inserted there",
                c.region
            ),
        ));
    }
    if c.all_in {
        let r = c.dist.r_max();
        let fit = inradius(&region.shape);
        if fit < r {
            return Err(InputError::at(
                rw.span.clone(),
                format!(
                    "with all_in yes no particle of radius {r} fits in region {} (the largest sphere inside has radius {fit})",
                    c.region
                ),
            ));
        }
    }
    Ok(c)
}

/// How a (bounded) region lies wholly outside the box, as the end of a message: the
/// insertion takes centres inside the box only (see [`insert_batch`]), so such a region
/// never gets a particle, whatever the boundary style.
fn outside_box(region: &crate::domain::Region, dom: &crate::domain::Domain) -> Option<String> {
    let (b, r) = (dom.bounds.as_ref()?, region.bounding_box()?);
    (0..3).find_map(|k| {
        let name = ["x", "y", "z"][k];
        (r.lo[k] >= b.hi[k] || r.hi[k] <= b.lo[k]).then(|| {
            format!(
                "lies outside the simulation box: its {name} runs from {} to {}, the box's from {} to {}",
                r.lo[k], r.hi[k], b.lo[k], b.hi[k]
            )
        })
    })
}

/// The volume the particles of an insertion can fill in its (bounded) region: the region's
/// own with `all_in yes`, else its bounding box grown by the largest radius on every side
/// (a sphere centred in the region may stick out of it).
pub fn space(c: &Common, region: &crate::domain::Region) -> f64 {
    if c.all_in {
        region.volume().expect("bounded")
    } else {
        let b = region.bounding_box().expect("bounded");
        let rmax = c.dist.r_max();
        (0..3).map(|k| b.hi[k] - b.lo[k] + 2.0 * rmax).product()
    }
}

/// Radius of the largest ball inside a (side in) shape.
pub fn inradius(shape: &crate::domain::region::Shape) -> f64 {
    use crate::domain::region::Shape;
    match *shape {
        Shape::Block { lo, hi } => (0..3)
            .map(|k| 0.5 * (hi[k] - lo[k]))
            .fold(f64::INFINITY, f64::min),
        Shape::Cylinder { radius, lo, hi, .. } => radius.min(0.5 * (hi - lo)),
        Shape::Sphere { radius, .. } => radius,
        Shape::Plane { .. } => f64::INFINITY,
    }
}

/// Uniform cell grid of spheres for the overlap test.
struct Grid {
    cell: f64,
    cells: HashMap<[i64; 3], Vec<usize>>,
    spheres: Vec<([f64; 3], f64)>,
    /// Periodic lengths (0: not periodic).
    period: [f64; 3],
    /// Spheres whose centre is outside this box cannot matter.
    lo: [f64; 3],
    hi: [f64; 3],
}

impl Grid {
    fn key(&self, x: [f64; 3]) -> [i64; 3] {
        x.map(|v| (v / self.cell).floor() as i64)
    }

    /// Add a sphere and its periodic images that fall in the box.
    fn add(&mut self, x: [f64; 3], r: f64) {
        let shifts = |d: usize| -> Vec<f64> {
            if self.period[d] > 0.0 {
                vec![0.0, -self.period[d], self.period[d]]
            } else {
                vec![0.0]
            }
        };
        let (sx, sy, sz) = (shifts(0), shifts(1), shifts(2));
        for &a in &sx {
            for &b in &sy {
                for &c in &sz {
                    let p = [x[0] + a, x[1] + b, x[2] + c];
                    if (0..3).all(|k| p[k] >= self.lo[k] && p[k] <= self.hi[k]) {
                        let key = self.key(p);
                        self.spheres.push((p, r));
                        let i = self.spheres.len() - 1;
                        self.cells.entry(key).or_default().push(i);
                    }
                }
            }
        }
    }

    /// Whether a sphere at `x` of radius `r` overlaps one in the grid.
    fn overlaps(&self, x: [f64; 3], r: f64) -> bool {
        let k = self.key(x);
        for i in -1..=1 {
            for j in -1..=1 {
                for l in -1..=1 {
                    let Some(list) = self.cells.get(&[k[0] + i, k[1] + j, k[2] + l]) else {
                        continue;
                    };
                    for &s in list {
                        let (p, rs) = self.spheres[s];
                        let d2 = (0..3).map(|d| (p[d] - x[d]).powi(2)).sum::<f64>();
                        let rr = r + rs;
                        if d2 < rr * rr {
                            return true;
                        }
                    }
                }
            }
        }
        false
    }
}

/// Result of one insertion batch.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct Batch {
    /// Particles requested.
    pub requested: usize,
    /// Particles inserted.
    pub inserted: usize,
    /// Their total mass.
    pub mass: f64,
}

/// Place a batch of `n` particles of `c.dist` in the region; the positions and
/// velocities come from `rng`.
pub fn insert_batch(c: &mut Common, rng: &mut Rand, w: &mut World, n: usize) -> Result<Batch> {
    let mut batch = Batch {
        requested: n,
        ..Batch::default()
    };
    if n == 0 {
        return Ok(batch);
    }
    let region = w.region(&c.region).cloned().ok_or_else(|| {
        InputError::at(
            c.span.clone(),
            format!("region {} no longer exists", c.region),
        )
    })?;
    let Some(bounds) = w.domain.bounds.clone() else {
        return Err(InputError::at(
            c.span.clone(),
            "insertion needs the simulation box",
        ));
    };
    let rbox = region.bounding_box().expect("bounded region");
    if let Some(msg) = crate::particles::capacity_error(w.particles.nlocal.saturating_add(n)) {
        return Err(InputError::at(
            c.span.clone(),
            format!("inserting {n} particles: {msg}"),
        ));
    }
    // the columns set_property names
    let mut props = Vec::new();
    for (name, v, span) in &c.set_property {
        let id = w.particles.find(name).ok_or_else(|| {
            let have: Vec<&str> = w
                .particles
                .extra
                .iter()
                .map(|c| c.spec.name.as_str())
                .collect();
            InputError::at(
                span.clone(),
                format!(
                    "set_property: there is no per-particle property '{name}' (defined: {})",
                    if have.is_empty() {
                        "none".to_string()
                    } else {
                        have.join(", ")
                    }
                ),
            )
        })?;
        if w.particles.column(id).spec.width != 1 {
            return Err(InputError::at(
                span.clone(),
                format!("set_property: {name} is not a scalar property"),
            ));
        }
        props.push((id, *v));
    }
    let drawn = c.dist.draw(n, c.exact);
    let r_new = drawn.iter().map(|d| d.radius).fold(0.0, f64::max);
    // where centres may go, before the region test
    let mut lo = [0.0; 3];
    let mut hi = [0.0; 3];
    for k in 0..3 {
        lo[k] = rbox.lo[k].max(bounds.lo[k]);
        hi[k] = rbox.hi[k].min(bounds.hi[k]);
    }
    let periodic = [0, 1, 2].map(|k| w.domain.periodic(k));
    // the grid of existing particles near the region
    let mut grid = None;
    if c.overlapcheck {
        let p = &w.particles;
        let r_old = p.max_radius();
        let cell = 2.0 * r_new.max(r_old);
        let reach = r_new + r_old;
        let period = [0, 1, 2].map(|k| {
            if periodic[k] {
                bounds.hi[k] - bounds.lo[k]
            } else {
                0.0
            }
        });
        let mut g = Grid {
            cell,
            cells: HashMap::new(),
            spheres: Vec::new(),
            period,
            lo: lo.map(|v| v - reach),
            hi: hi.map(|v| v + reach),
        };
        for i in 0..p.nlocal {
            g.add(p.x[i], p.radius[i]);
        }
        grid = Some(g);
    }
    let mut budget = n.saturating_mul(c.maxattempt);
    let mut tag = w.particles.max_tag();
    for d in &drawn {
        let r = d.radius;
        // the box of candidate centres for this radius
        let mut blo = lo;
        let mut bhi = hi;
        for k in 0..3 {
            if c.all_in {
                blo[k] = blo[k].max(rbox.lo[k] + r);
                bhi[k] = bhi[k].min(rbox.hi[k] - r);
            }
            if c.overlapcheck && c.check_border && !periodic[k] {
                blo[k] = blo[k].max(bounds.lo[k] + r);
                bhi[k] = bhi[k].min(bounds.hi[k] - r);
            }
        }
        if (0..3).any(|k| blo[k] > bhi[k]) {
            continue;
        }
        let mut placed = None;
        while budget > 0 {
            budget -= 1;
            // a point of the region (bounded tries: a thin region may reject most)
            let mut pos = None;
            for _ in 0..1000 {
                let x = [0, 1, 2].map(|k| blo[k] + (bhi[k] - blo[k]) * uniform(rng));
                let inside = if c.all_in {
                    region.contains_sphere(x, r)
                } else {
                    region.contains(x)
                };
                if inside {
                    pos = Some(x);
                    break;
                }
            }
            let Some(x) = pos else { continue };
            if let Some(g) = &grid {
                if g.overlaps(x, r) {
                    continue;
                }
            }
            placed = Some(x);
            break;
        }
        let Some(x) = placed else { break };
        if let Some(g) = grid.as_mut() {
            g.add(x, r);
        }
        let v = c.vel.sample(rng);
        tag += 1;
        let groups = c.header.group | d.groups;
        let idx = w.add_particle(
            NewParticle {
                tag,
                kind: d.atom_type,
                radius: r,
                density: d.density,
                x,
                v,
                omega: c.omega,
            },
            groups,
        );
        for &(id, v) in &props {
            w.particles.values_mut(id)[idx] = v;
        }
        batch.inserted += 1;
        batch.mass += w.particles.rmass[idx];
    }
    Ok(batch)
}

/// The global vector of the insertion fixes: `[1]` particles inserted so far, `[2]` their mass.
pub fn totals_vector(total: usize, total_mass: f64, index: usize) -> Option<f64> {
    match index {
        1 => Some(total as f64),
        2 => Some(total_mass),
        _ => None,
    }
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

/// Insert `n` particles, add them to `total` / `total_mass`, and queue the report (with
/// `verbose`, and only for a non-empty batch unless `report_empty`) and the warning for a
/// batch that fell short. Shared by the insertion fixes.
pub fn insert_counted(
    c: &mut Common,
    rng: &mut Rand,
    w: &mut World,
    n: usize,
    (total, total_mass): (&mut usize, &mut f64),
    report_empty: bool,
) -> Result<()> {
    let b = insert_batch(c, rng, w, n)?;
    *total += b.inserted;
    *total_mass += b.mass;
    if c.verbose && (n > 0 || report_empty) {
        let lines = report(&c.header.id, &b, w.step, *total, *total_mass);
        w.notes.extend(lines);
    }
    if b.inserted < b.requested {
        let msg = short_warning(&c.header.id, &b, w.step, c.maxattempt);
        w.warnings.push(msg);
    }
    Ok(())
}

/// The two lines LIGGGHTS prints after an insertion.
pub fn report(id: &str, b: &Batch, step: i64, total: usize, total_mass: f64) -> [String; 2] {
    [
        format!(
            "INFO: Particle insertion {id}: inserted {} particle templates (mass {}) at step {step}",
            b.inserted,
            fmt_e(b.mass)
        ),
        format!(
            " - a total of {total} particle templates (mass {}) inserted so far.",
            fmt_e(total_mass)
        ),
    ]
}

/// The warning when a batch fell short.
pub fn short_warning(id: &str, b: &Batch, step: i64, maxattempt: usize) -> String {
    format!(
        "Particle insertion {id}: less insertions than requested: inserted {} of {} particles at step {step} (after {} tries at {} per particle: the region is too full; lower the target or raise maxattempt)",
        b.inserted,
        b.requested,
        b.requested * maxattempt,
        maxattempt
    )
}

/// Check the atom types of the distribution against the box (at run start).
pub fn check_types(c: &Common, w: &World) -> Result<()> {
    for comp in &c.dist.components {
        let t = comp.template.atom_type;
        if t > w.domain.ntypes {
            return Err(InputError::at(
                c.span.clone(),
                format!(
                    "template {} of distribution {} has atom type {t}, but the box has {} atom type(s)",
                    comp.template.id, c.dist.id, w.domain.ntypes
                ),
            ));
        }
    }
    Ok(())
}

/// "defined: A, B" or "none is defined yet", for errors about unknown template or distribution IDs.
pub fn known_ids<'a>(ids: impl Iterator<Item = &'a str>) -> String {
    let known: Vec<&str> = ids.collect();
    if known.is_empty() {
        "none is defined yet".to_string()
    } else {
        format!("defined: {}", known.join(", "))
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn template(id: &str, r: RadiusDist, rho: f64, seed: u64) -> Template {
        Template {
            id: id.into(),
            group: 1,
            seed,
            atom_type: 1,
            density: rho,
            radius: r,
            relative: false,
            rng: rng(seed, 0),
        }
    }

    #[test]
    fn normal_deviates_have_unit_variance() {
        let mut r = rng(7, 0);
        let n = 200_000;
        let xs: Vec<f64> = (0..n).map(|_| normal(&mut r)).collect();
        let mean = xs.iter().sum::<f64>() / n as f64;
        let var = xs.iter().map(|x| (x - mean).powi(2)).sum::<f64>() / n as f64;
        assert!(mean.abs() < 0.01, "{mean}");
        assert!((var - 1.0).abs() < 0.01, "{var}");
    }

    #[test]
    fn cut_distributions_stay_in_range_and_match_moments() {
        for d in [
            RadiusDist::Gaussian {
                mu: 1.0,
                sigma: 0.2,
            },
            RadiusDist::Lognormal {
                mu: 1.0,
                sigma: 0.5,
            },
        ] {
            let mut r = rng(11, 0);
            let n = 100_000;
            let xs: Vec<f64> = (0..n).map(|_| d.sample(&mut r)).collect();
            assert!(xs.iter().all(|&x| x >= d.min() && x <= d.max() && x > 0.0));
            let m3 = xs.iter().map(|x| x.powi(3)).sum::<f64>() / n as f64;
            assert!(
                (m3 / d.moment(3) - 1.0).abs() < 0.02,
                "{d:?}: {m3} vs {}",
                d.moment(3)
            );
        }
        // the uncut log-normal has mean mu; cutting at 3 s changes it little
        let d = RadiusDist::Lognormal {
            mu: 2.0,
            sigma: 0.3,
        };
        assert!((d.moment(1) - 2.0).abs() < 0.01);
        assert_eq!(RadiusDist::Constant(0.5).moment(3), 0.125);
    }

    #[test]
    fn exact_counts_add_up_and_follow_fractions() {
        let mut d = Distribution {
            id: "d".into(),
            group: 1,
            seed: 3,
            components: vec![
                Component {
                    template: template("a", RadiusDist::Constant(1.0), 1.0, 5),
                    mass_frac: 0.5,
                    number_frac: 0.637,
                },
                Component {
                    template: template("b", RadiusDist::Constant(2.0), 1.0, 6),
                    mass_frac: 0.5,
                    number_frac: 0.363,
                },
            ],
            rng: rng(3, 0),
        };
        let mut tot = [0usize; 2];
        for _ in 0..1000 {
            let c = d.counts(10, true);
            assert_eq!(c[0] + c[1], 10);
            assert!(c[0] == 6 || c[0] == 7, "{c:?}");
            tot[0] += c[0];
            tot[1] += c[1];
        }
        assert!((tot[0] as f64 / 10_000.0 - 0.637).abs() < 0.01, "{tot:?}");
        let drawn = d.draw(5, true);
        assert!(drawn.windows(2).all(|p| p[0].radius >= p[1].radius));
        // uncorrelated: counts vary, the mean follows
        let c: usize = (0..1000).map(|_| d.counts(10, false)[0]).sum();
        assert!((c as f64 / 10_000.0 - 0.637).abs() < 0.02, "{c}");
    }

    #[test]
    fn copies_are_reseeded_by_owner() {
        let d = Distribution {
            id: "d".into(),
            group: 1,
            seed: 3,
            components: vec![Component {
                template: template(
                    "a",
                    RadiusDist::Gaussian {
                        mu: 1.0,
                        sigma: 0.1,
                    },
                    1.0,
                    5,
                ),
                mass_frac: 1.0,
                number_frac: 1.0,
            }],
            rng: rng(3, 0),
        };
        let r = |s| {
            d.copy_for(s)
                .draw(3, true)
                .iter()
                .map(|x| x.radius)
                .collect::<Vec<_>>()
        };
        assert_eq!(r(10), r(10));
        assert_ne!(r(10), r(11));
    }

    #[test]
    fn grid_sees_periodic_images() {
        let mut g = Grid {
            cell: 1.0,
            cells: HashMap::new(),
            spheres: Vec::new(),
            period: [10.0, 0.0, 0.0],
            lo: [-1.0; 3],
            hi: [11.0; 3],
        };
        g.add([9.8, 5.0, 5.0], 0.5);
        assert!(g.overlaps([0.1, 5.0, 5.0], 0.5));
        assert!(!g.overlaps([1.0, 5.0, 5.0], 0.5));
        // touching is not overlapping
        assert!(!g.overlaps([9.8, 5.0, 6.0], 0.5));
        assert!(g.overlaps([9.8, 5.0, 5.99], 0.5));
    }
}
