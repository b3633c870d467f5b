//! Script-level commands: variable, print, include, label, jump, next, echo,
//! log, clear. A keyword of print given twice keeps its last value, as in
//! LIGGGHTS, with a warning.

use crate::error::{InputError, Result};
use crate::output::files;
use crate::script::cursor::Seen;
use crate::script::lexer;
use crate::script::var_file::ValueFile;
use crate::script::variables::VarKind;
use crate::script::{Args, Word};
use crate::simulation::{parse_formula_words, Echo, Simulation, Source};

/// `variable NAME index|loop|world|universe|uloop|string|getenv|file|atomfile|equal|atom|delete ...`.
pub fn variable(sim: &mut Simulation, args: &mut Args) -> Result<()> {
    let nw = args.word("variable name")?;
    let name = nw.text.as_str();
    if name.is_empty() || !name.chars().all(|c| c.is_ascii_alphanumeric() || c == '_') {
        return Err(InputError::at(
            nw.span.clone(),
            format!("bad variable name '{name}': use letters, digits and _"),
        ));
    }
    let style = args.choice(
        "variable style",
        &[
            "index", "loop", "string", "equal", "atom", "delete", "world", "universe", "uloop",
            "file", "getenv", "format", "python", "internal", "vector", "atomfile",
        ],
    )?;
    let kind = match style {
        "delete" => {
            args.finish()?;
            let gone = sim.variables.delete(name);
            retire(sim, gone);
            return Ok(());
        }
        "index" => {
            let mut values = Vec::new();
            while !args.is_done() {
                values.push(args.str("value")?.to_string());
            }
            if values.is_empty() {
                return Err(
                    args.error_next("missing argument: an index variable needs at least one value")
                );
            }
            VarKind::Index { values, pos: 0 }
        }
        "loop" => {
            let a = args.i64("loop count or first value")?;
            let (first, last) = match args.peek_str() {
                Some(s) if s.parse::<i64>().is_ok() => (a, args.i64("last value")?),
                _ => {
                    if a < 1 {
                        return Err(args.error_last(format!(
                            "a loop variable needs a count of at least 1, found {a}"
                        )));
                    }
                    (1, a)
                }
            };
            if last < first {
                return Err(args.error_last(format!(
                    "the loop's last value {last} is below its first value {first}"
                )));
            }
            if let Some(w) = args.peek().filter(|w| w.text != "pad") {
                return Err(InputError::at(
                    w.span.clone(),
                    format!(
                        "unexpected extra argument '{}': a loop variable takes N, or N1 N2, and optionally pad",
                        w.text
                    ),
                ));
            }
            let pad = args.eat("pad");
            args.finish()?;
            VarKind::Loop {
                first,
                last,
                current: first,
                pad,
            }
        }
        "world" => {
            let v = args.str("world value (one per partition)")?.to_string();
            if let Some(w) = args.peek() {
                return Err(InputError::at(
                    w.span.clone(),
                    "a world variable takes one value per partition, and granroast runs one partition: give exactly one value",
                ));
            }
            VarKind::World(v)
        }
        "universe" => {
            let mut values = Vec::new();
            while !args.is_done() {
                values.push(args.str("value")?.to_string());
            }
            if values.is_empty() {
                return Err(args
                    .error_next("missing argument: a universe variable needs at least one value"));
            }
            VarKind::Universe { values, pos: 0 }
        }
        "uloop" => {
            let n = args.i64("uloop count N")?;
            if n < 1 {
                return Err(args.error_last(format!(
                    "a uloop variable needs a count of at least 1, found {n}"
                )));
            }
            if let Some(w) = args.peek().filter(|w| w.text != "pad") {
                return Err(InputError::at(
                    w.span.clone(),
                    format!(
                        "unexpected extra argument '{}': a uloop variable takes N and optionally pad",
                        w.text
                    ),
                ));
            }
            let pad = args.eat("pad");
            args.finish()?;
            VarKind::ULoop {
                count: n as usize,
                pos: 0,
                pad,
            }
        }
        "file" | "atomfile" => {
            let fw = args.word("file name")?;
            args.finish()?;
            if sim.variables.contains(name) {
                return Ok(()); // kept as it is, without opening the file (as LIGGGHTS)
            }
            let at = |m: String| InputError::at(fw.span.clone(), m);
            let mut file = ValueFile::open(&fw.text).map_err(at)?;
            if style == "file" {
                let value = file.next_value().map_err(at)?.ok_or_else(|| {
                    at(format!(
                        "variable file {} holds no value (every line is blank or a comment)",
                        fw.text
                    ))
                })?;
                VarKind::File { value, file }
            } else {
                super::require_box(sim, args, "variable atomfile")?;
                let values = file.next_set(max_id(sim)).map_err(at)?.ok_or_else(|| {
                    at(format!(
                        "variable file {} holds no complete set of values (a count N, then N lines ID value)",
                        fw.text
                    ))
                })?;
                let col = sim.world.particles.register(crate::particles::PropSpec {
                    name: format!("_atomfile_{name}"),
                    width: 1,
                    default: 0.0,
                    forward: false,
                    reverse: false,
                });
                fill_atomfile(sim, col, &values);
                VarKind::AtomFile { values, file, col }
            }
        }
        "string" => {
            let s = args.str("string value")?.to_string();
            args.finish()?;
            VarKind::Str(s)
        }
        "getenv" => {
            let s = args.str("environment variable name")?.to_string();
            args.finish()?;
            VarKind::GetEnv(s)
        }
        "equal" | "atom" => {
            let mut words = Vec::new();
            while !args.is_done() {
                words.push(args.word("formula")?.clone());
            }
            if words.is_empty() {
                return Err(args.error_next("missing argument: expected a formula"));
            }
            let (text, expr) = parse_formula_words(&words)?;
            let expr = Box::new(expr);
            if style == "atom" {
                VarKind::Atom { text, expr }
            } else {
                VarKind::Equal { text, expr }
            }
        }
        other => {
            return Err(args.error_last(format!(
                "variable style {other} is not supported yet by granroast"
            )))
        }
    };
    // the rules for a name defined again are `Variables::define`'s
    let span = args.line().words[2].span.clone();
    sim.variables
        .define(name, kind)
        .map_err(|msg| InputError::at(span, msg))
}

