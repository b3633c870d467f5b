//! Commands on particles: group, set, velocity, delete_atoms, displace_atoms.
//! A keyword of set, velocity or delete_atoms given twice keeps its last value,
//! as in LIGGGHTS, with a warning (set's `property/atom` once per property).

use crate::error::{InputError, Result};
use crate::particles::sphere_mass;
use crate::script::cursor::Seen;
use crate::script::{Args, Word};
use crate::simulation::Simulation;

/// A selection of integers written as `N`, `A:B`, `A:B:C` (every `C`-th from `A`), `A*B`,
/// `*B`, `A*`, `*`: the bounds and the increment.
fn int_range(w: &Word, what: &str) -> Result<(i64, i64, i64)> {
    let t = w.text.as_str();
    let bad = || {
        InputError::at(
            w.span.clone(),
            format!("expected {what} as N, A:B, A:B:C or A*B, found '{t}'"),
        )
    };
    let sep = t.find([':', '*']);
    match sep {
        None => {
            let v = t.parse::<i64>().map_err(|_| bad())?;
            Ok((v, v, 1))
        }
        Some(k) => {
            let (a, rest) = (&t[..k], &t[k + 1..]);
            let (b, step) = match rest.split_once(':').filter(|_| t.as_bytes()[k] == b':') {
                Some((b, c)) => (
                    b,
                    c.parse::<i64>().ok().filter(|&c| c > 0).ok_or_else(|| {
                        InputError::at(
                            w.span.clone(),
                            format!("the increment of '{t}' must be a positive integer"),
                        )
                    })?,
                ),
                None => (rest, 1),
            };
            let a = if a.is_empty() {
                i64::MIN
            } else {
                a.parse::<i64>().map_err(|_| bad())?
            };
            let b = if b.is_empty() {
                i64::MAX
            } else {
                b.parse::<i64>().map_err(|_| bad())?
            };
            if a > b {
                return Err(InputError::at(
                    w.span.clone(),
                    format!("empty range '{t}': the lower bound is above the upper"),
                ));
            }
            if step > 1 && a == i64::MIN {
                return Err(InputError::at(
                    w.span.clone(),
                    format!("'{t}': a sequence with an increment needs its first value"),
                ));
            }
            Ok((a, b, step))
        }
    }
}

/// Whether `v` is in the selection `(a, b, step)` of [`int_range`].
fn in_range(v: i64, (a, b, step): (i64, i64, i64)) -> bool {
    v >= a && v <= b && (step == 1 || (v - a) % step == 0)
}

/// The comparisons `group ID type|id` takes instead of a list (`<>`: between, inclusive).
const LOGICALS: &[&str] = &["<", "<=", ">", ">=", "==", "!=", "<>"];

/// `group ID type|id LOGICAL value [value2]`: the selection as bounds.
fn logical_range(args: &mut Args, style: &str) -> Result<(i64, i64, bool)> {
    let op = args.word("logical")?.text.as_str();
    let what = format!("{style} to compare with");
    let v = args.i64(&what)?;
    Ok(match op {
        "<" => (i64::MIN, v.saturating_sub(1), false),
        "<=" => (i64::MIN, v, false),
        ">" => (v.saturating_add(1), i64::MAX, false),
        ">=" => (v, i64::MAX, false),
        "==" => (v, v, false),
        "!=" => (v, v, true),
        _ => {
            let hi = args.i64(&format!("upper {style} of '<>'"))?;
            (v, hi, false)
        }
    })
}

/// A type selection from [`int_range`] must name types of the box (open ends are fine).
fn check_types(w: &Word, a: i64, b: i64, ntypes: usize) -> Result<()> {
    let n = ntypes as i64;
    let bad = |t: i64| t != i64::MIN && t != i64::MAX && !(1..=n).contains(&t);
    if bad(a) || bad(b) {
        let what = if a == b {
            format!("atom type {a} is")
        } else {
            format!("atom types '{}' are", w.text)
        };
        return Err(InputError::at(
            w.span.clone(),
            format!("{what} out of range: the box has {ntypes} atom type(s)"),
        ));
    }
    Ok(())
}

