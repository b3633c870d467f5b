//! `fix ID group ave/euler nevery N cell_size_relative C parallel yes|no
//! [basevolume_region R]`: cell averages of the particles of the group on a regular
//! grid, every `N` steps, as LIGGGHTS 3.8.0's `FixAveEuler` computes them (one process).
//!
//! The grid is [`grid`]'s (cells of at least `C` times the largest contact distance
//! `2 r_max`, over the box; made at each run's set-up, and again at each average when a
//! face of the box is shrink-wrapped). A particle belongs to the cell its centre is in;
//! in each cell, summing over its particles in index order (LIGGGHTS: atom order; the
//! same while both keep the data file's order, `atom_modify sort 0 0.0`):
//!
//! ```text
//! v_avg  = (sum m_i v_i) (1 / sum m_i)                         Favre (mass) average
//! radius = (sum r_i) / n
//! volumefraction = (sum r_i^3) ((4/3 pi / V) / w)              V cell volume, w weight
//! sigma_ab = (sum -m_i (v_i,a - v_avg,a)(v_i,b - v_avg,b) + S_i,ab) ((1 / V) / w)
//! pressure = -0.333333333333333 (sigma_xx + sigma_yy + sigma_zz)
//! ```
//!
//! with `S_i` the pair part of `compute stress/atom` (LIGGGHTS's internal
//! `stress_faveu all stress/atom pair`, see [`crate::compute::stress_atom`]): the
//! convective term replaces its kinetic term. With `parallel no` the pressure is taken
//! again from the scaled stresses after the sum over processes (the other order of
//! rounding; `parallel yes` takes it before the scaling). A cell whose weight is below
//! 1/50 gets volume fraction and stresses 0 (the weight of a cell with particles but
//! weight 0 becomes 1/50 first, and stays so). The weights are 1, or with
//! `basevolume_region` the Monte Carlo fractions of [`grid`].
//!
//! Values are computed at the end of every step that is a multiple of `N`, and in a run's
//! set-up (LIGGGHTS 3.8.0 does, measured: its dump at the first step of a run shows the
//! averages of that state); between, the last ones stay. `dump euler/vtk` writes them;
//! `f_ID[I][J]` gives row `I` (cell `I - 1`) with columns 1-3 the centre, 4 the volume
//! fraction, 5-7 the mean velocity (LIGGGHTS's seven columns), and, beyond LIGGGHTS,
//! 8 the pressure, 9-14 the stress (xx yy zz xy xz yz) and 15 the mean radius (rows
//! beyond the grid give 0, as in LIGGGHTS); `f_ID[1]`, beyond LIGGGHTS, is the number of
//! cells.

pub mod grid;

use super::{Fix, FixHeader, Hooks};
use crate::compute::stress_atom::virial::{PairVirial, Six};
use crate::domain::Face;
use crate::error::{InputError, Result};
use crate::random_park::RanPark;
use crate::script::Args;
use crate::world::World;
use grid::{Grid, SEED, TRIES_PER_CELL};
use std::f64::consts::PI;

/// The averages of each cell.
#[derive(Clone, Debug, Default)]
pub struct Cells {
    /// Mass-averaged velocity.
    pub v_avg: Vec<[f64; 3]>,
    /// Volume fraction.
    pub vol_fr: Vec<f64>,
    /// Mean radius.
    pub radius: Vec<f64>,
    /// Particles in the cell.
    pub count: Vec<usize>,
    /// Their mass.
    pub mass: Vec<f64>,
    /// Pressure, then the stress xx yy zz xy xz yz.
    pub stress: Vec<[f64; 7]>,
}

impl Cells {
    fn zeroed(n: usize) -> Self {
        Cells {
            v_avg: vec![[0.0; 3]; n],
            vol_fr: vec![0.0; n],
            radius: vec![0.0; n],
            count: vec![0; n],
            mass: vec![0.0; n],
            stress: vec![[0.0; 7]; n],
        }
    }
}

/// The fix.
pub struct AveEuler {
    header: FixHeader,
    every: i64,
    cell_size_relative: f64,
    parallel: bool,
    region: Option<String>,
    /// The largest contact distance at the run's start (LIGGGHTS: cutneighmax - skin).
    contact_range: f64,
    rng: RanPark,
    grid: Grid,
    cells: Cells,
    pass: PairVirial,
    /// Linked lists of the particles of each cell (first particle, next particle).
    head: Vec<usize>,
    next: Vec<usize>,
    warned_regrid: bool,
}

