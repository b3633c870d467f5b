//! The keywords that `insert/pack` and `insert/rate/region` share.

use super::{known_ids, Distribution};
use crate::domain::region;
use crate::error::{InputError, Result, Span};
use crate::fix::FixHeader;
use crate::random_park::RanPark;
use crate::script::cursor::Seen;
use crate::script::Args;
use crate::world::World;

/// A random seed: a positive integer that fits LIGGGHTS' generators (at most 2^31 - 1).
pub fn seed(args: &mut Args, what: &str) -> Result<u64> {
    park_seed(args, what).map(|v| v as u64)
}

/// A random seed as [`seed`] reads it, as the generator takes it.
pub fn park_seed(args: &mut Args, what: &str) -> Result<i32> {
    let v = args.i64(what)?;
    if v <= 0 || v > i32::MAX as i64 {
        return Err(args.error_last(format!(
            "{what} must be a positive integer of at most {} (LIGGGHTS' generators are 32-bit), found {v}",
            i32::MAX
        )));
    }
    Ok(v as i32)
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
    /// One velocity drawn from it, as LIGGGHTS draws it: `v + dv 2 (u - 1/2)` or
    /// `v + s g` per component, `x` first (nothing is drawn for a constant one).
    pub fn sample(&self, r: &mut RanPark) -> [f64; 3] {
        match self {
            Velocity::Constant(v) => *v,
            Velocity::Uniform(v, dv) => {
                [0, 1, 2].map(|k| v[k] + dv[k] * 2.0 * (r.uniform() - 0.50))
            }
            Velocity::Gaussian(v, s) => [0, 1, 2].map(|k| v[k] + s[k] * r.gaussian()),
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
    /// How full the region already is for the coming batch of insert/pack (particles,
    /// volume or mass in it over the target, in [0, 1]): LIGGGHTS's `calc_maxtry` gives
    /// the batch `n maxattempt / (1 - filled)` tries, so that a batch topping up a nearly
    /// full region does not give up early; 0 for the other styles.
    pub filled: f64,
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
    /// `orientation random`: spheres have no orientation, but LIGGGHTS draws a random
    /// quaternion (three numbers of the fix's generator) for each position it tests.
    pub orientation_random: bool,
    /// `ntry_mc` (default 100000): the points of the Monte Carlo region volume.
    pub ntry_mc: usize,
    /// `set_property NAME VALUE` pairs, with the span of NAME.
    pub set_property: Vec<(String, f64, Span)>,
    /// `region` ID.
    pub region: String,
    /// `verbose` (default yes): print each insertion.
    pub verbose: bool,
    /// `check_dist_from_subdomain_border` (default yes).
    pub check_border: bool,
    /// `warn_region` (default yes): warn, once, when the region's bounding box leaves a
    /// box with a fixed face (LIGGGHTS stops with an error there).
    pub warn_region: bool,
    /// Whether the fix gave that warning.
    pub warned_outside: bool,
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

const COMMON_KEYWORDS: &str = "seed, distributiontemplate, maxattempt, insert_every, start, overlapcheck, all_in, random_distribute, vel, omega, set_property, region, verbose, check_dist_from_subdomain_border, ntry_mc, warn_region, compress_tags, orientation";

/// The common keywords of a style that inserts into no region.
const COMMON_KEYWORDS_NO_REGION: &str = "seed, distributiontemplate, maxattempt, insert_every, start, overlapcheck, all_in, random_distribute, vel, omega, set_property, verbose, compress_tags, orientation";

/// The error for a keyword neither the common reader nor the style's knows.
fn unknown(span: &Span, style: &str, kw: &str, opts: Opts, style_keywords: &str) -> InputError {
    let common = if opts.region {
        COMMON_KEYWORDS
    } else {
        COMMON_KEYWORDS_NO_REGION
    };
    InputError::at(
        span.clone(),
        format!("unknown fix {style} keyword '{kw}': expected {common}, {style_keywords}"),
    )
}

fn xyz(args: &mut Args, what: &str) -> Result<[f64; 3]> {
    let mut v = [0.0; 3];
    for (k, d) in ["x", "y", "z"].iter().enumerate() {
        v[k] = args.f64(&format!("{what} {d}"))?;
    }
    Ok(v)
}

/// Read the words of an insert fix: the common keywords here, the style's
/// own through `style_kw` (which gets the keyword just read), in any order.
/// A keyword given twice keeps its last value, as in LIGGGHTS, and `seen`
/// gets a warning for it.
/// `insert_every` may be `once` only when `once_ok`. `region` and
/// `insert_every` must be given.
pub fn parse_common(
    w: &World,
    header: FixHeader,
    args: &mut Args,
    once_ok: bool,
    style_keywords: &str,
    seen: &mut Seen,
    style_kw: impl FnMut(&str, &mut Args) -> Result<Kw>,
) -> Result<Common> {
    let opts = Opts {
        once_ok,
        region: true,
    };
    parse_common_as(w, header, args, opts, style_keywords, seen, style_kw)
}

/// How [`parse_common_as`] reads a style's line.
#[derive(Clone, Copy, Debug)]
pub struct Opts {
    /// `insert_every once` is allowed.
    pub once_ok: bool,
    /// The style inserts into a region: `region` (required), `insert_every` (required),
    /// `check_dist_from_subdomain_border` and `ntry_mc` are common keywords. Without
    /// it (insert/stream) the first three are not keywords of the style, `insert_every`
    /// may be left out ([`Common::every`] is then `None`) and `ntry_mc` goes to the
    /// style's reader.
    pub region: bool,
}

/// [`parse_common`] with the style's [`Opts`].
pub fn parse_common_as(
    w: &World,
    header: FixHeader,
    args: &mut Args,
    opts: Opts,
    style_keywords: &str,
    seen: &mut Seen,
    mut style_kw: impl FnMut(&str, &mut Args) -> Result<Kw>,
) -> Result<Common> {
    let once_ok = opts.once_ok;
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
            defined_at: None,
        },
        maxattempt: 50,
        filled: 0.0,
        every: None,
        start: w.step + 1,
        overlapcheck: true,
        all_in: false,
        exact: true,
        vel: Velocity::Constant([0.0; 3]),
        omega: [0.0; 3],
        orientation_random: false,
        ntry_mc: 100_000,
        set_property: Vec::new(),
        region: String::new(),
        verbose: true,
        check_border: true,
        warn_region: true,
        warned_outside: false,
        span,
    };
    let mut region_word = None;
    while let Some(word) = args.peek() {
        let at = args.position();
        let kw = args.word("keyword")?.text.as_str();
        let region_kw = matches!(
            kw,
            "region" | "check_dist_from_subdomain_border" | "ntry_mc" | "warn_region"
        );
        if region_kw && !opts.region {
            match style_kw(kw, args)? {
                Kw::Taken => {
                    seen.given(args, at);
                    continue;
                }
                Kw::Unknown => return Err(unknown(&word.span, &style, kw, opts, style_keywords)),
            }
        }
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
                        return Err(
                            args.error_last(format!("insert_every must be positive, found {v}"))
                        );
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
            "warn_region" => c.warn_region = args.yes_no("warn_region")?,
            "ntry_mc" => {
                let v = args.positive("ntry_mc")?;
                if v < 1000 {
                    return Err(args.error_last(format!(
                        "ntry_mc must be at least 1000 (LIGGGHTS' floor), found {v}"
                    )));
                }
                c.ntry_mc = v;
            }
            "compress_tags" => {
                if args.yes_no("compress_tags")? {
                    return Err(
                        args.error_last("compress_tags yes is not supported yet by granroast")
                    );
                }
            }
            "orientation" => {
                // spheres have no orientation; random still draws numbers
                let o = args.choice("orientation", &["random", "template", "constant"])?;
                c.orientation_random = o == "random";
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
                        let what = if s == "uniform" {
                            "vel amplitude"
                        } else {
                            "vel deviation"
                        };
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
                c.set_property
                    .push((name.text.clone(), v, name.span.clone()));
                // several properties may be set; one set twice keeps its last value
                seen.given_words(args, at, 2);
                continue;
            }
            "region" => {
                let r = region::region_word(args, &w.regions, None)?;
                c.region = r.text.clone();
                region_word = Some(r);
            }
            other => match style_kw(other, args)? {
                Kw::Taken => {}
                Kw::Unknown => {
                    return Err(unknown(&word.span, &style, other, opts, style_keywords))
                }
            },
        }
        seen.given(args, at);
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
    super::check_at_definition(dist, &w.insertion, &dw.span)?;
    c.dist = dist.clone();
    if !every_given && opts.region {
        let what = if once_ok { "once or N" } else { "N" };
        return Err(InputError::at(
            end.clone(),
            format!("fix {style} needs 'insert_every {what}'"),
        ));
    }
    c.every = every;
    if !opts.region {
        return Ok(c);
    }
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
/// insertion takes centres inside the box only (see [`insert_batch`](super::insert_batch)), so such a region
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
