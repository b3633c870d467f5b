//! Script control: `if`, `quit` and `shell`, and the running of commands given as words
//! (the commands of `if` and of `run N every M "cmd" ...`).
//!
//! `if BOOLEAN then "c1" "c2" ... [elif BOOLEAN "c" ...] ... [else "c" ...]` substitutes
//! the variables of the Boolean (it is usually quoted, so the line left them alone), evaluates
//! it ([`boolean`]) and runs the commands of the first branch that holds, one after the other,
//! as LAMMPS's `Input::ifthenelse` does. Each command is a line of its own: its variables are
//! substituted when it runs (so `"print 'a is $a'"` sees the value of `a` at that moment) and
//! errors point at its words in the `if` line.
//!
//! The commands that move in the script act as in LIGGGHTS:
//!
//! * `jump SELF label` (or another file) moves the script to the label at once and the rest
//!   of the list is not run (LIGGGHTS skips every command while it looks for the label); a
//!   `jump` without a label moves to the top of the file and the rest of the list still runs;
//! * `next` that exhausts its variable makes the next `jump` do nothing, inside the list or
//!   after it;
//! * `quit` ends the script: the rest of the list is not run;
//! * `include` is an error (LIGGGHTS: "Cannot use include command within an if command").
//!
//! `quit` empties the stack of script sources, so the interpreter stops as at the end of
//! the input: the program closes its outputs and prints the wall time.
//!
//! `shell` does `cd`, `mkdir`, `rm`, `rmdir`, `mv` and `putenv` itself and hands any other
//! line to `sh -c`, as LIGGGHTS does (`system()`), with the screen flushed first so that the
//! output of the command comes in order.

mod boolean;

use crate::error::{InputError, Result, Span};
use crate::script::lexer::{self, RawLine, Substitution, Word};
use crate::script::Args;
use crate::simulation::{Echo, Simulation, DIRFLUX};
use std::cell::Cell;
use std::sync::Arc;

thread_local! {
    /// Set when a list of commands stopped at a `jump` to a label, for the list that ran it
    /// (an `if` inside an `if`): that one stops too.
    static JUMPED_TO_LABEL: Cell<bool> = const { Cell::new(false) };
}

/// How a list of commands given as words ended.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub(super) enum Flow {
    /// Every command ran.
    Done,
    /// A `jump` to a label: the script goes on there, the rest of the list was skipped.
    JumpedToLabel,
    /// `quit`: the script ends.
    Quit,
}

/// What runs a list of commands (for the messages).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub(super) enum Host {
    /// The branch of an `if`.
    If,
    /// `run N every M`.
    RunEvery,
}

/// Run `commands` (each word one command line) in order; see the module doc.
pub(super) fn run_commands(sim: &mut Simulation, commands: &[Word], host: Host) -> Result<Flow> {
    let in_script = !sim.sources.is_empty();
    for w in commands {
        JUMPED_TO_LABEL.with(|f| f.set(false));
        let Some(line) = parse_command(sim, w)? else {
            continue;
        };
        let name = line.words[0].text.as_str();
        if name == "include" {
            let msg = match host {
                Host::If => "include cannot be used inside an if command (as in LIGGGHTS): put the include on a line of its own, e.g. after a jump to a label",
                Host::RunEvery => "include cannot be used between the chunks of run every: put it on a line of its own after the run",
            };
            return Err(InputError::at(line.words[0].span.clone(), msg));
        }
        let labelled_jump =
            name == "jump" && line.words.len() == 3 && !sim.variables.skip_next_jump;
        execute_line(sim, &line, w)?;
        if in_script && sim.sources.is_empty() {
            return Ok(Flow::Quit);
        }
        if labelled_jump || JUMPED_TO_LABEL.with(|f| f.get()) {
            JUMPED_TO_LABEL.with(|f| f.set(true));
            return Ok(Flow::JumpedToLabel);
        }
    }
    Ok(Flow::Done)
}

