//! Resolving the names outputs ask for: per-particle attributes and
//! references (`x`, `vx`, `c_ID[2]`, `f_Temp`, `v_name` of an atom-style
//! variable) for dumps and reductions, and global keywords (`step`, `ke`,
//! `c_ID`, `f_ID[3]`, `v_name`) for thermo and formulas.

use crate::simulation::Simulation;

/// Particle attributes a dump or `compute property/atom` can name.
pub const ATTRIBUTES: &[&str] = &[
    "id", "type", "mass", "radius", "diameter", "density", "x", "y", "z", "xu", "yu", "zu", "ix",
    "iy", "iz", "vx", "vy", "vz", "fx", "fy", "fz", "omegax", "omegay", "omegaz", "tqx", "tqy",
    "tqz",
];

/// A reference `c_ID`, `f_ID` or `v_ID`, with an optional index.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct Reference<'a> {
    /// `c`, `f` or `v`.
    pub kind: char,
    /// The ID.
    pub id: &'a str,
    /// The index in brackets, if any.
    pub index: Option<usize>,
    /// A second index (`f_ID[I][J]`: row I, column J of a global array), if any.
    pub index2: Option<usize>,
}

/// Split `c_ID[N]` into its parts; None if `name` is not a reference.
pub fn parse_reference(name: &str) -> Option<std::result::Result<Reference<'_>, String>> {
    let kind = name.chars().next()?;
    if !matches!(kind, 'c' | 'f' | 'v') || name.as_bytes().get(1) != Some(&b'_') {
        return None;
    }
    let rest = &name[2..];
    let (id, index, index2) = match rest.find('[') {
        None => (rest, None, None),
        Some(k) => {
            let Some(inner) = rest[k + 1..].strip_suffix(']') else {
                return Some(Err(format!(
                    "'{name}': expected a closing ']' after the index"
                )));
            };
            let (first, second) = match inner.split_once("][") {
                Some((a, b)) => (a, Some(b)),
                None => (inner, None),
            };
            let parse = |t: &str| {
                t.parse::<usize>().map_err(|_| {
                    format!("'{name}': the index in brackets must be a non-negative integer")
                })
            };
            let first = match parse(first) {
                Ok(n) => n,
                Err(e) => return Some(Err(e)),
            };
            let second = match second.map(parse).transpose() {
                Ok(n) => n,
                Err(e) => return Some(Err(e)),
            };
            (&rest[..k], Some(first), second)
        }
    };
    if id.is_empty() {
        return Some(Err(format!("'{name}': missing ID after '{kind}_'")));
    }
    Some(Ok(Reference {
        kind,
        id,
        index,
        index2,
    }))
}

/// Why compute `c` has no per-particle value `name` (`c_ID` or `c_ID[index]`): it has
/// only global values, or per-particle values named otherwise (a vector named with an
/// index, an array without one or past its last column).
fn missing_column(
    sim: &Simulation,
    c: &dyn crate::compute::Compute,
    name: &str,
    index: Option<usize>,
) -> String {
    let h = c.header();
    let (id, style) = (&h.id, &h.style);
    let vector = c.per_particle(sim, 0).is_some();
    let columns = (1..=64)
        .take_while(|&k| c.per_particle(sim, k).is_some())
        .count();
    match index {
        _ if !vector && columns == 0 => format!(
            "compute {id} ({style}) has no per-particle value {name}: it gives global values (use them in thermo_style or a variable)"
        ),
        Some(_) if vector && columns <= 1 => format!(
            "compute {id} ({style}) gives one value per particle: write c_{id} without an index"
        ),
        None => format!(
            "compute {id} ({style}) gives {columns} values per particle: name one, c_{id}[1] .. c_{id}[{columns}]"
        ),
        Some(k) => format!(
            "{name}: compute {id} ({style}) has {columns} values per particle: expected an index from 1 to {columns}, found {k}"
        ),
    }
}

/// The error for `c_ID[I][J]` where per-particle values are read.
fn two_indices(name: &str) -> String {
    format!("'{name}' names an element of a global array (row, column): per-particle values take one index at most, c_ID[N] or f_ID[N]")
}

