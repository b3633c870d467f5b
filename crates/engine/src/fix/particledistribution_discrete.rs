//! `fix ID group particledistribution/discrete SEED N T1 W1 ... TN WN`: a
//! discrete mixture of particle templates for the insert fixes.
//!
//! The weights are mass fractions (also with the style name
//! `particledistribution/discrete/massbased`) or, for
//! `particledistribution/discrete/numberbased`, number fractions. They must be
//! positive; if they do not add up to 1 they are scaled to do so, with a
//! warning. From the mass fractions `w_i` and the templates' expected masses
//! `m_i` the number fractions are `p_i = (w_i/m_i) / sum_j (w_j/m_j)`. Both
//! tables are printed as LIGGGHTS prints them (`d` is the largest diameter a
//! template can give).

use super::insertion::{self, Component, Distribution};
use super::{Fix, FixHeader, Hooks};
use crate::error::{InputError, Result};
use crate::script::Args;
use crate::world::World;

/// The distribution fix: holds nothing at run time (the distribution is in the registry).
pub struct ParticleDistributionDiscrete {
    header: FixHeader,
}

/// Parse the distribution, print its tables and store it in the registry.
pub fn create(w: &mut World, header: FixHeader, args: &mut Args) -> Result<Box<dyn Fix>> {
    let (d, warn) = parse(w, &header, args)?;
    if let Some(msg) = warn {
        w.warnings.push(msg);
    }
    w.notes.extend(table(&d, &header.style));
    w.insertion.put_distribution(d);
    Ok(Box::new(ParticleDistributionDiscrete { header }))
}

/// Parse the words after the style name; also returns the normalisation warning, if any.
pub fn parse(
    w: &World,
    header: &FixHeader,
    args: &mut Args,
) -> Result<(Distribution, Option<String>)> {
    let number_based = header.style.ends_with("/numberbased");
    let seed = insertion::seed(args, "seed")?;
    let n = args.positive("number of templates N")?;
    // N template and weight pairs must follow: checked before anything is sized by N
    if args.remaining() / 2 < n {
        return Err(args.error_last(format!(
            "{n} templates declared, but {} template and weight pair(s) follow: expected N \
             pairs 'template-ID weight'",
            args.remaining() / 2
        )));
    }
    let mut comps: Vec<Component> = Vec::with_capacity(n);
    let mut weights = Vec::with_capacity(n);
    for k in 1..=n {
        let tw = args.word(&format!(
            "ID of template {k} of {n} (a fix particletemplate/sphere)"
        ))?;
        let t = w.insertion.template(&tw.text).ok_or_else(|| {
            let hint =
                super::insertion::known_ids(w.insertion.templates.iter().map(|t| t.id.as_str()));
            InputError::at(
                tw.span.clone(),
                format!(
                    "'{}' is not the ID of a fix particletemplate/sphere ({hint})",
                    tw.text
                ),
            )
        })?;
        if comps.iter().any(|c| c.template.id == t.id) {
            return Err(InputError::at(
                tw.span.clone(),
                format!("template {} is used twice in this distribution", t.id),
            ));
        }
        let basis = if number_based { "number" } else { "mass" };
        let wt = args.f64_where(&format!("{basis} weight of {}", t.id), "positive", |v| {
            v > 0.0
        })?;
        weights.push(wt);
        comps.push(Component {
            template: t.clone(),
            mass_frac: 0.0,
            number_frac: 0.0,
        });
    }
    args.finish()?;
    let sum: f64 = weights.iter().sum();
    let warn = ((sum - 1.0).abs() > 1e-10).then(|| {
        format!(
            "fix {} {}: the weights add up to {sum}, not 1: scaling them to 1",
            header.style, header.id
        )
    });
    let frac: Vec<f64> = weights.iter().map(|v| v / sum).collect();
    let masses: Vec<f64> = comps.iter().map(|c| c.template.mass_expect()).collect();
    if number_based {
        let total: f64 = frac.iter().zip(&masses).map(|(p, m)| p * m).sum();
        for (i, c) in comps.iter_mut().enumerate() {
            c.number_frac = frac[i];
            c.mass_frac = frac[i] * masses[i] / total;
        }
    } else {
        let total: f64 = frac.iter().zip(&masses).map(|(w, m)| w / m).sum();
        for (i, c) in comps.iter_mut().enumerate() {
            c.mass_frac = frac[i];
            c.number_frac = frac[i] / masses[i] / total;
        }
    }
    Ok((
        Distribution {
            id: header.id.clone(),
            group: header.group,
            seed,
            components: comps,
            defined_at: args.line().words.get(1).map(|w| w.span.clone()),
        },
        warn,
    ))
}

/// The mass% and number% tables, as LIGGGHTS prints them (number% only for
/// `/numberbased`; LIGGGHTS names the style `particledistribution/discrete` for all three).
pub fn table(d: &Distribution, style: &str) -> Vec<String> {
    let mut out = Vec::new();
    let mut part = |basis: &str, f: &dyn Fn(&Component) -> f64| {
        out.push(format!(
            "Fix particledistribution/discrete (id {}): distribution based on {basis}%:",
            d.id
        ));
        for c in &d.components {
            out.push(format!(
                "    {}: d={} (max. bounding sphere) {basis}%={}%",
                c.template.id,
                insertion::fmt_e(2.0 * c.template.r_max()),
                insertion::fmt_f(100.0 * f(c))
            ));
        }
    };
    if !style.ends_with("/numberbased") {
        part("mass", &|c| c.mass_frac);
    }
    part("number", &|c| c.number_frac);
    out
}

