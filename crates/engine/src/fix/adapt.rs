//! `fix ID group adapt N atom diameter v_NAME [scale yes|no] [reset yes|no]`:
//! set the diameter of each particle of the group from a variable, once when
//! each run starts and then every `N` steps (`N = 0`: only when a run starts),
//! as LIGGGHTS 3.8.0 does (its `setup_pre_force` and `pre_force` at steps that
//! are multiples of `N`).
//!
//! The variable may be atom-style (one diameter per particle, e.g.
//! `variable d atom 1.001*2*c_rad` with `compute rad all property/atom radius`
//! grows every particle by 0.1 %) or equal-style (one diameter for all). With
//! `scale yes` the value multiplies the current diameter instead. The mass
//! follows so that the density stays what it was; the radius change asks for
//! a neighbor-list rebuild.
//!
//! Variables live in the simulation, which fixes do not see: the fix names
//! the variable through [`Fix::wants_variable`] at the calls where it acts,
//! and the run loop evaluates it for the owned particles and hands the values
//! over ([`Fix::variable_values`]) just before the fix's `pre_exchange`. That
//! call comes after the first half of the integration and before the
//! neighbor decision and the forces, so the forces of that step see the new
//! sizes, as after LIGGGHTS's `pre_force`.
//!
//! `reset yes` is accepted and, as in LIGGGHTS 3.8.0 for diameters, changes
//! nothing: the diameters stay as the fix left them after a run. `scale` or
//! `reset` given twice keeps its last value, as in LIGGGHTS, with a warning.

use super::{Fix, FixHeader, Hooks};
use crate::error::{InputError, Result};
use crate::particles::sphere_mass;
use crate::script::cursor::Seen;
use crate::script::Args;
use crate::world::World;

/// Sets particle diameters from a variable.
pub struct Adapt {
    header: FixHeader,
    /// Act every this many steps (0: only when a run starts).
    every: i64,
    /// The variable's name (without `v_`).
    var: String,
    /// `scale yes`: the value multiplies the current diameter.
    scale: bool,
    /// `reset yes` (no effect, as in LIGGGHTS 3.8.0).
    reset: bool,
    /// A run started and the set-up call has not come yet.
    setup_pending: bool,
    /// The variable's values for this call, one per owned particle.
    values: Vec<f64>,
}

/// `fix ID group adapt N atom diameter v_NAME [scale yes|no] [reset yes|no]`.
pub fn create(w: &mut World, header: FixHeader, args: &mut Args) -> Result<Box<dyn Fix>> {
    let every = args.i64("adapt interval N (steps, 0: only when a run starts)")?;
    if every < 0 {
        return Err(args.error_last(format!(
            "the adapt interval must be 0 or more steps, found {every}"
        )));
    }
    let mut var: Option<String> = None;
    let (mut scale, mut reset) = (false, false);
    let mut seen = Seen::new();
    while let Some(word) = args.peek() {
        let at = args.position();
        match word.text.as_str() {
            "atom" => {
                args.word("attribute")?;
                let attr = args.word("atom parameter (diameter)")?;
                match attr.text.as_str() {
                    "diameter" => {}
                    "charge" => {
                        return Err(InputError::at(
                            attr.span.clone(),
                            "fix adapt atom charge: granular particles have no charge (LIGGGHTS: Fix adapt requires atom attribute charge); fix adapt can change the diameter",
                        ))
                    }
                    other => {
                        return Err(InputError::at(
                            attr.span.clone(),
                            format!(
                                "unknown fix adapt atom parameter '{other}': LIGGGHTS has diameter and charge"
                            ),
                        ))
                    }
                }
                let vw = args.word("variable reference v_name")?;
                let name = match vw.text.strip_prefix("v_") {
                    Some(n) if !n.is_empty() && !n.contains('[') => n,
                    _ => {
                        return Err(InputError::at(
                            vw.span.clone(),
                            format!(
                                "expected a variable reference v_name for the diameter, found '{}'",
                                vw.text
                            ),
                        ))
                    }
                };
                if var.is_some() {
                    return Err(InputError::at(
                        word.span.clone(),
                        "a second attribute in one fix adapt is not supported yet by granroast: use one fix adapt per attribute",
                    ));
                }
                var = Some(name.to_string());
            }
            "pair" | "kspace" => {
                return Err(InputError::at(
                    word.span.clone(),
                    format!(
                        "fix adapt {} is not supported yet by granroast: it adapts atom diameter only",
                        word.text
                    ),
                ))
            }
            "scale" => {
                args.word("keyword")?;
                scale = args.yes_no("scale")?;
                seen.given(args, at);
            }
            "reset" => {
                args.word("keyword")?;
                reset = args.yes_no("reset")?;
                seen.given(args, at);
            }
            other => {
                return Err(InputError::at(
                    word.span.clone(),
                    format!(
                        "unknown fix adapt argument '{other}': expected atom diameter v_name, then scale or reset"
                    ),
                ))
            }
        }
    }
    w.warnings.extend(seen.take_warnings());
    let Some(var) = var else {
        return Err(args.error_next(
            "missing argument: expected what to adapt, atom diameter v_name (pair and kspace are not supported yet by granroast)",
        ));
    };
    Ok(Box::new(Adapt {
        header,
        every,
        var,
        scale,
        reset,
        setup_pending: false,
        values: Vec::new(),
    }))
}