/// The command of word `w` split into words, its variables substituted now; None when it
/// is only blanks or a comment. The words point into the line that holds `w` where `w` was
/// written as is or in one pair of quotes, else at `w` as a whole.
fn parse_command(sim: &Simulation, w: &Word) -> Result<Option<lexer::Line>> {
    if w.text.trim().is_empty() {
        return Err(InputError::at(
            w.span.clone(),
            "empty command: each command is a quoted line such as \"print 'a is $a'\"",
        ));
    }
    let n = w.text.chars().count();
    let inner = lexer::inner_span(&w.span, &w.text, 0, n).filter(|s| s.len == n.max(1));
    let original: Arc<str> = w.span.text.clone();
    // the command's text at the columns where it was written, blanks elsewhere
    let text: Arc<str> = match &inner {
        Some(s) => {
            let mut t = " ".repeat(s.col - 1);
            t.push_str(&w.text);
            t.into()
        }
        None => w.text.as_str().into(),
    };
    let raw = RawLine {
        file: w.span.file.clone(),
        line: w.span.line,
        text: text.clone(),
    };
    // a span into `raw` made for the written line (or for `w` where the text was not written)
    let relocate = |s: &mut Span| {
        if Arc::ptr_eq(&s.text, &text) {
            if inner.is_some() {
                s.text = original.clone();
            } else {
                *s = w.span.clone();
            }
        }
    };
    let mut subst = |s: Substitution<'_>, at: &Span| -> Result<String> {
        match s {
            Substitution::Variable(name) => sim.variable_text(name),
            Substitution::Expression(formula) => {
                let v = sim.evaluate(formula, Some(at))?;
                crate::output::cformat::format_one("%.20g", crate::output::cformat::Arg::Float(v))
                    .map_err(|e| InputError::at(at.clone(), e))
            }
        }
    };
    let mut line = lexer::parse_line_spanned(&raw, &mut subst).map_err(|mut e| {
        if let Some(s) = e.span.as_mut() {
            relocate(s);
        }
        e
    })?;
    if line.words.is_empty() {
        return Ok(None);
    }
    for word in &mut line.words {
        relocate(&mut word.span);
    }
    line.raw = RawLine {
        file: w.span.file.clone(),
        line: w.span.line,
        text: original,
    };
    Ok(Some(line))
}

/// Execute one parsed command as the interpreter does a script line: echo, the command,
/// the checks of new fixes, the check of the screen and log writes.
fn execute_line(sim: &mut Simulation, line: &lexer::Line, w: &Word) -> Result<()> {
    if line.words.iter().any(|w| w.text.contains(DIRFLUX)) {
        sim.names_dirflux = true;
    }
    match sim.echo {
        Echo::Screen => sim.log.screen_line(&w.text),
        Echo::Log => sim.log.log_only(&w.text),
        Echo::Both => sim.log.line(&w.text),
        Echo::None => {}
    }
    super::execute(sim, line)?;
    sim.check_new_fixes()?;
    sim.log
        .check()
        .map_err(|e| InputError::at(line.words[0].span.clone(), e))
}

/// One branch of an `if`: its Boolean (None for `else`) and its commands.
struct Branch<'a> {
    condition: Option<&'a Word>,
    commands: Vec<Word>,
}

/// `if BOOLEAN then "cmd" ... [elif BOOLEAN "cmd" ...] ... [else "cmd" ...]`.
pub fn if_command(sim: &mut Simulation, args: &mut Args) -> Result<()> {
    let branches = if_branches(args)?;
    for b in &branches {
        let holds = match b.condition {
            None => true,
            Some(w) => condition_holds(sim, w)?,
        };
        if holds {
            run_commands(sim, &b.commands, Host::If)?;
            return Ok(());
        }
    }
    Ok(())
}

