//! The simulation: the world plus fixes, computes, variables and outputs, and
//! the interpreter that runs script lines against them.
//!
//! Lines are read from a stack of sources (the main script, `include`d files);
//! `label`/`jump` move within a source. Each line is split into words after
//! variable substitution (see [`crate::script::lexer`]) and its first word is
//! looked up in the command table [`crate::commands::COMMANDS`].

use crate::commands;
use crate::compute::Compute;
use crate::error::{InputError, Result, Span};
use crate::fix::Fix;
use crate::output::dump::Dump;
use crate::output::thermo::Thermo;
use crate::output::Log;
use crate::script::expr::{Expr, ExprContext, ExprError};
use crate::script::lexer::{self, Line, RawLine, Substitution, Word};
use crate::script::variables::{VarKind, Variables};
use crate::world::World;

/// Where lines come from.
pub struct Source {
    /// File name.
    pub name: String,
    /// Its logical lines.
    pub lines: Vec<RawLine>,
    /// Next line to execute.
    pub pos: usize,
}

/// Echo setting: where executed lines are copied.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Echo {
    /// Nowhere.
    None,
    /// To the screen.
    Screen,
    /// To the log file (default).
    Log,
    /// Both.
    Both,
}

/// A whole simulation.
pub struct Simulation {
    /// Particles, box, contacts, time.
    pub world: World,
    /// Fixes in definition order.
    pub fixes: Vec<Box<dyn Fix>>,
    /// Computes in definition order.
    pub computes: Vec<Box<dyn Compute>>,
    /// Script variables.
    pub variables: Variables,
    /// Thermo settings.
    pub thermo: Thermo,
    /// Active dumps.
    pub dumps: Vec<Dump>,
    /// Screen and log.
    pub log: Log,
    /// Echo setting.
    pub echo: Echo,
    /// Source stack for include/jump.
    pub sources: Vec<Source>,
    /// Number of threads requested on the command line.
    pub threads: usize,
    /// Set when the script has run at least once (for `clear`).
    pub has_run: bool,
    /// Helper threads of the contact pass: `threads - 1` (the calling thread is the other one).
    pub pool: rayon::ThreadPool,
    /// Scratch buffers of the contact pass.
    pub scratch: crate::contact_pass::ContactScratch,
}

impl Simulation {
    /// A new simulation with `threads` worker threads and the given log.
    pub fn new(threads: usize, log: Log) -> Self {
        Simulation {
            world: World::new(threads),
            fixes: Vec::new(),
            computes: Vec::new(),
            variables: Variables::default(),
            thermo: Thermo::default(),
            dumps: Vec::new(),
            log,
            echo: Echo::Log,
            sources: Vec::new(),
            threads,
            has_run: false,
            pool: rayon::ThreadPoolBuilder::new()
                .num_threads(threads.saturating_sub(1).max(1))
                .build()
                .expect("thread pool"),
            scratch: Default::default(),
        }
    }

    /// `clear`: forget everything but variables, the log and settings of the program.
    pub fn clear(&mut self) {
        self.world = World::new(self.threads);
        self.fixes.clear();
        self.computes.clear();
        self.thermo = Thermo::default();
        self.dumps.clear();
    }

    /// Run a script given as text.
    pub fn run_script(&mut self, name: &str, text: &str) -> Result<()> {
        let depth = self.sources.len();
        self.sources.push(Source {
            name: name.to_string(),
            lines: lexer::logical_lines(name, text),
            pos: 0,
        });
        let result = self.run_sources(depth);
        self.sources.truncate(depth);
        for d in &mut self.dumps {
            d.flush();
        }
        self.log.flush();
        result
    }

    /// Run a script file.
    pub fn run_file(&mut self, path: &str) -> Result<()> {
        let text = std::fs::read_to_string(path)
            .map_err(|e| InputError::new(format!("cannot open input script {path}: {e}")))?;
        self.run_script(path, &text)
    }

