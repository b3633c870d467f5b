//! `compute ID group temp`: the temperature of the group's translational motion, as
//! LIGGGHTS 3.8.0 computes it, and the built-in `thermo_temp` (`compute thermo_temp all
//! temp`, defined from the start: see [`super::builtins`]):
//!
//! ```text
//! T = sum_i m_i |v_i|^2 / (dof kB)     dof = 3 N - extra
//! ```
//!
//! over the `N` particles of the group, with Boltzmann's constant `kB` of the unit system
//! ([`boltzmann`]); `T = 0` when `dof <= 0` (no particle, one particle, or a large
//! `extra`). `extra` is 3 by default (the total momentum) and is set by
//! `compute_modify ID extra N` (an integer, negative to add degrees of freedom).
//!
//! The global vector (`c_ID[1]` to `c_ID[6]`) is twice the kinetic energy tensor,
//! `sum m vx vx, m vy vy, m vz vz, m vx vy, m vx vz, m vy vz` (energy units): it does not
//! depend on `dof`, and it is extensive (`thermo_modify norm yes` divides it by the number
//! of particles, the scalar is not divided).
//!
//! When `N` is counted (measured on LIGGGHTS 3.8.0): once per run, when the run starts
//! and before the set-up inserts anything ([`Temp::run_starts`], called through
//! [`super::runs_start`]), so particles inserted or deleted during a run count only from
//! the next run on: a run that starts empty prints 0 throughout (`run N pre no` after
//! the first run does not count again). `compute_modify ID
//! dynamic yes` counts the group at every evaluation instead. Between runs the count of the
//! last run is used; before the first run the group is counted at each evaluation (where
//! LIGGGHTS refuses to evaluate a compute at all).

use super::{Compute, ComputeHeader};
use crate::error::Result;
use crate::script::Args;
use crate::simulation::Simulation;
use crate::world::{Units, World};

/// The degrees of freedom subtracted from `3 N` unless `compute_modify extra` says
/// otherwise: those of the total momentum in 3d.
pub const DEFAULT_EXTRA: i32 = 3;

/// Boltzmann's constant in the unit system (J/K for si, erg/K for cgs), the value of
/// LAMMPS and LIGGGHTS.
pub fn boltzmann(units: Units) -> f64 {
    match units {
        Units::Si => 1.3806504e-23,
        Units::Cgs => 1.3806504e-16,
    }
}

/// What `compute_modify` sets on a temperature compute.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct DofSettings {
    /// Degrees of freedom subtracted from `3 N` (`extra`, default [`DEFAULT_EXTRA`]; may be
    /// negative to add some). LIGGGHTS keeps it in a C `int`, so it is an `i32` here too.
    pub extra: i32,
    /// Count `N` at every evaluation (`dynamic yes`) instead of once per run.
    pub dynamic: bool,
}

impl Default for DofSettings {
    fn default() -> Self {
        DofSettings {
            extra: DEFAULT_EXTRA,
            dynamic: false,
        }
    }
}

/// Temperature of a group.
pub struct Temp {
    header: ComputeHeader,
    dof: DofSettings,
    /// The group's particles when the last run started; None before the first run.
    counted: Option<usize>,
}

/// `compute ID group temp` (no arguments).
pub fn create(
    _sim: &mut Simulation,
    header: ComputeHeader,
    args: &mut Args,
) -> Result<Box<dyn Compute>> {
    args.finish()?;
    Ok(Box::new(Temp::new(header)))
}

impl Temp {
    /// A temperature compute with the default settings.
    pub fn new(header: ComputeHeader) -> Self {
        Temp {
            header,
            dof: DofSettings::default(),
            counted: None,
        }
    }

    /// Its `compute_modify` settings.
    pub fn dof_settings(&self) -> DofSettings {
        self.dof
    }

    /// `N` for an evaluation now: the group counted now with `dynamic yes` (or before the
    /// first run), else as counted when the last run started.
    pub fn count(&self, w: &World) -> usize {
        match self.counted {
            Some(n) if !self.dof.dynamic => n,
            _ => w.count(self.header.group),
        }
    }

    /// The degrees of freedom now, `3 N - extra` (may be zero or negative).
    pub fn dof(&self, w: &World) -> f64 {
        3.0 * self.count(w) as f64 - f64::from(self.dof.extra)
    }

