//! `fix ID group heat/gran/roasting initial_temperature T0 [heat/gran keywords]
//! [conduction yes|no] [time_scale ts] [delete_below r0] [parameters p1 p2 p3 p4]`:
//! heat conduction as `fix heat/gran/conduction` plus the progress of a
//! solid-solid reaction (roasting, drying), logged per particle as
//! `roastDegree = m_roasted / m_particle`.
//!
//! The contract is the user's documentation (shared/spec/fix_heat_gran_roasting.txt),
//! read as shared/spec/roasting-decisions.md says. Per particle of the group,
//! after the heat flow `Q` of the step is summed (conduction + heat source),
//! with `lh` = roastHeat and `Tr` = roastTemp of its type, `RD` = roastDegree:
//!
//! ```text
//! endothermic (lh < 0), if T > Tr and RD < 1:
//!     mdot = -Q/lh (only if Q > 0)  -  m cp (T - Tr) / dt / lh,   capped so that RD + mdot dt/m <= 1
//! exothermic (lh >= 0), if T > Tr and RD < 1:
//!     tau = ts d,   dRD = (1 - RD)(1 - exp(-dt/tau)),   mdot = m dRD / dt
//! then   RD += mdot dt / m,   Q += mdot lh,   T += dt Q / (m cp)
//! ```
//!
//! Term (1) absorbs the heat flowing in, term (2) pulls a particle that is
//! above `Tr` (e.g. after `set`) back to `Tr` in one step. A particle held
//! above `Tr` for a time t reaches `RD = 1 - exp(-t/tau)` exactly. The
//! reaction is irreversible (RD never decreases) and stops at RD = 1.
//!
//! Global scalar `f_ID`: thermal energy `sum m cp T` of the group. Global
//! vector: `[1]` thermal energy, `[2]` roasted mass `sum m RD`, `[3]` roasted mass
//! fraction, `[4]` net reaction heat released so far (J, exothermic positive),
//! `[5]` (granroast) heat that entered the group through walls, heat sources and
//! particles outside the group (J), so that `[1]` = initial + `[4]` + `[5]`.

use super::heat_gran::{
    check_per_type, check_stability, conduction_setup, heat_materials, parse_heat_keyword,
    register_columns, thermal_energy, HeatColumns, HeatOptions,
};
use super::roast_sweep::{roast_particles, RoastParams};
use super::{Fix, FixHeader, Hooks, PerParticle};
use crate::error::{InputError, Result, Span};
use crate::heat::AreaMode;
use crate::particles::{PropId, PropSpec};
use crate::script::cursor::Seen;
use crate::script::Args;
use crate::world::World;

/// The roasting fix.
pub struct HeatGranRoasting {
    header: FixHeader,
    span: Span,
    opts: HeatOptions,
    conduction: bool,
    /// Time scale ts (s/m): tau = ts * diameter.
    time_scale: Option<f64>,
    delete_below: Option<f64>,
    cols: HeatColumns,
    roast: PropId,
    capacity: Vec<f64>,
    roast_heat: Vec<f64>,
    roast_temp: Vec<f64>,
    /// Net reaction heat released so far (J).
    released: f64,
    /// Heat that entered the group so far (J).
    heat_in: f64,
    /// The step's sums by blocks of particles (see `roast_sweep`).
    block_sums: Vec<[f64; 2]>,
}

