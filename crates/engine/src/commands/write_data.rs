//! `write_data FILE [pair ii|ij]`: the current state as a LAMMPS/LIGGGHTS data
//! file (atom_style granular) that [`read_data`](super::box_cmds) of granroast and
//! of LIGGGHTS 3.8.0 read.
//!
//! The file's layout and number formats are those of LIGGGHTS 3.8.0
//! (`WriteData` with `AtomVecSphere`); what is written, and how the values are
//! chosen so that granroast's `read_data` gives back the same bits, is in
//! [`file`](mod@file). A `*` in the name (the first one, as LIGGGHTS) becomes the step.
//! The command does not change the simulation (LIGGGHTS re-initialises and
//! wraps the particles into the box first; granroast wraps a copy, which gives
//! the numbers the next run's set-up gives).

mod file;

use crate::error::{InputError, Result};
use crate::script::cursor::Seen;
use crate::script::Args;
use crate::simulation::Simulation;
use crate::world::LostPolicy;

/// The file name for `pattern`: the first `*` becomes the step (LIGGGHTS replaces only
/// the first; a second `*` stays in the name).
fn file_name(pattern: &str, step: i64) -> String {
    match pattern.split_once('*') {
        Some((head, tail)) => format!("{head}{step}{tail}"),
        None => pattern.to_string(),
    }
}

/// Read the keywords after the file name: `pair ii|ij` (any number of times, the last
/// counts, as in LIGGGHTS; granular pair styles write no coefficients, so the value has
/// no effect on the file).
fn keywords(sim: &mut Simulation, args: &mut Args) -> Result<()> {
    let mut seen = Seen::new();
    while let Some(k) = args.peek() {
        let at = args.position();
        match k.text.as_str() {
            "pair" => {
                args.word("keyword")?;
                args.choice("pair coefficient layout", &["ii", "ij"])?;
                seen.given(args, at);
            }
            "tag_offset" => {
                return Err(InputError::at(
                    k.span.clone(),
                    "write_data keyword 'tag_offset' is not supported yet by granroast",
                ));
            }
            _ => {
                return Err(InputError::at(
                    k.span.clone(),
                    format!(
                        "unknown write_data keyword '{}': LIGGGHTS 3.8.0 knows only pair (ii or ij)",
                        k.text
                    ),
                ));
            }
        }
    }
    for text in seen.take_warnings() {
        sim.log.warn(&text);
    }
    Ok(())
}

/// `write_data FILE [pair ii|ij]`.
pub fn write_data(sim: &mut Simulation, args: &mut Args) -> Result<()> {
    super::require_box(sim, args, "write_data")?;
    let fw = args.word("data file name")?;
    keywords(sim, args)?;
    let command = args.line().words[0].span.clone();
    let state = file::FileState::gather(&sim.world);
    if !state.lost.is_empty() {
        let n = state.lost.len();
        let first = sim.world.particles.tag[state.lost[0]];
        let what = format!(
            "{n} particle(s) lie beyond a fixed face of the box (the first: atom {first}); LIGGGHTS loses them before it writes"
        );
        match sim.world.lost_policy {
            LostPolicy::Error => {
                return Err(InputError::at(
                    command,
                    format!(
                        "{what}: thermo_modify lost warn or ignore leaves them out of the file"
                    ),
                ))
            }
            LostPolicy::Warn => sim.log.warn(&format!(
                "write_data: {what}; they are left out of the file"
            )),
            LostPolicy::Ignore => {}
        }
    }
    let name = file_name(&fw.text, sim.world.step);
    let written = std::fs::File::create(&name).and_then(|f| {
        let mut out = std::io::BufWriter::new(f);
        state.write(&sim.world, &mut out)?;
        std::io::Write::flush(&mut out)
    });
    written.map_err(|e| {
        InputError::at(
            fw.span.clone(),
            format!("cannot write data file {name}: {e}"),
        )
    })?;
    sim.log.line(&format!(
        "  wrote data file {name}: {} atoms at step {}",
        state.count(),
        sim.world.step
    ));
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::file_name;

    #[test]
    fn only_the_first_star_becomes_the_step() {
        assert_eq!(file_name("data.*", 2000), "data.2000");
        assert_eq!(file_name("a*b*c", 7), "a7b*c");
        assert_eq!(file_name("plain.data", 7), "plain.data");
    }
}