    /// `sum m v_a v_b` over the group for the six pairs `xx yy zz xy xz yz`.
    pub fn tensor(&self, w: &World) -> [f64; 6] {
        let p = &w.particles;
        let mut t = [0.0; 6];
        for i in 0..p.nlocal {
            if p.mask[i] & self.header.group == 0 {
                continue;
            }
            let (m, v) = (p.rmass[i], p.v[i]);
            t[0] += m * v[0] * v[0];
            t[1] += m * v[1] * v[1];
            t[2] += m * v[2] * v[2];
            t[3] += m * v[0] * v[1];
            t[4] += m * v[0] * v[2];
            t[5] += m * v[1] * v[2];
        }
        t
    }

    /// The temperature now.
    pub fn temperature(&self, w: &World) -> f64 {
        let p = &w.particles;
        let mut mv2 = 0.0;
        for i in 0..p.nlocal {
            if p.mask[i] & self.header.group != 0 {
                let v = p.v[i];
                mv2 += (v[0] * v[0] + v[1] * v[1] + v[2] * v[2]) * p.rmass[i];
            }
        }
        let dof = self.dof(w);
        // as LIGGGHTS: the factor first, then the product (the same rounding)
        let factor = if dof > 0.0 {
            1.0 / (dof * boltzmann(w.units))
        } else {
            0.0
        };
        mv2 * factor
    }
}