/// No particle (end of a cell's list).
const NONE: usize = usize::MAX;

/// Most cells a grid may have (each holds about twenty numbers).
const MAX_CELLS: u64 = 20_000_000;

/// Parse the fix line.
pub fn create(w: &mut World, header: FixHeader, args: &mut Args) -> Result<Box<dyn Fix>> {
    keyword(args, "nevery")?;
    let every = args.positive("nevery (average every this many steps)")? as i64;
    keyword(args, "cell_size_relative")?;
    let cell_size_relative = args.f64("cell size relative to the largest contact distance")?;
    // LIGGGHTS 3.8.0 refuses values below 1 (measured: 1 and 2 run, 0.5 stops); its manual
    // asks for at least 3
    if !(cell_size_relative >= 1.0 && cell_size_relative.is_finite()) {
        return Err(args.error_last(format!(
            "fix ave/euler: cell_size_relative must be at least 1 (LIGGGHTS: 'cell_size_relative' > 1 required), found {cell_size_relative}"
        )));
    }
    keyword(args, "parallel")?;
    let parallel = args.yes_no("parallel")?;
    let mut region = None;
    while let Some(kw) = args.peek() {
        args.word("keyword")?;
        match kw.text.as_str() {
            "basevolume_region" => {
                let rw = args.word("region ID")?;
                if w.region(&rw.text).is_none() {
                    return Err(InputError::at(
                        rw.span.clone(),
                        format!(
                            "fix ave/euler basevolume_region: unknown region ID '{}'",
                            rw.text
                        ),
                    ));
                }
                region = Some(rw.text.clone());
            }
            o => {
                return Err(InputError::at(
                    kw.span.clone(),
                    format!(
                        "unknown fix ave/euler keyword '{o}': expected basevolume_region (after nevery, cell_size_relative and parallel)"
                    ),
                ))
            }
        }
    }
    Ok(Box::new(AveEuler {
        header,
        every,
        cell_size_relative,
        parallel,
        region,
        contact_range: 0.0,
        rng: RanPark::new(SEED),
        grid: Grid::default(),
        cells: Cells::default(),
        pass: PairVirial::new(),
        head: Vec::new(),
        next: Vec::new(),
        warned_regrid: false,
    }))
}

/// The obligatory keyword `name`, in its place.
fn keyword(args: &mut Args, name: &str) -> Result<()> {
    let w = args.word(&format!("keyword '{name}'"))?;
    if w.text != name {
        return Err(InputError::at(
            w.span.clone(),
            format!(
                "fix ave/euler expects keyword '{name}' here (nevery N cell_size_relative C parallel yes|no), found '{}'",
                w.text
            ),
        ));
    }
    Ok(())
}

impl AveEuler {
    /// The grid over the box, weighed by the base volume region.
    fn setup_grid(&mut self, w: &mut World) {
        let Some(b) = w.domain.bounds.clone() else {
            return;
        };
        let ideal = self.cell_size_relative * self.contact_range;
        let mut few = false;
        self.grid = Grid::new(b.lo, b.hi, ideal, || few = true);
        if few {
            w.warnings
                .push("Number of cells for fix_ave_euler was less than 1".to_string());
        }
        if let Some(region) = self.region.as_ref().and_then(|id| w.region(id)) {
            self.grid.weigh(region, &mut self.rng);
        }
        self.cells = Cells::zeroed(self.grid.len());
    }

    /// Whether the box may change size (a shrink-wrapped face): the grid is made again
    /// at each average.
    fn box_changes(w: &World) -> bool {
        w.domain
            .faces
            .iter()
            .flatten()
            .any(|f| matches!(f, Face::Shrink | Face::ShrinkMin))
    }

    /// The particles of the group in each cell, in index order.
    fn bin(&mut self, w: &World) {
        let p = &w.particles;
        self.head.clear();
        self.head.resize(self.grid.len(), NONE);
        self.next.clear();
        self.next.resize(p.nlocal, NONE);
        for i in (0..p.nlocal).rev() {
            if p.mask[i] & self.header.group == 0 {
                continue;
            }
            if let Some(k) = self.grid.cell_of(p.x[i]) {
                self.next[i] = self.head[k];
                self.head[k] = i;
            }
        }
    }