/// `group ID region R | type T... | id I... | subtract A B... | union A... | intersect A B... | delete`.
pub fn group(sim: &mut Simulation, args: &mut Args) -> Result<()> {
    super::require_box(sim, args, "group")?;
    let idw = args.word("group ID")?;
    super::check_id(idw, "group ID")?;
    let id = idw.text.as_str();
    let style = args.choice(
        "group style",
        &[
            "region",
            "type",
            "id",
            "variable",
            "subtract",
            "union",
            "intersect",
            "delete",
        ],
    )?;
    // an atom-style variable is evaluated before the world is borrowed for the update
    let variable_values = if style == "variable" {
        let vw = args.word("atom-style variable name")?;
        args.finish()?;
        let name = vw.text.strip_prefix("v_").unwrap_or(&vw.text);
        sim.atom_values(name)
            .map_err(|m| InputError::at(vw.span.clone(), m))?
    } else {
        Vec::new()
    };
    let w = &mut sim.world;
    if style == "delete" {
        args.finish()?;
        if id == "all" {
            return Err(InputError::at(
                idw.span.clone(),
                "group all cannot be deleted",
            ));
        }
        let bit = w.groups.require(id, &idw.span)?;
        if let Some(c) = sim.computes.iter().find(|c| c.header().group == bit) {
            return Err(InputError::at(
                idw.span.clone(),
                format!(
                    "group {id} is used by compute {} and cannot be deleted",
                    c.header().id
                ),
            ));
        }
        if let Some(d) = sim.dumps.iter().find(|d| d.group == bit) {
            return Err(InputError::at(
                idw.span.clone(),
                format!("group {id} is used by dump {} and cannot be deleted", d.id),
            ));
        }
        if let Some(f) = sim.fixes.iter().find(|f| f.header().group == bit) {
            return Err(InputError::at(
                idw.span.clone(),
                format!(
                    "group {id} is used by fix {} and cannot be deleted",
                    f.header().id
                ),
            ));
        }
        for m in w.particles.mask.iter_mut() {
            *m &= !bit;
        }
        w.groups.delete(id);
        return Ok(());
    }
    if id == "all" {
        return Err(InputError::at(
            idw.span.clone(),
            "group all always holds every particle and cannot be changed",
        ));
    }
    let n = w.particles.nlocal;
    let mut select = vec![false; n];
    match style {
        "region" => {
            let rw = args.word("region ID")?;
            let r = w.region(&rw.text).ok_or_else(|| {
                InputError::at(rw.span.clone(), format!("unknown region '{}'", rw.text))
            })?;
            for (i, s) in select.iter_mut().enumerate() {
                *s = r.contains(w.particles.x[i]);
            }
            args.finish()?;
        }
        "type" | "id" => {
            if args.is_done() {
                return Err(
                    args.error_next(format!("missing argument: expected the {style}s to select"))
                );
            }
            let value = |i: usize| {
                if style == "type" {
                    w.particles.kind[i] as i64
                } else {
                    w.particles.tag[i]
                }
            };
            if args.peek_str().is_some_and(|t| LOGICALS.contains(&t)) {
                let (a, b, not) = logical_range(args, style)?;
                args.finish()?;
                for (i, s) in select.iter_mut().enumerate() {
                    *s = (a..=b).contains(&value(i)) != not;
                }
            } else {
                let mut ranges = Vec::new();
                while !args.is_done() {
                    let v = args.word(style)?;
                    let (a, b, step) = int_range(v, style)?;
                    if style == "type" {
                        check_types(v, a, b, w.domain.ntypes)?;
                    }
                    ranges.push((a, b, step));
                }
                for (i, s) in select.iter_mut().enumerate() {
                    *s = ranges.iter().any(|&r| in_range(value(i), r));
                }
            }
        }
        "variable" => {
            for (s, v) in select.iter_mut().zip(variable_values.iter()) {
                *s = *v != 0.0;
            }
        }
        _ => {
            let mut bits = Vec::new();
            while !args.is_done() {
                let g = args.word("group ID")?;
                bits.push(w.groups.require(&g.text, &g.span)?);
            }
            let need = if style == "union" { 1 } else { 2 };
            if bits.len() < need {
                return Err(args.error_next(format!(
                    "missing argument: group {style} needs at least {need} group(s)"
                )));
            }
            for (i, s) in select.iter_mut().enumerate() {
                let m = w.particles.mask[i];
                *s = match style {
                    "union" => bits.iter().any(|b| m & b != 0),
                    "intersect" => bits.iter().all(|b| m & b != 0),
                    _ => m & bits[0] != 0 && bits[1..].iter().all(|b| m & b == 0),
                };
            }
        }
    }
    let bit = w.groups.find_or_create(id, &idw.span)?;
    let mut count = 0;
    for (i, s) in select.iter().enumerate() {
        if *s {
            w.particles.mask[i] |= bit;
            count += 1;
        }
    }
    let total = w.count(bit);
    sim.log.line(&format!(
        "  {count} atoms added to group {id} ({total} in group)"
    ));
    Ok(())
}

