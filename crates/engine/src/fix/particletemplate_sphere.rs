//! `fix ID group particletemplate/sphere SEED keyword values ...`: a kind of
//! spherical particle for `fix particledistribution/discrete`.
//!
//! Keywords: `atom_type T` (default 1), `density constant RHO` (required),
//! `radius constant R | gaussian MU SIGMA | lognormal MU SIGMA` (required),
//! `volume_limit V` (default 1e-12: a smaller expected volume is an error),
//! `relative yes|no` (default no; kept for other commands).
//!
//! Random radii (not in LIGGGHTS-PUBLIC): `gaussian` is the normal
//! distribution of mean MU and deviation SIGMA cut at MU ± 3 SIGMA, and
//! MU - 3 SIGMA must be positive; `lognormal` is the log-normal distribution
//! whose mean is MU and deviation SIGMA (so `ln r` has deviation
//! `s = sqrt(ln(1 + (SIGMA/MU)²))`), cut at ± 3 s in `ln r`. Cut values are
//! drawn again, so every radius lies in the cut range and is positive.
//!
//! The template lives in the world's insertion registry under the fix ID.

use super::insertion::{self, RadiusDist, Template};
use super::{Fix, FixHeader, Hooks};
use crate::error::{InputError, Result};
use crate::script::cursor::Seen;
use crate::script::Args;
use crate::world::World;

/// The template fix: holds nothing at run time (the template is in the registry).
pub struct ParticleTemplateSphere {
    header: FixHeader,
}

/// Parse the template and store it in the registry.
pub fn create(w: &mut World, header: FixHeader, args: &mut Args) -> Result<Box<dyn Fix>> {
    let mut seen = Seen::new();
    let t = parse(&header, args, &mut seen)?;
    w.warnings.extend(seen.take_warnings());
    w.insertion.put_template(t);
    Ok(Box::new(ParticleTemplateSphere { header }))
}

/// The optional weighting word of `radius gaussian|lognormal [number] MU SIGMA`: scripts
/// written for later LIGGGHTS versions name the distribution's weighting there. The radii
/// drawn here are number-weighted (each particle's radius is one draw), so `number` is
/// taken; `mass` and `volume` weightings are not supported yet.
fn number_weighting(args: &mut Args, style: &str) -> Result<()> {
    match args.peek_str() {
        Some("number") => {
            args.word("weighting")?;
        }
        Some(w @ ("mass" | "volume")) => {
            args.word("weighting")?;
            return Err(args.error_last(format!(
                "radius {style} {w}: {w}-weighted radii are not supported yet by granroast: use 'radius {style} number MU SIGMA' (or 'radius {style} MU SIGMA'), whose radii are number-weighted"
            )));
        }
        _ => {}
    }
    Ok(())
}

/// Parse the words after the style name. A keyword given twice keeps its last
/// value, as in LIGGGHTS, and `seen` gets a warning for it.
pub fn parse(header: &FixHeader, args: &mut Args, seen: &mut Seen) -> Result<Template> {
    let seed = insertion::seed(args, "seed")?;
    let mut atom_type = 1;
    let mut density = None;
    let mut radius = None;
    let mut radius_span = None;
    let mut volume_limit = 1e-12;
    let mut relative = false;
    while let Some(word) = args.peek() {
        let at = args.position();
        let kw = args.word("keyword")?.text.as_str();
        match kw {
            "atom_type" => atom_type = args.positive("atom_type")?,
            "density" => {
                args.choice("density style", &["constant"])?;
                density = Some(args.f64_where("density", "positive", |v| v > 0.0)?);
            }
            "radius" => {
                let style = args.choice("radius style", &["constant", "gaussian", "lognormal"])?;
                radius_span = Some(args.last().span.clone());
                radius = Some(match style {
                    "constant" => {
                        RadiusDist::Constant(args.f64_where("radius", "positive", |v| v > 0.0)?)
                    }
                    s => {
                        number_weighting(args, s)?;
                        let mu = args.f64_where(&format!("{s} mean radius MU"), "positive", |v| {
                            v > 0.0
                        })?;
                        let sigma = args.f64_where(
                            &format!("{s} radius deviation SIGMA"),
                            "zero or positive",
                            |v| v >= 0.0,
                        )?;
                        if s == "gaussian" {
                            if mu - insertion::CUT_SIGMAS * sigma <= 0.0 {
                                return Err(args.error_last(format!(
                                    "radius gaussian {mu} {sigma}: radii are drawn from MU ± 3 SIGMA, so SIGMA must be below MU/3 ({}) to keep them positive",
                                    mu / 3.0
                                )));
                            }
                            RadiusDist::Gaussian { mu, sigma }
                        } else {
                            RadiusDist::Lognormal { mu, sigma }
                        }
                    }
                });
            }
            "volume_limit" => {
                volume_limit = args.f64_where("volume_limit", "positive", |v| v > 0.0)?;
            }
            "relative" => relative = args.yes_no("relative")?,
            other => {
                return Err(InputError::at(
                    word.span.clone(),
                    format!(
                        "unknown fix particletemplate/sphere keyword '{other}': expected atom_type, density, radius, volume_limit or relative"
                    ),
                ))
            }
        }
        seen.given(args, at);
    }
    let end = args.end_span();
    let density = density.ok_or_else(|| {
        InputError::at(
            end.clone(),
            "fix particletemplate/sphere needs 'density constant RHO'",
        )
    })?;
    let radius = radius.ok_or_else(|| {
        InputError::at(
            end.clone(),
            "fix particletemplate/sphere needs 'radius constant R' (or gaussian/lognormal MU SIGMA)",
        )
    })?;
    let t = Template {
        id: header.id.clone(),
        group: header.group,
        seed,
        atom_type,
        density,
        radius,
        relative,
        defined_at: args.line().words.get(1).map(|w| w.span.clone()),
    };
    let v = t.volume_expect();
    if v < volume_limit {
        return Err(InputError::at(
            radius_span.unwrap_or(end),
            format!(
                "the expected particle volume {} is below volume_limit {volume_limit}: use a larger radius, or lower volume_limit if the units really need it",
                insertion::fmt_e(v)
            ),
        ));
    }
    Ok(t)
}

