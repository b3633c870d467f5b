//! Particle templates and radius distributions, and the registry the insert fixes find them in.

use super::CUT_SIGMAS;
use crate::error::Span;
use crate::random_park::RanPark;
use std::collections::HashMap;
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

    /// One radius. A Gaussian radius is drawn as LIGGGHTS draws it: `mu + g sigma` for
    /// normal numbers `g` until it lies in `[mu - 3 sigma, mu + 3 sigma]`.
    pub fn sample(&self, r: &mut RanPark) -> f64 {
        match *self {
            RadiusDist::Constant(v) => v,
            RadiusDist::Gaussian { mu, sigma } => loop {
                let v = mu + r.gaussian() * sigma;
                if v >= mu - 3.0 * sigma && v <= mu + 3.0 * sigma {
                    return v;
                }
            },
            RadiusDist::Lognormal { .. } => loop {
                let z = r.gaussian();
                if z.abs() <= CUT_SIGMAS {
                    return self.at(z);
                }
            },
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
    /// Where the script defined it (the fix's ID word), for messages.
    pub defined_at: Option<Span>,
}

/// The volume of a sphere as LIGGGHTS' templates compute it, `((r r r) 4) pi / 3`.
pub fn template_volume(r: f64) -> f64 {
    r * r * r * 4.0 * PI / 3.0
}

impl Template {
    /// Expected particle volume (for a constant radius [`template_volume`], as
    /// LIGGGHTS).
    pub fn volume_expect(&self) -> f64 {
        match self.radius {
            RadiusDist::Constant(r) => template_volume(r),
            _ => self.radius.moment(3) * 4.0 * PI / 3.0,
        }
    }

    /// Expected particle mass: density times [`Template::volume_expect`], as LIGGGHTS.
    pub fn mass_expect(&self) -> f64 {
        self.density * self.volume_expect()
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
    /// Mass: density times [`template_volume`], as LIGGGHTS' templates give it.
    pub mass: f64,
    /// Atom type.
    pub atom_type: usize,
    /// Group bits (template's and distribution's).
    pub groups: u32,
}

impl Distribution {
    /// Expected particle volume: `sum_i p_i v_i` in the order of the components.
    pub fn volume_expect(&self) -> f64 {
        self.components.iter().fold(0.0, |acc, c| {
            acc + c.template.volume_expect() * c.number_frac
        })
    }

    /// Expected particle mass: `sum_i p_i m_i` in the order of the components.
    pub fn mass_expect(&self) -> f64 {
        self.components
            .iter()
            .fold(0.0, |acc, c| acc + c.template.mass_expect() * c.number_frac)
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

    /// The order LIGGGHTS inserts the components in: by expected volume, largest first
    /// (a stable sort, as its bubble sort: equal volumes keep the script's order).
    pub fn insertion_order(&self) -> Vec<usize> {
        let mut order: Vec<usize> = (0..self.components.len()).collect();
        let vol: Vec<f64> = self
            .components
            .iter()
            .map(|c| c.template.volume_expect())
            .collect();
        order.sort_by(|&a, &b| vol[b].total_cmp(&vol[a]));
        order
    }

    /// How many particles of each component a batch of `n` gets, as LIGGGHTS'
    /// `randomize_list`: `exact` truncates `n p_i` and gives each of the missing ones to
    /// the component where `u gap` (`u` uniform, `gap` the number missing) falls on the
    /// running sum of the remainders `n p_i - floor(n p_i)`; otherwise each component gets
    /// `floor(n p_i + u)` (one `u` each), so the total may differ from `n`.
    pub fn counts(&self, n: usize, exact: bool, rng: &mut RanPark) -> Vec<usize> {
        let nf = n as f64;
        if !exact {
            return self
                .components
                .iter()
                .map(|c| (nf * c.number_frac + rng.uniform()) as usize)
                .collect();
        }
        let mut counts: Vec<usize> = self
            .components
            .iter()
            .map(|c| (nf * c.number_frac) as usize)
            .collect();
        let remainder: Vec<f64> = self
            .components
            .iter()
            .zip(&counts)
            .map(|(c, &k)| nf * c.number_frac - k as f64)
            .collect();
        let gap = n.saturating_sub(counts.iter().sum());
        for _ in 0..gap {
            let r = rng.uniform() * gap as f64;
            let mut j = 0;
            let mut rsum = remainder[0];
            while rsum < r && j + 1 < remainder.len() {
                j += 1;
                rsum += remainder[j];
            }
            counts[j] += 1;
        }
        counts
    }

    /// Draw a batch of `n` particles: the counts ([`Distribution::counts`], from the
    /// distribution's generator in `rngs`), the radii of each component in the script's
    /// order (from its template's generator), then listed in
    /// [`Distribution::insertion_order`].
    pub fn draw(&self, n: usize, exact: bool, rngs: &mut Rngs) -> Vec<Drawn> {
        let counts = self.counts(n, exact, rngs.distribution(&self.id, self.seed));
        let mut per: Vec<Vec<Drawn>> = Vec::with_capacity(counts.len());
        for (i, (c, &m)) in self.components.iter().zip(&counts).enumerate() {
            let t = &c.template;
            let trng = rngs.template(&t.id, t.seed);
            per.push(
                (0..m)
                    .map(|_| {
                        let radius = t.radius.sample(trng);
                        Drawn {
                            component: i,
                            radius,
                            density: t.density,
                            mass: t.density * template_volume(radius),
                            atom_type: t.atom_type,
                            groups: t.group | self.group,
                        }
                    })
                    .collect(),
            );
        }
        let mut out = Vec::with_capacity(counts.iter().sum());
        for i in self.insertion_order() {
            out.append(&mut per[i]);
        }
        out
    }
}

/// The state of LIGGGHTS' generators that the insertion shares: one per distribution
/// (it picks the templates of every batch), one per template (its radii) and one per
/// region (the points the insertion fixes draw in it), each by ID, made from its seed
/// when first used and dropped when its owner is defined again or removed (and one per
/// insertion face mesh, [`MESH_SEED`]). As in
/// LIGGGHTS, every insert fix that uses a distribution, template or region draws from
/// its one generator, in the order the fixes insert.
#[derive(Clone, Debug, Default)]
pub struct Rngs {
    distributions: HashMap<String, RanPark>,
    templates: HashMap<String, RanPark>,
    regions: HashMap<String, RanPark>,
    meshes: HashMap<String, RanPark>,
}

/// The seed of every mesh's generator in LIGGGHTS 3.8.0 (`MultiNodeMesh`).
pub const MESH_SEED: i32 = 179424799;

fn park<'a>(map: &'a mut HashMap<String, RanPark>, id: &str, seed: i32) -> &'a mut RanPark {
    map.entry(id.to_string())
        .or_insert_with(|| RanPark::new(seed.max(1)))
}

impl Rngs {
    /// The generator of distribution `id` (seed `seed`).
    pub fn distribution(&mut self, id: &str, seed: u64) -> &mut RanPark {
        park(&mut self.distributions, id, seed as i32)
    }

    /// The generator of template `id` (seed `seed`).
    pub fn template(&mut self, id: &str, seed: u64) -> &mut RanPark {
        park(&mut self.templates, id, seed as i32)
    }

    /// The generator of region `region`.
    pub fn region(&mut self, region: &crate::domain::Region) -> &mut RanPark {
        park(&mut self.regions, &region.id, region.seed)
    }

    /// The generator of the mesh of `fix mesh/surface` `id` (an insertion face).
    pub fn mesh(&mut self, id: &str) -> &mut RanPark {
        park(&mut self.meshes, id, MESH_SEED)
    }

    /// Forget the generator of mesh `id` (its fix defined again or removed).
    pub fn forget_mesh(&mut self, id: &str) {
        self.meshes.remove(id);
    }

    /// The state of the generator of template or distribution fix `id` (its seed while
    /// unused), for restart files (LIGGGHTS writes both).
    pub fn fix_state(&self, id: &str, seed: u64) -> i32 {
        self.distributions
            .get(id)
            .or_else(|| self.templates.get(id))
            .map_or(seed as i32, RanPark::state)
    }

    /// Set the generator of template or distribution fix `id` to `state` (from a restart
    /// file), as LIGGGHTS' `restart` resets it.
    pub fn restore_fix(&mut self, id: &str, distribution: bool, state: i32) {
        let map = if distribution {
            &mut self.distributions
        } else {
            &mut self.templates
        };
        map.insert(id.to_string(), RanPark::new(state.max(1)));
    }

    /// Forget the generator of region `id` (defined again or deleted).
    pub fn forget_region(&mut self, id: &str) {
        self.regions.remove(id);
    }

    /// Forget the generators of the template or distribution fix `id`.
    pub fn forget_fix(&mut self, id: &str) {
        self.templates.remove(id);
        self.distributions.remove(id);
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
    /// The generators of the distributions, templates and regions.
    pub rngs: Rngs,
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
        self.rngs.forget_fix(&t.id);
        self.templates.retain(|o| o.id != t.id);
        self.templates.push(t);
    }

    /// Define or replace a distribution.
    pub fn put_distribution(&mut self, d: Distribution) {
        self.rngs.forget_fix(&d.id);
        self.distributions.retain(|o| o.id != d.id);
        self.distributions.push(d);
    }

    /// Forget what fix `id` defined (on `unfix`).
    pub fn remove(&mut self, id: &str) {
        self.rngs.forget_fix(id);
        self.templates.retain(|t| t.id != id);
        self.distributions.retain(|d| d.id != id);
    }
}