/// Selected owned particles for `set` and friends.
fn selection(sim: &Simulation, style: &str, idw: &Word) -> Result<Vec<usize>> {
    let w = &sim.world;
    let p = &w.particles;
    let n = p.nlocal;
    Ok(match style {
        "atom" => {
            let r = int_range(idw, "atom IDs")?;
            (0..n).filter(|&i| in_range(p.tag[i], r)).collect()
        }
        "type" => {
            let r = int_range(idw, "atom types")?;
            check_types(idw, r.0, r.1, w.domain.ntypes)?;
            (0..n).filter(|&i| in_range(p.kind[i] as i64, r)).collect()
        }
        "group" => {
            let bit = w.groups.require(&idw.text, &idw.span)?;
            (0..n).filter(|&i| p.mask[i] & bit != 0).collect()
        }
        _ => {
            let r = w.region(&idw.text).ok_or_else(|| {
                InputError::at(idw.span.clone(), format!("unknown region '{}'", idw.text))
            })?;
            (0..n).filter(|&i| r.contains(p.x[i])).collect()
        }
    })
}

/// Fail at the value just read when the mass of a selected particle, from its new radius
/// and density (`new(i)`), would not be a positive finite number.
fn check_masses(
    args: &Args,
    p: &crate::particles::Particles,
    sel: &[usize],
    new: impl Fn(usize) -> (f64, f64),
) -> Result<()> {
    for &i in sel {
        let (r, rho) = new(i);
        if let Some(msg) = crate::particles::sphere_mass_problem(r, rho) {
            return Err(args.error_last(format!("atom {}: {msg}", p.tag[i])));
        }
    }
    Ok(())
}