/// The largest ID of the owned particles (0 without particles): the largest an atomfile
/// may name.
fn max_id(sim: &Simulation) -> i64 {
    let p = &sim.world.particles;
    p.tag[..p.nlocal].iter().copied().max().unwrap_or(0)
}

/// Put an atomfile set into its column: each owned particle its value by ID, 0 if the set
/// leaves it out.
fn fill_atomfile(
    sim: &mut Simulation,
    col: crate::particles::PropId,
    values: &std::collections::HashMap<i64, f64>,
) {
    let p = &mut sim.world.particles;
    let n = p.nlocal;
    let data = &mut p.extra[col.0].data;
    for i in 0..n {
        data[i] = values.get(&p.tag[i]).copied().unwrap_or(0.0);
    }
}

/// Give up the column of an atomfile variable that was deleted or ran out.
fn retire(sim: &mut Simulation, gone: Option<VarKind>) {
    if let Some(VarKind::AtomFile { col, .. }) = gone {
        let name = format!("_retired{}", sim.world.particles.column(col).spec.name);
        sim.world.particles.retire(col, name);
    }
}

/// `print "text" [screen yes|no] [file F] [append F]`: the text is substituted again.
pub fn print(sim: &mut Simulation, args: &mut Args) -> Result<()> {
    let w = args.word("text to print")?;
    let mut screen = true;
    let mut file: Option<(&Word, bool)> = None;
    let mut seen = Seen::new();
    while let Some(k) = args.peek() {
        let at = args.position();
        if !["screen", "file", "append", "universe"].contains(&k.text.as_str()) {
            return Err(InputError::at(
                k.span.clone(),
                format!(
                    "unknown print keyword '{}': expected screen, file, append or universe (to print several words, quote them: print \"a b\")",
                    k.text
                ),
            ));
        }
        match args.choice("print keyword", &["screen", "file", "append", "universe"])? {
            "screen" => screen = args.yes_no("screen")?,
            kw @ ("file" | "append") => {
                let fw = args.word("file name")?;
                // both name the one output file
                if let Some((first, _)) = seen.repeat("file", &k.span) {
                    let msg = format!(
                        "{kw} names a second output file (the first at column {}): the text goes to {} only, as in LIGGGHTS (which also creates or empties the first file; granroast leaves it alone)",
                        first.col, fw.text
                    );
                    seen.warn(&k.span, &msg);
                }
                file = Some((fw, kw == "append"));
                continue;
            }
            _ => {
                args.yes_no("universe")?;
            }
        }
        seen.given(args, at);
    }
    for text in seen.take_warnings() {
        sim.log.warn(&text);
    }
    // substitute variables in the text (quotes kept literally)
    let text = sim.substitute_text(w)?;
    if screen {
        sim.log.line(&text);
    } else {
        sim.log.log_only(&text);
    }
    if let Some((fw, append)) = file {
        use std::io::Write;
        let f = &fw.text;
        let mut h = std::fs::OpenOptions::new()
            .create(true)
            .write(true)
            .append(append)
            .truncate(!append)
            .open(f)
            .map_err(|e| InputError::at(fw.span.clone(), format!("cannot open {f}: {e}")))?;
        writeln!(h, "{text}")
            .map_err(|e| InputError::at(fw.span.clone(), format!("cannot write {f}: {e}")))?;
    }
    Ok(())
}