    fn run_sources(&mut self, depth: usize) -> Result<()> {
        while self.sources.len() > depth {
            let top = self.sources.last_mut().expect("source stack");
            if top.pos >= top.lines.len() {
                self.sources.pop();
                continue;
            }
            let raw = top.lines[top.pos].clone();
            top.pos += 1;
            self.execute_raw(&raw)?;
        }
        Ok(())
    }

    /// Substitute, split and execute one logical line.
    pub fn execute_raw(&mut self, raw: &RawLine) -> Result<()> {
        let line = {
            let mut subst = |s: Substitution<'_>, at: &Span| self.substitute(s, at);
            lexer::parse_line_spanned(raw, &mut subst)?
        };
        if line.words.is_empty() {
            return Ok(());
        }
        match self.echo {
            Echo::Screen if self.log.screen => println!("{}", raw.text),
            Echo::Screen => {}
            Echo::Log => self.log.log_only(&raw.text),
            Echo::Both => self.log.line(&raw.text),
            Echo::None => {}
        }
        commands::execute(self, &line)
    }

    /// Execute one line of text (for tests and the `-var`-free API).
    pub fn command(&mut self, text: &str) -> Result<()> {
        let raw = lexer::logical_lines("<command>", text);
        for r in raw {
            self.execute_raw(&r)?;
        }
        Ok(())
    }

    /// The text of a `$` reference; `at` is the span of its name or expression.
    fn substitute(&self, s: Substitution<'_>, at: &Span) -> Result<String> {
        match s {
            Substitution::Variable(name) => self.variable_text(name),
            Substitution::Expression(text) => {
                let v = self.evaluate(text, Some(at))?;
                Ok(crate::output::cformat::format_one(
                    "%.20g",
                    crate::output::cformat::Arg::Float(v),
                )
                .unwrap_or_else(|_| v.to_string()))
            }
        }
    }

    /// The text a `${name}` reference turns into.
    pub fn variable_text(&self, name: &str) -> Result<String> {
        match self.variables.get(name) {
            None => Err(InputError::new(format!("substitution of undefined variable '{name}': define it with the variable command or -var"))),
            Some(VarKind::Equal { .. }) => {
                let v = self.equal_value(name, 0)?;
                Ok(fmt_g15(v))
            }
            Some(_) => Ok(self.variables.text(name).unwrap_or_default()),
        }
    }

    /// Evaluate an equal-style variable.
    pub fn equal_value(&self, name: &str, depth: usize) -> Result<f64> {
        if depth > 64 {
            return Err(InputError::new(format!(
                "{CYCLE} variable {name} refers to itself (directly or through other variables)"
            )));
        }
        match self.variables.get(name) {
            None => Err(InputError::new(format!("undefined variable '{name}'"))),
            Some(VarKind::Equal { expr, text }) => {
                let mut ctx = EvalContext {
                    sim: self,
                    depth: depth + 1,
                };
                expr.eval(&mut ctx).map_err(|e| {
                    if e.message.starts_with(CYCLE) {
                        // one line for the whole cycle, not one per level
                        return InputError::new(e.message);
                    }
                    InputError::new(format!(
                        "in variable {name} = {text}: {} (at character {})",
                        e.message,
                        e.offset + 1
                    ))
                })
            }
            Some(_) => {
                let t = self.variables.text(name).unwrap_or_default();
                t.trim().parse::<f64>().map_err(|_| {
                    InputError::new(format!(
                        "variable {name} = '{t}' is used as a number but is not one"
                    ))
                })
            }
        }
    }

    /// Evaluate a formula now; errors point into `span` when given.
    pub fn evaluate(&self, text: &str, span: Option<&Span>) -> Result<f64> {
        let mut ctx = EvalContext {
            sim: self,
            depth: 0,
        };
        crate::script::expr::evaluate(text, &mut ctx).map_err(|e| expr_error(text, e, span))
    }

    /// Value of a thermo keyword or reference (`step`, `ke`, `c_ID[2]`, `v_x`, ...).
    pub fn keyword_value(&self, name: &str, depth: usize) -> std::result::Result<f64, String> {
        crate::output::thermo::keyword_value(self, name, depth)
    }
}

/// How the error about a variable that refers to itself starts.
const CYCLE: &str = "circular reference:";

