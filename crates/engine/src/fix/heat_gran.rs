//! `fix ID group heat/gran initial_temperature T0 [contact_area overlap|constant A|projection]
//! [area_correction yes|no] [store_contact_data yes|no]` (also spelt `heat/gran/conduction`):
//! heat conduction between particles in contact and with walls at a
//! temperature, and the explicit Euler update of the particle temperatures.
//!
//! Per step: the contact pass sums `Q_i` (see [`crate::heat`]) from the
//! temperatures at the start of the step, walls add their terms in
//! `post_force`, and `final_integrate` applies, for particles of the group,
//!
//! ```text
//! T_i += dt (Q_i + S_i) / (m_i cp_i)
//! ```
//!
//! with `S_i` the heat source. Particles outside the group exchange heat with
//! members but keep their temperature. As in LIGGGHTS 3.8.0 the setup before
//! the first step computes only the wall terms.
//!
//! Explicit Euler is stable only for `dt < m cp / sum(hc)`; the fix checks this
//! at the start of each run and after each neighbor rebuild and warns with
//! the particle's ID and the largest stable step.
//!
//! A keyword given twice warns at the second: `contact_area`, `area_correction`
//! and `store_contact_data` keep their last value, `initial_temperature` its
//! first, each as LIGGGHTS 3.8.0 does (its `heat/gran` reads no keyword after a
//! second `initial_temperature`; its `heat/gran/conduction` stops there with
//! "unknown keyword", and so does granroast's).

use super::{Fix, FixHeader, Hooks, PerParticle};
use crate::error::{InputError, Result, Span};
use crate::heat::{AreaMode, Conduction, StabilityWatch};
use crate::particles::{PropId, PropSpec};
use crate::script::cursor::{times, Seen};
use crate::script::Args;
use crate::world::World;

/// Options shared with `fix heat/gran/roasting`.
#[derive(Clone, Debug)]
pub struct HeatOptions {
    /// Initial temperature of every particle.
    pub initial_temperature: f64,
    /// Contact area mode.
    pub area: AreaMode,
    /// Scale overlaps by (Y*/Y*orig)^(2/3).
    pub area_correction: bool,
    /// Keep per-particle contact counts, areas and wall coefficients.
    pub store_contact_data: bool,
}

impl Default for HeatOptions {
    /// The defaults of the keywords (initial_temperature is required, so 0 here).
    fn default() -> Self {
        HeatOptions {
            initial_temperature: 0.0,
            area: AreaMode::Overlap,
            area_correction: false,
            store_contact_data: false,
        }
    }
}

/// Run the explicit-Euler stability check when it is due (see
/// [`crate::heat::StabilityWatch`]) and queue a warning in `w.warnings` if the step is
/// unstable for a particle of `group` (the first violation of a run only).
pub fn check_stability(w: &mut World, group: u32, capacity: &[f64], cols: &HeatColumns) {
    let builds = w.neighbor.builds;
    if !w
        .conduction
        .as_ref()
        .is_some_and(|c| c.stability.due(builds))
    {
        return;
    }
    let msg = stability_check(w, group, capacity, cols);
    if let Some(c) = w.conduction.as_mut() {
        c.stability.checked(builds, msg.is_some());
    }
    w.warnings.extend(msg);
}

/// Parse one of the heat/gran keywords at the cursor; Ok(false) if the word is not one.
/// Each keyword is noted in `seen` (a repeat warns there); `style` is the fix's style, for
/// the warning about a second `initial_temperature`.
pub fn parse_heat_keyword(
    args: &mut Args,
    opts: &mut HeatOptions,
    seen: &mut Seen,
    style: &str,
) -> Result<bool> {
    let Some(k) = args.peek_str() else {
        return Ok(false);
    };
    let at = args.position();
    match k {
        "initial_temperature" => {
            let kw = args.word("keyword")?;
            let t0 = args.f64_where("initial_temperature", ">= 0 K", |v| v >= 0.0)?;
            match seen.repeat("initial_temperature", &kw.span) {
                None => opts.initial_temperature = t0,
                Some((first, count)) => {
                    let msg = second_t0_message(args, style, &first, count, opts);
                    seen.warn(&kw.span, &msg);
                }
            }
            return Ok(true);
        }
        "contact_area" => {
            args.word("keyword")?;
            opts.area = match args
                .choice("contact_area mode", &["overlap", "constant", "projection"])?
            {
                "overlap" => AreaMode::Overlap,
                "projection" => AreaMode::Projection,
                _ => AreaMode::Constant(args.f64_where("contact area", "positive", |v| v > 0.0)?),
            };
        }
        "area_correction" => {
            args.word("keyword")?;
            opts.area_correction = args.yes_no("area_correction")?;
        }
        "store_contact_data" => {
            args.word("keyword")?;
            opts.store_contact_data = args.yes_no("store_contact_data")?;
        }
        _ => return Ok(false),
    }
    seen.given(args, at);
    Ok(true)
}

