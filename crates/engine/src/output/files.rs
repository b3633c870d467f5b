//! Which output writes which file: two outputs never write one.
//!
//! LIGGGHTS 3.8.0 lets two dumps, or a dump and the log file, name the same
//! file; they then overwrite or interleave each other's text without a word.
//! granroast stops at the command that names the file a second time, at the
//! file name:
//!
//! ```text
//! ERROR: in.x:14:28: dump d2 would write ./dump.x, which dump d1 (in.x:12) writes already: give each output its own file
//! ```
//!
//! The outputs are those that write files now: every dump (a `custom/vtk`
//! dump's pieces and bounding-box files too), the log file (the `log`
//! command's or the command line's `-log`), the periodic restart files of
//! `restart N FILE`, the file of `thermo_log` and the files of fixes that write one (fix print's `file` or
//! `append`, fix ave/time's `file`: [`crate::fix::Fix::output_file`]). A dump
//! that was `undump`ed, a fix `unfix`ed, a log file closed or replaced
//! and `restart 0` free their files: the check reads the outputs as they are
//! ([`claim`]), nothing is registered. One-off files (`write_dump`,
//! `write_restart`) are not outputs here.
//!
//! Names are compared after normalising them without the file system (no link
//! is followed): a relative name is taken from the current folder, `.`
//! components and repeated `/` are dropped, `..` takes the folder before it
//! (`./dump.x`, `dump.x` and `post/../dump.x` are one file). A name with `*`
//! (one file a snapshot, the step in place of the first `*`) is the same files
//! as the same pattern, and holds a plain name that the pattern gives for some
//! step (`dump.*` holds `dump.100`).

use crate::error::{InputError, Result, Span};
use crate::script::Word;
use crate::simulation::Simulation;
use std::path::{Component, Path, PathBuf};

/// An output that writes files, as the check names it.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Output<'a> {
    /// `dump ID ...`.
    Dump(&'a str),
    /// The log file (`log FILE`, `-log FILE`).
    Log,
    /// `restart N FILE [FILE2]`.
    Restart,
    /// `fix ID ...` with an output file.
    Fix(&'a str),
    /// `thermo_log FILE`.
    ThermoLog,
}

impl Output<'_> {
    fn name(&self) -> String {
        match self {
            Output::Dump(id) => format!("dump {id}"),
            Output::Log => "log".to_string(),
            Output::Restart => "restart".to_string(),
            Output::Fix(id) => format!("fix {id}"),
            Output::ThermoLog => "thermo_log".to_string(),
        }
    }
}

/// One output's files, as written in the script, and where it was defined.
struct Writer<'a> {
    output: Output<'a>,
    files: Vec<String>,
    at: Option<Span>,
}

/// The outputs writing files now.
fn writers(sim: &Simulation) -> Vec<Writer<'_>> {
    let mut all: Vec<Writer<'_>> = sim
        .dumps
        .iter()
        .map(|d| Writer {
            output: Output::Dump(&d.id),
            files: d.files(),
            at: d.at.clone(),
        })
        .collect();
    all.extend(sim.fixes.iter().filter_map(|f| {
        let name = f.output_file()?;
        Some(Writer {
            output: Output::Fix(&f.header().id),
            files: vec![name.text.clone()],
            at: Some(name.span.clone()),
        })
    }));
    if let Some(t) = &sim.thermo_log {
        all.push(Writer {
            output: Output::ThermoLog,
            files: vec![t.name.text.clone()],
            at: Some(t.name.span.clone()),
        });
    }
    if let Some(path) = sim.log.file_path() {
        all.push(Writer {
            output: Output::Log,
            files: vec![path.to_string()],
            at: sim.log.file_at().cloned(),
        });
    }
    if let Some(r) = &sim.restart {
        all.push(Writer {
            output: Output::Restart,
            files: restart_files(&r.files),
            // (the restart setting keeps no line)
            at: None,
        });
    }
    all
}

/// The file names `restart N FILE [FILE2]` writes: a single name without `*` gets
/// `.*` (the step) appended, as LAMMPS does (see `commands::periodic_restart`).
pub fn restart_files(files: &[String]) -> Vec<String> {
    match files {
        [one] if !one.contains('*') => vec![format!("{one}.*")],
        _ => files.to_vec(),
    }
}