/// `set atom|type|group|region ID keyword value ...`.
pub fn set(sim: &mut Simulation, args: &mut Args) -> Result<()> {
    super::require_box(sim, args, "set")?;
    let style = args.choice("set style", &["atom", "type", "group", "region", "mol"])?;
    if style == "mol" {
        return Err(args.error_last("set mol is not supported by granroast (no molecules)"));
    }
    let idw = args.word(&format!("{style} ID"))?;
    let sel = selection(sim, style, idw)?;
    if args.is_done() {
        return Err(args.error_next("missing argument: expected a keyword (diameter, density, type, vx, vy, vz, omega, property/atom)"));
    }
    let mut seen = Seen::new();
    while !args.is_done() {
        let at = args.position();
        // `property/atom NAME` is one key per property
        let mut key_words = 1;
        let mut alias_key: Option<String> = None;
        let kw = args.word("set keyword")?;
        let p = &mut sim.world.particles;
        match kw.text.as_str() {
            "diameter" => {
                let d = args.f64_where("diameter", "positive", |v| v > 0.0)?;
                check_masses(args, p, &sel, |i| (0.5 * d, p.density[i]))?;
                for &i in &sel {
                    p.radius[i] = 0.5 * d;
                    p.rmass[i] = sphere_mass(p.radius[i], p.density[i]);
                }
            }
            "density" => {
                let rho = args.f64_where("density", "positive", |v| v > 0.0)?;
                check_masses(args, p, &sel, |i| (p.radius[i], rho))?;
                for &i in &sel {
                    p.density[i] = rho;
                    p.rmass[i] = sphere_mass(p.radius[i], rho);
                }
            }
            "mass" => {
                let m = args.f64_where("mass", "positive", |v| v > 0.0)?;
                for &i in &sel {
                    p.rmass[i] = m;
                    // keep the density consistent, so a later `set diameter` keeps this mass density
                    p.density[i] = m / sphere_mass(p.radius[i], 1.0);
                }
            }
            "type" => {
                let t = args.positive("atom type")?;
                if t > sim.world.domain.ntypes {
                    return Err(args.error_last(format!(
                        "atom type {t} is out of range: the box has {} type(s)",
                        sim.world.domain.ntypes
                    )));
                }
                for &i in &sel {
                    sim.world.particles.kind[i] = t;
                }
            }
            "vx" | "vy" | "vz" => {
                let d = (kw.text.as_bytes()[1] - b'x') as usize;
                let v = args.f64(&kw.text)?;
                for &i in &sel {
                    p.v[i][d] = v;
                }
            }
            "omega" => {
                let w = [args.f64("omega x")?, args.f64("omega y")?, args.f64("omega z")?];
                for &i in &sel {
                    p.omega[i] = w;
                }
            }
            "omegax" | "omegay" | "omegaz" => {
                let d = (kw.text.as_bytes()[5] - b'x') as usize;
                let v = args.f64(&kw.text)?;
                for &i in &sel {
                    p.omega[i][d] = v;
                }
            }
            "property/atom" | "property/peratom" => {
                key_words = 2;
                let nw = args.word("property name (e.g. Temp, heatSource)")?;
                alias_key = Some(format!("property/atom {}", nw.text));
                let Some(col) = p.find(&nw.text).filter(|_| !nw.text.starts_with('_')) else {
                    let names: Vec<&str> = p
                        .extra
                        .iter()
                        .map(|c| c.spec.name.as_str())
                        .filter(|n| !n.starts_with('_'))
                        .collect();
                    return Err(InputError::at(
                        nw.span.clone(),
                        format!(
                            "unknown per-particle property '{}': {}",
                            nw.text,
                            if names.is_empty() {
                                "none is defined yet (fix property/atom defines one; heat fixes define Temp and heatSource)".to_string()
                            } else {
                                format!("defined are {}", names.join(", "))
                            }
                        ),
                    ));
                };
                let width = p.column(col).spec.width;
                let mut vals = Vec::new();
                for k in 0..width {
                    vals.push(args.f64(&format!(
                        "value {} of {} ({width} per particle)",
                        k + 1,
                        nw.text
                    ))?);
                }
                if let Some(msg) = property_range_error(&nw.text, vals[0]) {
                    return Err(args.error_last(msg));
                }
                let data = p.values_mut(col);
                for &i in &sel {
                    data[i * width..(i + 1) * width].copy_from_slice(&vals);
                }
            }
            other => {
                return Err(InputError::at(
                    kw.span.clone(),
                    format!("unknown set keyword '{other}': expected diameter, density, mass, type, vx, vy, vz, omega, omegax, omegay, omegaz or property/atom"),
                ))
            }
        }
        seen.given_words_as(args, at, key_words, alias_key.take().as_deref());
    }
    for text in seen.take_warnings() {
        sim.log.warn(&text);
    }
    sim.log.line(&format!(
        "  setting atom values ... {} settings made",
        sel.len()
    ));
    Ok(())
}