impl Fix for ParticleDistributionDiscrete {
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
        let seed = w.insertion.distribution(&self.header.id)?.seed;
        Some(vec![
            w.insertion.rngs.fix_state(&self.header.id, seed) as f64
        ])
    }
    fn restore_state(&mut self, w: &mut World, state: &[f64]) {
        if let [s] = *state {
            w.insertion
                .rngs
                .restore_fix(&self.header.id, true, s as i32);
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::script::lexer::{logical_lines, parse_line, Substitution};

    fn world() -> World {
        let mut w = World::new(1);
        for (id, seed, r) in [("pts1", 15485863, 0.005), ("pts2", 15485867, 0.008)] {
            let src = format!(
                "fix {id} all particletemplate/sphere {seed} atom_type 1 density constant 2500 radius constant {r}"
            );
            run(&mut w, &src, "particletemplate/sphere").unwrap();
        }
        w
    }

    fn run(w: &mut World, src: &str, style: &str) -> Result<Box<dyn Fix>> {
        let raw = logical_lines("in.t", src);
        let mut s = |_r: Substitution<'_>| -> Result<String> { Ok(String::new()) };
        let line = parse_line(&raw[0], &mut s).unwrap();
        let header = FixHeader {
            id: line.words[1].text.clone(),
            group_name: "all".into(),
            group: 1,
            style: style.into(),
        };
        let mut args = Args::new(&line, 4);
        crate::fix::find(style).unwrap()(w, header, &mut args)
    }

    #[test]
    fn prints_the_liggghts_tables() {
        let mut w = world();
        run(
            &mut w,
            "fix pdd1 all particledistribution/discrete 32452843 2 pts1 0.3 pts2 0.7",
            "particledistribution/discrete",
        )
        .unwrap();
        // the lines LIGGGHTS 3.8.0 prints for the packing tutorial
        let expect = "Fix particledistribution/discrete (id pdd1): distribution based on mass%:
    pts1: d=1.000000e-02 (max. bounding sphere) mass%=30.000000%
    pts2: d=1.600000e-02 (max. bounding sphere) mass%=70.000000%
Fix particledistribution/discrete (id pdd1): distribution based on number%:
    pts1: d=1.000000e-02 (max. bounding sphere) number%=63.708005%
    pts2: d=1.600000e-02 (max. bounding sphere) number%=36.291995%";
        assert_eq!(w.notes.join("\n"), expect);
        assert!(w.warnings.is_empty());
        let d = w.insertion.distribution("pdd1").unwrap();
        assert!((d.components[0].number_frac - 0.63708005).abs() < 1e-8);
    }

    #[test]
    fn number_based_and_normalising() {
        let mut w = world();
        run(
            &mut w,
            "fix pdd2 all particledistribution/discrete/numberbased 32452843 2 pts1 1 pts2 1",
            "particledistribution/discrete/numberbased",
        )
        .unwrap();
        assert_eq!(w.notes.len(), 3);
        // LIGGGHTS names the base style in the table of every variant
        let head = "Fix particledistribution/discrete (id pdd2): distribution based on number%:";
        assert_eq!(w.notes[0], head);
        assert!(w.notes[1].ends_with("number%=50.000000%"), "{:?}", w.notes);
        assert!(w.warnings[0].contains("add up to 2"), "{:?}", w.warnings);
        let d = w.insertion.distribution("pdd2").unwrap();
        // mass fractions from equal numbers: r^3 ratio 125 : 512
        assert!((d.components[0].mass_frac - 125.0 / 637.0).abs() < 1e-12);
    }

    /// Message part ; the line, with `@` before the word the error must point at.
    const ERRORS: &str = "
        'ptsx' is not the ID of a fix particletemplate/sphere (defined: pts1, pts2) ; fix pdd1 all particledistribution/discrete 7 2 pts1 0.5 @ptsx 0.5
        mass weight of pts1 must be positive ; fix pdd1 all particledistribution/discrete 7 1 pts1 @-1
        mass weight of pts1 must be positive ; fix pdd1 all particledistribution/discrete 7 1 pts1 @0
        template pts1 is used twice ; fix pdd1 all particledistribution/discrete 7 2 pts1 0.5 @pts1 0.5
        2 templates declared, but 1 template and weight pair(s) follow ; fix pdd1 all particledistribution/discrete 7 @2 pts1 1
        2147483648 templates declared, but 2 template ; fix pdd1 all particledistribution/discrete 7 @2147483648 pts1 1 pts2 1
        unexpected extra argument 'pts2' ; fix pdd1 all particledistribution/discrete 7 1 pts1 1 @pts2 1
        number of templates N must be positive ; fix pdd1 all particledistribution/discrete 7 @0";

    #[test]
    fn errors_point_at_the_word() {
        for row in ERRORS.lines().filter(|l| !l.trim().is_empty()) {
            let (msg, src) = row.trim().split_once(" ; ").unwrap();
            let col = src.find('@').unwrap() + 1;
            let mut w = world();
            let style = "particledistribution/discrete";
            let e = run(&mut w, &src.replace('@', ""), style).err().unwrap();
            assert!(e.message.contains(msg), "{row}: {}", e.message);
            assert_eq!(e.span.unwrap().col, col, "{row}: {}", e.message);
        }
    }
}