/// The warning at a second `initial_temperature`: the first value stays, as in LIGGGHTS.
fn second_t0_message(
    args: &Args,
    style: &str,
    first: &Span,
    count: usize,
    opts: &HeatOptions,
) -> String {
    let head = format!(
        "initial_temperature is given {} (first at column {}); the first value, {}, is used",
        times(count),
        first.col,
        opts.initial_temperature
    );
    if style == "heat/gran/roasting" {
        return format!("{head}, as fix heat/gran does in LIGGGHTS");
    }
    if args.is_done() {
        format!("{head}, as in LIGGGHTS")
    } else {
        format!(
            "{head}, as in LIGGGHTS, whose heat/gran also ignores every word after this one \
             (granroast reads them)"
        )
    }
}

/// The columns a heat fix owns.
#[derive(Clone, Copy, Debug)]
pub struct HeatColumns {
    /// `Temp`.
    pub temp: PropId,
    /// `heatFlux`.
    pub flux: PropId,
    /// `heatSource`.
    pub source: PropId,
    /// `directionalHeatFlux` (3 values).
    pub dirflux: PropId,
    /// Sum of contact conductances (internal).
    pub conductance: PropId,
    /// `nContactsConduction`, `contactAreaConduction` with store_contact_data.
    pub contact_data: Option<(PropId, PropId)>,
    /// `wallHeattransferCoeff` with store_contact_data.
    pub wall_data: Option<PropId>,
}

fn column(
    w: &mut World,
    name: &str,
    width: usize,
    default: f64,
    forward: bool,
    reverse: bool,
) -> PropId {
    w.particles.register(PropSpec {
        name: name.into(),
        width,
        default,
        forward,
        reverse,
    })
}

/// Register the heat columns (they exist from the fix line on, so `set` works before the first run).
pub fn register_columns(
    w: &mut World,
    header: &FixHeader,
    opts: &HeatOptions,
    span: &Span,
) -> Result<HeatColumns> {
    if let Some(owner) = w.heat_owner.as_ref().filter(|o| **o != header.id) {
        let _ = owner;
        return Err(InputError::at(
            span.clone(),
            format!(
                "fix {}: another heat fix already defines the particle temperature: only one of heat/gran, heat/gran/conduction and heat/gran/roasting may be used (heat would be counted twice)",
                header.id
            ),
        ));
    }
    // a user's property/atom fix of one of these names: replaced, or an error (as LIGGGHTS)
    for (name, default) in [
        ("Temp", opts.initial_temperature),
        ("heatFlux", 0.0),
        ("heatSource", 0.0),
        (crate::simulation::DIRFLUX, 0.0),
    ] {
        super::property_atom::hand_over(w, name, default, &header.id, span)?;
    }
    if opts.store_contact_data {
        for name in [
            "nContactsConduction",
            "contactAreaConduction",
            "wallHeattransferCoeff",
            "wallTemp",
        ] {
            super::property_atom::hand_over(w, name, 0.0, &header.id, span)?;
        }
    }
    w.heat_owner = Some(header.id.clone());
    let temp = column(w, "Temp", 1, opts.initial_temperature, true, false);
    let flux = column(w, "heatFlux", 1, 0.0, false, true);
    let source = column(w, "heatSource", 1, 0.0, false, false);
    let dirflux = column(w, crate::simulation::DIRFLUX, 3, 0.0, false, true);
    let conductance = column(w, "_heatConductanceSum", 1, 0.0, false, true);
    let (contact_data, wall_data) = if opts.store_contact_data {
        (
            Some((
                column(w, "nContactsConduction", 1, 0.0, false, true),
                column(w, "contactAreaConduction", 1, 0.0, false, true),
            )),
            Some(column(w, "wallHeattransferCoeff", 1, 0.0, false, false)),
        )
    } else {
        (None, None)
    };
    // wallTemp exists in LIGGGHTS with store_contact_data and stays 0 for primitive walls
    if opts.store_contact_data {
        column(w, "wallTemp", 1, 0.0, false, false);
    }
    Ok(HeatColumns {
        temp,
        flux,
        source,
        dirflux,
        conductance,
        contact_data,
        wall_data,
    })
}