    /// The members of cell `k`.
    fn members(&self, k: usize) -> impl Iterator<Item = usize> + '_ {
        let mut i = self.head[k];
        std::iter::from_fn(move || {
            (i != NONE).then(|| {
                let cur = i;
                i = self.next[cur];
                cur
            })
        })
    }

    /// The averages of the current state.
    fn average(&mut self, w: &mut World) {
        if self.grid.is_empty() {
            return;
        }
        if Self::box_changes(w) {
            if self.region.is_some() && !self.warned_regrid {
                self.warned_regrid = true;
                w.warnings.push("Fix ave/euler using 'basevolume_region' and a changing simulation box: the Monte Carlo weights are drawn again at each average (huge overhead)".to_string());
            }
            self.setup_grid(w);
        }
        self.bin(w);
        let stress_atom = match self.pass.virial(w) {
            Ok(mut s) => {
                crate::compute::stress_atom::finish(
                    w,
                    crate::particles::groups::ALL_BIT,
                    false,
                    &mut s,
                );
                s
            }
            Err(e) => {
                w.warnings.push(format!(
                    "fix {} (ave/euler): {e}; the stresses are left out",
                    self.header.id
                ));
                vec![[0.0; 6]; w.particles.nlocal]
            }
        };
        self.calculate(w, &stress_atom);
    }

    /// LIGGGHTS's `calculate_eu`.
    fn calculate(&mut self, w: &World, stress_atom: &[Six]) {
        let p = &w.particles;
        let n = self.grid.len();
        let volume = self.grid.volume;
        let prefactor_vol_fr = 4.0 / 3.0 * PI / volume;
        let prefactor_stress = 1.0 / volume;
        let mut c = std::mem::take(&mut self.cells);
        if c.count.len() != n {
            c = Cells::zeroed(n);
        }
        for k in 0..n {
            c.count[k] = 0;
            c.v_avg[k] = [0.0; 3];
            c.vol_fr[k] = 0.0;
            c.radius[k] = 0.0;
            c.mass[k] = 0.0;
            c.stress[k] = [0.0; 7];
            for i in self.members(k) {
                let (m, r, v) = (p.rmass[i], p.radius[i], p.v[i]);
                let mv = [m * v[0], m * v[1], m * v[2]];
                for d in 0..3 {
                    c.v_avg[k][d] += mv[d];
                }
                c.vol_fr[k] += r * r * r;
                c.radius[k] += r;
                c.mass[k] += m;
                c.count[k] += 1;
            }
        }
        let eps = 1.0 / TRIES_PER_CELL as f64;
        for k in 0..n {
            if c.count[k] > 0 {
                let inv = 1.0 / c.mass[k];
                c.v_avg[k] = c.v_avg[k].map(|x| inv * x);
                c.radius[k] /= c.count[k] as f64;
            }
            let weight = &mut self.grid.weight[k];
            if c.vol_fr[k] > 0.0 && weight.abs() < 1e-6 {
                *weight = eps;
            }
            let weight = *weight;
            if weight < eps {
                c.vol_fr[k] = 0.0;
            } else {
                c.vol_fr[k] *= prefactor_vol_fr / weight;
            }
            let va = c.v_avg[k];
            let s = &mut c.stress[k];
            for i in self.members(k) {
                let (m, v, sa) = (p.rmass[i], p.v[i], &stress_atom[i]);
                let d = [v[0] - va[0], v[1] - va[1], v[2] - va[2]];
                s[1] += -m * d[0] * d[0] + sa[0];
                s[2] += -m * d[1] * d[1] + sa[1];
                s[3] += -m * d[2] * d[2] + sa[2];
                s[4] += -m * d[0] * d[1] + sa[3];
                s[5] += -m * d[0] * d[2] + sa[4];
                s[6] += -m * d[1] * d[2] + sa[5];
            }
            s[0] = -0.333333333333333 * (s[1] + s[2] + s[3]);
            if weight < eps {
                *s = [0.0; 7];
            } else {
                let f = prefactor_stress / weight;
                s.iter_mut().for_each(|x| *x *= f);
            }
        }
        if !self.parallel {
            // the pressure again, from the stresses summed over the processes
            for s in c.stress.iter_mut() {
                s[0] = -0.333333333333333 * (s[1] + s[2] + s[3]);
            }
        }
        self.cells = c;
    }

    /// Whether the pass of `step` is read (an average at its end) / the history it leaves
    /// is needed (the next step's average).
    fn keeps(&self, step: i64) -> (bool, bool) {
        (step % self.every == 0, (step + 1) % self.every == 0)
    }

    /// The cells (for `dump euler/vtk`): the grid and the last averages.
    pub fn cells(&self) -> (&Grid, &Cells) {
        (&self.grid, &self.cells)
    }
}

