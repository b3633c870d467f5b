//! Particle templates and radius distributions, and the registry the insert fixes find them in.

use super::{mix, normal, rng, uniform, Rand, CUT_SIGMAS};
use crate::error::Span;
use std::f64::consts::PI;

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
    /// Where the script defined it (the fix's ID word), for messages.
    pub defined_at: Option<Span>,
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

    /// Whether `other` gives the same particles: everything but the generator's
    /// state and the place of the definition (and the seed, when the radius is
    /// constant: nothing is drawn).
    pub fn same_definition(&self, other: &Template) -> bool {
        let constant = matches!(self.radius, RadiusDist::Constant(_));
        self.id == other.id
            && self.group == other.group
            && (self.seed == other.seed || constant)
            && self.atom_type == other.atom_type
            && self.density.to_bits() == other.density.to_bits()
            && self.radius == other.radius
            && self.relative == other.relative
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
    /// Where the script defined it (the fix's ID word), for messages.
    pub defined_at: Option<Span>,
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

    /// Whether `other` gives the same particles: its templates (see
    /// [`Template::same_definition`]) and fractions; not the generators' state.
    pub fn same_definition(&self, other: &Distribution) -> bool {
        self.id == other.id
            && self.group == other.group
            && self.seed == other.seed
            && self.components.len() == other.components.len()
            && self.components.iter().zip(&other.components).all(|(a, b)| {
                a.template.same_definition(&b.template)
                    && a.mass_frac.to_bits() == b.mass_frac.to_bits()
                    && a.number_frac.to_bits() == b.number_frac.to_bits()
            })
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
    /// The IDs of the `fix insert/stream` fixes, in the order they were made: the first
    /// moves the particles of all of them until their release, as in LIGGGHTS.
    pub stream_fixes: Vec<String>,
    /// The ID of the last `fix insert/stream` taken out (unfixed or about to be defined
    /// again), if no other is left.
    pub stream_removed: Option<String>,
    /// The insertion period (steps) of each `fix insert/stream`, by fix ID, as its last
    /// run's set-up planned it (fix property/atom/tracer/stream reads it).
    pub stream_periods: Vec<(String, i64)>,
}

impl Registry {
    /// The insertion period of `fix insert/stream` `id`, once a run's set-up planned it.
    pub fn stream_period(&self, id: &str) -> Option<i64> {
        self.stream_periods
            .iter()
            .find(|(i, _)| i == id)
            .map(|&(_, p)| p)
    }

    /// Note the insertion period of `fix insert/stream` `id`.
    pub fn set_stream_period(&mut self, id: &str, period: i64) {
        self.stream_periods.retain(|(i, _)| i != id);
        self.stream_periods.push((id.to_string(), period));
    }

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