impl Fix for ParticleTemplateSphere {
    fn header(&self) -> &FixHeader {
        &self.header
    }
    fn hooks(&self) -> Hooks {
        Hooks::NONE
    }
    fn remove(&mut self, w: &mut World) {
        w.insertion.remove(&self.header.id);
    }
    fn restart_state(&self, w: &World) -> Option<Vec<f64>> {
        let seed = w.insertion.template(&self.header.id)?.seed;
        Some(vec![
            w.insertion.rngs.fix_state(&self.header.id, seed) as f64
        ])
    }
    fn restore_state(&mut self, w: &mut World, state: &[f64]) {
        if let [s] = *state {
            w.insertion
                .rngs
                .restore_fix(&self.header.id, false, s as i32);
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::script::lexer::{logical_lines, parse_line, Substitution};

    fn parse_str(src: &str) -> Result<Template> {
        let raw = logical_lines("in.t", src);
        let mut s = |_r: Substitution<'_>| -> Result<String> { Ok(String::new()) };
        let line = parse_line(&raw[0], &mut s).unwrap();
        let header = FixHeader {
            id: "pts1".into(),
            group_name: "all".into(),
            group: 1,
            style: "particletemplate/sphere".into(),
        };
        let mut args = Args::new(&line, 4);
        parse(&header, &mut args, &mut Seen::new())
    }

    #[test]
    fn reads_the_liggghts_line() {
        let t = parse_str("fix pts1 all particletemplate/sphere 15485863 atom_type 1 density constant 8000 radius constant 0.004").unwrap();
        assert_eq!((t.atom_type, t.density, t.seed), (1, 8000.0, 15485863));
        assert_eq!(t.radius, RadiusDist::Constant(0.004));
        assert!(
            (t.mass_expect() - 8000.0 * 4.0 / 3.0 * std::f64::consts::PI * 0.004f64.powi(3)).abs()
                < 1e-15
        );
        let t = parse_str("fix pts1 all particletemplate/sphere 1 density constant 1 radius gaussian 1 0.1 relative yes atom_type 2").unwrap();
        assert!(t.relative && t.atom_type == 2);
        assert!((t.r_max() - 1.3).abs() < 1e-12);
    }

    /// `number` after the style, as scripts for later LIGGGHTS versions write it, is the
    /// same distribution as without it.
    #[test]
    fn number_weighting_is_the_plain_distribution() {
        for style in ["gaussian", "lognormal"] {
            let line = |w: &str| {
                format!("fix pts1 all particletemplate/sphere 7 density constant 1000 radius {style} {w} 0.008 2.5e-3")
            };
            let (a, b) = (
                parse_str(&line("number")).unwrap(),
                parse_str(&line("")).unwrap(),
            );
            assert_eq!(a.radius, b.radius, "{style}");
        }
    }

    /// Message part ; the line, with `@` before the word the error must point at.
    const ERRORS: &str = "
        seed must be a positive integer ; fix pts1 all particletemplate/sphere @-5 density constant 1 radius constant 1
        expected an integer for seed ; fix pts1 all particletemplate/sphere @abc
        needs 'density constant RHO' ; fix pts1 all particletemplate/sphere 7 radius constant 1 @
        needs 'radius constant R' ; fix pts1 all particletemplate/sphere 7 density constant 1 @
        unknown radius style 'uniform' ; fix pts1 all particletemplate/sphere 7 density constant 1 radius @uniform 1 2
        SIGMA must be below MU/3 ; fix pts1 all particletemplate/sphere 7 density constant 1 radius gaussian 1 @0.4
        below volume_limit ; fix pts1 all particletemplate/sphere 7 density constant 1 radius @constant 1e-5
        unknown fix particletemplate/sphere keyword 'mass' ; fix pts1 all particletemplate/sphere 7 @mass 3
        radius must be positive ; fix pts1 all particletemplate/sphere 7 density constant 1 radius constant @-1
        density must be positive ; fix pts1 all particletemplate/sphere 7 density constant @0 radius constant 1
        mass-weighted radii are not supported yet ; fix pts1 all particletemplate/sphere 7 density constant 1 radius gaussian @mass 1 0.1
        volume-weighted radii are not supported yet ; fix pts1 all particletemplate/sphere 7 density constant 1 radius lognormal @volume 1 0.1
        expected a number for gaussian mean radius MU ; fix pts1 all particletemplate/sphere 7 density constant 1 radius gaussian number @number 1 0.1";

    #[test]
    fn errors_point_at_the_word() {
        for row in ERRORS.lines().filter(|l| !l.trim().is_empty()) {
            let (msg, src) = row.trim().split_once(" ; ").unwrap();
            let col = src.find('@').unwrap() + 1;
            let e = parse_str(&src.replace('@', "")).unwrap_err();
            assert!(e.message.contains(msg), "{row}: {}", e.message);
            assert_eq!(e.span.unwrap().col, col, "{row}: {}", e.message);
        }
        // lowering volume_limit accepts tiny particles
        parse_str("fix pts1 all particletemplate/sphere 7 density constant 1 radius constant 1e-5 volume_limit 1e-20").unwrap();
    }
}
