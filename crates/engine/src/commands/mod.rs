//! The command table: every script command granroast understands, in one
//! plain, greppable list, and the dispatcher.
//!
//! A command is a function `fn(&mut Simulation, &mut Args) -> Result<()>`; it
//! reads its own words with the argument cursor and must consume all of
//! them. Adding a command: write the function in the file of its kind and add
//! one line to [`COMMANDS`] and a page under docs/commands/.

mod box_cmds;
mod change_box;
mod compute_modify;
mod control_cmds;
mod lattice_cmds;
mod output_cmds;
pub(crate) mod particle_cmds;
mod replicate;
mod restart_cmds;

pub use box_cmds::MAX_TYPES;
pub use lattice_cmds::Lattice;
pub use restart_cmds::{periodic_restart, PeriodicRestart};
mod run_cmds;
mod script_cmds;
mod setup_cmds;
mod write_data;

use crate::error::{InputError, Result};
use crate::script::{Args, Line};
use crate::simulation::Simulation;

/// A command's implementation.
pub type Command = fn(&mut Simulation, &mut Args) -> Result<()>;

/// Every command, by name.
pub const COMMANDS: &[(&str, Command)] = &[
    ("atom_modify", setup_cmds::atom_modify),
    ("atom_style", setup_cmds::atom_style),
    ("boundary", setup_cmds::boundary),
    ("clear", script_cmds::clear),
    ("comm_modify", setup_cmds::comm_modify),
    ("communicate", setup_cmds::communicate),
    ("change_box", change_box::change_box),
    ("compute", run_cmds::compute),
    ("compute_modify", compute_modify::compute_modify),
    ("create_atoms", lattice_cmds::create_atoms),
    ("create_box", box_cmds::create_box),
    ("delete_atoms", particle_cmds::delete_atoms),
    ("dimension", setup_cmds::dimension),
    ("displace_atoms", particle_cmds::displace_atoms),
    ("dump", output_cmds::dump),
    ("dump_modify", output_cmds::dump_modify),
    ("echo", script_cmds::echo),
    ("fix", run_cmds::fix),
    ("group", particle_cmds::group),
    ("hard_particles", setup_cmds::hard_particles),
    ("if", control_cmds::if_command),
    ("include", script_cmds::include),
    ("jump", script_cmds::jump),
    ("label", script_cmds::label),
    ("lattice", lattice_cmds::lattice),
    ("log", script_cmds::log),
    ("neigh_modify", run_cmds::neigh_modify),
    ("neighbor", run_cmds::neighbor),
    ("newton", setup_cmds::newton),
    ("next", script_cmds::next),
    ("pair_coeff", run_cmds::pair_coeff),
    ("pair_style", run_cmds::pair_style),
    ("print", script_cmds::print),
    ("processors", setup_cmds::processors),
    ("quit", control_cmds::quit),
    ("read_data", box_cmds::read_data),
    ("read_restart", restart_cmds::read_restart),
    ("replicate", replicate::replicate),
    ("region", box_cmds::region),
    ("reset_timestep", run_cmds::reset_timestep),
    ("restart", restart_cmds::restart),
    ("run", run_cmds::run),
    ("set", particle_cmds::set),
    ("shell", control_cmds::shell),
    ("soft_particles", setup_cmds::soft_particles),
    ("thermo", output_cmds::thermo),
    ("thermo_log", script_cmds::thermo_log),
    ("thermo_modify", output_cmds::thermo_modify),
    ("thermo_style", output_cmds::thermo_style),
    ("timestep", run_cmds::timestep),
    ("uncompute", run_cmds::uncompute),
    ("undump", output_cmds::undump),
    ("unfix", run_cmds::unfix),
    ("units", setup_cmds::units),
    ("variable", script_cmds::variable),
    ("velocity", particle_cmds::velocity),
    ("write_dump", output_cmds::write_dump),
    ("write_data", write_data::write_data),
    ("write_restart", restart_cmds::write_restart),
];

/// LIGGGHTS 3.8.0 commands granroast does not have yet (named as such in the error).
pub const NOT_YET: &[&str] = &[
    "angle_coeff",
    "angle_style",
    "bond_coeff",
    "bond_style",
    "box",
    "delete_bonds",
    "dielectric",
    "dihedral_coeff",
    "dihedral_style",
    "fix_modify",
    "force_dt_reset",
    "improper_coeff",
    "improper_style",
    "info",
    "kspace_modify",
    "kspace_style",
    "mass",
    "min_modify",
    "min_style",
    "minimize",
    "modify_timing",
    "package",
    "pair_modify",
    "pair_write",
    "partition",
    "read_dump",
    "rotate",
    "run_style",
    "run_time",
    "special_bonds",
    "suffix",
    "write_restart_on_signal",
];

/// Fail unless the simulation box exists (as LIGGGHTS: "X command before simulation box is defined").
pub(crate) fn require_box(sim: &Simulation, args: &Args, cmd: &str) -> Result<()> {
    if sim.world.domain.bounds.is_some() {
        return Ok(());
    }
    Err(InputError::at(
        args.line().words[0].span.clone(),
        format!("{cmd} before the simulation box exists: use create_box or read_data first"),
    ))
}

/// Check a user ID (fix, compute, group, region): letters, digits and `_`,
/// as LIGGGHTS requires.
pub(crate) fn check_id(w: &crate::script::Word, what: &str) -> Result<()> {
    let ok = !w.text.is_empty()
        && w.text
            .chars()
            .all(|c| c.is_ascii_alphanumeric() || c == '_');
    if ok {
        Ok(())
    } else {
        Err(InputError::at(
            w.span.clone(),
            format!(
                "bad {what} '{}': an ID may hold only letters, digits and _",
                w.text
            ),
        ))
    }
}

/// Look a command up.
pub fn find(name: &str) -> Option<Command> {
    COMMANDS.iter().find(|(n, _)| *n == name).map(|(_, c)| *c)
}

/// Execute a parsed line.
pub fn execute(sim: &mut Simulation, line: &Line) -> Result<()> {
    let name = &line.words[0];
    let cmd = match find(&name.text) {
        Some(c) => c,
        None => {
            let msg = if NOT_YET.contains(&name.text.as_str()) {
                format!(
                    "the LIGGGHTS command '{}' is not supported yet by granroast",
                    name.text
                )
            } else {
                let near = nearest(&name.text);
                format!(
                    "unknown command '{}'{}",
                    name.text,
                    near.map(|n| format!(": did you mean '{n}'?"))
                        .unwrap_or_default()
                )
            };
            return Err(InputError::at(name.span.clone(), msg));
        }
    };
    let mut args = Args::new(line, 1);
    cmd(sim, &mut args)
}

/// The known command closest to a misspelt one (edit distance <= 2).
fn nearest(name: &str) -> Option<&'static str> {
    COMMANDS
        .iter()
        .map(|(n, _)| (*n, edit_distance(n, name)))
        .filter(|(_, d)| *d <= 2)
        .min_by_key(|(_, d)| *d)
        .map(|(n, _)| n)
}

/// Levenshtein distance.
pub fn edit_distance(a: &str, b: &str) -> usize {
    let b: Vec<char> = b.chars().collect();
    let mut prev: Vec<usize> = (0..=b.len()).collect();
    for (i, ca) in a.chars().enumerate() {
        let mut cur = vec![i + 1];
        for (j, cb) in b.iter().enumerate() {
            let sub = prev[j] + usize::from(ca != *cb);
            cur.push(sub.min(prev[j + 1] + 1).min(cur[j] + 1));
        }
        prev = cur;
    }
    prev[b.len()]
}