/// Check that a per-particle name can be resolved (at definition time).
pub fn check_per_particle(sim: &Simulation, name: &str) -> std::result::Result<(), String> {
    if ATTRIBUTES.contains(&name) {
        return Ok(());
    }
    match parse_reference(name) {
        None => Err(format!(
            "unknown per-particle value '{name}': expected an attribute ({}) or c_ID, f_ID, v_name",
            ATTRIBUTES.join(" ")
        )),
        Some(Err(e)) => Err(e),
        Some(Ok(r)) if r.index2.is_some() => Err(two_indices(name)),
        Some(Ok(r)) => match r.kind {
            'c' => match sim.computes.iter().find(|c| c.header().id == r.id) {
                None => Err(format!("unknown compute ID '{}' in '{name}'", r.id)),
                // asked once here (property/atom reads its columns), so that a global
                // compute is named at the command that uses it, not at `run`
                Some(c) if c.per_particle(sim, r.index.unwrap_or(0)).is_none() => {
                    Err(missing_column(sim, c.as_ref(), name, r.index))
                }
                Some(_) => Ok(()),
            },
            'f' => column_of(sim, r.id, r.index).map(|_| ()),
            _ => atom_variable(sim, name, r.id, r.index).map(|_| ()),
        },
    }
}

/// The atom-style variable `v_ID` names (checks only; `index` must be None).
fn atom_variable<'a>(
    sim: &'a Simulation,
    name: &str,
    id: &'a str,
    index: Option<usize>,
) -> std::result::Result<&'a str, String> {
    if index.is_some() {
        return Err(format!(
            "'{name}': per-particle output takes the whole atom-style variable, v_{id}, without an index"
        ));
    }
    match sim.variables.get(id) {
        Some(v) if v.per_particle() => Ok(id),
        Some(other) => Err(format!(
            "variable {id} is {}-style: per-particle output (dump custom, compute reduce) needs an atom-style variable (variable {id} atom ...)",
            other.style()
        )),
        None => Err(format!(
            "unknown variable '{id}' in '{name}': define it (variable {id} atom ...) before it is used here"
        )),
    }
}

/// Per-particle values of a reference `c_ID`, `f_ID`, `v_NAME` (with index) for
/// the owned particles, as atom-style formulas read them: None when the
/// reference exists but has no per-particle values (a global compute or fix
/// value, an equal-style variable) or `name` is not a reference.
pub fn per_particle_reference(
    sim: &Simulation,
    name: &str,
) -> Option<std::result::Result<Vec<f64>, String>> {
    let r = match parse_reference(name)? {
        Ok(r) => r,
        Err(e) => return Some(Err(e)),
    };
    if r.index2.is_some() {
        return Some(Err(two_indices(name)));
    }
    match r.kind {
        'c' => match sim.computes.iter().find(|c| c.header().id == r.id) {
            Some(c) => c.per_particle(sim, r.index.unwrap_or(0)),
            None => Some(Err(format!("unknown compute ID '{}' in {name}", r.id))),
        },
        'f' => {
            let fix = sim.fixes.iter().find(|f| f.header().id == r.id);
            // columns whose name starts with '_' are internal, as in column_of
            let column = !r.id.starts_with('_') && sim.world.particles.find(r.id).is_some();
            if fix.is_some_and(|f| f.per_particle().is_none()) && !column {
                return None;
            }
            if fix.is_none() && !column {
                return Some(Err(format!(
                    "unknown fix or per-particle property '{}' in {name}",
                    r.id
                )));
            }
            Some(per_particle(sim, name))
        }
        _ => match sim.variables.get(r.id) {
            Some(v) if v.per_particle() && r.index.is_none() => Some(sim.atom_values(r.id)),
            _ => None,
        },
    }
}

/// The registered column (and component) that `f_ID` / `f_ID[N]` refers to.
fn column_of(
    sim: &Simulation,
    id: &str,
    index: Option<usize>,
) -> std::result::Result<(crate::particles::PropId, usize), String> {
    let p = &sim.world.particles;
    let col = match sim
        .fixes
        .iter()
        .find(|f| f.header().id == id)
        .and_then(|f| f.per_particle())
    {
        Some(crate::fix::PerParticle::Column(c, _)) => Some(c),
        // columns whose name starts with '_' are internal (contact history, conductance sums)
        None if id.starts_with('_') => None,
        // a fix property/atom's values are named by its fix ID, as in LIGGGHTS
        None if sim.world.atom_properties.contains_key(id) => None,
        None => p.find(id),
    };
    let Some(col) = col else {
        if let Some(fix) = sim.world.atom_properties.get(id) {
            return Err(format!(
                "{id} is the property of fix {fix} (property/atom): outputs name it by the fix ID, f_{fix}"
            ));
        }
        return Err(if sim.fixes.iter().any(|f| f.header().id == id) {
            format!("fix {id} has no per-particle values")
        } else {
            format!("unknown fix or per-particle property '{id}' in f_{id}")
        });
    };
    // the pass sums the directional heat flux only on the steps something may read it
    // (run::sum_dirflux): a read on another step would see an old value, so it is refused
    if let Some(c) = sim.world.conduction.as_ref() {
        if col == c.dirflux && !c.sum_dirflux {
            return Err(format!(
                "f_{id} was not computed on step {} (internal: no command named it before the run)",
                sim.world.step
            ));
        }
    }
    let width = p.column(col).spec.width;
    match index {
        None if width == 1 => Ok((col, 0)),
        None => Err(format!("f_{id} has {width} components per particle: write f_{id}[1] .. f_{id}[{width}]")),
        Some(0) if width == 1 => Ok((col, 0)),
        Some(0) => Err(format!(
            "f_{id}[0] is ambiguous: indices are 1-based here, use f_{id}[1] for the x component (f_{id}[1] .. f_{id}[{width}])"
        )),
        Some(k) if width == 1 && k == 1 => Ok((col, 0)),
        Some(k) if k <= width && width > 1 => Ok((col, k - 1)),
        Some(k) => Err(format!("f_{id}[{k}] is out of range: f_{id} has {width} component(s) per particle")),
    }
}

