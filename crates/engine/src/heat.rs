//! Heat conduction between particles and with walls: the LIGGGHTS 3.8.0
//! model (documented in `fix_heat_gran_conduction` and measured, see
//! shared/spec/heat-model.md).
//!
//! For two particles in contact, `d = |x_i - x_j| < r_i + r_j`:
//!
//! ```text
//! A    = contact area, by mode:
//!        overlap:    -pi/4 (d-ri-rj)(d+ri-rj)(d-ri+rj)(d+ri+rj) / d^2    (the circle where the
//!                    spheres intersect); pi min(ri,rj)^2 if d < max(ri, rj)
//!        constant:   the given A
//!        projection: pi min(ri, rj)^2
//! area_correction (overlap only): the overlap dn = ri + rj - d is first scaled by
//!        (Y*/Y*orig)^(2/3) (Hertz) or (Y*/Y*orig) (Hooke)
//! hc   = 4 ki kj / (ki + kj) sqrt(A)                (Batchelor & O'Brien 1977 style conductance)
//! Q_ij = hc (T_j - T_i)                              heat flow into i; j gets -Q_ij
//! ```
//!
//! Walls with a temperature: `A = pi (r^2 - (r - dn)^2)` whatever the heat fix's
//! mode (as LIGGGHTS 3.8.0 does), scaled overlap with area_correction; a wall's
//! own `contact_area constant A|projection` replaces it;
//! `hc = 4 kp kw / (kp + kw) sqrt(A)`, `Q = hc (T_w - T_p)`.
//!
//! The pair terms are computed in the contact pass ([`crate::contact_pass`]),
//! from the same geometry as the forces; the wall terms in `fix wall/gran`.

use crate::particles::PropId;
use std::f64::consts::PI;

/// How the contact area is computed.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum AreaMode {
    /// The intersection circle of the two spheres.
    Overlap,
    /// A given constant area.
    Constant(f64),
    /// `pi min(ri, rj)^2`.
    Projection,
}

/// What the contact pass and the walls need to conduct heat; set by the heat fix at run start.
#[derive(Clone, Debug)]
pub struct Conduction {
    /// ID of the heat fix (for messages).
    pub fix_id: String,
    /// Group bit of the heat fix: a pair conducts if either particle is in it.
    pub group: u32,
    /// Pair and wall conduction on (`conduction no` of roasting turns both off).
    pub enabled: bool,
    /// thermalConductivity per type (index 0 = type 1).
    pub conductivity: Vec<f64>,
    /// Contact area mode.
    pub area: AreaMode,
    /// Overlap scale factor per type pair (row-major), with area_correction.
    pub area_factor: Option<Vec<f64>>,
    /// Number of types.
    pub ntypes: usize,
    /// Temperature column.
    pub temp: PropId,
    /// Heat flow column (W).
    pub flux: PropId,
    /// Directional heat flux column (3 values, W m).
    pub dirflux: PropId,
    /// Whether the contact pass sums the directional heat flux: the run sets it just before
    /// each pass, on the steps something may read it (see `run`); on the others the column
    /// is left as it was. So it also says whether the column holds the last pass's values
    /// (true before any pass).
    pub sum_dirflux: bool,
    /// Sum of the conductances of each particle's contacts (W/K), for the stability check.
    pub conductance: PropId,
    /// When the stability check runs (the conductances are summed only on those steps).
    pub stability: StabilityWatch,
    /// With store_contact_data: number of conducting pair contacts and their summed area.
    pub contact_data: Option<(PropId, PropId)>,
    /// With store_contact_data: the wall heat transfer coefficient hc (W/K).
    pub wall_data: Option<PropId>,
}

/// When the explicit-Euler stability check of a heat fix runs: on the first step after
/// each neighbor list build, until it has warned once in the run.
#[derive(Clone, Debug)]
pub struct StabilityWatch {
    last_checked_build: u64,
    warned: bool,
}

impl Default for StabilityWatch {
    fn default() -> Self {
        StabilityWatch {
            last_checked_build: u64::MAX,
            warned: false,
        }
    }
}

impl StabilityWatch {
    /// Whether the check runs at the end of the step in which the list has been built
    /// `builds` times (so the contact pass and walls of that step sum the conductances).
    pub fn due(&self, builds: u64) -> bool {
        !self.warned && builds != self.last_checked_build
    }

    /// The check ran after `builds` builds; `warned`: it found the step unstable.
    pub fn checked(&mut self, builds: u64, warned: bool) {
        self.last_checked_build = builds;
        self.warned |= warned;
    }
}

/// Conductance factor `4 ki kj / (ki + kj)`, 0 when either is ~0.
#[inline]
pub fn conductivity_factor(ki: f64, kj: f64) -> f64 {
    if ki.abs() < 1e-300 || kj.abs() < 1e-300 {
        0.0
    } else {
        4.0 * ki * kj / (ki + kj)
    }
}

