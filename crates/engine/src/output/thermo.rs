//! Thermo output: `thermo N`, `thermo_style custom ...`, `thermo_modify ...`.
//!
//! Columns are printed as LIGGGHTS 3.8.0 prints them: integers with `%8d`,
//! floats with `%14.8g` (or the `thermo_modify format` given), each followed by
//! one space; the header right-aligns the column names to the same widths.
//! Column names: `Step`, `Atoms`, `KinEng`, `Time`, `Dt`, `Volume`, `CPU`, and
//! the ID for `c_ID`, `f_ID`, `v_name` (with the index, e.g. `ID[2]`).
//!
//! A row holds numbers only: a value that is not finite (`inf`, `nan`) is an
//! error naming its column ([`non_finite_column`]), where LIGGGHTS prints it
//! and goes on. The run checks the particle state first
//! ([`crate::finite_check`]), so such a value overflows from a finite state
//! (a kinetic energy of velocities near `1e160`) or comes from a formula.

use super::cformat::{Arg, Format};
use super::values::parse_reference;
use crate::simulation::Simulation;

/// Thermo settings.
#[derive(Clone, Debug)]
pub struct Thermo {
    /// Print every this many steps (0: first and last step of each run only).
    pub every: i64,
    /// Keywords of `thermo_style custom`.
    pub keywords: Vec<String>,
    /// `thermo_modify norm yes`: extensive values divided by the number of particles.
    pub norm: bool,
    /// Format for float columns (`thermo_modify format float`).
    pub float_format: Format,
    /// Format for integer columns (`thermo_modify format int`).
    pub int_format: Format,
    /// Per-column formats (`thermo_modify format N fmt`), 1-based column.
    pub column_formats: Vec<(usize, Format)>,
    /// Wall-clock start of the current run (for `cpu`).
    pub run_start: Option<std::time::Instant>,
    /// Step at which the current run started (for `elapsed`).
    pub run_first_step: i64,
    /// First and last step of the run in progress (for ramp() and the wiggles); None between runs.
    pub run_steps: Option<(i64, i64)>,
}

impl Default for Thermo {
    fn default() -> Self {
        Thermo {
            every: 0,
            keywords: vec!["step".into(), "atoms".into(), "ke".into()],
            norm: false,
            float_format: Format::parse("%14.8g").expect("valid default format"),
            int_format: Format::parse("%8d").expect("valid default format"),
            column_formats: Vec::new(),
            run_start: None,
            run_first_step: 0,
            run_steps: None,
        }
    }
}

/// Keywords that are integers.
pub(crate) fn is_int_keyword(k: &str) -> bool {
    matches!(k, "step" | "atoms" | "elapsed")
}

/// Keywords known to thermo (besides c_, f_, v_ references).
pub const KEYWORDS: &[&str] = &[
    "step", "elapsed", "atoms", "ke", "time", "dt", "vol", "cpu", "lx", "ly", "lz", "xlo", "xhi",
    "ylo", "yhi", "zlo", "zhi",
];

/// Header name of a keyword.
pub fn column_name(k: &str) -> String {
    match k {
        "step" => "Step".into(),
        "elapsed" => "Elapsed".into(),
        "atoms" => "Atoms".into(),
        "ke" => "KinEng".into(),
        "time" => "Time".into(),
        "dt" => "Dt".into(),
        "vol" => "Volume".into(),
        "cpu" => "CPU".into(),
        "lx" => "Lx".into(),
        "ly" => "Ly".into(),
        "lz" => "Lz".into(),
        "xlo" => "Xlo".into(),
        "xhi" => "Xhi".into(),
        "ylo" => "Ylo".into(),
        "yhi" => "Yhi".into(),
        "zlo" => "Zlo".into(),
        "zhi" => "Zhi".into(),
        _ => match parse_reference(k) {
            Some(Ok(r)) => match (r.index, r.index2) {
                (Some(i), Some(j)) => format!("{}[{i}][{j}]", r.id),
                (Some(i), None) => format!("{}[{i}]", r.id),
                _ => r.id.to_string(),
            },
            _ => k.to_string(),
        },
    }
}