impl Compute for Temp {
    fn header(&self) -> &ComputeHeader {
        &self.header
    }
    fn scalar(&self, sim: &Simulation, _depth: usize) -> Option<std::result::Result<f64, String>> {
        Some(Ok(self.temperature(&sim.world)))
    }
    fn vector(
        &self,
        sim: &Simulation,
        index: usize,
        _depth: usize,
    ) -> Option<std::result::Result<f64, String>> {
        let k = index.checked_sub(1).filter(|&k| k < 6)?;
        Some(Ok(self.tensor(&sim.world)[k]))
    }
    /// The vector is extensive, the temperature is not.
    fn extensive(&self, index: Option<usize>) -> bool {
        index.is_some()
    }
    /// Count the group for the run that starts.
    fn run_starts(&mut self, w: &World) {
        self.counted = Some(w.count(self.header.group));
    }
    fn dof_settings_mut(&mut self) -> Option<&mut DofSettings> {
        Some(&mut self.dof)
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::output::Log;
    use crate::particles::groups::ALL_BIT;

    /// A box with three spheres of masses 1, 2, 3 kg moving at `(1, 0, 0)`,
    /// `(0, 2, 0)` and `(1, 1, 3)` m/s.
    fn three() -> Simulation {
        let mut s = Simulation::new(1, Log::capture());
        s.command("atom_style granular\nunits si\nboundary f f f\nregion b block 0 1 0 1 0 1\ncreate_box 2 b")
            .unwrap();
        let vs = [[1.0, 0.0, 0.0], [0.0, 2.0, 0.0], [1.0, 1.0, 3.0]];
        for (k, v) in vs.iter().enumerate() {
            add(&mut s, k as i64 + 1, *v, k as f64 + 1.0);
        }
        s
    }

    /// Add particle `tag` of mass `m` with velocity `v` to group all.
    fn add(s: &mut Simulation, tag: i64, v: [f64; 3], m: f64) {
        let p = &mut s.world.particles;
        p.push_local(
            crate::particles::NewParticle {
                tag,
                kind: 1,
                x: [0.1 * tag as f64, 0.5, 0.5],
                v,
                radius: 0.01,
                density: 1000.0,
                omega: [0.0; 3],
            },
            ALL_BIT,
        );
        let i = p.nlocal - 1;
        p.rmass[i] = m;
    }

    fn all_temp() -> Temp {
        Temp::new(ComputeHeader {
            id: "T".into(),
            group: ALL_BIT,
            style: "temp".into(),
        })
    }

    /// sum m v^2 of [`three`]: 1*1 + 2*4 + 3*11.
    const MV2: f64 = 42.0;

    #[test]
    fn temperature_is_mv2_over_dof_kb() {
        let s = three();
        let t = all_temp();
        // dof = 9 - 3
        let want = MV2 * (1.0 / (6.0 * 1.3806504e-23));
        assert_eq!(t.temperature(&s.world), want);
    }

    #[test]
    fn cgs_uses_its_boltzmann_constant() {
        let mut s = three();
        s.world.units = Units::Cgs;
        let want = MV2 * (1.0 / (6.0 * 1.3806504e-16));
        assert_eq!(all_temp().temperature(&s.world), want);
    }

    #[test]
    fn no_positive_dof_gives_zero() {
        let s = three();
        let mut t = all_temp();
        for extra in [9, 10, 1000] {
            t.dof.extra = extra;
            assert_eq!(t.temperature(&s.world), 0.0, "extra {extra}");
        }
        t.dof.extra = -3;
        let want = MV2 * (1.0 / (12.0 * 1.3806504e-23));
        assert_eq!(t.temperature(&s.world), want);
    }

    #[test]
    fn tensor_components() {
        let s = three();
        let t = all_temp();
        // xx: 1 + 3, yy: 8 + 3, zz: 27, xy: 3, xz: 9, yz: 9
        assert_eq!(t.tensor(&s.world), [4.0, 11.0, 27.0, 3.0, 9.0, 9.0]);
        let sum: f64 = t.tensor(&s.world)[..3].iter().sum();
        assert_eq!(sum, MV2);
    }

    #[test]
    fn only_the_group_counts() {
        let mut s = three();
        s.world.particles.mask[1] |= 2;
        let t = Temp::new(ComputeHeader {
            id: "T".into(),
            group: 2,
            style: "temp".into(),
        });
        assert_eq!(t.count(&s.world), 1);
        // one particle: dof 0
        assert_eq!(t.temperature(&s.world), 0.0);
        assert_eq!(t.tensor(&s.world), [0.0, 8.0, 0.0, 0.0, 0.0, 0.0]);
    }

    #[test]
    fn counts_once_per_run_unless_dynamic() {
        let mut s = three();
        let mut t = all_temp();
        // before any run: counted at each evaluation
        assert_eq!(t.count(&s.world), 3);
        t.run_starts(&s.world);
        add(&mut s, 4, [0.0, 0.0, 1.0], 1.0);
        assert_eq!(t.count(&s.world), 3);
        let want = (MV2 + 1.0) * (1.0 / (6.0 * 1.3806504e-23));
        assert_eq!(t.temperature(&s.world), want);
        t.dof.dynamic = true;
        assert_eq!(t.count(&s.world), 4);
        t.dof.dynamic = false;
        assert_eq!(t.count(&s.world), 3);
        t.run_starts(&s.world);
        assert_eq!(t.count(&s.world), 4);
    }

    #[test]
    fn builtin_thermo_temp_exists_and_is_remade_after_clear() {
        let mut s = three();
        let find = |s: &Simulation| {
            s.computes
                .iter()
                .filter(|c| c.header().id == "thermo_temp")
                .map(|c| (c.header().group, c.header().style.clone()))
                .collect::<Vec<_>>()
        };
        assert_eq!(find(&s), [(ALL_BIT, "temp".to_string())]);
        s.command("clear\natom_style granular").unwrap();
        assert_eq!(find(&s), [(ALL_BIT, "temp".to_string())]);
        s.command("uncompute thermo_temp").unwrap();
        assert!(find(&s).is_empty());
        s.command("thermo_style custom step ke\natom_modify map array")
            .unwrap();
        assert!(
            find(&s).is_empty(),
            "uncompute thermo_temp lasts until clear"
        );
    }

    #[test]
    fn compute_modify_sets_extra_and_dynamic() {
        let mut s = three();
        s.command("compute T all temp\ncompute_modify T extra -2 dynamic yes")
            .unwrap();
        let c = s
            .computes
            .iter_mut()
            .find(|c| c.header().id == "T")
            .unwrap();
        let d = *c.dof_settings_mut().unwrap();
        let c = s.computes.iter().find(|c| c.header().id == "T").unwrap();
        assert_eq!(
            d,
            DofSettings {
                extra: -2,
                dynamic: true
            }
        );
        let v = c.scalar(&s, 0).unwrap().unwrap();
        assert_eq!(v, MV2 * (1.0 / (11.0 * 1.3806504e-23)));
        assert!(c.extensive(Some(1)) && !c.extensive(None));
        assert!(c.vector(&s, 7, 0).is_none() && c.vector(&s, 0, 0).is_none());
    }
}