/// `pi min(ri, rj)^2`: the projection area of the smaller sphere.
#[inline(always)]
pub fn projection_area(ri: f64, rj: f64) -> f64 {
    let m = ri.min(rj);
    PI * m * m
}

/// The circle where spheres `ri`, `rj` at centre distance `d` intersect (the projection
/// area when one centre lies inside the other sphere, `d < max(ri, rj)`).
#[inline(always)]
pub fn overlap_area(d: f64, ri: f64, rj: f64) -> f64 {
    if d < ri.max(rj) {
        projection_area(ri, rj)
    } else {
        // LIGGGHTS' order: the product of the four factors first, then times -pi/4
        -PI / 4.0 * ((d - ri - rj) * (d + ri - rj) * (d - ri + rj) * (d + ri + rj)) / (d * d)
    }
}

/// The distance `area_correction` puts in [`overlap_area`]: the overlap `ri + rj - r`
/// scaled by `factor`.
#[inline(always)]
pub fn scaled_distance(r: f64, ri: f64, rj: f64, factor: f64) -> f64 {
    let dn = ri + rj - r;
    ri + rj - dn * factor
}

impl Conduction {
    /// Contact area of a particle pair at centre distance `r`.
    #[inline]
    pub fn pair_area(&self, r: f64, ri: f64, rj: f64, ti: usize, tj: usize) -> f64 {
        match self.area {
            AreaMode::Constant(a) => a,
            AreaMode::Projection => projection_area(ri, rj),
            AreaMode::Overlap => {
                let d = match &self.area_factor {
                    Some(f) => scaled_distance(r, ri, rj, f[ti * self.ntypes + tj]),
                    None => r,
                };
                overlap_area(d, ri, rj)
            }
        }
    }

    /// Conductance `hc` of a pair contact of area `a`.
    #[inline]
    pub fn pair_conductance(&self, a: f64, ti: usize, tj: usize) -> f64 {
        conductivity_factor(self.conductivity[ti], self.conductivity[tj]) * a.sqrt()
    }

    /// Conductance of a particle of type `tp` and radius `r` overlapping a wall of type `tw` by `dn`,
    /// with the wall's own contact-area mode (`Overlap`, LIGGGHTS 3.8.0's, unless the wall says otherwise).
    #[inline]
    pub fn wall_conductance(&self, r: f64, dn: f64, tp: usize, tw: usize, mode: AreaMode) -> f64 {
        let a = match mode {
            AreaMode::Constant(a) => a,
            AreaMode::Projection => PI * r * r,
            AreaMode::Overlap => {
                let dn = match &self.area_factor {
                    Some(f) => dn * f[tp * self.ntypes + tw],
                    None => dn,
                };
                PI * (r * r - (r - dn) * (r - dn))
            }
        };
        conductivity_factor(self.conductivity[tp], self.conductivity[tw]) * a.max(0.0).sqrt()
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn cond(area: AreaMode) -> Conduction {
        Conduction {
            fix_id: "ht".into(),
            group: 1,
            enabled: true,
            conductivity: vec![10.0],
            area,
            area_factor: None,
            ntypes: 1,
            temp: PropId(0),
            flux: PropId(1),
            dirflux: PropId(2),
            sum_dirflux: true,
            conductance: PropId(3),
            stability: StabilityWatch::default(),
            contact_data: None,
            wall_data: None,
        }
    }

    #[test]
    fn stability_check_is_due_once_per_list_until_it_warns() {
        let mut w = StabilityWatch::default();
        assert!(w.due(0), "the first step of a run checks");
        w.checked(0, false);
        assert!(!w.due(0), "checked for this list");
        assert!(w.due(1), "a new list is checked");
        w.checked(1, true);
        assert!(!w.due(2), "no check after the warning");
    }

    #[test]
    fn two_spheres_conductance_matches_liggghts() {
        // r = 5 mm, k = 10, centre distance 9 mm: LIGGGHTS gives hc = 0.07726 W/K
        let c = cond(AreaMode::Overlap);
        let a = c.pair_area(0.009, 0.005, 0.005, 0, 0);
        let hc = c.pair_conductance(a, 0, 0);
        assert!((hc - 0.07726).abs() < 5e-6, "hc = {hc}");
        // equal spheres: the circle of radius sqrt(r^2 - (d/2)^2)
        let expect = PI * (0.005f64 * 0.005 - 0.0045 * 0.0045);
        assert!((a - expect).abs() < 1e-15);
    }

    #[test]
    fn area_modes() {
        let c = cond(AreaMode::Projection);
        assert_eq!(c.pair_area(0.009, 0.005, 0.004, 0, 0), PI * 0.004 * 0.004);
        let c = cond(AreaMode::Constant(2e-6));
        assert_eq!(c.pair_area(0.009, 0.005, 0.004, 0, 0), 2e-6);
        // one centre inside the other
        let c = cond(AreaMode::Overlap);
        assert_eq!(c.pair_area(0.001, 0.005, 0.002, 0, 0), PI * 0.002 * 0.002);
        assert_eq!(conductivity_factor(0.0, 5.0), 0.0);
    }
}