/// Check that no other output writes the files `files` (names or `*` patterns, as
/// written) that `output` is to write, which the script names with `word`; the error
/// is located at `word`. An output does not conflict with itself as it is now (a `log`
/// command replaces the log file, a `restart` command the restart files).
pub fn claim(sim: &Simulation, output: Output<'_>, word: &Word, files: &[String]) -> Result<()> {
    let here = std::env::current_dir().ok();
    let others = writers(sim);
    for file in files {
        let mine = normalise(file, here.as_deref());
        for w in others.iter().filter(|w| w.output != output) {
            for theirs in &w.files {
                let Some(how) = overlap(&mine, &normalise(theirs, here.as_deref())) else {
                    continue;
                };
                let whose = match &w.at {
                    Some(at) => format!("{} ({})", w.output.name(), at.place()),
                    None if w.output == Output::Log => {
                        "the log file (the command line's -log, default log.granroast)".to_string()
                    }
                    None => format!("the {} command", w.output.name()),
                };
                let detail = match how {
                    Overlap::Same if theirs == file => String::new(),
                    Overlap::Same => format!(" (as {theirs})"),
                    Overlap::Holds => format!(" (as one of {theirs})"),
                    Overlap::Inside => format!(" (one of them as {theirs})"),
                };
                return Err(InputError::at(
                    word.span.clone(),
                    format!(
                        "{} would write {file}, which {whose} writes already{detail}: give each output its own file",
                        output.name()
                    ),
                ));
            }
        }
    }
    Ok(())
}

/// How two normalised names overlap.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
enum Overlap {
    /// The same name or pattern.
    Same,
    /// The second is a pattern that gives the first (a plain name) for some step.
    Holds,
    /// The first is a pattern that gives the second for some step.
    Inside,
}

fn overlap(a: &str, b: &str) -> Option<Overlap> {
    if a == b {
        Some(Overlap::Same)
    } else if !a.contains('*') && gives(b, a) {
        Some(Overlap::Holds)
    } else if !b.contains('*') && gives(a, b) {
        Some(Overlap::Inside)
    } else {
        None
    }
}

/// Whether the pattern `pattern` (its first `*` the step, digits) gives the name `name`.
fn gives(pattern: &str, name: &str) -> bool {
    let Some((before, after)) = pattern.split_once('*') else {
        return false;
    };
    name.len() > before.len() + after.len()
        && name.starts_with(before)
        && name.ends_with(after)
        && name[before.len()..name.len() - after.len()]
            .bytes()
            .all(|b| b.is_ascii_digit())
}