/// `velocity GROUP set vx vy vz | zero linear|angular | create T SEED` (+ `sum`, `units box`).
pub fn velocity(sim: &mut Simulation, args: &mut Args) -> Result<()> {
    super::require_box(sim, args, "velocity")?;
    let gw = args.word("group ID")?;
    let bit = sim.world.groups.require(&gw.text, &gw.span)?;
    let style = args.choice(
        "velocity style",
        &["set", "zero", "create", "scale", "ramp"],
    )?;
    let sel: Vec<usize> = (0..sim.world.particles.nlocal)
        .filter(|&i| sim.world.particles.mask[i] & bit != 0)
        .collect();
    match style {
        "set" => {
            let mut v: [Option<f64>; 3] = [None; 3];
            for (d, c) in ["vx", "vy", "vz"].iter().enumerate() {
                let w = args.word(&format!("{c} (a number or NULL)"))?;
                if w.text != "NULL" {
                    v[d] = Some(crate::script::cursor::parse_f64(w, c)?);
                }
            }
            let mut sum = false;
            let mut seen = Seen::new();
            while !args.is_done() {
                let at = args.position();
                match args.choice("velocity keyword", &["sum", "units"])? {
                    "sum" => sum = args.yes_no("sum")?,
                    _ => {
                        units(args, sim.world.lattice.scaling())?;
                    }
                }
                seen.given(args, at);
            }
            for text in seen.take_warnings() {
                sim.log.warn(&text);
            }
            let p = &mut sim.world.particles;
            for &i in &sel {
                for d in 0..3 {
                    if let Some(x) = v[d] {
                        p.v[i][d] = if sum { p.v[i][d] + x } else { x };
                    }
                }
            }
        }
        "zero" => {
            let what = args.choice("velocity zero mode", &["linear", "angular"])?;
            args.finish()?;
            use crate::particles::momentum::{periodic_lengths, zero_angular, zero_linear};
            let lengths = periodic_lengths(&sim.world.domain);
            let p = &mut sim.world.particles;
            if what == "linear" {
                zero_linear(p, &sel, [true; 3]);
            } else {
                zero_angular(p, &sel, lengths);
            }
        }
        "create" => velocity_create(sim, args, &sel)?,
        _ => {
            return Err(args.error_last(format!(
                "velocity {style} is not supported yet by granroast"
            )));
        }
    }
    Ok(())
}

/// `delete_atoms group G | region R`.
pub fn delete_atoms(sim: &mut Simulation, args: &mut Args) -> Result<()> {
    super::require_box(sim, args, "delete_atoms")?;
    let style = args.choice(
        "delete_atoms style",
        &["group", "region", "overlap", "porosity"],
    )?;
    if style == "overlap" || style == "porosity" {
        return Err(args.error_last(format!(
            "delete_atoms {style} is not supported yet by granroast"
        )));
    }
    let idw = args.word(&format!("{style} ID"))?;
    let sel = selection(sim, style, idw)?;
    let mut compress = true;
    let mut seen = Seen::new();
    while !args.is_done() {
        let at = args.position();
        match args.choice("delete_atoms keyword", &["compress", "mol"])? {
            "compress" => compress = args.yes_no("compress")?,
            _ => {
                if args.yes_no("mol")? {
                    return Err(args.error_last("delete_atoms mol yes: granroast has no molecules"));
                }
            }
        }
        seen.given(args, at);
    }
    for text in seen.take_warnings() {
        sim.log.warn(&text);
    }
    let p = &mut sim.world.particles;
    p.clear_ghosts();
    let mut keep = vec![true; p.nlocal];
    for &i in &sel {
        keep[i] = false;
    }
    p.retain_local(&keep);
    if compress {
        renumber_ids(&mut sim.world);
    }
    sim.world.neighbor.force_rebuild = true;
    sim.log.line(&format!(
        "  deleted {} atoms, new total = {}",
        sel.len(),
        sim.world.particles.nlocal
    ));
    Ok(())
}