/// Per-type material values a heat fix needs, with range checks.
pub fn heat_materials(
    w: &World,
    who: &str,
    need_conductivity: bool,
) -> Result<(Vec<f64>, Vec<f64>)> {
    let n = w.domain.ntypes;
    let cp = w.props.per_type("thermalCapacity", n, who)?;
    check_positive(w, "thermalCapacity", &cp)?;
    let k = if need_conductivity {
        let k = w.props.per_type("thermalConductivity", n, who)?;
        check_positive(w, "thermalConductivity", &k)?;
        k
    } else {
        vec![0.0; n]
    };
    Ok((k, cp))
}

fn check_positive(w: &World, name: &str, vals: &[f64]) -> Result<()> {
    check_per_type(w, name, vals, "positive", |v| v > 0.0)
}

/// Check every per-type value of property `name` against `ok`; the error points at the value.
pub fn check_per_type(
    w: &World,
    name: &str,
    vals: &[f64],
    rule: &str,
    ok: impl Fn(f64) -> bool,
) -> Result<()> {
    for (t, v) in vals.iter().enumerate() {
        if !ok(*v) {
            let p = w.props.get(name).expect("looked up before");
            let span = p
                .value_spans
                .get(t)
                .cloned()
                .unwrap_or_else(|| p.span.clone());
            return Err(InputError::at(
                span,
                format!("{name} of type {} must be {rule}, found {v}", t + 1),
            ));
        }
    }
    Ok(())
}

/// The overlap scale factors of area_correction, per type pair.
pub fn area_factors(w: &World, who: &str) -> Result<Vec<f64>> {
    let n = w.domain.ntypes;
    let y = w.props.per_type("youngsModulus", n, who)?;
    let nu = w.props.per_type("poissonsRatio", n, who)?;
    let y0 = w.props.per_type("youngsModulusOriginal", n, who)?;
    check_positive(w, "youngsModulusOriginal", &y0)?;
    // LIGGGHTS' stress-strain exponent: 1 for the Hooke models (hooke, hooke/stiffness,
    // hooke/hysteresis), 3/2 for the Hertz ones
    let hooke = w.pair.as_ref().is_some_and(|p| p.model.normal.is_linear());
    let mut f = vec![0.0; n * n];
    for i in 0..n {
        for j in 0..n {
            let yeff = 1.0 / ((1.0 - nu[i] * nu[i]) / y[i] + (1.0 - nu[j] * nu[j]) / y[j]);
            let yorig = 1.0 / ((1.0 - nu[i] * nu[i]) / y0[i] + (1.0 - nu[j] * nu[j]) / y0[j]);
            let ratio = yeff / yorig;
            f[i * n + j] = if hooke { ratio } else { ratio.powf(2.0 / 3.0) };
        }
    }
    Ok(f)
}

/// The conduction fix.
pub struct HeatGran {
    header: FixHeader,
    opts: HeatOptions,
    cols: HeatColumns,
    capacity: Vec<f64>,
}

/// Parse `fix ID group heat/gran ...`.
pub fn create(w: &mut World, header: FixHeader, args: &mut Args) -> Result<Box<dyn Fix>> {
    let span = args.line().words[0].span.clone();
    let mut opts = HeatOptions::default();
    let mut seen = Seen::new();
    while !args.is_done() {
        if let (Some("initial_temperature"), Some(first), "heat/gran/conduction") = (
            args.peek_str(),
            seen.first("initial_temperature"),
            header.style.as_str(),
        ) {
            return Err(args.error_next(format!(
                "initial_temperature is given twice (first at column {}): give it once (LIGGGHTS's heat/gran/conduction stops here with 'unknown keyword'; its heat/gran keeps the first)",
                first.col
            )));
        }
        if !parse_heat_keyword(args, &mut opts, &mut seen, &header.style)? {
            let k = args.peek_str().unwrap_or("");
            let msg = if k == "conduction"
                || k == "time_scale"
                || k == "delete_below"
                || k == "parameters"
            {
                format!(
                    "keyword '{k}' belongs to fix heat/gran/roasting, not {}",
                    header.style
                )
            } else {
                format!(
                    "unknown keyword '{k}' for fix {}: expected initial_temperature, contact_area, area_correction or store_contact_data",
                    header.style
                )
            };
            return Err(args.error_next(msg));
        }
    }
    if !seen.contains("initial_temperature") {
        return Err(args.error_next(format!(
            "fix {} needs 'initial_temperature T0'",
            header.style
        )));
    }
    if opts.area_correction && opts.area != AreaMode::Overlap {
        return Err(args.error_last("area_correction yes works only with contact_area overlap"));
    }
    let cols = register_columns(w, &header, &opts, &span)?;
    w.warnings.extend(seen.take_warnings());
    Ok(Box::new(HeatGran {
        header,
        opts,
        cols,
        capacity: Vec::new(),
    }))
}

