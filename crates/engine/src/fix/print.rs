//! `fix ID group print N "text" [file F | append F] [screen yes|no] [title T]`:
//! print a line of text at every step of a run that is a multiple of `N`, as
//! LIGGGHTS 3.8.0 does.
//!
//! What LIGGGHTS 3.8.0 does (measured):
//!
//! * the line is printed at the end of each step that is a multiple of `N`, before
//!   that step's thermo row; never in a run's set-up, so neither at step 0 nor
//!   again at the first step of a run that starts where the last one ended;
//! * `$x`, `${name}` and `$(formula)` in the text are substituted when the line is
//!   printed (as the `print` command does: `$(...)` with `%.20g`, an equal-style
//!   `${name}` with `%.15g`); a text in quotes keeps its `$` until then, an
//!   unquoted one is substituted once, when the fix line is read;
//! * `screen yes` (the default) prints the line on the screen and in the log
//!   file, `screen no` in neither;
//! * `file F` creates or empties `F`, `append F` adds to it; either way the title
//!   line is written first, when the fix is defined: `# Fix print output for fix
//!   ID`, or the `title` text (written as is, not substituted); `title none`
//!   writes none. Each printed line goes to the file too.
//!
//! The fix does not see the variables: it names its text through
//! [`Fix::wants_evaluation`] on the steps it prints, and the run loop hands the
//! substituted line back ([`Fix::evaluated`]), where it is written. The output
//! file is claimed like a dump's (see [`crate::output::files`]) before it is
//! opened ([`Fix::pending_checks`]). A substitution or a write that fails stops
//! the run, naming the step. `unfix` stops the printing and closes the file.

use super::{Answer, Checks, Fix, FixHeader, Query};
use crate::error::{InputError, Result};
use crate::script::cursor::Seen;
use crate::script::{Args, Word};
use crate::world::World;
use std::io::Write;

/// Prints a line every `every` steps.
pub struct Print {
    header: FixHeader,
    /// Print at the steps that are multiples of this.
    every: i64,
    /// The text as written on the line (after the line's own substitution).
    text: Word,
    /// `screen yes`: print on the screen and in the log.
    screen: bool,
    /// The output file, if any.
    file: Option<PrintFile>,
}

/// The file of `file F` or `append F`.
struct PrintFile {
    /// The name as written.
    name: Word,
    /// `append`: add to the file instead of emptying it.
    append: bool,
    /// The first line (None: `title none`).
    title: Option<String>,
    /// Open once the simulation has claimed the name ([`Fix::checks_passed`]).
    handle: Option<std::fs::File>,
}

/// Parse the fix line (args after the style name).
pub fn create(w: &mut World, header: FixHeader, args: &mut Args) -> Result<Box<dyn Fix>> {
    let every = args.positive("N (print every this many steps)")? as i64;
    let text = args.word("text to print (quote it to keep blanks and $ until printing)")?;
    let mut screen = true;
    let mut file: Option<(&Word, bool)> = None;
    let mut title: Option<&Word> = None;
    let mut seen = Seen::new();
    while let Some(k) = args.peek() {
        let at = args.position();
        let keyword = args.word("keyword")?;
        match keyword.text.as_str() {
            "screen" => screen = args.yes_no("screen")?,
            "title" => title = Some(args.word("title text (none: no title line)")?),
            kw @ ("file" | "append") => {
                let name = args.word("file name")?;
                // both name the one output file
                if let Some((first, _)) = seen.repeat("file", &k.span) {
                    let msg = format!(
                        "{kw} names a second output file (the first at column {}): the fix writes to {} only, as in LIGGGHTS (which also creates or empties the first file; granroast leaves it alone)",
                        first.col, name.text
                    );
                    seen.warn(&k.span, &msg);
                }
                file = Some((name, kw == "append"));
                continue;
            }
            other => {
                return Err(InputError::at(
                    k.span.clone(),
                    format!(
                        "unknown fix print keyword '{other}': expected file, append, screen or title (to print several words, quote them: \"a b\")"
                    ),
                ))
            }
        }
        seen.given(args, at);
    }
    w.warnings.extend(seen.take_warnings());
    let file = file.map(|(name, append)| PrintFile {
        name: name.clone(),
        append,
        title: match title.map(|t| t.text.as_str()) {
            Some("none") => None,
            Some(t) => Some(t.to_string()),
            None => Some(format!("# Fix print output for fix {}", header.id)),
        },
        handle: None,
    });
    Ok(Box::new(Print {
        header,
        every,
        text: text.clone(),
        screen,
        file,
    }))
}

impl Print {
    /// A write error of the file, located at its name.
    fn write_error(&self, name: &Word, when: &str, e: std::io::Error) -> InputError {
        InputError::at(
            name.span.clone(),
            format!(
                "fix {} (print){when}: cannot write {}: {e}",
                self.header.id, name.text
            ),
        )
    }
}

impl Fix for Print {
    end_of_step_output_fix!();
    fn wants_evaluation(&self, w: &World, setup: bool) -> Option<Query<'_>> {
        (!setup && w.step % self.every == 0).then_some(Query::Text(&self.text))
    }
    fn evaluated(&mut self, w: &mut World, answer: Answer) -> Result<()> {
        let Answer::Text(line) = answer else {
            return Ok(());
        };
        if let Some(f) = &self.file {
            if let Some(mut h) = f.handle.as_ref() {
                let when = format!(" at step {}", w.step);
                h.write_all(format!("{line}\n").as_bytes())
                    .map_err(|e| self.write_error(&f.name, &when, e))?;
            }
        }
        if self.screen {
            w.notes.push(line);
        }
        Ok(())
    }
    fn pending_checks(&self) -> Option<Checks<'_>> {
        let f = self.file.as_ref().filter(|f| f.handle.is_none())?;
        Some(Checks {
            file: Some(&f.name),
            values: &[],
            per_particle: &[],
            every: self.every,
        })
    }
    fn checks_passed(&mut self) -> Result<()> {
        let Some(f) = self.file.as_ref() else {
            return Ok(());
        };
        let name = &f.name;
        let mut h = std::fs::OpenOptions::new()
            .create(true)
            .write(true)
            .append(f.append)
            .truncate(!f.append)
            .open(&name.text)
            .map_err(|e| {
                InputError::at(
                    name.span.clone(),
                    format!(
                        "fix {} (print): cannot open {}: {e}",
                        self.header.id, name.text
                    ),
                )
            })?;
        if let Some(title) = &f.title {
            h.write_all(format!("{title}\n").as_bytes())
                .map_err(|e| self.write_error(name, "", e))?;
        }
        if let Some(f) = self.file.as_mut() {
            f.handle = Some(h);
        }
        Ok(())
    }
    fn output_file(&self) -> Option<&Word> {
        self.file.as_ref().map(|f| &f.name)
    }
}