/// Most files open at once through `include`.
const MAX_INCLUDE_DEPTH: usize = 64;

/// `include FILE`.
pub fn include(sim: &mut Simulation, args: &mut Args) -> Result<()> {
    let fw = args.word("file name")?;
    args.finish()?;
    if sim.sources.len() >= MAX_INCLUDE_DEPTH {
        return Err(InputError::at(
            fw.span.clone(),
            format!(
                "include nested {MAX_INCLUDE_DEPTH} files deep: does {} include itself?",
                fw.text
            ),
        ));
    }
    let lines = read_script(fw)?;
    sim.sources.push(Source {
        name: fw.text.clone(),
        lines,
        pos: 0,
    });
    Ok(())
}

/// The logical lines of the script file named by `fw` (for include and jump): a file that
/// cannot be read is an error at the word, one that is not a script (not UTF-8, a `&` on
/// its last line) an error in the file.
fn read_script(fw: &Word) -> Result<Vec<lexer::RawLine>> {
    let bytes = std::fs::read(&fw.text)
        .map_err(|e| InputError::at(fw.span.clone(), format!("cannot open {}: {e}", fw.text)))?;
    let text = lexer::script_text(&fw.text, bytes)?;
    lexer::script_lines(&fw.text, &text)
}

/// `label NAME` (a jump target; does nothing when executed).
pub fn label(_sim: &mut Simulation, args: &mut Args) -> Result<()> {
    args.str("label name")?;
    args.finish()
}

/// `jump FILE|SELF [label]`.
pub fn jump(sim: &mut Simulation, args: &mut Args) -> Result<()> {
    let fw = args.word("file name or SELF")?;
    let label = if args.is_done() {
        None
    } else {
        Some(args.word("label name")?.clone())
    };
    args.finish()?;
    if sim.variables.skip_next_jump {
        sim.variables.skip_next_jump = false;
        return Ok(());
    }
    if fw.text != "SELF" {
        let lines = read_script(fw)?;
        let top = sim
            .sources
            .last_mut()
            .ok_or_else(|| InputError::new("jump outside a script"))?;
        top.name = fw.text.clone();
        top.lines = lines;
        top.pos = 0;
    }
    let top = sim
        .sources
        .last_mut()
        .ok_or_else(|| InputError::new("jump outside a script"))?;
    match label {
        None => top.pos = 0,
        Some(l) => {
            let found = top.lines.iter().position(|raw| {
                let mut words = raw.text.split_whitespace();
                words.next() == Some("label") && words.next() == Some(l.text.as_str())
            });
            match found {
                Some(k) => top.pos = k + 1,
                None => {
                    return Err(InputError::at(
                        l.span.clone(),
                        format!("label {} not found in {}", l.text, top.name),
                    ));
                }
            }
        }
    }
    Ok(())
}