/// Values of a per-particle name for the owned particles.
pub fn per_particle(sim: &Simulation, name: &str) -> std::result::Result<Vec<f64>, String> {
    let p = &sim.world.particles;
    let n = p.nlocal;
    let lens = sim
        .world
        .domain
        .bounds
        .as_ref()
        .map(|b| [b.hi[0] - b.lo[0], b.hi[1] - b.lo[1], b.hi[2] - b.lo[2]])
        .unwrap_or([0.0; 3]);
    let vec3 = |v: &Vec<[f64; 3]>, d: usize| -> Vec<f64> { v[..n].iter().map(|a| a[d]).collect() };
    let out = match name {
        "id" => p.tag[..n].iter().map(|&t| t as f64).collect(),
        "type" => p.kind[..n].iter().map(|&t| t as f64).collect(),
        "mass" => p.rmass[..n].to_vec(),
        "radius" => p.radius[..n].to_vec(),
        "diameter" => p.radius[..n].iter().map(|r| 2.0 * r).collect(),
        "density" => p.density[..n].to_vec(),
        "x" => vec3(&p.x, 0),
        "y" => vec3(&p.x, 1),
        "z" => vec3(&p.x, 2),
        "xu" | "yu" | "zu" => {
            let d = (name.as_bytes()[0] - b'x') as usize;
            (0..n).map(|i| p.unwrapped(i, lens)[d]).collect()
        }
        "ix" | "iy" | "iz" => {
            let d = (name.as_bytes()[1] - b'x') as usize;
            (0..n).map(|i| p.image[i][d] as f64).collect()
        }
        "vx" => vec3(&p.v, 0),
        "vy" => vec3(&p.v, 1),
        "vz" => vec3(&p.v, 2),
        "fx" => vec3(&p.f, 0),
        "fy" => vec3(&p.f, 1),
        "fz" => vec3(&p.f, 2),
        "omegax" => vec3(&p.omega, 0),
        "omegay" => vec3(&p.omega, 1),
        "omegaz" => vec3(&p.omega, 2),
        "tqx" => vec3(&p.torque, 0),
        "tqy" => vec3(&p.torque, 1),
        "tqz" => vec3(&p.torque, 2),
        _ => {
            let r = match parse_reference(name) {
                Some(r) => r?,
                None => return Err(format!("unknown per-particle value '{name}'")),
            };
            if r.index2.is_some() {
                return Err(two_indices(name));
            }
            match r.kind {
                'c' => {
                    let c = sim
                        .computes
                        .iter()
                        .find(|c| c.header().id == r.id)
                        .ok_or_else(|| format!("unknown compute ID '{}'", r.id))?;
                    c.per_particle(sim, r.index.unwrap_or(0))
                        .unwrap_or_else(|| {
                            Err(format!("compute {} has no per-particle value {name}", r.id))
                        })?
                }
                'f' => {
                    let (col, k) = column_of(sim, r.id, r.index)?;
                    let c = p.column(col);
                    let w = c.spec.width;
                    (0..n).map(|i| c.data[i * w + k]).collect()
                }
                _ => sim.atom_values(atom_variable(sim, name, r.id, r.index)?)?,
            }
        }
    };
    Ok(out)
}

/// Integer-valued attributes (printed with %d by default).
pub fn is_integer(name: &str) -> bool {
    matches!(name, "id" | "type" | "ix" | "iy" | "iz")
}
