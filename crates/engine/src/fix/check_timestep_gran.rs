//! `fix ID group check/timestep/gran N FRACTION_R FRACTION_H [warn yes|no]
//! [error yes|no] [vmax V]`: every N steps, compares the time step with the
//! Rayleigh and Hertz times of the particles in the group, as LIGGGHTS does.
//!
//! * Rayleigh time, smallest over the particles:
//!   `dt_r = pi r sqrt(rho / G) / (0.1631 nu + 0.8766)`, `G = Y / (2 (1 + nu))`.
//! * Hertz time of a particle hitting its twin at the largest particle speed
//!   `v_max` (at least `vmax`): `dt_h = 2.87 (m² / (r Y*² v_max))^(1/5)`,
//!   `Y* = Y / (2 (1 - nu²))`, smallest over the particles. (These are the
//!   numbers LIGGGHTS 3.8.0 prints; checked against it.)
//! * The distance two particles can close in one step, `2 v_max dt`, against
//!   the neighbor skin and the smallest radius.
//!
//! It warns when `dt > FRACTION_R dt_r`, `dt > FRACTION_H dt_h`, `2 v_max dt >
//! skin` or `2 v_max dt > r_min` (`warn no`: silent; `error yes`: the run
//! stops at the start of the next step; a keyword given twice keeps its last
//! value, as in LIGGGHTS, with a warning). Global vector: `f_ID[1] = dt/dt_r`,
//! `f_ID[2] = dt/dt_h`, `f_ID[3] = 2 v_max dt / skin` (0 until first computed).

use super::{Fix, FixHeader, Hooks};
use crate::error::{InputError, Result, Span};
use crate::script::cursor::Seen;
use crate::script::Args;
use crate::world::World;
use std::f64::consts::PI;

/// The time step check.
pub struct CheckTimestepGran {
    header: FixHeader,
    every: i64,
    fraction_r: f64,
    fraction_h: f64,
    warn: bool,
    error: bool,
    vmax_user: f64,
    young: Vec<f64>,
    poisson: Vec<f64>,
    values: [f64; 3],
    pending: Option<String>,
    span: Span,
}

/// Parse the fix line.
pub fn create(w: &mut World, header: FixHeader, args: &mut Args) -> Result<Box<dyn Fix>> {
    let span = args.last().span.clone();
    let every = args.positive("nevery (check every this many steps)")? as i64;
    let fraction_r = args.f64_where("fraction of the Rayleigh time", "positive", |v| v > 0.0)?;
    let fraction_h = args.f64_where("fraction of the Hertz time", "positive", |v| v > 0.0)?;
    let (mut warn, mut error, mut vmax_user) = (true, false, 0.0);
    let mut seen = Seen::new();
    while let Some(kw) = args.peek() {
        let at = args.position();
        match args.word("keyword")?.text.as_str() {
            "warn" => warn = args.yes_no("warn")?,
            "error" => error = args.yes_no("error")?,
            "vmax" => vmax_user = args.f64_where("vmax", "zero or positive", |v| v >= 0.0)?,
            other => {
                return Err(InputError::at(
                    kw.span.clone(),
                    format!(
                        "unknown fix check/timestep/gran keyword '{other}': expected warn, error or vmax"
                    ),
                ))
            }
        }
        seen.given(args, at);
    }
    w.warnings.extend(seen.take_warnings());
    Ok(Box::new(CheckTimestepGran {
        header,
        every,
        fraction_r,
        fraction_h,
        warn,
        error,
        vmax_user,
        young: Vec::new(),
        poisson: Vec::new(),
        values: [0.0; 3],
        pending: None,
        span,
    }))
}

/// The three ratios and the warnings, for a world and its materials.
pub struct Check {
    /// `dt / dt_r`.
    pub rayleigh: f64,
    /// `dt / dt_h`.
    pub hertz: f64,
    /// `2 v_max dt / skin`.
    pub skin: f64,
    /// `2 v_max dt`.
    pub travel: f64,
    /// Smallest radius.
    pub r_min: f64,
}

