//! The parameters of `change_box`, read in order, with LIGGGHTS 3.8.0's checks.

use crate::domain::Face;
use crate::error::Span;
use crate::error::{InputError, Result};
use crate::script::Args;
use crate::simulation::Simulation;

/// How an `x`, `y` or `z` parameter changes its dimension.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Style {
    /// `final lo hi`.
    Final(f64, f64),
    /// `delta dlo dhi`.
    Delta(f64, f64),
    /// `scale factor`.
    Scale(f64),
}

/// An `x`, `y` or `z` parameter and the dimensions that `volume` parameters after it
/// scale to keep the volume.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Resize {
    /// 0, 1, 2 for x, y, z.
    pub dim: usize,
    /// The change.
    pub style: Style,
    /// The dimensions of the `volume` parameters that follow it (at most two).
    pub volume: [Option<usize>; 2],
}

/// One parameter.
#[derive(Clone, Debug, PartialEq)]
pub enum Op {
    /// `x|y|z final|delta|scale ...`.
    Resize(Resize),
    /// `boundary x y z`.
    Boundary([[Face; 2]; 3]),
    /// `ortho`.
    Ortho,
    /// `force`.
    Force,
    /// `set`.
    Set,
    /// `remap`.
    Remap,
}

const PARAMETERS: &[&str] = &[
    "x",
    "y",
    "z",
    "xy",
    "xz",
    "yz",
    "boundary",
    "ortho",
    "triclinic",
    "set",
    "remap",
    "force",
    "units",
];

/// The parameters (each with the span of its first word) and whether `units lattice`
/// was given last.
pub fn parse(sim: &Simulation, args: &mut Args) -> Result<(Vec<(Op, Span)>, bool)> {
    let mut ops: Vec<(Op, Span)> = Vec::new();
    while let Some(word) = args.peek() {
        if word.text == "units" {
            break;
        }
        let name = args.choice("change_box parameter", PARAMETERS)?;
        let span = word.span.clone();
        let op = match name {
            "x" | "y" | "z" => {
                let dim = ["x", "y", "z"].iter().position(|&n| n == name).expect("x y z");
                let style = args.choice(
                    &format!("change_box {name} style"),
                    &["final", "delta", "scale", "volume"],
                )?;
                match style {
                    "final" => {
                        let lo = args.f64(&format!("{name}lo"))?;
                        let hi = args.f64(&format!("{name}hi"))?;
                        resize(dim, Style::Final(lo, hi))
                    }
                    "delta" => {
                        let lo = args.f64(&format!("change of {name}lo"))?;
                        let hi = args.f64(&format!("change of {name}hi"))?;
                        resize(dim, Style::Delta(lo, hi))
                    }
                    "scale" => resize(dim, Style::Scale(args.f64("scale factor")?)),
                    _ => {
                        add_volume(&mut ops, dim, name, &span)?;
                        continue;
                    }
                }
            }
            "xy" | "xz" | "yz" => {
                return Err(InputError::at(
                    span,
                    format!(
                        "change_box {name}: tilt factors need a triclinic box, which granroast does not support (its boxes are orthogonal)"
                    ),
                ))
            }
            "triclinic" => {
                return Err(InputError::at(
                    span,
                    "change_box triclinic: triclinic boxes are not supported by granroast (its boxes are orthogonal)",
                ))
            }
            "boundary" => Op::Boundary(boundary(args)?),
            "ortho" => {
                ortho_check(sim, &span)?;
                Op::Ortho
            }
            "set" => Op::Set,
            "remap" => Op::Remap,
            _ => Op::Force,
        };
        ops.push((op, span));
    }
    if ops.iter().all(|(op, _)| *op == Op::Force) {
        return Err(
            args.error_next("change_box needs a parameter: x, y, z, boundary, ortho, set or remap")
        );
    }
    let mut lattice = false;
    while !args.is_done() {
        let w = args.word("units")?;
        if w.text != "units" {
            return Err(InputError::at(
                w.span.clone(),
                format!(
                    "change_box: '{}' after units: only units may follow the first units keyword (LIGGGHTS reads no parameter after it); put it before units",
                    w.text
                ),
            ));
        }
        lattice = args.choice("units", &["box", "lattice"])? == "lattice";
    }
    Ok((ops, lattice))
}

fn resize(dim: usize, style: Style) -> Op {
    Op::Resize(Resize {
        dim,
        style,
        volume: [None; 2],
    })
}

/// A `volume` parameter for dimension `dim`: it belongs to the `x`, `y` or `z`
/// parameter just before it (other `volume` parameters between them), of another
/// dimension, which may have at most two.
fn add_volume(ops: &mut [(Op, Span)], dim: usize, name: &str, span: &Span) -> Result<()> {
    let wrong = |why: &str| {
        Err(InputError::at(
            span.clone(),
            format!("change_box {name} volume used incorrectly: {why}"),
        ))
    };
    let Some((Op::Resize(r), _)) = ops.last_mut() else {
        return wrong("it must follow an x, y or z change (final, delta or scale), whose change of volume it undoes");
    };
    if r.dim == dim {
        return wrong(&format!(
            "it follows a change of {name} itself; name another dimension"
        ));
    }
    match r.volume {
        [None, _] => r.volume[0] = Some(dim),
        [Some(_), None] => r.volume[1] = Some(dim),
        _ => return wrong("a change may be followed by at most two volume parameters"),
    }
    Ok(())
}

/// `boundary x y z`: each `p`, `f`, `s`, `m` or two of them (lower, upper face).
fn boundary(args: &mut Args) -> Result<[[Face; 2]; 3]> {
    crate::commands::setup_cmds::boundary_faces(args)
}

/// LIGGGHTS refuses `ortho` (and `triclinic`) while a dump or a fix that sizes itself
/// by the box (fix ave/spatial) is defined.
fn ortho_check(sim: &Simulation, span: &Span) -> Result<()> {
    if !sim.dumps.is_empty() {
        return Err(InputError::at(
            span.clone(),
            "change_box ortho while a dump is defined: LIGGGHTS 3.8.0 refuses it (undump first)",
        ));
    }
    if let Some(f) = sim.fixes.iter().find(|f| f.header().style == "ave/spatial") {
        return Err(InputError::at(
            span.clone(),
            format!(
                "change_box ortho while fix {} ave/spatial is defined: LIGGGHTS 3.8.0 refuses it (unfix it first)",
                f.header().id
            ),
        ));
    }
    Ok(())
}