impl Adapt {
    /// Does the fix act at this call of `pre_exchange`?
    fn due(&self, w: &World) -> bool {
        self.setup_pending || (self.every > 0 && w.step % self.every == 0)
    }
}

impl Fix for Adapt {
    fn header(&self) -> &FixHeader {
        &self.header
    }
    fn hooks(&self) -> Hooks {
        Hooks::PRE_EXCHANGE
    }
    fn pre_exchange_keeps_particles(&self, w: &World) -> bool {
        !self.due(w)
    }
    fn init(&mut self, _w: &mut World) -> Result<()> {
        // the next pre_exchange is the run's set-up call
        self.setup_pending = true;
        let _ = self.reset;
        Ok(())
    }
    fn wants_variable(&self, w: &World) -> Option<&str> {
        self.due(w).then_some(self.var.as_str())
    }
    fn variable_values(&mut self, values: Vec<f64>) {
        self.values = values;
    }
    fn pre_exchange(&mut self, w: &mut World) -> Result<()> {
        if !self.due(w) {
            return Ok(());
        }
        self.setup_pending = false;
        let values = std::mem::take(&mut self.values);
        let p = &mut w.particles;
        if values.len() != p.nlocal {
            return Err(InputError::new(format!(
                "fix {} adapt: got {} values of v_{} for {} particles",
                self.header.id,
                values.len(),
                self.var,
                p.nlocal
            )));
        }
        let g = self.header.group;
        let mut changed = false;
        for (i, &v) in values.iter().enumerate() {
            if p.mask[i] & g == 0 {
                continue;
            }
            let d = if self.scale { v * 2.0 * p.radius[i] } else { v };
            if !(d > 0.0 && d.is_finite()) {
                return Err(InputError::new(format!(
                    "fix {} adapt: v_{} gives particle {} the diameter {d} at step {}: a diameter must be a positive number",
                    self.header.id, self.var, p.tag[i], w.step
                )));
            }
            let r = 0.5 * d;
            if r != p.radius[i] {
                p.radius[i] = r;
                p.rmass[i] = sphere_mass(r, p.density[i]);
                changed = true;
            }
        }
        if changed {
            // the list holds pairs closer than r_i + r_j + skin of the old sizes
            w.neighbor.force_rebuild = true;
        }
        Ok(())
    }
}

#[cfg(test)]
mod tests {
    use crate::output::Log;
    use crate::Simulation;

    /// Three particles of radius 0.005 and 0.008 (types 1, 1, 2), no contacts.
    const SETUP: &str = "atom_style granular\nunits si\nboundary f f f\n\
        region box block 0 1 0 1 0 1 units box\ncreate_box 2 box\n\
        fix m1 all property/global youngsModulus peratomtype 5e6 5e6\n\
        fix m2 all property/global poissonsRatio peratomtype 0.45 0.45\n\
        fix m3 all property/global coefficientRestitution peratomtypepair 2 0.3 0.3 0.3 0.3\n\
        fix m4 all property/global coefficientFriction peratomtypepair 2 0.5 0.5 0.5 0.5\n\
        pair_style gran model hertz tangential history\npair_coeff * *\ntimestep 1e-5\n\
        fix pts1 all particletemplate/sphere 15485863 atom_type 1 density constant 2500 radius constant 0.005\n\
        fix pts2 all particletemplate/sphere 15485867 atom_type 2 density constant 2000 radius constant 0.008\n\
        fix pdd all particledistribution/discrete 32452843 2 pts1 0.5 pts2 0.5\n\
        fix ins all insert/pack seed 32452867 distributiontemplate pdd insert_every once overlapcheck yes all_in yes vel constant 0 0 0 region box particles_in_region 6\n\
        fix integr all nve/sphere\nrun 1\nunfix ins\n\
        group small type 1\ncompute rad all property/atom radius\n";

    fn sim(script: &str) -> Simulation {
        let mut s = Simulation::new(1, Log::capture());
        s.run_script("in.t", &format!("{SETUP}{script}")).unwrap();
        s
    }

    fn err(script: &str) -> String {
        let mut s = Simulation::new(1, Log::capture());
        s.run_script("in.t", &format!("{SETUP}{script}"))
            .unwrap_err()
            .to_string()
    }

    /// (type, radius, mass, density) of each particle.
    fn state(s: &Simulation) -> Vec<(usize, f64, f64, f64)> {
        let p = &s.world.particles;
        (0..p.nlocal)
            .map(|i| (p.kind[i], p.radius[i], p.rmass[i], p.density[i]))
            .collect()
    }

    fn close(a: f64, b: f64) -> bool {
        (a - b).abs() <= 1e-12 * b.abs()
    }