impl Thermo {
    /// The header line.
    pub fn header(&self) -> String {
        let mut s = String::new();
        for k in &self.keywords {
            let name = column_name(k);
            if is_int_keyword(k) {
                s.push_str(&format!("{name:>8} "));
            } else {
                s.push_str(&format!("{name:>14} "));
            }
        }
        s
    }

    /// One row of values.
    pub fn row(&self, sim: &Simulation) -> std::result::Result<String, String> {
        let mut s = String::new();
        let natoms = sim.world.particles.nlocal.max(1) as f64;
        for (c, k) in self.keywords.iter().enumerate() {
            let v = keyword_value(sim, k, 0)?;
            if !v.is_finite() {
                return Err(non_finite_column(k, v));
            }
            let custom = self
                .column_formats
                .iter()
                .find(|(n, _)| *n == c + 1)
                .map(|(_, f)| f);
            if is_int_keyword(k) {
                let f = custom.unwrap_or(&self.int_format);
                f.write(&mut s, &[Arg::Int(v as i64)])?;
            } else {
                let v = if self.norm && extensive(sim, k) {
                    v / natoms
                } else {
                    v
                };
                let f = custom.unwrap_or(&self.float_format);
                f.write(&mut s, &[Arg::Float(v)])?;
            }
            s.push(' ');
        }
        Ok(s)
    }
}

/// Whether `thermo_modify norm yes` divides keyword `k` by the number of particles: `ke`
/// and the extensive values of computes ([`Compute::extensive`](crate::compute::Compute::extensive))
/// and fixes ([`Fix::extensive`](crate::fix::Fix::extensive)),
/// as LIGGGHTS does.
fn extensive(sim: &Simulation, k: &str) -> bool {
    if k == "ke" {
        return true;
    }
    let Some(Ok(r)) = parse_reference(k) else {
        return false;
    };
    match r.kind {
        'c' => sim
            .computes
            .iter()
            .find(|c| c.header().id == r.id)
            .is_some_and(|c| c.extensive(r.index)),
        'f' if r.index2.is_none() => sim
            .fixes
            .iter()
            .find(|f| f.header().id == r.id)
            .is_some_and(|f| f.extensive(r.index)),
        _ => false,
    }
}

/// The error of a thermo column `keyword` whose value `v` is not finite.
pub fn non_finite_column(keyword: &str, v: f64) -> String {
    format!(
        "thermo column {} is {v}, not a finite number (every particle's state is finite: \
         the value itself overflows or is undefined). Usual causes: velocities or masses so \
         large that the kinetic energy overflows, or a variable, compute or fix that divides \
         by zero or overflows",
        column_name(keyword)
    )
}