/// `compress yes` (the default, as LIGGGHTS): give the remaining particles the IDs 1..N in
/// the order of their old IDs, and carry the contact history keys over to the new IDs.
fn renumber_ids(w: &mut crate::world::World) {
    let p = &mut w.particles;
    let mut order: Vec<usize> = (0..p.nlocal).collect();
    order.sort_by_key(|&i| p.tag[i]);
    let mut new_id = std::collections::HashMap::with_capacity(order.len());
    for (k, &i) in order.iter().enumerate() {
        let t = k as i64 + 1;
        new_id.insert(p.tag[i], t);
        p.tag[i] = t;
    }
    for ids in w.neighbor.list.ids.iter_mut() {
        // pairs with a deleted particle keep an ID no particle has, so their history is dropped
        *ids = match (new_id.get(&ids[0]), new_id.get(&ids[1])) {
            (Some(&a), Some(&b)) => [a, b],
            _ => [0, 0],
        };
    }
}

/// `displace_atoms group move dx dy dz [units box]`.
pub fn displace_atoms(sim: &mut Simulation, args: &mut Args) -> Result<()> {
    super::require_box(sim, args, "displace_atoms")?;
    let gw = args.word("group ID")?;
    let bit = sim.world.groups.require(&gw.text, &gw.span)?;
    let style = args.word("displacement style (move)")?;
    if style.text != "move" {
        return Err(InputError::at(
            style.span.clone(),
            format!(
                "displace_atoms style '{}' is not supported yet by granroast: use move",
                style.text
            ),
        ));
    }
    let d = [args.f64("dx")?, args.f64("dy")?, args.f64("dz")?];
    if args.eat("units") {
        units(args, sim.world.lattice.scaling())?;
    }
    args.finish()?;
    let p = &mut sim.world.particles;
    for i in 0..p.nlocal {
        if p.mask[i] & bit != 0 {
            for k in 0..3 {
                p.x[i][k] += d[k];
            }
        }
    }
    sim.world.neighbor.force_rebuild = true;
    Ok(())
}

/// The value of a `units` keyword: `box` (LIGGGHTS 3.8.0's default for these commands), or
/// `lattice`, the same while the lattice spacings are 1 (no `lattice` command); with
/// another lattice LIGGGHTS scales the values by its spacings, which granroast does not yet
/// do: an error ([`unscaled_lattice`]).
fn units(args: &mut Args, lattice: Option<&str>) -> Result<()> {
    if args.choice("units", &["box", "lattice"])? == "lattice" {
        if let Some(style) = lattice {
            return Err(args.error_last(unscaled_lattice(style)));
        }
    }
    Ok(())
}

/// The error of `units lattice` while a lattice with spacings other than 1 is defined.
pub(crate) fn unscaled_lattice(style: &str) -> String {
    format!(
        "units lattice with a {style} lattice defined is not supported yet by granroast (LIGGGHTS scales the values by the lattice spacings): give them in box units (units box, the default)"
    )
}

/// Range rules of per-particle properties set by `set ... property/atom` (and by the
/// insertion fixes' `set_property`).
pub(crate) fn property_range_error(name: &str, v: f64) -> Option<String> {
    match name {
        "roastDegree" if !(0.0..=1.0).contains(&v) => {
            Some(format!("roastDegree must be between 0 and 1, found {v}"))
        }
        "Temp" if v < 0.0 => Some(format!("Temp must be >= 0 K, found {v}")),
        _ => None,
    }
}

