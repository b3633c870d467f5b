//! Which point-data arrays a dump's fields make, and the values of one snapshot.

use crate::output::values;
use crate::simulation::Simulation;

/// One point-data array: its name and the per-particle names of its components.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct ArraySpec {
    /// Array name.
    pub name: String,
    /// Per-particle value names (1 or 3), as [`values::per_particle`] takes them.
    pub components: Vec<String>,
    /// Written as 32-bit integers.
    pub int: bool,
}

/// Attributes in the order LIGGGHTS writes them (position attributes included,
/// though they never become arrays).
const ORDER: &[&str] = &[
    "id", "type", "mass", "x", "y", "z", "xu", "yu", "zu", "ix", "iy", "iz", "vx", "vy", "vz",
    "fx", "fy", "fz", "radius", "diameter", "omegax", "omegay", "omegaz", "tqx", "tqy", "tqz",
    "density",
];

/// Component triples and the name of their array.
const TRIPLES: &[([&str; 3], &str)] = &[
    (["xu", "yu", "zu"], "xu"),
    (["ix", "iy", "iz"], "i"),
    (["vx", "vy", "vz"], "v"),
    (["fx", "fy", "fz"], "f"),
    (["omegax", "omegay", "omegaz"], "omega"),
    (["tqx", "tqy", "tqz"], "tq"),
];

/// The arrays a field list gives (see the module doc for the rules).
pub fn layout(fields: &[String]) -> Vec<ArraySpec> {
    let mut out: Vec<ArraySpec> = Vec::new();
    let has = |n: &str| fields.iter().any(|f| f == n);
    let mut done: Vec<&str> = Vec::new();
    for &a in ORDER {
        if !has(a) || done.contains(&a) || matches!(a, "x" | "y" | "z") {
            continue;
        }
        if let Some((tri, name)) = TRIPLES.iter().find(|(t, _)| t.contains(&a)) {
            if tri.iter().all(|c| has(c)) {
                done.extend(tri.iter());
                out.push(ArraySpec {
                    name: name.to_string(),
                    components: tri.iter().map(|c| c.to_string()).collect(),
                    int: values::is_integer(a),
                });
                continue;
            }
        }
        done.push(a);
        out.push(ArraySpec {
            name: a.to_string(),
            components: vec![a.to_string()],
            int: values::is_integer(a),
        });
    }
    // references, in the order given
    let indexed = |f: &str| -> Option<(char, String, usize)> {
        match values::parse_reference(f) {
            Some(Ok(r)) => match r.index {
                Some(k) if k >= 1 => Some((r.kind, r.id.to_string(), k)),
                _ => None,
            },
            _ => None,
        }
    };
    let mut refs: Vec<ArraySpec> = Vec::new();
    let mut p = 0;
    while p < fields.len() {
        let f = &fields[p];
        if ORDER.contains(&f.as_str()) {
            p += 1;
            continue;
        }
        let spec = match (
            indexed(f),
            fields.get(p + 1).and_then(|g| indexed(g)),
            fields.get(p + 2).and_then(|g| indexed(g)),
        ) {
            (Some((k0, id0, i0)), Some((k1, id1, _)), Some((k2, id2, i2)))
                if k0 == k1 && k0 == k2 && id0 == id1 && id0 == id2 =>
            {
                let s = ArraySpec {
                    name: format!("{k0}_{id0}[{i0}-{i2}]"),
                    components: fields[p..p + 3].to_vec(),
                    int: false,
                };
                p += 3;
                s
            }
            _ => {
                p += 1;
                ArraySpec {
                    name: f.clone(),
                    components: vec![f.clone()],
                    int: false,
                }
            }
        };
        // a name already present keeps its place and takes the later values
        match refs.iter_mut().find(|r| r.name == spec.name) {
            Some(r) => *r = spec,
            None => refs.push(spec),
        }
    }
    out.extend(refs);
    out
}

/// One array of a snapshot.
#[derive(Clone, Debug, PartialEq)]
pub struct FrameArray {
    /// Name.
    pub name: String,
    /// Components per point (1 or 3).
    pub ncomp: usize,
    /// Written as integers.
    pub int: bool,
    /// `ncomp` values per point, point by point.
    pub values: Vec<f64>,
}

/// One snapshot: points and point data.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct Frame {
    /// Particle positions.
    pub points: Vec<[f64; 3]>,
    /// Point data arrays.
    pub arrays: Vec<FrameArray>,
}

/// Gather the snapshot of the particles in `group` (sorted by ID if `sort`).
pub fn frame(
    sim: &Simulation,
    group: u32,
    sort: bool,
    arrays: &[ArraySpec],
) -> std::result::Result<Frame, String> {
    let p = &sim.world.particles;
    let mut rows: Vec<usize> = (0..p.nlocal).filter(|&i| p.mask[i] & group != 0).collect();
    if sort {
        rows.sort_by_key(|&i| p.tag[i]);
    }
    let mut cache: Vec<(&str, Vec<f64>)> = Vec::new();
    let mut out = Frame {
        points: rows.iter().map(|&i| p.x[i]).collect(),
        arrays: Vec::with_capacity(arrays.len()),
    };
    for a in arrays {
        for c in &a.components {
            if !cache.iter().any(|(n, _)| n == c) {
                cache.push((c, values::per_particle(sim, c)?));
            }
        }
        let cols: Vec<&Vec<f64>> = a
            .components
            .iter()
            .map(|c| &cache.iter().find(|(n, _)| n == c).expect("cached").1)
            .collect();
        let mut v = Vec::with_capacity(rows.len() * cols.len());
        for &i in &rows {
            for col in &cols {
                v.push(col[i]);
            }
        }
        out.arrays.push(FrameArray {
            name: a.name.clone(),
            ncomp: cols.len(),
            int: a.int,
            values: v,
        });
    }
    Ok(out)
}