/// Build the conduction set-up of a heat fix for the contact pass and walls.
pub fn conduction_setup(
    w: &World,
    header: &FixHeader,
    opts: &HeatOptions,
    cols: &HeatColumns,
    conductivity: Vec<f64>,
    enabled: bool,
) -> Result<Conduction> {
    let who = format!("fix {} {}", header.id, header.style);
    let area_factor = if opts.area_correction && enabled {
        Some(area_factors(w, &who)?)
    } else {
        None
    };
    Ok(Conduction {
        fix_id: header.id.clone(),
        group: header.group,
        enabled,
        conductivity,
        area: opts.area,
        area_factor,
        ntypes: w.domain.ntypes,
        temp: cols.temp,
        flux: cols.flux,
        dirflux: cols.dirflux,
        sum_dirflux: true,
        conductance: cols.conductance,
        stability: StabilityWatch::default(),
        contact_data: cols.contact_data,
        wall_data: cols.wall_data,
    })
}

/// Warn if explicit Euler is unstable for some particle of the group: dt > m cp / sum(hc).
///
/// Each thread looks through its range of the pass's ranges for the particle of the
/// smallest limit (the first of equal ones); the ranges' are then taken in order, so the
/// particle named is the one a look through all particles finds.
pub fn stability_check(
    w: &World,
    group: u32,
    temp_capacity: &[f64],
    cols: &HeatColumns,
) -> Option<String> {
    let p = &w.particles;
    let g = p.values(cols.conductance);
    let bounds = crate::parallel::range_bounds(&w.ranges, p.nlocal);
    let mut worst: crate::parallel::PerThread<Option<(usize, f64)>> =
        bounds.windows(2).map(|_| None).collect();
    let tasks = worst.iter_mut().zip(bounds.windows(2));
    w.workers.run_ranges(tasks, |(worst, r)| {
        let limits = (r[0]..r[1])
            .filter(|&i| p.mask[i] & group != 0 && g[i] > 0.0)
            .map(|i| (i, p.rmass[i] * temp_capacity[p.kind[i] - 1] / g[i]));
        *worst = first_smallest(limits);
    });
    let (i, limit) = first_smallest(worst.into_iter().flatten())?;
    (w.dt > limit).then(|| {
        format!(
            "heat conduction is unstable: particle {} has m cp / sum(hc) = {:.4e} s < timestep {:.4e} s; use a timestep below {:.4e} s",
            p.tag[i], limit, w.dt, limit
        )
    })
}

/// The first of the `(particle, limit)` values with the smallest limit. A limit that is
/// not a number (an infinite mass over an infinite conductance) is left out: kept, it
/// would win or lose by where the ranges are cut.
fn first_smallest(limits: impl Iterator<Item = (usize, f64)>) -> Option<(usize, f64)> {
    limits
        .filter(|l| !l.1.is_nan())
        .reduce(|a, b| if b.1 < a.1 { b } else { a })
}

/// The temperature update `T += dt (Q + S) / (m cp)` for particles of `group`.
pub fn integrate_temperature(w: &mut World, group: u32, capacity: &[f64], cols: &HeatColumns) {
    let dt = w.dt;
    let p = &mut w.particles;
    let n = p.nlocal;
    let bounds = crate::parallel::range_bounds(&w.ranges, n);
    let mut temp = std::mem::take(&mut p.extra[cols.temp.0].data);
    let tasks = crate::parallel::range_tasks(&mut temp[..n], &bounds);
    let (flux, source) = (p.values(cols.flux), p.values(cols.source));
    let (mask, kind, rmass) = (&p.mask, &p.kind, &p.rmass);
    // each thread its range of particles (each is updated on its own)
    w.workers.run_ranges(tasks, |(temp, r)| {
        let c = TempColumns {
            flux: &flux[r.clone()],
            source: &source[r.clone()],
            mask: &mask[r.clone()],
            kind: &kind[r.clone()],
            rmass: &rmass[r],
        };
        crate::simd::vectorised(
            #[inline(always)]
            || update_temperatures(temp, c, capacity, group, dt),
        );
    });
    p.extra[cols.temp.0].data = temp;
}

/// What the temperature update of a range of particles reads.
#[derive(Clone, Copy)]
struct TempColumns<'a> {
    flux: &'a [f64],
    source: &'a [f64],
    mask: &'a [u32],
    kind: &'a [usize],
    rmass: &'a [f64],
}

