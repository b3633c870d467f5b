//! Set-up commands: units, atom_style, atom_modify, boundary, newton,
//! communicate, comm_modify, processors, dimension. A keyword of atom_modify,
//! communicate or comm_modify given twice keeps its last value, as in
//! LIGGGHTS, with a warning.

use crate::domain::Face;
use crate::error::{InputError, Result};
use crate::script::cursor::Seen;
use crate::script::Args;
use crate::simulation::Simulation;
use crate::world::Units;

fn before_box(sim: &Simulation, args: &Args, cmd: &str) -> Result<()> {
    if sim.world.domain.bounds.is_some() {
        return Err(InputError::at(
            args.line().words[0].span.clone(),
            format!(
                "{cmd} must come before the simulation box is created (create_box or read_data)"
            ),
        ));
    }
    Ok(())
}

/// `units si|cgs`.
pub fn units(sim: &mut Simulation, args: &mut Args) -> Result<()> {
    before_box(sim, args, "units")?;
    let w = args.word("unit style (si or cgs)")?;
    // as LAMMPS/LIGGGHTS, `units` also resets the time step and skin to the style's defaults
    sim.world.units = match w.text.as_str() {
        "si" => Units::Si,
        "cgs" => Units::Cgs,
        "lj" | "real" | "metal" | "electron" | "micro" | "nano" => {
            return Err(InputError::at(
                w.span.clone(),
                format!(
                    "units {} is not supported by granroast: granular simulations use si or cgs",
                    w.text
                ),
            ))
        }
        other => {
            return Err(InputError::at(
                w.span.clone(),
                format!("unknown unit style '{other}': expected si or cgs"),
            ))
        }
    };
    args.finish()?;
    sim.world.dt = 1e-8;
    sim.world.neighbor.settings.skin = if sim.world.units == Units::Cgs {
        0.1
    } else {
        0.001
    };
    Ok(())
}

/// `atom_style granular|sphere`.
pub fn atom_style(sim: &mut Simulation, args: &mut Args) -> Result<()> {
    before_box(sim, args, "atom_style")?;
    let w = args.word("atom style (granular or sphere)")?;
    match w.text.as_str() {
        "granular" | "sphere" => {}
        "atomic" | "bond" | "molecular" | "full" | "charge" | "ellipsoid" | "hybrid"
        | "superquadric" | "convexhull" | "line" | "tri" | "sph" => {
            return Err(InputError::at(
                w.span.clone(),
                format!(
                    "atom_style {} is not supported yet by granroast: use granular",
                    w.text
                ),
            ))
        }
        other => {
            return Err(InputError::at(
                w.span.clone(),
                format!("unknown atom style '{other}': expected granular or sphere"),
            ))
        }
    }
    sim.world.atom_style = Some(w.text.clone());
    args.finish()
}

/// `atom_modify map array|hash|yes [sort N BIN] [first group]`: the ID map is always available here.
pub fn atom_modify(sim: &mut Simulation, args: &mut Args) -> Result<()> {
    if args.is_done() {
        return Err(args.error_next("missing argument: expected a keyword (map, sort)"));
    }
    let mut seen = Seen::new();
    while !args.is_done() {
        let at = args.position();
        match args.choice("atom_modify keyword", &["map", "sort", "first", "id"])? {
            "map" => {
                // as LIGGGHTS: "Atom_modify map command after simulation box is defined"
                if sim.world.domain.bounds.is_some() {
                    return Err(args.error_last(
                        "atom_modify map must come before the simulation box is created (create_box or read_data)",
                    ));
                }
                args.choice("map style", &["array", "hash", "yes"])?;
            }
            "sort" => {
                // granroast sorts particles spatially at every neighbor rebuild; `sort 0 ...` turns it off
                let every = args.usize("sort frequency")?;
                args.f64_where("sort bin size", ">= 0", |v| v >= 0.0)?;
                sim.world.spatial_sort = every > 0;
            }
            "id" => {
                args.yes_no("id")?;
            }
            _ => {
                return Err(args.error_last("atom_modify first is not supported yet by granroast"));
            }
        }
        seen.given(args, at);
    }
    for text in seen.take_warnings() {
        sim.log.warn(&text);
    }
    Ok(())
}

/// `boundary x y z`, each `p`, `f`, `s`, `m` or a pair like `fm`.
pub fn boundary(sim: &mut Simulation, args: &mut Args) -> Result<()> {
    before_box(sim, args, "boundary")?;
    let faces = boundary_faces(args)?;
    args.finish()?;
    sim.world.domain.faces = faces;
    Ok(())
}