/// Parse the fix line.
pub fn create(w: &mut World, header: FixHeader, args: &mut Args) -> Result<Box<dyn Fix>> {
    let span = args.line().words[0].span.clone();
    let mut opts = HeatOptions::default();
    let mut seen = Seen::new();
    let mut conduction = true;
    let mut time_scale: Option<(f64, Span)> = None;
    let mut parameters: Option<(f64, Span)> = None;
    let mut delete_below = None;
    while !args.is_done() {
        if parse_heat_keyword(args, &mut opts, &mut seen, &header.style)? {
            continue;
        }
        let at = args.position();
        let k = args.word("keyword")?;
        match k.text.as_str() {
            "conduction" => conduction = args.yes_no("conduction")?,
            "time_scale" => {
                let ts = args.f64_where("time_scale", "positive (s/m: tau = ts * diameter)", |v| v > 0.0)?;
                time_scale = Some((ts, k.span.clone()));
            }
            "delete_below" => {
                delete_below = Some(args.f64_where("delete_below radius", ">= 0", |v| v >= 0.0)?);
            }
            "parameters" => {
                let p1 = args.f64_where("parameters p1 (the time scale)", "positive", |v| v > 0.0)?;
                for n in 2..=4 {
                    let v = args.f64(&format!("parameters p{n}"))?;
                    if v != 0.0 {
                        return Err(args.error_last(format!(
                            "parameters p{n} = {v}: the meaning of p2, p3 and p4 is not defined by the documentation of heat/gran/roasting, so they must be 0 (p1 is the time scale)"
                        )));
                    }
                }
                parameters = Some((p1, k.span.clone()));
            }
            other => {
                return Err(InputError::at(
                    k.span.clone(),
                    format!(
                        "unknown keyword '{other}' for fix heat/gran/roasting: expected initial_temperature, contact_area, area_correction, store_contact_data, conduction, time_scale, delete_below or parameters"
                    ),
                ))
            }
        }
        seen.given(args, at);
    }
    if !seen.contains("initial_temperature") {
        return Err(args.error_next("fix heat/gran/roasting needs 'initial_temperature T0'"));
    }
    if opts.area_correction && opts.area != AreaMode::Overlap {
        return Err(InputError::at(
            span,
            "area_correction yes works only with contact_area overlap",
        ));
    }
    let time_scale = match (time_scale, parameters) {
        (Some(_), Some((_, pspan))) => {
            return Err(InputError::at(
                pspan,
                "both time_scale and parameters give the time scale: use only one (parameters p1 is the time scale when time_scale is not given)",
            ))
        }
        (Some((t, _)), None) | (None, Some((t, _))) => Some(t),
        (None, None) => None,
    };
    super::property_atom::hand_over(w, "roastDegree", 0.0, &header.id, &span)?;
    let cols = register_columns(w, &header, &opts, &span)?;
    let roast = w.particles.register(PropSpec {
        name: "roastDegree".into(),
        width: 1,
        default: 0.0,
        forward: false,
        reverse: false,
    });
    w.warnings.extend(seen.take_warnings());
    Ok(Box::new(HeatGranRoasting {
        header,
        span,
        opts,
        conduction,
        time_scale,
        delete_below,
        cols,
        roast,
        capacity: Vec::new(),
        roast_heat: Vec::new(),
        roast_temp: Vec::new(),
        released: 0.0,
        heat_in: 0.0,
        block_sums: Vec::new(),
    }))
}

/// What one particle does in one step.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct RoastStep {
    /// Reaction rate mdot (kg/s), >= 0.
    pub mdot: f64,
    /// New roastDegree.
    pub roast_degree: f64,
    /// New temperature.
    pub temperature: f64,
}

/// The roasting update of one particle (see the module doc); `q` is the heat flow of the step.
#[allow(clippy::too_many_arguments)]
pub fn roast_step(
    t: f64,
    rd: f64,
    q: f64,
    m: f64,
    cp: f64,
    d: f64,
    dt: f64,
    lh: f64,
    tr: f64,
    ts: Option<f64>,
) -> RoastStep {
    let mut mdot = 0.0;
    let mut rd_new = rd;
    if t > tr && rd < 1.0 {
        if lh < 0.0 {
            let term1 = if q > 0.0 { -q / lh } else { 0.0 };
            let term2 = -m * cp * (t - tr) / dt / lh;
            mdot = term1 + term2;
            let max = (1.0 - rd) * m / dt;
            if mdot > max {
                mdot = max;
            }
            rd_new = (rd + mdot * dt / m).min(1.0);
        } else if let Some(ts) = ts {
            let tau = ts * d;
            let drd = (1.0 - rd) * (1.0 - (-dt / tau).exp());
            mdot = m * drd / dt;
            rd_new = rd + drd;
        }
    }
    let q_total = q + mdot * lh;
    RoastStep {
        mdot,
        roast_degree: rd_new,
        temperature: t + dt * q_total / (m * cp),
    }
}