/// `T += dt (Q + S) / (m cp)` for the particles of `group` among `temp` (the others keep
/// their temperature). Written without a branch, so that with one particle type the loop
/// runs in vector registers (the division is most of its cost).
#[inline(always)]
fn update_temperatures(
    temp: &mut [f64],
    c: TempColumns<'_>,
    capacity: &[f64],
    group: u32,
    dt: f64,
) {
    let n = temp.len();
    let (flux, source, mask, rmass) = (&c.flux[..n], &c.source[..n], &c.mask[..n], &c.rmass[..n]);
    let step = |t: f64, i: usize, cp: f64| {
        let q = flux[i] + source[i];
        let dtemp = q * dt / (rmass[i] * cp);
        if mask[i] & group != 0 {
            t + dtemp
        } else {
            t
        }
    };
    if let [cp] = *capacity {
        for (i, t) in temp.iter_mut().enumerate() {
            *t = step(*t, i, cp);
        }
    } else {
        let kind = &c.kind[..n];
        for (i, t) in temp.iter_mut().enumerate() {
            *t = step(*t, i, capacity[kind[i] - 1]);
        }
    }
}

/// Total thermal energy `sum m cp T` of the group.
pub fn thermal_energy(w: &World, group: u32, capacity: &[f64], temp: PropId) -> f64 {
    let p = &w.particles;
    let t = p.values(temp);
    (0..p.nlocal)
        .filter(|&i| p.mask[i] & group != 0)
        .map(|i| p.rmass[i] * capacity.get(p.kind[i] - 1).copied().unwrap_or(0.0) * t[i])
        .fold(0.0, |a, b| a + b)
}

impl Fix for HeatGran {
    fn header(&self) -> &FixHeader {
        &self.header
    }
    fn hooks(&self) -> Hooks {
        Hooks::FINAL_INTEGRATE | Hooks::END_OF_STEP
    }
    fn init(&mut self, w: &mut World) -> Result<()> {
        let who = format!("fix {} {}", self.header.id, self.header.style);
        let (k, cp) = heat_materials(w, &who, true)?;
        self.capacity = cp;
        w.conduction = Some(conduction_setup(
            w,
            &self.header,
            &self.opts,
            &self.cols,
            k,
            true,
        )?);
        Ok(())
    }
    fn setup(&mut self, _w: &mut World) {}
    fn leaves_motion_alone(&self) -> bool {
        // the temperature update reads heat flows, temperatures and masses; the
        // stability check conductances and masses
        true
    }
    fn final_integrate(&mut self, w: &mut World) {
        integrate_temperature(w, self.header.group, &self.capacity, &self.cols);
    }
    fn end_of_step(&mut self, w: &mut World) {
        check_stability(w, self.header.group, &self.capacity, &self.cols);
    }
    fn scalar(&self, w: &World) -> Option<f64> {
        Some(thermal_energy(
            w,
            self.header.group,
            &self.capacity,
            self.cols.temp,
        ))
    }
    fn per_particle(&self) -> Option<PerParticle> {
        Some(PerParticle::Column(self.cols.temp, 1))
    }
    fn remove(&mut self, w: &mut World) {
        w.conduction = None;
        w.heat_owner = None;
    }
}

#[cfg(test)]
mod tests {
    use super::first_smallest;

    #[test]
    fn the_ranges_smallest_limits_taken_in_order_name_the_first_smallest_of_all() {
        // limits with many ties, cut into ranges anywhere: the smallest of each range's
        // smallest is the first smallest of all (the particle a look through all names)
        let mut lcg = crate::test_rng::Lcg::new(3);
        for _ in 0..200 {
            let n = 1 + (lcg.uniform() * 40.0) as usize;
            // a few limits that are not numbers among them
            let limits: Vec<(usize, f64)> = (0..n)
                .map(|i| (i, (lcg.uniform() * 4.4).floor()))
                .map(|(i, l)| (i, if l >= 4.0 { f64::NAN } else { l }))
                .collect();
            let all = first_smallest(limits.iter().copied());
            let min = limits.iter().map(|l| l.1).fold(f64::INFINITY, f64::min);
            let first = limits.iter().position(|l| l.1 == min);
            assert_eq!(all, first.map(|i| (i, min)), "the first of the smallest");
            let mut cuts: Vec<usize> = (0..3)
                .map(|_| (lcg.uniform() * n as f64) as usize)
                .collect();
            cuts.sort_unstable();
            let bounds: Vec<usize> = [0].into_iter().chain(cuts).chain([n]).collect();
            let ranges = bounds
                .windows(2)
                .map(|b| first_smallest(limits[b[0]..b[1]].iter().copied()));
            assert_eq!(first_smallest(ranges.flatten()), all, "cut at {bounds:?}");
        }
    }
}