/// The three words `x y z` of `boundary` (also of `change_box ... boundary`): each `p`,
/// `f`, `s`, `m` or two of them (lower, upper face); a periodic dimension is periodic on
/// both sides.
pub(crate) fn boundary_faces(args: &mut Args) -> Result<[[Face; 2]; 3]> {
    let mut faces = [[Face::Periodic; 2]; 3];
    for (d, name) in ["x", "y", "z"].iter().enumerate() {
        let w = args.word(&format!("boundary style for {name} (p, f, s or m)"))?;
        let letters: Vec<char> = w.text.chars().collect();
        let parse = |c: char| -> Option<Face> {
            match c {
                'p' => Some(Face::Periodic),
                'f' => Some(Face::Fixed),
                's' => Some(Face::Shrink),
                'm' => Some(Face::ShrinkMin),
                _ => None,
            }
        };
        let pair = match letters.as_slice() {
            [a] => parse(*a).map(|f| [f, f]),
            [a, b] => parse(*a).zip(parse(*b)).map(|(x, y)| [x, y]),
            _ => None,
        };
        let Some(pair) = pair else {
            return Err(InputError::at(
                w.span.clone(),
                format!(
                    "bad boundary '{}' for {name}: expected p, f, s or m (or two letters like fm)",
                    w.text
                ),
            ));
        };
        if (pair[0] == Face::Periodic) != (pair[1] == Face::Periodic) {
            return Err(InputError::at(
                w.span.clone(),
                format!(
                    "boundary '{}': a periodic dimension must be periodic on both sides",
                    w.text
                ),
            ));
        }
        faces[d] = pair;
    }
    Ok(faces)
}

/// `newton on|off` (accepted; granroast always stores each pair once).
pub fn newton(_sim: &mut Simulation, args: &mut Args) -> Result<()> {
    args.choice("newton setting", &["on", "off"])?;
    if !args.is_done() {
        args.choice("newton setting for bonds", &["on", "off"])?;
    }
    args.finish()
}

/// `hard_particles yes|no`: allow Young's moduli above LIGGGHTS' bound
/// ([`crate::contact::youngs_limits`]); `no` keeps the bound.
pub fn hard_particles(sim: &mut Simulation, args: &mut Args) -> Result<()> {
    let allow = args.choice("hard_particles setting", &["yes", "no"])? == "yes";
    args.finish()?;
    sim.world.youngs_allowed.hard = allow;
    Ok(())
}

/// `soft_particles yes|no`: allow Young's moduli below LIGGGHTS' bound.
pub fn soft_particles(sim: &mut Simulation, args: &mut Args) -> Result<()> {
    let allow = args.choice("soft_particles setting", &["yes", "no"])? == "yes";
    args.finish()?;
    sim.world.youngs_allowed.soft = allow;
    Ok(())
}

/// `communicate single vel yes` (and `cutoff X`): accepted for one process.
pub fn communicate(sim: &mut Simulation, args: &mut Args) -> Result<()> {
    let style = args.choice("communication style", &["single", "multi"])?;
    if style == "multi" {
        return Err(args.error_last("communicate multi is not supported yet by granroast"));
    }
    comm_keywords(sim, args)
}

/// `comm_modify vel yes [cutoff X]`.
pub fn comm_modify(sim: &mut Simulation, args: &mut Args) -> Result<()> {
    if args.is_done() {
        return Err(args.error_next("missing argument: expected a keyword (vel, cutoff)"));
    }
    comm_keywords(sim, args)
}

fn comm_keywords(sim: &mut Simulation, args: &mut Args) -> Result<()> {
    let mut seen = Seen::new();
    while !args.is_done() {
        let at = args.position();
        match args.choice("communication keyword", &["vel", "cutoff", "mode", "group"])? {
            "vel" => {
                if !args.yes_no("vel")? {
                    return Err(args.error_last(
                        "vel no: granular contacts need the velocities of ghost particles, and \
                         granroast always gives them (LIGGGHTS stops a granular run with vel no: \
                         'Pair granular requires ghost atoms store velocity'): use vel yes",
                    ));
                }
            }
            "cutoff" => {
                args.f64_where("cutoff", ">= 0", |v| v >= 0.0)?;
            }
            "mode" => {
                args.choice("mode", &["single"])?;
            }
            _ => {
                return Err(args.error_last(
                    "communication keyword 'group' is not supported yet by granroast",
                ));
            }
        }
        seen.given(args, at);
    }
    for text in seen.take_warnings() {
        sim.log.warn(&text);
    }
    Ok(())
}

/// `processors Px Py Pz`: one process only for now (`*` or 1).
///
/// A grid of more processes (`processors 2 1 1`, for a script run with `mpirun -np 2`) is
/// taken with a warning: granroast runs as one process on threads, whatever the grid, and
/// its results do not depend on their number.
pub fn processors(sim: &mut Simulation, args: &mut Args) -> Result<()> {
    let mut grid = Vec::new();
    for d in ["x", "y", "z"] {
        let w = args.word(&format!(
            "number of processes in {d} (* or a positive integer)"
        ))?;
        if w.text != "*" && !w.text.parse::<u32>().is_ok_and(|n| n > 0) {
            return Err(InputError::at(
                w.span.clone(),
                format!(
                    "processors takes * or a positive integer per dimension, found '{}'",
                    w.text
                ),
            ));
        }
        grid.push(w);
    }
    args.finish()?;
    if grid.iter().any(|w| w.text != "*" && w.text != "1") {
        let text: Vec<&str> = grid.iter().map(|w| w.text.as_str()).collect();
        let msg = format!(
            "processors {}: granroast runs as one process, on threads (-threads N, default all cores), so the process grid is not used; the results do not depend on the number of threads",
            text.join(" ")
        );
        sim.log.warn(&crate::error::located(&grid[0].span, &msg));
    }
    Ok(())
}

/// `dimension 3` (2d granular simulations are not supported).
pub fn dimension(_sim: &mut Simulation, args: &mut Args) -> Result<()> {
    let d = args.i64("dimension")?;
    if d != 3 {
        return Err(args.error_last("dimension 2 is not supported yet by granroast: only 3d"));
    }
    args.finish()
}