/// Compute the check for the particles of `group`.
pub fn compute(w: &World, group: u32, young: &[f64], poisson: &[f64], vmax_user: f64) -> Check {
    let p = &w.particles;
    let mut vmax: f64 = 0.0;
    let mut r_min = f64::INFINITY;
    for i in (0..p.nlocal).filter(|&i| p.mask[i] & group != 0) {
        let v = p.v[i];
        vmax = vmax.max((v[0] * v[0] + v[1] * v[1] + v[2] * v[2]).sqrt());
        r_min = r_min.min(p.radius[i]);
    }
    let vmax = vmax.max(vmax_user);
    let (mut dt_r, mut dt_h) = (f64::INFINITY, f64::INFINITY);
    for i in (0..p.nlocal).filter(|&i| p.mask[i] & group != 0) {
        let t = p.kind[i] - 1;
        let (y, nu) = (young[t], poisson[t]);
        let r = p.radius[i];
        let g = y / (2.0 * (1.0 + nu));
        dt_r = dt_r.min(PI * r * (p.density[i] / g).sqrt() / (0.1631 * nu + 0.8766));
        if vmax > 0.0 {
            let ys = y / (2.0 * (1.0 - nu * nu));
            let m = p.rmass[i];
            dt_h = dt_h.min(2.87 * (m * m / (r * ys * ys * vmax)).powf(0.2));
        }
    }
    let travel = 2.0 * vmax * w.dt;
    let skin = w.neighbor.settings.skin;
    Check {
        rayleigh: w.dt / dt_r,
        hertz: w.dt / dt_h,
        skin: if skin > 0.0 { travel / skin } else { 0.0 },
        travel,
        r_min,
    }
}

impl Fix for CheckTimestepGran {
    fn header(&self) -> &FixHeader {
        &self.header
    }
    fn hooks(&self) -> Hooks {
        Hooks::END_OF_STEP | Hooks::PRE_EXCHANGE
    }
    fn init(&mut self, w: &mut World) -> Result<()> {
        let who = "fix check/timestep/gran";
        let n = w.domain.ntypes;
        self.young = w.props.per_type("youngsModulus", n, who)?;
        self.poisson = w.props.per_type("poissonsRatio", n, who)?;
        Ok(())
    }
    fn leaves_motion_alone(&self) -> bool {
        // it changes nothing; the steps of its checks read the velocities
        true
    }
    fn reads_motion_at_end_of_step(&self, w: &World) -> bool {
        w.step % self.every == 0
    }
    fn pre_exchange_keeps_particles(&self, _w: &World) -> bool {
        // it only reports a message noted at the last end of step
        true
    }
    fn pre_exchange(&mut self, _w: &mut World) -> Result<()> {
        match self.pending.take() {
            Some(msg) => Err(InputError::at(self.span.clone(), msg)),
            None => Ok(()),
        }
    }
    fn end_of_step(&mut self, w: &mut World) {
        if w.step % self.every != 0 {
            return;
        }
        let c = compute(
            w,
            self.header.group,
            &self.young,
            &self.poisson,
            self.vmax_user,
        );
        self.values = [c.rayleigh, c.hertz, c.skin];
        let pct = |v: f64| crate::fix::insertion::fmt_f(100.0 * v);
        let f = |v: f64| crate::fix::insertion::fmt_f(v);
        let mut msgs = Vec::new();
        if c.rayleigh > self.fraction_r {
            msgs.push(format!(
                "time-step is {} % of rayleigh time (fix {} allows {} %)",
                pct(c.rayleigh),
                self.header.id,
                pct(self.fraction_r)
            ));
        }
        if c.hertz > self.fraction_h {
            msgs.push(format!(
                "time-step is {} % of hertz time (fix {} allows {} %)",
                pct(c.hertz),
                self.header.id,
                pct(self.fraction_h)
            ));
        }
        if c.skin > 1.0 {
            msgs.push(format!(
                "time step too large or skin too small - particles may relatively travel a distance of {} per time-step, but skin is {}",
                f(c.travel),
                f(w.neighbor.settings.skin)
            ));
        }
        if c.travel > c.r_min {
            msgs.push(format!(
                "time step way too large - particles may relatively travel {} per time-step, further than the smallest radius {}",
                f(c.travel),
                f(c.r_min)
            ));
        }
        if self.error && !msgs.is_empty() {
            self.pending = Some(format!(
                "fix {} (check/timestep/gran, error yes) at step {}: {}",
                self.header.id,
                w.step,
                msgs.join("; ")
            ));
        }
        if self.warn {
            w.warnings.extend(msgs);
        }
    }
    fn vector(&self, _w: &World, index: usize) -> Option<f64> {
        (1..=3).contains(&index).then(|| self.values[index - 1])
    }
}