impl HeatGranRoasting {
    fn vector_values(&self, w: &World) -> [f64; 5] {
        let p = &w.particles;
        let rd = p.values(self.roast);
        let g = self.header.group;
        let mut mass = 0.0;
        let mut roasted = 0.0;
        for i in 0..p.nlocal {
            if p.mask[i] & g != 0 {
                mass += p.rmass[i];
                roasted += p.rmass[i] * rd[i];
            }
        }
        let energy = thermal_energy(w, g, &self.capacity, self.cols.temp);
        let fraction = if mass > 0.0 { roasted / mass } else { 0.0 };
        [energy, roasted, fraction, self.released, self.heat_in]
    }
}

impl Fix for HeatGranRoasting {
    fn header(&self) -> &FixHeader {
        &self.header
    }
    fn hooks(&self) -> Hooks {
        Hooks::FINAL_INTEGRATE | Hooks::END_OF_STEP
    }
    fn init(&mut self, w: &mut World) -> Result<()> {
        let who = format!("fix {} heat/gran/roasting", self.header.id);
        let n = w.domain.ntypes;
        let (k, cp) = heat_materials(w, &who, self.conduction).map_err(|e| e.or_at(&self.span))?;
        self.capacity = cp;
        self.roast_heat = w
            .props
            .per_type("roastHeat", n, &who)
            .map_err(|e| e.or_at(&self.span))?;
        self.roast_temp = w
            .props
            .per_type("roastTemp", n, &who)
            .map_err(|e| e.or_at(&self.span))?;
        check_per_type(w, "roastTemp", &self.roast_temp, ">= 0 K", |v| v >= 0.0)?;
        if self.time_scale.is_none() {
            if let Some(t) = self.roast_heat.iter().position(|&lh| lh >= 0.0) {
                return Err(InputError::at(
                    self.span.clone(),
                    format!(
                        "atom type {} has roastHeat {} >= 0 (exothermic), which needs a time scale: add 'time_scale TS' (s/m, tau = TS * diameter) to fix {}",
                        t + 1,
                        self.roast_heat[t],
                        self.header.id
                    ),
                ));
            }
        }
        w.conduction = Some(
            conduction_setup(w, &self.header, &self.opts, &self.cols, k, self.conduction)
                .map_err(|e| e.or_at(&self.span))?,
        );
        Ok(())
    }
    fn setup(&mut self, _w: &mut World) {}
    fn leaves_motion_alone(&self) -> bool {
        // the roasting update reads a particle's mass and radius and changes neither;
        // deleting particles (delete_below) changes every column
        self.delete_below.is_none()
    }
    fn final_integrate(&mut self, w: &mut World) {
        let params = RoastParams {
            group: self.header.group,
            dt: w.dt,
            capacity: &self.capacity,
            roast_heat: &self.roast_heat,
            roast_temp: &self.roast_temp,
            time_scale: self.time_scale,
        };
        let [released, heat_in] =
            roast_particles(w, params, &self.cols, self.roast, &mut self.block_sums);
        self.released += released;
        // conduction between two group members cancels in the sum; what is left came from outside
        self.heat_in += heat_in;
    }
    fn end_of_step(&mut self, w: &mut World) {
        check_stability(w, self.header.group, &self.capacity, &self.cols);
        if let Some(r0) = self.delete_below {
            let p = &w.particles;
            let g = self.header.group;
            let doomed: Vec<usize> = (0..p.nlocal)
                .filter(|&i| p.mask[i] & g != 0 && p.radius[i] < r0)
                .collect();
            if !doomed.is_empty() {
                let t = p.values(self.cols.temp);
                let energy: f64 = doomed
                    .iter()
                    .map(|&i| p.rmass[i] * self.capacity[p.kind[i] - 1] * t[i])
                    .sum();
                let mut keep = vec![true; p.nlocal];
                for &i in &doomed {
                    keep[i] = false;
                }
                let step = w.step;
                w.delete_particles(&keep);
                w.notes.push(format!(
                    "fix {}: deleted {} particle(s) with radius below {} at step {step}, thermal energy {} J",
                    self.header.id,
                    doomed.len(),
                    r0,
                    crate::simulation::fmt_g6(energy)
                ));
            }
        }
    }
    fn scalar(&self, w: &World) -> Option<f64> {
        Some(thermal_energy(
            w,
            self.header.group,
            &self.capacity,
            self.cols.temp,
        ))
    }
    fn restart_state(&self, _w: &World) -> Option<Vec<f64>> {
        Some(vec![self.released, self.heat_in])
    }
    fn restore_state(&mut self, _w: &mut World, state: &[f64]) {
        if let [released, heat_in] = state {
            self.released = *released;
            self.heat_in = *heat_in;
        }
    }
    fn vector(&self, w: &World, index: usize) -> Option<f64> {
        (1..=5)
            .contains(&index)
            .then(|| self.vector_values(w)[index - 1])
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
    use super::*;

    #[test]
    fn endothermic_holds_roast_temperature() {
        // a particle at Tr + 5 is pulled back to Tr in one step (term 2)
        let s = roast_step(
            405.0, 0.0, 0.0, 1e-3, 1000.0, 0.006, 1e-3, -2e5, 400.0, None,
        );
        assert!((s.temperature - 400.0).abs() < 1e-9);
        assert!(s.roast_degree > 0.0);
        // heat flowing in is absorbed (term 1) as well
        let s = roast_step(
            400.5, 0.0, 2.0, 1e-3, 1000.0, 0.006, 1e-3, -2e5, 400.0, None,
        );
        assert!((s.temperature - 400.0).abs() < 1e-9);
    }

    #[test]
    fn capped_at_one() {
        let s = roast_step(
            500.0, 0.999, 10.0, 1e-3, 1000.0, 0.006, 1e-3, -2e5, 400.0, None,
        );
        assert_eq!(s.roast_degree, 1.0);
        let s2 = roast_step(
            500.0, 1.0, 10.0, 1e-3, 1000.0, 0.006, 1e-3, -2e5, 400.0, None,
        );
        assert_eq!(s2.mdot, 0.0);
        assert_eq!(s2.temperature, 500.0 + 1e-3 * 10.0 / 1.0);
    }

    #[test]
    fn exothermic_exponential() {
        let (dt, ts, d) = (1e-3, 100.0, 0.006);
        let mut rd = 0.0;
        for n in 1..=1000 {
            rd = roast_step(500.0, rd, 0.0, 1e-3, 1000.0, d, dt, 1e5, 400.0, Some(ts)).roast_degree;
            let exact = 1.0 - (-(n as f64) * dt / (ts * d)).exp();
            assert!((rd - exact).abs() < 1e-12, "step {n}: {rd} vs {exact}");
        }
    }

    #[test]
    fn below_roast_temperature_nothing_happens() {
        let s = roast_step(
            399.0, 0.2, 1.0, 1e-3, 1000.0, 0.006, 1e-3, -2e5, 400.0, None,
        );
        assert_eq!(s.mdot, 0.0);
        assert_eq!(s.roast_degree, 0.2);
        // equal is not above: strict comparison
        let s = roast_step(
            400.0, 0.2, 1.0, 1e-3, 1000.0, 0.006, 1e-3, -2e5, 400.0, None,
        );
        assert_eq!(s.mdot, 0.0);
    }
}