/// Value of a thermo keyword or reference.
pub fn keyword_value(
    sim: &Simulation,
    name: &str,
    depth: usize,
) -> std::result::Result<f64, String> {
    let w = &sim.world;
    let b = w.domain.bounds.as_ref();
    let bound = |d: usize, hi: bool| b.map(|b| if hi { b.hi[d] } else { b.lo[d] }).unwrap_or(0.0);
    Ok(match name {
        "step" => w.step as f64,
        "elapsed" => (w.step - sim.thermo.run_first_step) as f64,
        "atoms" => w.particles.nlocal as f64,
        "ke" => w.kinetic_energy(u32::MAX),
        "time" => w.time(),
        "dt" => w.dt,
        "vol" => w.domain.volume(),
        "cpu" => sim
            .thermo
            .run_start
            .map(|t| t.elapsed().as_secs_f64())
            .unwrap_or(0.0),
        "lx" => bound(0, true) - bound(0, false),
        "ly" => bound(1, true) - bound(1, false),
        "lz" => bound(2, true) - bound(2, false),
        "xlo" => bound(0, false),
        "xhi" => bound(0, true),
        "ylo" => bound(1, false),
        "yhi" => bound(1, true),
        "zlo" => bound(2, false),
        "zhi" => bound(2, true),
        _ => {
            let r = match parse_reference(name) {
                Some(r) => r?,
                None => {
                    return Err(format!(
                        "unknown thermo keyword '{name}': expected one of {} or c_ID, f_ID, v_name",
                        KEYWORDS.join(" ")
                    ))
                }
            };
            if let (Some(i), Some(j)) = (r.index, r.index2) {
                return global_array_element(sim, &r, i, j);
            }
            match r.kind {
                'c' => {
                    let c = sim
                        .computes
                        .iter()
                        .find(|c| c.header().id == r.id)
                        .ok_or_else(|| format!("unknown compute ID '{}' in {name}", r.id))?;
                    let v = match r.index {
                        None => c.scalar(sim, depth),
                        Some(i) => c.vector(sim, i, depth),
                    };
                    v.unwrap_or_else(|| {
                        Err(match r.index {
                            None if c.vector(sim, 1, depth).is_some() => format!(
                                "compute {id} has no global scalar: it gives a global vector (use c_{id}[1], c_{id}[2], ...)",
                                id = r.id
                            ),
                            None => format!("compute {} has no global scalar: it gives per-particle values (use it in a dump or compute reduce)", r.id),
                            Some(i) => format!("compute {} has no global vector element {i}", r.id),
                        })
                    })?
                }
                'f' => {
                    let f = sim
                        .fixes
                        .iter()
                        .find(|f| f.header().id == r.id)
                        .ok_or_else(|| format!("unknown fix ID '{}' in {name}", r.id))?;
                    let v = match r.index {
                        None => f.scalar(w),
                        Some(i) => f.vector(w, i),
                    };
                    v.ok_or_else(|| match r.index {
                        None => format!("fix {} ({}) has no global scalar", r.id, f.header().style),
                        Some(i) => format!(
                            "fix {} ({}) has no global vector element {i}",
                            r.id,
                            f.header().style
                        ),
                    })?
                }
                _ => {
                    if r.index.is_some() {
                        return Err(match sim.variables.get(r.id) {
                            None => format!("{name}: there is no variable {}", r.id),
                            Some(_) => format!(
                                "{name}: vector-style variables are not supported yet by granroast"
                            ),
                        });
                    }
                    sim.equal_value(r.id, depth + 1).map_err(|e| e.message)?
                }
            }
        }
    })
}

/// Row `i`, column `j` of a fix's global array (`f_ID[I][J]`, both 1-based).
fn global_array_element(
    sim: &Simulation,
    r: &crate::output::values::Reference<'_>,
    i: usize,
    j: usize,
) -> std::result::Result<f64, String> {
    if r.kind != 'f' {
        let what = if r.kind == 'c' { "compute" } else { "variable" };
        return Err(format!(
            "{what} {} has no global array element [{i}][{j}]: only fixes have global arrays (row, column) in granroast, such as fix ave/spatial",
            r.id
        ));
    }
    let f = sim
        .fixes
        .iter()
        .find(|f| f.header().id == r.id)
        .ok_or_else(|| format!("unknown fix ID '{}' in f_{}[{i}][{j}]", r.id, r.id))?;
    f.array(&sim.world, i, j).ok_or_else(|| {
        format!(
            "fix {} ({}) has no global array element [{i}][{j}]",
            r.id,
            f.header().style
        )
    })
}