/// `file` as an absolute name without `.`, `..` and repeated separators, from the folder
/// `here` when relative (kept relative when the folder is not known); no link is
/// followed.
fn normalise(file: &str, here: Option<&Path>) -> String {
    let path = Path::new(file);
    let full = match here {
        Some(here) if path.is_relative() => here.join(path),
        _ => path.to_path_buf(),
    };
    let mut out = PathBuf::new();
    for c in full.components() {
        match c {
            Component::CurDir => {}
            Component::ParentDir => {
                // above the root stays the root; a relative name keeps its leading `..`
                if !out.pop() && !full.is_absolute() {
                    out.push("..");
                }
            }
            other => out.push(other.as_os_str()),
        }
    }
    out.to_string_lossy().into_owned()
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::output::dump::Dump;
    use crate::output::Log;

    fn word(text: &str, col: usize) -> Word {
        Word {
            text: text.to_string(),
            span: Span {
                file: "in.x".into(),
                line: 14,
                col,
                len: text.len(),
                text: "a line".into(),
            },
        }
    }

    /// A dump `id` of `file` defined at in.x:`line`.
    fn dump(id: &str, file: &str, line: usize) -> Dump {
        let mut d = Dump::new(id.into(), 1, 10, file.into(), vec!["id".into()]);
        let mut w = word(file, 1);
        w.span.line = line;
        d.at = Some(w.span);
        d
    }

    fn sim_with(dumps: Vec<Dump>) -> Simulation {
        let mut sim = Simulation::new(1, Log::capture());
        sim.dumps = dumps;
        sim
    }

    fn claim_dump(sim: &Simulation, id: &str, file: &str) -> Result<()> {
        let d = dump(id, file, 14);
        claim(sim, Output::Dump(id), &word(file, 28), &d.files())
    }

    #[test]
    fn normalised_names_are_absolute_without_dots() {
        let here = Path::new("/run/bed");
        let n = |f| normalise(f, Some(here));
        assert_eq!(n("dump.x"), "/run/bed/dump.x");
        assert_eq!(n("./dump.x"), "/run/bed/dump.x");
        assert_eq!(n(".//post/../dump.x"), "/run/bed/dump.x");
        assert_eq!(n("../bed/dump.x"), "/run/bed/dump.x");
        assert_eq!(n("/tmp//a/./b"), "/tmp/a/b");
        assert_eq!(n("/../a"), "/a");
        assert_eq!(normalise("../a/./b", None), "../a/b");
        assert_eq!(n("post/dump*.x"), "/run/bed/post/dump*.x");
    }

    #[test]
    fn a_pattern_holds_the_names_it_gives() {
        assert_eq!(overlap("/a/d.*", "/a/d.*"), Some(Overlap::Same));
        assert_eq!(overlap("/a/d.100", "/a/d.*"), Some(Overlap::Holds));
        assert_eq!(overlap("/a/d.*", "/a/d.00100"), Some(Overlap::Inside));
        assert_eq!(overlap("/a/d.x", "/a/d.*"), None);
        assert_eq!(overlap("/a/d.", "/a/d.*"), None);
        assert_eq!(overlap("/a/d1.vtk", "/a/d*.vtk"), Some(Overlap::Holds));
        assert_eq!(overlap("/a/d*.vtk", "/a/d*.vtp"), None);
        // two different patterns are left alone, even where they could meet
        assert_eq!(overlap("/a/d1*", "/a/d*"), None);
    }

    #[test]
    fn a_second_dump_of_the_same_file_is_an_error_at_its_name() {
        let sim = sim_with(vec![dump("d1", "dump.x", 12)]);
        let e = claim_dump(&sim, "d2", "./dump.x").expect_err("the same file");
        assert_eq!(
            e.message,
            "dump d2 would write ./dump.x, which dump d1 (in.x:12) writes already (as dump.x): give each output its own file"
        );
        assert_eq!(e.span.as_ref().map(|s| (s.line, s.col)), Some((14, 28)));
        let e = claim_dump(&sim, "d2", "dump.x").expect_err("the same file");
        assert_eq!(
            e.message,
            "dump d2 would write dump.x, which dump d1 (in.x:12) writes already: give each output its own file"
        );
        claim_dump(&sim, "d2", "dump2.x").expect("another file");
    }

    #[test]
    fn patterns_count_and_an_undumped_dump_frees_its_file() {
        let mut sim = sim_with(vec![dump("d1", "post/snap*.liggghts", 12)]);
        let e = claim_dump(&sim, "d2", "post/./snap*.liggghts").expect_err("the same files");
        assert!(
            e.message
                .contains("which dump d1 (in.x:12) writes already (as post/snap*.liggghts)"),
            "{}",
            e.message
        );
        let e = claim_dump(&sim, "d2", "post/snap500.liggghts").expect_err("one of them");
        assert!(
            e.message.contains("(as one of post/snap*.liggghts)"),
            "{}",
            e.message
        );
        claim_dump(&sim, "d2", "post/snap*.vtk").expect("other files");
        sim.dumps.clear();
        claim_dump(&sim, "d2", "post/snap*.liggghts").expect("freed");
    }

    #[test]
    fn a_vtk_dump_claims_its_box_and_piece_files() {
        let mut d = Dump::new_vtk("v".into(), 1, 10, "out/p*.pvtu".into(), vec!["id".into()])
            .expect("a vtk dump");
        d.at = Some(word("out/p*.pvtu", 1).span);
        let sim = sim_with(vec![d]);
        for (file, theirs) in [
            ("out/p100_0.vtu", "out/p*_0.vtu"),
            ("out/pboundingBox_*.pvtr", "out/pboundingBox_*.pvtr"),
            ("out/pboundingBox_*_0.vtr", "out/pboundingBox_*_0.vtr"),
        ] {
            let e = claim_dump(&sim, "d2", file).expect_err(file);
            assert!(e.message.contains(theirs), "{file}: {}", e.message);
        }
    }

    #[test]
    fn the_log_file_and_restart_files_are_outputs() {
        let dir = std::env::temp_dir().join(format!("granroast-files-{}", std::process::id()));
        std::fs::create_dir_all(&dir).unwrap();
        let log_path = dir.join("log.x").to_string_lossy().into_owned();
        let mut sim = sim_with(vec![dump("d1", "dump.x", 12)]);
        // a log file opened by the command line: no line to name
        sim.log.open_file(&log_path, false).unwrap();
        let e = claim_dump(&sim, "d2", &log_path).expect_err("the log file");
        assert!(
            e.message.contains("which the log file (the command line's -log, default log.granroast) writes already"),
            "{}",
            e.message
        );
        // the log command: its line; it may name its own file again (it replaces it)
        sim.log.set_file_at(word(&log_path, 5).span);
        let e = claim_dump(&sim, "d2", &log_path).expect_err("the log file");
        assert!(
            e.message.contains("which log (in.x:14) writes already"),
            "{}",
            e.message
        );
        claim(
            &sim,
            Output::Log,
            &word(&log_path, 5),
            std::slice::from_ref(&log_path),
        )
        .expect("itself");
        let e = claim(&sim, Output::Log, &word("dump.x", 5), &["dump.x".into()])
            .expect_err("a dump's file");
        assert_eq!(
            e.message,
            "log would write dump.x, which dump d1 (in.x:12) writes already: give each output its own file"
        );
        // restart N FILE writes FILE.<step>
        sim.restart = Some(crate::commands::PeriodicRestart {
            every: 100,
            files: vec!["bed.restart".into()],
            next: 0,
        });
        let e = claim_dump(&sim, "d2", "bed.restart.2000").expect_err("a restart file");
        assert!(
            e.message
                .contains("which the restart command writes already (as one of bed.restart.*)"),
            "{}",
            e.message
        );
        claim_dump(&sim, "d2", "bed.restart").expect("not a restart file");
        claim(
            &sim,
            Output::Restart,
            &word("a", 1),
            &restart_files(&["bed.restart".into()]),
        )
        .expect("restart replaces its own files");
        sim.log.close_file().unwrap();
        claim_dump(&sim, "d2", &log_path).expect("the log file closed");
        std::fs::remove_dir_all(&dir).unwrap();
    }
}