/// The branches of an `if` line, checked as a whole before anything runs.
fn if_branches<'a>(args: &mut Args<'a>) -> Result<Vec<Branch<'a>>> {
    let condition = args.word("Boolean (e.g. \"${a} > 3\")")?;
    match args.peek() {
        None => return Err(args.error_next("missing argument: expected then after the Boolean")),
        Some(t) if t.text != "then" => {
            return Err(InputError::at(
                t.span.clone(),
                format!(
                    "expected then after the Boolean, found '{}' (a Boolean with blanks must be quoted: if \"$a > 3\" then ...)",
                    t.text
                ),
            ))
        }
        Some(_) => {
            args.word("then")?;
        }
    }
    let mut branches = vec![Branch {
        condition: Some(condition),
        commands: branch_commands(args, "then")?,
    }];
    while let Some(k) = args.peek() {
        args.word("elif or else")?;
        if branches.last().is_some_and(|b| b.condition.is_none()) {
            return Err(InputError::at(
                k.span.clone(),
                format!(
                    "{} after else: else must be the last branch of an if",
                    k.text
                ),
            ));
        }
        let condition = if k.text == "elif" {
            let c = args.word("Boolean after elif")?;
            if c.text == "elif" || c.text == "else" {
                return Err(InputError::at(
                    c.span.clone(),
                    format!(
                        "missing argument: expected a Boolean after elif, found {}",
                        c.text
                    ),
                ));
            }
            if let Some(t) = args.peek().filter(|t| t.text == "then") {
                return Err(InputError::at(
                    t.span.clone(),
                    "elif takes no then: write elif BOOLEAN \"command\" ... (LIGGGHTS would run 'then' as a command)",
                ));
            }
            Some(c)
        } else {
            None
        };
        let commands = branch_commands(args, &k.text)?;
        branches.push(Branch {
            condition,
            commands,
        });
    }
    Ok(branches)
}

/// The commands after `keyword` up to the next `elif`, `else` or the end (at least one).
fn branch_commands(args: &mut Args, keyword: &str) -> Result<Vec<Word>> {
    let mut commands = Vec::new();
    while let Some(w) = args.peek() {
        if w.text == "elif" || w.text == "else" {
            break;
        }
        commands.push(args.word("command")?.clone());
    }
    if commands.is_empty() {
        let msg = format!(
            "missing argument: {keyword} needs at least one command, each in quotes (e.g. \"print 'a is $a'\")"
        );
        return Err(args.error_next(msg));
    }
    Ok(commands)
}

/// Whether the Boolean of word `w` holds, its variables substituted now. LIGGGHTS's
/// `property_NAME` asks whether a fix property/global defines `NAME`.
fn condition_holds(sim: &Simulation, w: &Word) -> Result<bool> {
    let text = sim.substitute_text(w)?;
    if let Some(name) = text.strip_prefix("property_") {
        if name.chars().count() < 2 {
            return Err(InputError::at(
                w.span.clone(),
                "property_NAME needs a property name of at least 2 characters (as in LIGGGHTS)",
            ));
        }
        return Ok(sim.world.props.get(name).is_some());
    }
    boolean::evaluate(&text).map_err(|e| {
        if text == w.text {
            InputError::at(w.span_of(e.offset, e.len), e.message)
        } else {
            InputError::at(
                w.span.clone(),
                format!(
                    "in the Boolean '{text}' (after substitution), at character {}: {}",
                    e.offset + 1,
                    e.message
                ),
            )
        }
    })
}

/// `quit`: end the script here, as at the end of the input.
pub fn quit(sim: &mut Simulation, args: &mut Args) -> Result<()> {
    if let Some(w) = args.peek() {
        return Err(InputError::at(
            w.span.clone(),
            format!(
                "quit takes no arguments, found '{}' (LIGGGHTS: Illegal quit command)",
                w.text
            ),
        ));
    }
    sim.sources.clear();
    Ok(())
}