/// Group functions in formulas: count, mass, xcm, vcm, bound, ke.
pub fn group_function(
    sim: &Simulation,
    func: &str,
    args: &[&str],
) -> std::result::Result<f64, String> {
    let w = &sim.world;
    let group = |name: &str| -> std::result::Result<u32, String> {
        w.groups
            .bit(name)
            .ok_or_else(|| format!("unknown group '{name}' in {func}()"))
    };
    let dim = |s: &str| -> std::result::Result<usize, String> {
        match s {
            "x" => Ok(0),
            "y" => Ok(1),
            "z" => Ok(2),
            _ => Err(format!("{func}(): expected x, y or z, found '{s}'")),
        }
    };
    let nargs = |n: usize| -> std::result::Result<(), String> {
        if args.len() == n {
            Ok(())
        } else {
            Err(format!(
                "{func}() takes {n} argument(s), found {}",
                args.len()
            ))
        }
    };
    let p = &w.particles;
    let members = |g: u32| (0..p.nlocal).filter(move |&i| p.mask[i] & g != 0);
    match func {
        "count" => {
            nargs(1)?;
            Ok(w.count(group(args[0])?) as f64)
        }
        "mass" => {
            nargs(1)?;
            let g = group(args[0])?;
            Ok(members(g).map(|i| p.rmass[i]).fold(0.0, |a, b| a + b))
        }
        "ke" => {
            nargs(1)?;
            Ok(w.kinetic_energy(group(args[0])?))
        }
        "xcm" | "vcm" => {
            nargs(2)?;
            let g = group(args[0])?;
            let d = dim(args[1])?;
            let m: f64 = members(g).map(|i| p.rmass[i]).sum();
            if m == 0.0 {
                return Ok(0.0);
            }
            let s: f64 = members(g)
                .map(|i| p.rmass[i] * if func == "xcm" { p.x[i][d] } else { p.v[i][d] })
                .sum();
            Ok(s / m)
        }
        "bound" => {
            nargs(2)?;
            let g = group(args[0])?;
            let (d, hi) = match args[1] {
                "xmin" => (0, false),
                "xmax" => (0, true),
                "ymin" => (1, false),
                "ymax" => (1, true),
                "zmin" => (2, false),
                "zmax" => (2, true),
                s => return Err(format!("bound(): expected xmin, xmax, ymin, ymax, zmin or zmax, found '{s}'")),
            };
            // a group without particles has no bounds (LIGGGHTS gives 1e20 and -1e20 there)
            if members(g).next().is_none() {
                return Err(format!(
                    "bound({}) in variable formula: group {} has no particles, so it has no bounds",
                    args.join(","),
                    args[0]
                ));
            }
            let it = members(g).map(|i| p.x[i][d]);
            Ok(if hi { it.fold(f64::NEG_INFINITY, f64::max) } else { it.fold(f64::INFINITY, f64::min) })
        }
        "ramp" | "vdisplace" | "swiggle" | "cwiggle" => time_function(sim, func, args),
        // LAMMPS' special functions of a global vector (`max(c_ID)`, `sum(f_ID)`, ...)
        "min" | "max" | "sum" | "ave" | "trap" | "slope" => Err(format!(
            "{func}() of one argument (LAMMPS' {func} over a compute's or fix's vector) is not supported yet by granroast: min() and max() take two or more numbers"
        )),
        _ => Err(format!(
            "unknown function '{func}()': granroast has sqrt exp ln log abs sin cos tan asin acos atan atan2 floor ceil round min max, ramp vdisplace swiggle cwiggle, and the group functions count mass ke xcm vcm bound"
        )),
    }
}

/// The LAMMPS functions of the run's progress, with `n` = steps since the run started:
///
/// ```text
/// ramp(x, y)         x + (n / (end - begin)) (y - x)
/// vdisplace(x, y)    x + y n dt
/// swiggle(x, y, T)   x + y sin(w n dt),        w = 2 pi / T
/// cwiggle(x, y, T)   x + y (1 - cos(w n dt))
/// ```
///
/// `n` counts from the begin step, `begin` and `end` are the run's first and last step or
/// those `run start/stop` give; the operations are those of LAMMPS, in its order.
fn time_function(sim: &Simulation, func: &str, args: &[&str]) -> std::result::Result<f64, String> {
    let want = if matches!(func, "ramp" | "vdisplace") {
        2
    } else {
        3
    };
    if args.len() != want {
        return Err(format!(
            "{func}() takes {want} arguments, found {}",
            args.len()
        ));
    }
    let Some((start, stop)) = sim.thermo.run_steps else {
        return Err(format!("{func}() can only be evaluated during a run"));
    };
    let vals: Vec<f64> = args
        .iter()
        .map(|a| sim.evaluate(a, None).map_err(|e| e.message))
        .collect::<std::result::Result<_, _>>()?;
    let n = (sim.world.step - start) as f64;
    let dt = sim.world.dt;
    Ok(match func {
        // in the order of LAMMPS's operations (the same rounding)
        "ramp" => {
            let len = (stop - start) as f64;
            let frac = if n != 0.0 && len != 0.0 { n / len } else { 0.0 };
            vals[0] + frac * (vals[1] - vals[0])
        }
        "vdisplace" => vals[0] + vals[1] * n * dt,
        _ => {
            if vals[2] == 0.0 {
                return Err(format!("{func}(): the period must not be 0"));
            }
            let omega = 2.0 * std::f64::consts::PI / vals[2];
            let arg = omega * n * dt;
            if func == "swiggle" {
                vals[0] + vals[1] * arg.sin()
            } else {
                vals[0] + vals[1] * (1.0 - arg.cos())
            }
        }
    })
}