#[cfg(test)]
mod tests {
    use crate::output::Log;
    use crate::Simulation;

    /// Two particles; the numbers LIGGGHTS 3.8.0 printed for this set-up
    /// (`f_ts[1..3]` = 0.07725846017 0.03028986727 0.02, then with vx 200
    /// 0.07725846017 0.0760847066 2 and all four warnings).
    fn case(vx: f64, fr: f64) -> Simulation {
        let data = format!(
            "LAMMPS data\n\n2 atoms\n1 atom types\n\n0 0.1 xlo xhi\n0 0.1 ylo yhi\n0 0.1 zlo zhi\n\nAtoms\n\n1 1 0.01 3000 0.05 0.05 0.05\n2 1 0.004 1000 0.02 0.05 0.05\n\nVelocities\n\n1 {vx} 0 0 0 0 0\n2 0 0.5 0.5 0 0 0\n"
        );
        let dir = tempdir();
        let path = dir.join("ts.data");
        std::fs::write(&path, data).unwrap();
        let script = format!(
            "atom_style granular\nunits si\nboundary m m m\nread_data {}\nneighbor 0.002 bin\nneigh_modify delay 0\nfix m1 all property/global youngsModulus peratomtype 7.e6\nfix m2 all property/global poissonsRatio peratomtype 0.25\nfix m3 all property/global coefficientRestitution peratomtypepair 1 0.7\nfix m4 all property/global coefficientFriction peratomtypepair 1 0.05\npair_style gran model hertz tangential history\npair_coeff * *\ntimestep 0.00001\nfix integr all nve/sphere\nfix ts all check/timestep/gran 1 {fr} {fr}\nrun 1\n",
            path.display()
        );
        let mut s = Simulation::new(1, Log::capture());
        s.run_script("in.t", &script).unwrap();
        s
    }

    fn tempdir() -> std::path::PathBuf {
        let d = std::env::temp_dir().join(format!(
            "granroast-ts-{}-{:?}",
            std::process::id(),
            std::thread::current().id()
        ));
        std::fs::create_dir_all(&d).unwrap();
        d
    }

    fn values(s: &Simulation) -> Vec<f64> {
        let f = s.fixes.iter().find(|f| f.header().id == "ts").unwrap();
        (1..=3).map(|i| f.vector(&s.world, i).unwrap()).collect()
    }

    #[test]
    fn matches_liggghts() {
        let s = case(2.0, 0.1);
        let v = values(&s);
        for (a, b) in v.iter().zip([0.07725846017, 0.03028986727, 0.02]) {
            assert!((a / b - 1.0).abs() < 1e-9, "{v:?}");
        }
        assert!(!s.log.captured.as_deref().unwrap().contains("WARNING"));
        let s = case(200.0, 0.01);
        let v = values(&s);
        for (a, b) in v.iter().zip([0.07725846017, 0.0760847066, 2.0]) {
            assert!((a / b - 1.0).abs() < 1e-9, "{v:?}");
        }
        let log = s.log.captured.as_deref().unwrap();
        assert!(
            log.contains("WARNING: time-step is 7.725846 % of rayleigh time"),
            "{log}"
        );
        assert!(
            log.contains("WARNING: time-step is 7.608471 % of hertz time"),
            "{log}"
        );
        assert!(
            log.contains("travel a distance of 0.004000 per time-step, but skin is 0.002000"),
            "{log}"
        );
        assert!(log.contains("WARNING: time step way too large"), "{log}");
    }
}