/// `velocity G create T SEED [dist uniform|gaussian] [mom yes|no] [rot no] [sum yes|no] [loop all|local|geom]`:
/// random velocities scaled to the temperature T (LAMMPS semantics: each particle's draw is
/// divided by sqrt(m); with `mom yes` the group's momentum is removed; T counts 3N-3 degrees
/// of freedom). Particles are visited in atom-ID order, so the result does not depend on
/// their storage order; the random numbers are not those of LAMMPS.
fn velocity_create(sim: &mut Simulation, args: &mut Args, sel: &[usize]) -> Result<()> {
    use rand::{Rng, SeedableRng};
    let t_target = args.f64_where("temperature", ">= 0", |v| v >= 0.0)?;
    let seed = args.i64("random seed")?;
    if seed <= 0 {
        return Err(args.error_last("the random seed must be a positive integer"));
    }
    let (mut gaussian, mut mom, mut sum) = (false, true, false);
    let mut seen = Seen::new();
    while !args.is_done() {
        let at = args.position();
        match args.choice(
            "velocity create keyword",
            &["dist", "mom", "rot", "sum", "loop", "units", "temp", "bias"],
        )? {
            "dist" => {
                gaussian = args.choice("distribution", &["uniform", "gaussian"])? == "gaussian"
            }
            "mom" => mom = args.yes_no("mom")?,
            "rot" => {
                if args.yes_no("rot")? {
                    return Err(args
                        .error_last("velocity create rot yes is not supported yet by granroast"));
                }
            }
            "sum" => sum = args.yes_no("sum")?,
            "loop" => {
                args.choice("loop style", &["all", "local", "geom"])?;
            }
            "units" => {
                units(args, sim.world.lattice.scaling())?;
            }
            kw => {
                return Err(args.error_last(format!(
                    "velocity create keyword '{kw}' is not supported yet by granroast"
                )))
            }
        }
        seen.given(args, at);
    }
    for text in seen.take_warnings() {
        sim.log.warn(&text);
    }
    let kb = crate::compute::temp::boltzmann(sim.world.units);
    let p = &mut sim.world.particles;
    let mut order: Vec<usize> = sel.to_vec();
    order.sort_by_key(|&i| p.tag[i]);
    let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(seed as u64);
    let draw = |rng: &mut rand_chacha::ChaCha8Rng| -> f64 {
        if gaussian {
            // Box-Muller
            let u1: f64 = 1.0 - rng.random::<f64>();
            let u2: f64 = rng.random::<f64>();
            (-2.0 * u1.ln()).sqrt() * (2.0 * std::f64::consts::PI * u2).cos()
        } else {
            rng.random::<f64>() - 0.5
        }
    };
    let mut vnew: Vec<[f64; 3]> = Vec::with_capacity(order.len());
    for &i in &order {
        let f = 1.0 / p.rmass[i].sqrt();
        vnew.push([draw(&mut rng) * f, draw(&mut rng) * f, draw(&mut rng) * f]);
    }
    if mom && !order.is_empty() {
        let mut pm = [0.0; 3];
        let mut m = 0.0;
        for (k, &i) in order.iter().enumerate() {
            m += p.rmass[i];
            for d in 0..3 {
                pm[d] += p.rmass[i] * vnew[k][d];
            }
        }
        for v in vnew.iter_mut() {
            for d in 0..3 {
                v[d] -= pm[d] / m;
            }
        }
    }
    let dof = (3 * order.len()) as f64 - 3.0;
    let mv2: f64 = order
        .iter()
        .enumerate()
        .map(|(k, &i)| {
            p.rmass[i]
                * (vnew[k][0] * vnew[k][0] + vnew[k][1] * vnew[k][1] + vnew[k][2] * vnew[k][2])
        })
        .sum();
    let t_now = if dof > 0.0 { mv2 / (dof * kb) } else { 0.0 };
    let scale = if t_now > 0.0 {
        (t_target / t_now).sqrt()
    } else {
        0.0
    };
    for (k, &i) in order.iter().enumerate() {
        for d in 0..3 {
            let v = vnew[k][d] * scale;
            p.v[i][d] = if sum { p.v[i][d] + v } else { v };
        }
    }
    Ok(())
}