    #[test]
    fn grows_at_setup_and_every_n_steps_like_liggghts() {
        // LIGGGHTS 3.8.0: run 0, run 3, run 4 from step 1 with N = 5 grows the
        // group four times (three set-ups and step 5)
        let s = sim("variable dg atom 2.2*c_rad\nfix grow small adapt 5 atom diameter v_dg\nrun 0\nrun 3\nrun 4\n");
        let st = state(&s);
        assert_eq!(st.len(), 6);
        for (t, r, m, rho) in st {
            let (r0, rho0) = if t == 1 {
                (0.005, 2500.0)
            } else {
                (0.008, 2000.0)
            };
            let want = if t == 1 { r0 * 1.1f64.powi(4) } else { r0 };
            assert!(close(r, want), "type {t}: r {r}, want {want}");
            assert_eq!(rho, rho0);
            assert!(close(m, crate::particles::sphere_mass(want, rho0)));
        }
    }

    #[test]
    fn equal_style_variable_and_n_zero() {
        // N = 0: only at the start of each run; equal-style: one diameter for all
        let s = sim(
            "variable dg equal 0.012+step*0.001\nfix grow all adapt 0 atom diameter v_dg\nrun 3\n",
        );
        for (_, r, _, _) in state(&s) {
            assert!(close(r, 0.0065), "{r}");
        }
        let s = sim(
            "variable dg equal 0.012+step*0.001\nfix grow all adapt 2 atom diameter v_dg\nrun 3\n",
        );
        for (_, r, _, _) in state(&s) {
            assert!(close(r, 0.008), "{r}"); // step 4: 0.016 / 2
        }
    }

    #[test]
    fn scale_multiplies_the_current_diameter_and_reset_changes_nothing() {
        let s = sim(
            "variable f equal 1.1\nfix grow small adapt 1 atom diameter v_f scale yes reset yes\nrun 2\n",
        );
        for (t, r, _, _) in state(&s) {
            let want = if t == 1 {
                0.005 * 1.1f64.powi(3)
            } else {
                0.008
            };
            assert!(close(r, want), "{r} {want}");
        }
    }

    #[test]
    fn growth_forces_a_neighbor_rebuild() {
        let s = sim("variable dg atom 2*r\nfix grow all adapt 1 atom diameter v_dg\nrun 0\n");
        let b0 = s.world.neighbor.builds;
        let mut s = s;
        s.command("variable dg atom 2.02*r\nrun 3").unwrap();
        // set-up build, then one rebuild per step because the sizes changed
        assert!(
            s.world.neighbor.builds >= b0 + 4,
            "{}",
            s.world.neighbor.builds
        );
    }

    #[test]
    fn errors_name_the_problem() {
        let e = err("fix grow all adapt 1 pair gran a * * v_x\n");
        assert!(
            e.contains("fix adapt pair is not supported yet by granroast"),
            "{e}"
        );
        let e = err("fix grow all adapt 1 atom charge v_x\n");
        assert!(e.contains("no charge"), "{e}");
        let e = err("fix grow all adapt 1 atom density v_x\n");
        assert!(
            e.contains("unknown fix adapt atom parameter 'density'"),
            "{e}"
        );
        let e = err("fix grow all adapt -1 atom diameter v_x\n");
        assert!(e.contains("0 or more"), "{e}");
        let e = err("fix grow all adapt 1 atom diameter dg\n");
        assert!(e.contains("expected a variable reference v_name"), "{e}");
        let e = err("fix grow all adapt 1\n");
        assert!(e.contains("atom diameter v_name"), "{e}");
        let e = err("fix grow all adapt 1 atom diameter v_a atom diameter v_b\n");
        assert!(e.contains("one fix adapt per attribute"), "{e}");
        let e = err("fix grow all adapt 1 atom diameter v_a reset maybe\n");
        assert!(e.contains("yes or no"), "{e}");
        // the variable is looked up when the run starts, as in LIGGGHTS
        let e = err("fix grow all adapt 1 atom diameter v_nope\nrun 1\n");
        assert!(
            e.contains("fix grow adapt: variable nope is not defined"),
            "{e}"
        );
        let e = err("variable s string abc\nfix grow all adapt 1 atom diameter v_s\nrun 1\n");
        assert!(e.contains("string-style variable"), "{e}");
        let e = err("variable d atom r-1\nfix grow all adapt 1 atom diameter v_d\nrun 1\n");
        assert!(e.contains("a diameter must be a positive number"), "{e}");
    }

    #[test]
    fn variable_defined_after_the_fix_and_redefined_between_runs() {
        let s = sim("fix grow small adapt 1 atom diameter v_dg\nvariable dg atom 2.2*c_rad\nrun 0\nvariable dg atom 2*c_rad\nrun 2\n");
        for (t, r, _, _) in state(&s) {
            let want = if t == 1 { 0.0055 } else { 0.008 };
            assert!(close(r, want), "{r} {want}");
        }
    }
}