/// `next V1 V2 ...`.
pub fn next(sim: &mut Simulation, args: &mut Args) -> Result<()> {
    if args.is_done() {
        return Err(args.error_next("missing argument: expected variable names"));
    }
    let mut words = Vec::new();
    while !args.is_done() {
        words.push(args.word("variable name")?.clone());
    }
    let names: Vec<&str> = words.iter().map(|w| w.text.as_str()).collect();
    let max = max_id(sim);
    let stepped = sim
        .variables
        .next(&names, max)
        .map_err(|(k, msg)| InputError::at(words[k].span.clone(), msg))?;
    if let Some(n) = stepped.universe {
        sim.log
            .line(&format!("Increment via next: value {n} on partition 0"));
    }
    for gone in stepped.removed {
        retire(sim, Some(gone));
    }
    for name in &names {
        if let Some(VarKind::AtomFile { values, col, .. }) = sim.variables.get(name) {
            let (values, col) = (values.clone(), *col);
            fill_atomfile(sim, col, &values);
        }
    }
    Ok(())
}

/// `echo none|screen|log|both`.
pub fn echo(sim: &mut Simulation, args: &mut Args) -> Result<()> {
    sim.echo = match args.choice("echo setting", &["none", "screen", "log", "both"])? {
        "none" => Echo::None,
        "screen" => Echo::Screen,
        "log" => Echo::Log,
        _ => Echo::Both,
    };
    args.finish()
}

/// `log FILE [append]` (`log none` closes it).
pub fn log(sim: &mut Simulation, args: &mut Args) -> Result<()> {
    let fw = args.word("log file name or none")?;
    let append = args.eat("append");
    args.finish()?;
    if fw.text != "none" {
        files::claim(sim, files::Output::Log, fw, std::slice::from_ref(&fw.text))?;
    }
    let command = &args.line().words[0].span;
    sim.log
        .close_file()
        .map_err(|e| InputError::at(command.clone(), e))?;
    if fw.text == "none" {
        return Ok(());
    }
    sim.log.open_file(&fw.text, append).map_err(|e| {
        InputError::at(
            fw.span.clone(),
            format!("cannot open log file {}: {e}", fw.text),
        )
    })?;
    sim.log.set_file_at(fw.span.clone());
    Ok(())
}

/// `thermo_log FILE|none`: also write the thermo output to `FILE` (see
/// [`crate::output::thermo_log`]); `none` stops that.
pub fn thermo_log(sim: &mut Simulation, args: &mut Args) -> Result<()> {
    let fw = args.word("thermo_log file name or none")?;
    args.finish()?;
    if fw.text != "none" {
        files::claim(
            sim,
            files::Output::ThermoLog,
            fw,
            std::slice::from_ref(&fw.text),
        )?;
    }
    sim.thermo_log = None;
    if fw.text == "none" {
        return Ok(());
    }
    let log = crate::output::thermo_log::ThermoLog::create(fw).map_err(|e| {
        InputError::at(
            fw.span.clone(),
            format!("cannot open thermo_log file {}: {e}", fw.text),
        )
    })?;
    sim.thermo_log = Some(log);
    Ok(())
}

/// `clear`.
pub fn clear(sim: &mut Simulation, args: &mut Args) -> Result<()> {
    args.finish()?;
    sim.clear();
    Ok(())
}