/// `shell cd DIR | mkdir D... | rm F... | rmdir D... | mv OLD NEW | putenv V=X... | COMMAND ...`.
pub fn shell(sim: &mut Simulation, args: &mut Args) -> Result<()> {
    let cmd = args.word("shell command (cd, mkdir, rm, rmdir, mv, putenv or a program)")?;
    let rest: Vec<&Word> = std::iter::from_fn(|| args.word("argument").ok()).collect();
    let need = |n: usize, what: &str| -> Result<()> {
        if rest.len() < n {
            let at = rest.last().map_or(&cmd.span, |w| &w.span);
            let mut s = at.clone();
            s.col += s.len + 1;
            s.len = 1;
            return Err(InputError::at(
                s,
                format!("missing argument: shell {} needs {what}", cmd.text),
            ));
        }
        Ok(())
    };
    let extra = |n: usize| -> Result<()> {
        match rest.get(n) {
            Some(w) => Err(InputError::at(
                w.span.clone(),
                format!(
                    "unexpected extra argument '{}': shell {} takes {n} argument(s)",
                    w.text, cmd.text
                ),
            )),
            None => Ok(()),
        }
    };
    match cmd.text.as_str() {
        "cd" => {
            need(1, "a directory")?;
            extra(1)?;
            let d = rest[0];
            std::env::set_current_dir(&d.text).map_err(|e| {
                InputError::at(
                    d.span.clone(),
                    format!("cannot change to directory {}: {e}", d.text),
                )
            })?;
        }
        "mkdir" => {
            need(1, "one or more directory names")?;
            for d in &rest {
                if let Err(e) = std::fs::create_dir_all(&d.text) {
                    warn_at(
                        sim,
                        d,
                        &format!("shell mkdir: cannot create directory {}: {e}", d.text),
                    );
                }
            }
        }
        "rm" => {
            need(1, "one or more file names")?;
            for f in &rest {
                match std::fs::remove_file(&f.text) {
                    Err(e) if e.kind() != std::io::ErrorKind::NotFound => {
                        let hint = if std::path::Path::new(&f.text).is_dir() {
                            " (a directory: use shell rmdir for an empty one)"
                        } else {
                            ""
                        };
                        warn_at(sim, f, &format!("shell rm: cannot remove {}: {e}{hint}", f.text));
                    }
                    Err(_) if f.text.starts_with('-') => warn_at(
                        sim,
                        f,
                        &format!(
                            "shell rm takes file names only: there is no file '{}' (options are not read, as in LIGGGHTS)",
                            f.text
                        ),
                    ),
                    _ => {}
                }
            }
        }
        "rmdir" => {
            need(1, "one or more directory names")?;
            for d in &rest {
                match std::fs::remove_dir(&d.text) {
                    Err(e) if e.kind() != std::io::ErrorKind::NotFound => {
                        warn_at(
                            sim,
                            d,
                            &format!("shell rmdir: cannot remove directory {}: {e}", d.text),
                        );
                    }
                    _ => {}
                }
            }
        }
        "mv" => {
            need(2, "the old and the new name")?;
            extra(2)?;
            let (from, to) = (rest[0], rest[1]);
            if let Err(e) = std::fs::rename(&from.text, &to.text) {
                warn_at(
                    sim,
                    from,
                    &format!("shell mv: cannot move {} to {}: {e}", from.text, to.text),
                );
            }
        }
        "putenv" => {
            need(1, "one or more NAME=VALUE")?;
            for d in &rest {
                if d.text.contains('\0') {
                    return Err(InputError::at(
                        d.span.clone(),
                        "shell putenv: a NUL character cannot be put in the environment",
                    ));
                }
                match d.text.split_once('=') {
                    Some(("", _)) => {
                        return Err(InputError::at(
                            d.span.clone(),
                            format!("shell putenv: '{}' has no name before the =", d.text),
                        ))
                    }
                    Some((name, value)) => std::env::set_var(name, value),
                    // glibc's putenv, which LIGGGHTS calls, removes a variable given without =
                    None if d.text.is_empty() => {
                        return Err(InputError::at(
                            d.span.clone(),
                            "shell putenv: an empty word names no variable: expected NAME=VALUE or NAME",
                        ))
                    }
                    None => std::env::remove_var(&d.text),
                }
            }
        }
        _ => system(sim, cmd, &rest)?,
    }
    Ok(())
}

/// Any other `shell` line: the words joined by blanks, run by `sh -c` (C's `system()`).
fn system(sim: &mut Simulation, cmd: &Word, rest: &[&Word]) -> Result<()> {
    let mut text = cmd.text.clone();
    for w in rest {
        text.push(' ');
        text.push_str(&w.text);
    }
    // what the screen and the log hold so far comes before the command's own output
    sim.log
        .flush()
        .map_err(|e| InputError::at(cmd.span.clone(), e))?;
    let status = std::process::Command::new("sh")
        .arg("-c")
        .arg(&text)
        .status()
        .map_err(|e| InputError::at(cmd.span.clone(), format!("cannot run sh -c '{text}': {e}")))?;
    if !status.success() {
        let how = match status.code() {
            Some(c) => format!("exited with status {c}"),
            None => "was stopped by a signal".to_string(),
        };
        warn_at(
            sim,
            cmd,
            &format!("shell command '{text}' {how}; the script goes on (as in LIGGGHTS)"),
        );
    }
    Ok(())
}

/// A warning about word `w`, with its line and a caret.
fn warn_at(sim: &mut Simulation, w: &Word, message: &str) {
    sim.log.warn(&crate::error::located(&w.span, message));
}