impl Fix for AveEuler {
    fn header(&self) -> &FixHeader {
        &self.header
    }
    fn hooks(&self) -> Hooks {
        Hooks::POST_FORCE | Hooks::END_OF_STEP
    }
    fn part(&self) -> crate::timing::Part {
        crate::timing::Part::Output
    }
    fn leaves_motion_alone(&self) -> bool {
        true
    }
    fn reads_motion_at_end_of_step(&self, w: &World) -> bool {
        w.step % self.every == 0
    }
    fn init(&mut self, w: &mut World) -> Result<()> {
        if let Some(id) = &self.region {
            if w.region(id).is_none() {
                return Err(InputError::new(format!(
                    "fix {} (ave/euler): its basevolume_region {id} no longer exists (regions used by this fix must not be deleted)",
                    self.header.id
                )));
            }
        }
        // the largest diameter of the particles and of the particle templates (LIGGGHTS's
        // largest neighbor cutoff counts the templates of insertions to come)
        let n = &w.neighbor;
        let particles = n.cutoff(&w.particles) - n.settings.skin;
        let templates = w
            .insertion
            .templates
            .iter()
            .map(|t| t.r_max())
            .fold(0.0, f64::max);
        self.contact_range = particles.max(2.0 * templates);
        if self.contact_range.partial_cmp(&0.0) != Some(std::cmp::Ordering::Greater) {
            return Err(InputError::new(format!(
                "fix {} (ave/euler): the cell size is a multiple of the largest particle diameter, but there are no particles or particle templates with a radius yet",
                self.header.id
            )));
        }
        // the grid must fit in memory: at most MAX_CELLS cells
        if let Some(b) = &w.domain.bounds {
            let ideal = self.cell_size_relative * self.contact_range;
            let cells = (0..3)
                .map(|d| (((b.hi[d] - b.lo[d]) / ideal) as u64).max(1))
                .try_fold(1u64, |acc, c| acc.checked_mul(c))
                .unwrap_or(u64::MAX);
            if cells > MAX_CELLS {
                return Err(InputError::new(format!(
                    "fix {} (ave/euler): the box would hold {cells} cells of size {ideal:e}, more than granroast makes ({MAX_CELLS}): take a larger cell_size_relative",
                    self.header.id
                )));
            }
        }
        Ok(())
    }
    fn setup(&mut self, w: &mut World) {
        self.setup_grid(w);
        let (_, history) = self.keeps(w.step);
        self.pass.after_pass(w, true, true, history);
        self.average(w);
    }
    fn post_force(&mut self, w: &mut World) {
        let (pass, history) = self.keeps(w.step);
        if pass || history {
            self.pass.after_pass(w, false, pass, history);
        }
    }
    fn end_of_step(&mut self, w: &mut World) {
        if w.step % self.every == 0 {
            self.average(w);
        }
    }
    fn vector(&self, _w: &World, index: usize) -> Option<f64> {
        // beyond LIGGGHTS (whose fix has no vector): the number of cells
        (index == 1).then_some(self.grid.len() as f64)
    }
    fn array(&self, _w: &World, row: usize, col: usize) -> Option<f64> {
        if row == 0 || !(1..=15).contains(&col) {
            return None;
        }
        // rows beyond the grid (or before it is made) are 0, as in LIGGGHTS
        let k = row - 1;
        if k >= self.grid.len() {
            return Some(0.0);
        }
        let c = &self.cells;
        let value = match col {
            1..=3 => self.grid.centre[k][col - 1],
            4 => c.vol_fr.get(k).copied().unwrap_or(0.0),
            5..=7 => c.v_avg.get(k).map_or(0.0, |v| v[col - 5]),
            8..=14 => c.stress.get(k).map_or(0.0, |s| s[col - 8]),
            _ => c.radius.get(k).copied().unwrap_or(0.0),
        };
        Some(value)
    }
}