/// Formats an equal-style value for substitution as LAMMPS does (`%.15g`).
pub fn fmt_g15(v: f64) -> String {
    crate::output::cformat::format_one("%.15g", crate::output::cformat::Arg::Float(v))
        .unwrap_or_else(|_| v.to_string())
}

/// The message of a formula error, naming the formula: `Divide by 0 in formula '1/0'`.
fn formula_message(text: &str, e: &ExprError) -> String {
    const PHRASE: &str = " in variable formula";
    let here = format!(" in formula '{text}'");
    if e.message.contains(PHRASE) {
        e.message.replacen(PHRASE, &here, 1)
    } else {
        format!("{}{here}", e.message)
    }
}

/// Turn a formula error into an input error. `span` is where the formula
/// text was written (a word, or the inside of `$(...)`); the caret goes under
/// the offending token when the text was written as is or in quotes.
pub fn expr_error(text: &str, e: ExprError, span: Option<&Span>) -> InputError {
    let msg = formula_message(text, &e);
    let at_char = format!(" (at character {})", e.offset + 1);
    match span {
        Some(s) => match lexer::inner_span(s, text, e.offset, e.len) {
            Some(inner) => InputError::at(inner, msg),
            None => InputError::at(s.clone(), msg + &at_char),
        },
        None => InputError::new(msg + &at_char),
    }
}

/// Parses a formula once (for `variable equal`); errors point into `span`.
pub fn parse_formula(text: &str, span: &Span) -> Result<Expr> {
    Expr::parse(text).map_err(|e| expr_error(text, e, Some(span)))
}

/// Parses a formula written as one or more words (joined by one blank, as
/// `variable NAME equal 2 * v_a` is); errors point at the offending token.
pub fn parse_formula_words(words: &[Word]) -> Result<(String, Expr)> {
    let parts: Vec<&str> = words.iter().map(|w| w.text.as_str()).collect();
    let text = parts.join(" ");
    match Expr::parse(&text) {
        Ok(expr) => Ok((text, expr)),
        Err(e) => Err(formula_error_in_words(&text, e, words)),
    }
}

/// A formula error located in the word that holds its offset.
fn formula_error_in_words(text: &str, e: ExprError, words: &[Word]) -> InputError {
    let Some(first) = words.first() else {
        return expr_error(text, e, None);
    };
    if words.len() == 1 {
        return expr_error(text, e, Some(&first.span));
    }
    let mut start = 0;
    for (k, w) in words.iter().enumerate() {
        let n = w.text.chars().count();
        if e.offset <= start + n || k + 1 == words.len() {
            let local = e.offset.saturating_sub(start);
            let msg = formula_message(text, &e);
            return match lexer::inner_span(&w.span, &w.text, local, e.len) {
                Some(span) => InputError::at(span, msg),
                None => InputError::at(
                    w.span.clone(),
                    format!("{msg} (at character {})", e.offset + 1),
                ),
            };
        }
        start += n + 1;
    }
    expr_error(text, e, Some(&first.span))
}

/// Gives formulas access to the simulation.
pub struct EvalContext<'a> {
    sim: &'a Simulation,
    depth: usize,
}

impl ExprContext for EvalContext<'_> {
    fn value(&mut self, name: &str) -> std::result::Result<f64, String> {
        self.sim.keyword_value(name, self.depth)
    }
    fn group_function(&mut self, func: &str, args: &[&str]) -> std::result::Result<f64, String> {
        crate::output::thermo::group_function(self.sim, func, args)
    }
}

/// Convenience for commands: the span of word `i` of a line.
pub fn word_span(line: &Line, i: usize) -> Span {
    match line.words.get(i).or(line.words.last()) {
        Some(w) => w.span.clone(),
        None => line.raw.whole(),
    }
}

/// `%g` formatting (six significant digits), as LAMMPS prints timings.
pub fn fmt_g6(v: f64) -> String {
    crate::output::cformat::format_one("%g", crate::output::cformat::Arg::Float(v))
        .unwrap_or_else(|_| v.to_string())
}
