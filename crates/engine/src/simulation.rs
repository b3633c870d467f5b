//! The simulation: the world plus fixes, computes, variables and outputs, and
//! the interpreter that runs script lines against them.
//!
//! Lines are read from a stack of sources (the main script, `include`d files);
//! `label`/`jump` move within a source. Each line is split into words after
//! variable substitution (see [`crate::script::lexer`]) and its first word is
//! looked up in the command table [`crate::commands::COMMANDS`].
//!
//! Fixes see the world only; the simulation works for them at two points (see
//! [`crate::fix`]): after each command, a fix just defined gets its output file
//! claimed and the global values it will read checked
//! ([`Simulation::check_new_fixes`]); during a run, what a fix asks to have
//! evaluated (a text to substitute, global values) is evaluated right before its
//! `end_of_step` ([`Simulation::evaluate_for_fix`]), as fix adapt's variable is
//! before its `pre_exchange` ([`Simulation::variable_for_fix`]).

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
use std::sync::atomic::{AtomicUsize, Ordering};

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

/// The name of the directional heat flux column (see [`Simulation::names_dirflux`]).
pub const DIRFLUX: &str = "directionalHeatFlux";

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
    /// `restart N file [file2]`: write a restart file every N steps.
    pub restart: Option<crate::commands::PeriodicRestart>,
    /// The file of `thermo_log`, if any (kept across `thermo_style`, closed by `clear`).
    pub thermo_log: Option<crate::output::thermo_log::ThermoLog>,
    /// Scratch buffers of the contact pass.
    pub scratch: crate::contact_pass::ContactScratch,
    /// Set once a command line (after substitution) names `directionalHeatFlux`: only
    /// then can something read it during a run, so only then does every step sum it.
    pub names_dirflux: bool,
    /// Whether a run may put nve/sphere's final half kick off to the start of the next
    /// step and do both kicks in one sweep (the same bits; see `fix::nve_sphere`). On
    /// unless a test turns it off to compare.
    pub put_off_kicks: bool,
    /// Whether a step may run its `post_force` fixes in the contact pass's tasks when they
    /// are gravity and primitive walls (the same bits; see `fix::range_forces`). On unless
    /// a test turns it off to compare.
    pub fuse_post_force: bool,
    /// How a run chooses the threads of each step: all of them, one while other programs
    /// use the cores (the same bits either way; see `parallel::governor`).
    pub thread_policy: crate::parallel::governor::ThreadPolicy,
    /// Atom-style evaluations in progress (nested through variables and computes):
    /// a guard against formulas that refer to themselves.
    atom_depth: AtomicUsize,
}

impl Simulation {
    /// A new simulation with `threads` worker threads and the given log.
    pub fn new(threads: usize, log: Log) -> Self {
        Simulation {
            world: World::new(threads),
            fixes: Vec::new(),
            computes: crate::compute::builtins(),
            variables: Variables::default(),
            thermo: Thermo::default(),
            dumps: Vec::new(),
            log,
            echo: Echo::Log,
            sources: Vec::new(),
            threads,
            has_run: false,
            scratch: Default::default(),
            restart: None,
            thermo_log: None,
            names_dirflux: false,
            put_off_kicks: true,
            fuse_post_force: true,
            thread_policy: Default::default(),
            atom_depth: AtomicUsize::new(0),
        }
    }

    /// `clear`: forget everything but variables, the log and settings of the program.
    pub fn clear(&mut self) {
        self.world = World::with_workers(self.world.workers.clone());
        self.fixes.clear();
        self.computes = crate::compute::builtins();
        self.thermo = Thermo::default();
        self.dumps.clear();
        self.restart = None;
        self.thermo_log = None;
    }

    /// Run a script given as text.
    pub fn run_script(&mut self, name: &str, text: &str) -> Result<()> {
        let lines = lexer::script_lines(name, text)?;
        let depth = self.sources.len();
        self.sources.push(Source {
            name: name.to_string(),
            lines,
            pos: 0,
        });
        let result = self.run_sources(depth);
        self.sources.truncate(depth);
        let flushed = self.log.flush().map_err(InputError::new);
        result.and(flushed)
    }

    /// Run a script file.
    pub fn run_file(&mut self, path: &str) -> Result<()> {
        let bytes = std::fs::read(path)
            .map_err(|e| InputError::new(format!("cannot open input script {path}: {e}")))?;
        self.run_script_bytes(path, bytes)
    }

    /// Run a script read as bytes (a file, standard input), which must be UTF-8 text
    /// (see [`lexer::script_text`]).
    pub fn run_script_bytes(&mut self, name: &str, bytes: Vec<u8>) -> Result<()> {
        let text = lexer::script_text(name, bytes)?;
        self.run_script(name, &text)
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
        if line.words.iter().any(|w| w.text.contains(DIRFLUX)) {
            self.names_dirflux = true;
        }
        match self.echo {
            Echo::Screen => self.log.screen_line(&raw.text),
            Echo::Log => self.log.log_only(&raw.text),
            Echo::Both => self.log.line(&raw.text),
            Echo::None => {}
        }
        commands::execute(self, &line)?;
        self.check_new_fixes()?;
        // a write to the screen or the log that failed (the echo, the command's own
        // text) stops the script at this command (see output::log)
        self.log
            .check()
            .map_err(|e| InputError::at(line.words[0].span.clone(), e))
    }

    /// Execute one line of text (for tests and the `-var`-free API).
    pub fn command(&mut self, text: &str) -> Result<()> {
        let raw = lexer::script_lines("<command>", text)?;
        for r in raw {
            self.execute_raw(&r)?;
        }
        Ok(())
    }

    /// The text of a `$` reference; `at` is the span of its name or expression.
    fn substitute(&self, s: Substitution<'_>, at: &Span) -> Result<String> {
        match s {
            Substitution::Variable(name) => self.variable_text(name),
            Substitution::Expression(text) => Ok(format_g20(self.evaluate(text, Some(at))?)),
        }
    }

    /// The text a `${name}` reference turns into.
    pub fn variable_text(&self, name: &str) -> Result<String> {
        match self.variables.get(name) {
            None if name.contains(['$', '{']) => Err(InputError::new(format!(
                "'${{{name}}}': a variable name cannot hold '$' or '{{' (nested ${{}} is not supported)"
            ))),
            None => Err(InputError::new(format!("substitution of undefined variable '{name}': define it with the variable command or -var"))),
            Some(VarKind::Equal { .. }) => {
                let v = self.equal_value(name, 0)?;
                Ok(fmt_g15(v))
            }
            Some(v) if v.per_particle() => Err(InputError::new(atom_as_number(name))),
            Some(_) => Ok(self.variables.text(name).unwrap_or_default()),
        }
    }

    /// Evaluate an equal-style variable.
    pub fn equal_value(&self, name: &str, depth: usize) -> Result<f64> {
        if depth > 64 {
            return Err(InputError::new(format!(
                "{CYCLE} variable {name} refers to itself (directly or through other variables), or variables are nested more than 64 deep"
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
            Some(v) if v.per_particle() => Err(InputError::new(atom_as_number(name))),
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

    /// Evaluate atom-style variable `name` for every owned particle (in storage order).
    ///
    /// The formula is parsed once (at `variable`); here it is evaluated once per
    /// particle. Each name it refers to is resolved once per call: per-particle
    /// quantities (atom values such as `mass` or `r`, per-particle computes
    /// `c_ID`/`c_ID[N]`, fix data and registered columns `f_ID`/`f_ID[N]`, other
    /// atom-style variables `v_NAME`, `gmask()`/`rmask()`/`grmask()`) become a
    /// vector over the particles, global ones (numbers, thermo keywords, global
    /// `c_`/`f_` values, equal-style `v_NAME`, group functions, one particle's
    /// value `x[ID]`/`v_NAME[ID]`) a single number; then the formula is evaluated
    /// for particle `i` with those vectors' element `i`.
    pub fn atom_values(&self, name: &str) -> std::result::Result<Vec<f64>, String> {
        // nested evaluations (an atom variable using another, or a compute reduce
        // of an atom variable) count here whatever path they took, so a formula
        // that refers to itself stops with a message instead of overflowing the stack
        struct Nest<'a>(&'a AtomicUsize);
        impl Drop for Nest<'_> {
            fn drop(&mut self) {
                self.0.fetch_sub(1, Ordering::Relaxed);
            }
        }
        let nest = Nest(&self.atom_depth);
        if nest.0.fetch_add(1, Ordering::Relaxed) >= MAX_ATOM_NESTING {
            return Err(format!(
                "{CYCLE} variable {name} refers to itself (directly or through other variables or computes), or atom-style variables are nested more than {MAX_ATOM_NESTING} deep"
            ));
        }
        let (text, expr) = match self.variables.get(name) {
            Some(VarKind::Atom { text, expr }) => (text, expr),
            Some(VarKind::AtomFile { col, .. }) => {
                let p = &self.world.particles;
                return Ok(p.values(*col)[..p.nlocal].to_vec());
            }
            Some(other) => {
                return Err(format!(
                    "variable {name} is {}-style, not atom-style: only atom-style variables give per-particle values",
                    other.style()
                ))
            }
            None => return Err(format!("undefined variable '{name}'")),
        };
        let n = self.world.particles.nlocal;
        let mut ctx = AtomContext {
            sim: self,
            i: 0,
            cache: Vec::new(),
        };
        let mut out = Vec::with_capacity(n);
        for i in 0..n {
            ctx.i = i;
            let v = expr.eval(&mut ctx).map_err(|e| {
                if e.message.starts_with(CYCLE) {
                    return e.message;
                }
                format!(
                    "in variable {name} = {text}: {} (at character {}, particle ID {})",
                    e.message,
                    e.offset + 1,
                    self.world.particles.tag[i]
                )
            })?;
            out.push(v);
        }
        drop(nest);
        Ok(out)
    }

    /// Per-particle values of a variable that may be atom- or equal-style (as
    /// `fix adapt` takes): an atom-style variable is evaluated per particle, an
    /// equal-style one gives its value for every particle.
    pub fn variable_per_particle(&self, name: &str) -> std::result::Result<Vec<f64>, String> {
        match self.variables.get(name) {
            None => Err(format!("variable {name} is not defined")),
            Some(v) if v.per_particle() => self.atom_values(name),
            Some(VarKind::Equal { .. }) => {
                let v = self.equal_value(name, 0).map_err(|e| e.message)?;
                Ok(vec![v; self.world.particles.nlocal])
            }
            Some(other) => Err(format!(
                "variable {name} is a {}-style variable: an equal- or atom-style one is needed",
                other.style()
            )),
        }
    }

    /// Evaluate the variable fix `k` asks for ([`crate::fix::Fix::wants_variable`],
    /// fix adapt) and hand it the values; the run loop calls this right before
    /// the fix's `pre_exchange`.
    pub fn variable_for_fix(&mut self, k: usize) -> Result<()> {
        let f = &self.fixes[k];
        let Some(name) = f.wants_variable(&self.world) else {
            return Ok(());
        };
        let values = self.variable_per_particle(name).map_err(|m| {
            let h = f.header();
            InputError::new(format!("fix {} {}: {m}", h.id, h.style))
        })?;
        self.fixes[k].variable_values(values);
        Ok(())
    }

    /// Evaluate the variables fix `k` reads in its `post_force`
    /// ([`crate::fix::Fix::post_force_variables`], fix setforce and addforce) and hand it
    /// the values; nothing when it reads none. The run loop calls this right before the
    /// fix's `post_force` (and its `setup`). An error names the fix and the step.
    pub fn post_force_variables_for_fix(&mut self, k: usize) -> Result<()> {
        let f = &self.fixes[k];
        let names = f.post_force_variables();
        if names.is_empty() {
            return Ok(());
        }
        let values = names
            .iter()
            .map(|name| {
                self.variable_per_particle(name).map_err(|m| {
                    let h = f.header();
                    InputError::new(format!(
                        "fix {} {} at step {}: {m}",
                        h.id, h.style, self.world.step
                    ))
                })
            })
            .collect::<Result<Vec<_>>>()?;
        self.fixes[k].post_force_values(values);
        Ok(())
    }

    /// Evaluate what fix `k` asks for now ([`Fix::wants_evaluation`]: a text to
    /// substitute, global values to read) and hand it the answer
    /// ([`Fix::evaluated`]); nothing when it asks nothing. The run loop calls this
    /// right before the fix's `end_of_step` (`setup`: in a run's set-up). An error
    /// names the fix and the step and points at the word of the fix's line.
    pub fn evaluate_for_fix(&mut self, k: usize, setup: bool) -> Result<()> {
        use crate::fix::{Answer, Query};
        let fix = &self.fixes[k];
        let Some(query) = fix.wants_evaluation(&self.world, setup) else {
            return Ok(());
        };
        let h = fix.header();
        let context = format!("fix {} ({}) at step {}: ", h.id, h.style, self.world.step);
        let answer = match query {
            Query::Text(word) => Answer::Text(self.substitute_text(word).map_err(|mut e| {
                e.message.insert_str(0, &context);
                e.or_at(&word.span)
            })?),
            Query::Values(words) => Answer::Values(
                words
                    .iter()
                    .map(|w| {
                        self.keyword_value(&w.text, 0)
                            .map_err(|m| InputError::at(w.span.clone(), format!("{context}{m}")))
                    })
                    .collect::<Result<_>>()?,
            ),
            Query::PerParticle(words) => Answer::PerParticle(
                words
                    .iter()
                    .map(|w| {
                        crate::output::values::per_particle(self, &w.text)
                            .map_err(|m| InputError::at(w.span.clone(), format!("{context}{m}")))
                    })
                    .collect::<Result<_>>()?,
            ),
        };
        self.fixes[k].evaluated(&mut self.world, answer)
    }

    /// What fixes defined by the last command need before they are used
    /// ([`Fix::pending_checks`]): the output file claimed ([`files::claim`]: no
    /// other output writes it), the global values they read checked
    /// ([`Simulation::check_global_value`]); then the fix opens its file
    /// ([`Fix::checks_passed`]). A fix that fails is removed again.
    ///
    /// [`files::claim`]: crate::output::files::claim
    pub fn check_new_fixes(&mut self) -> Result<()> {
        use crate::output::files::{claim, Output};
        for k in 0..self.fixes.len() {
            let fix = &self.fixes[k];
            let Some(checks) = fix.pending_checks() else {
                continue;
            };
            let mut result = checks.values.iter().try_for_each(|w| {
                self.check_global_value(&w.text, checks.every)
                    .map_err(|m| InputError::at(w.span.clone(), m))
            });
            if result.is_ok() {
                result = checks.per_particle.iter().try_for_each(|w| {
                    crate::output::values::check_per_particle(self, &w.text)
                        .and_then(|()| self.unready_message(&w.text, checks.every))
                        .map_err(|m| InputError::at(w.span.clone(), m))
                });
            }
            if let (Ok(()), Some(file)) = (&result, checks.file) {
                let id = &fix.header().id;
                result = claim(
                    self,
                    Output::Fix(id),
                    file,
                    std::slice::from_ref(&file.text),
                );
            }
            let result = result.and_then(|()| self.fixes[k].checks_passed());
            if result.is_err() {
                let mut f = self.fixes.remove(k);
                f.remove(&mut self.world);
                return result;
            }
        }
        Ok(())
    }

    /// The fix that `name` (`f_ID`, `f_ID[I]`, `f_ID[I][J]`) reads and the interval its
    /// values are ready at ([`Fix::global_freq`]: fix ave/time's `Nfreq`, fix ave/atom's
    /// partial sums in between), when a reader every `every` steps would read them on
    /// other steps; None for any other name.
    pub fn unready_fix(&self, name: &str, every: i64) -> Option<(&dyn Fix, i64)> {
        let r = crate::output::values::parse_reference(name)?.ok()?;
        if r.kind != 'f' {
            return None;
        }
        let fix = self.fixes.iter().find(|f| f.header().id == r.id)?;
        let freq = fix.global_freq();
        (every % freq != 0).then_some((fix.as_ref(), freq))
    }

    /// The error of a fix or the simulation reading `name` every `every` steps when its
    /// values are ready only on other steps ([`Simulation::unready_fix`]).
    fn unready_message(&self, name: &str, every: i64) -> std::result::Result<(), String> {
        match self.unready_fix(name, every) {
            None => Ok(()),
            Some((fix, freq)) => Err(format!(
                "'{name}': fix {} ({}) has its values ready every {freq} steps only, but they would be read every {every} steps: make that a multiple of {freq}",
                fix.header().id,
                fix.header().style
            )),
        }
    }

    /// Whether `name` is a global value that a fix reading it every `every` steps can
    /// use: `c_ID` (a compute's global scalar), `c_ID[I]` (element I of its global
    /// vector), `f_ID`, `f_ID[I]` (the same of a fix, whose values are up to date on
    /// those steps: its [`Fix::global_freq`] divides `every`) or `v_name` (an
    /// equal-style variable). The message says what is wrong.
    pub fn check_global_value(&self, name: &str, every: i64) -> std::result::Result<(), String> {
        use crate::output::values::parse_reference;
        let r = match parse_reference(name) {
            Some(r) => r?,
            None => {
                return Err(format!(
                "'{name}' is not a global value: expected c_ID, c_ID[I], f_ID, f_ID[I] or v_name"
            ))
            }
        };
        let (id, what) = (r.id, if r.kind == 'f' { "fix" } else { "compute" });
        if r.index2.is_some() && r.kind != 'f' {
            return Err(format!(
                "'{name}': only fixes have global arrays (row, column) in granroast, such as fix ave/spatial"
            ));
        }
        let (scalar, element, style) = match r.kind {
            'v' => {
                return match self.variables.get(id) {
                    None => Err(format!("'{name}': there is no variable {id}")),
                    Some(VarKind::Equal { .. }) => Ok(()),
                    Some(other) => Err(format!(
                        "'{name}': variable {id} is {}-style: only an equal-style variable gives one global value",
                        other.style()
                    )),
                };
            }
            'c' => {
                let c = self.computes.iter().find(|c| c.header().id == id);
                let c = c.ok_or_else(|| format!("'{name}': there is no compute {id}"))?;
                let element = r.index.map(|i| c.vector(self, i, 0).is_some());
                (
                    c.scalar(self, 0).is_some(),
                    element,
                    c.header().style.clone(),
                )
            }
            _ => {
                let f = self.fixes.iter().find(|f| f.header().id == id);
                let f = f.ok_or_else(|| format!("'{name}': there is no fix {id}"))?;
                self.unready_message(name, every)?;
                let element = match (r.index, r.index2) {
                    (Some(i), Some(j)) => Some(f.array(&self.world, i, j).is_some()),
                    (i, _) => i.map(|i| f.vector(&self.world, i).is_some()),
                };
                (
                    f.scalar(&self.world).is_some(),
                    element,
                    f.header().style.clone(),
                )
            }
        };
        match (r.index, element) {
            (None, _) if scalar => Ok(()),
            (None, _) => Err(format!(
                "'{name}': {what} {id} ({style}) has no global scalar{}",
                if style == "reduce" || r.kind == 'f' {
                    format!(" (a global vector: name an element, {name}[1])")
                } else {
                    String::new()
                }
            )),
            (Some(_), Some(true)) => Ok(()),
            (Some(i), _) => Err(format!(
                "'{name}': {what} {id} ({style}) has no global vector element {i}"
            )),
        }
    }

    /// The text of a word with its `$x`, `${name}` and `$(formula)` substituted, as
    /// the `print` command and fix print print it: `$(...)` with `%.20g`, an
    /// equal-style `${name}` with `%.15g` ([`Simulation::variable_text`]). Errors
    /// point at the reference inside the word where it was written as is or in quotes.
    pub fn substitute_text(&self, w: &Word) -> Result<String> {
        let chars: Vec<char> = w.text.chars().collect();
        let mut out = String::new();
        let mut i = 0;
        while i < chars.len() {
            if chars[i] != '$' {
                out.push(chars[i]);
                i += 1;
                continue;
            }
            match chars.get(i + 1) {
                Some('{') => {
                    let Some(close) = chars[i + 2..].iter().position(|&c| c == '}') else {
                        return Err(InputError::at(
                            w.span_of(i, 2),
                            "'${' without a closing '}'",
                        ));
                    };
                    let name: String = chars[i + 2..i + 2 + close].iter().collect();
                    let at = w.span_of(i, close + 3);
                    if name.is_empty() {
                        return Err(InputError::at(at, "empty variable name in '${}'"));
                    }
                    out.push_str(&self.variable_text(&name).map_err(|e| e.or_at(&at))?);
                    i += 3 + close;
                }
                Some('(') => {
                    let Some(end) = closing_paren(&chars, i + 1) else {
                        return Err(InputError::at(
                            w.span_of(i, 2),
                            "'$(' without a matching ')'",
                        ));
                    };
                    let expr: String = chars[i + 2..end].iter().collect();
                    let v = match lexer::inner_span(&w.span, &w.text, i + 2, end - i - 2) {
                        Some(inner) => self.evaluate(&expr, Some(&inner))?,
                        None => self.evaluate(&expr, None).map_err(|e| e.or_at(&w.span))?,
                    };
                    out.push_str(&format_g20(v));
                    i = end + 1;
                }
                Some(c) if !c.is_whitespace() => {
                    let at = w.span_of(i, 2);
                    out.push_str(
                        &self
                            .variable_text(&c.to_string())
                            .map_err(|e| e.or_at(&at))?,
                    );
                    i += 2;
                }
                _ => {
                    out.push('$');
                    i += 1;
                }
            }
        }
        Ok(out)
    }

    /// One particle's value: `ATTR[ID]` (an atom value), `v_NAME[ID]` (an
    /// atom-style variable at particle ID), `c_ID[I]` (particle I's value of a
    /// compute with a per-particle vector and no global vector) or
    /// `c_ID[I][J]` (particle I's column J of a per-particle array), as LAMMPS
    /// reads them. None if `name` is none of these forms.
    fn one_particle_value(&self, name: &str) -> Option<std::result::Result<f64, String>> {
        let (base, rest) = name.split_once('[')?;
        let rest = rest.strip_suffix(']')?;
        let (id, col) = match rest.split_once("][") {
            Some((a, b)) => (a, Some(b)),
            None => (rest, None),
        };
        enum Source<'a> {
            Attr(&'a str),
            Var(&'a str),
            Compute(&'a dyn crate::compute::Compute, usize),
        }
        let source = if let Some(v) = base.strip_prefix("v_") {
            match self.variables.get(v) {
                Some(k) if k.per_particle() && col.is_none() => Source::Var(v),
                _ => return None,
            }
        } else if let Some(cid) = base.strip_prefix("c_") {
            let c = self.computes.iter().find(|c| c.header().id == cid)?;
            let col = match col {
                None => {
                    let i = id.parse::<usize>().ok()?;
                    // a global vector element wins, as the thermo keyword c_ID[I]
                    if c.vector(self, i, 0).is_some() || c.per_particle(self, 0).is_none() {
                        return None;
                    }
                    0
                }
                Some(j) => j.parse::<usize>().ok().filter(|&j| j > 0)?,
            };
            Source::Compute(c.as_ref(), col)
        } else if ATOM_VALUES.contains(&base) && col.is_none() {
            Source::Attr(base)
        } else {
            return None;
        };
        let Ok(id) = id.parse::<i64>() else {
            return Some(Err(format!(
                "'{name}': the particle ID in brackets must be an integer"
            )));
        };
        let p = &self.world.particles;
        let Some(i) = p.tag[..p.nlocal].iter().position(|&t| t == id) else {
            return Some(Err(format!("'{name}': there is no particle with ID {id}")));
        };
        let values = match source {
            Source::Var(v) => self.atom_values(v),
            Source::Attr(a) => atom_value_vector(self, a),
            Source::Compute(c, col) => c.per_particle(self, col).unwrap_or_else(|| {
                Err(format!(
                    "'{name}': compute {} has no per-particle column {col}",
                    c.header().id
                ))
            }),
        };
        Some(values.map(|v| v[i]))
    }
}

/// The index of the `)` that closes the `(` at `open`, if any.
fn closing_paren(chars: &[char], open: usize) -> Option<usize> {
    let mut depth = 0usize;
    for (k, &c) in chars.iter().enumerate().skip(open) {
        match c {
            '(' => depth += 1,
            ')' => {
                depth -= 1;
                if depth == 0 {
                    return Some(k);
                }
            }
            _ => {}
        }
    }
    None
}

/// A `$(formula)` value as LAMMPS substitutes it (`%.20g`).
fn format_g20(v: f64) -> String {
    crate::output::cformat::format_one("%.20g", crate::output::cformat::Arg::Float(v))
        .unwrap_or_else(|_| v.to_string())
}

/// Most atom-style evaluations nested in one another before it counts as a cycle.
const MAX_ATOM_NESTING: usize = 32;

/// The atom values formulas can name, as in LIGGGHTS 3.8.0 (`r` is the radius).
pub const ATOM_VALUES: &[&str] = &[
    "id", "mass", "type", "x", "y", "z", "vx", "vy", "vz", "fx", "fy", "fz", "omegax", "omegay",
    "omegaz", "tqx", "tqy", "tqz", "r", "density",
];

/// The error for an atom-style variable used where one number is needed.
fn atom_as_number(name: &str) -> String {
    format!(
        "variable {name} is atom-style (one value per particle) and cannot be used as a single number (thermo output, ${{{name}}}, $(...), equal-style formulas): use it in dump custom, compute reduce or fix adapt, or take one particle's value with v_{name}[ID]"
    )
}

/// The values of atom value `name` (one of [`ATOM_VALUES`]) for the owned particles.
fn atom_value_vector(sim: &Simulation, name: &str) -> std::result::Result<Vec<f64>, String> {
    crate::output::values::per_particle(sim, if name == "r" { "radius" } else { name })
}

/// A value an atom-style formula refers to: one number or one per particle.
enum Resolved {
    Global(f64),
    PerParticle(Vec<f64>),
}

/// Evaluates an atom-style formula for particle `i`; each name is resolved once
/// (on first use) and kept for the other particles.
struct AtomContext<'a> {
    sim: &'a Simulation,
    i: usize,
    cache: Vec<(String, Resolved)>,
}

impl AtomContext<'_> {
    fn lookup(
        &mut self,
        key: &str,
        resolve: impl FnOnce(&Simulation) -> std::result::Result<Resolved, String>,
    ) -> std::result::Result<f64, String> {
        let k = match self.cache.iter().position(|(n, _)| n == key) {
            Some(k) => k,
            None => {
                let r = resolve(self.sim)?;
                self.cache.push((key.to_string(), r));
                self.cache.len() - 1
            }
        };
        Ok(match &self.cache[k].1 {
            Resolved::Global(v) => *v,
            Resolved::PerParticle(v) => v[self.i],
        })
    }
}

/// What a name in an atom-style formula stands for.
fn resolve_atom_name(sim: &Simulation, name: &str) -> std::result::Result<Resolved, String> {
    use crate::output::values::{self, parse_reference};
    if ATOM_VALUES.contains(&name) {
        return atom_value_vector(sim, name).map(Resolved::PerParticle);
    }
    if let Some(v) = sim.one_particle_value(name) {
        return v.map(Resolved::Global);
    }
    let hint = match name {
        "radius" => Some("use r (the radius)"),
        "diameter" => Some("use 2*r"),
        _ if values::ATTRIBUTES.contains(&name) => {
            Some("define compute ID all property/atom with it and use c_ID")
        }
        _ => None,
    };
    if let Some(hint) = hint {
        return Err(format!(
            "'{name}' is not an atom value in formulas (LIGGGHTS has {}): {hint}",
            ATOM_VALUES.join(" ")
        ));
    }
    match parse_reference(name) {
        Some(Ok(r)) if r.kind == 'v' => {
            if r.index.is_some() {
                // v_NAME[ID] of an atom variable was handled above
                return Err(format!(
                    "{name}: only an atom-style variable can be indexed (by particle ID)"
                ));
            }
            match sim.variables.get(r.id) {
                Some(v) if v.per_particle() => sim.atom_values(r.id).map(Resolved::PerParticle),
                Some(_) => sim
                    .equal_value(r.id, 1)
                    .map(Resolved::Global)
                    .map_err(|e| e.message),
                None => Err(format!("undefined variable '{}' in {name}", r.id)),
            }
        }
        Some(Ok(_)) => match values::per_particle_reference(sim, name) {
            Some(v) => v.map(Resolved::PerParticle),
            None => sim.keyword_value(name, 1).map(Resolved::Global),
        },
        Some(Err(e)) => Err(e),
        None => sim.keyword_value(name, 1).map(Resolved::Global),
    }
}

impl ExprContext for AtomContext<'_> {
    fn value(&mut self, name: &str) -> std::result::Result<f64, String> {
        self.lookup(name, |sim| resolve_atom_name(sim, name))
    }
    fn group_function(&mut self, func: &str, args: &[&str]) -> std::result::Result<f64, String> {
        let key = format!("{func}({})", args.join(","));
        self.lookup(&key, |sim| {
            let w = &sim.world;
            let p = &w.particles;
            let group = |g: &str| {
                w.groups
                    .bit(g)
                    .ok_or_else(|| format!("unknown group '{g}' in {func}()"))
            };
            let region = |r: &str| {
                w.region(r)
                    .ok_or_else(|| format!("unknown region '{r}' in {func}()"))
            };
            let mask = |f: &dyn Fn(usize) -> bool| {
                Resolved::PerParticle((0..p.nlocal).map(|i| f64::from(u8::from(f(i)))).collect())
            };
            match (func, args) {
                ("gmask", [g]) => {
                    let g = group(g)?;
                    Ok(mask(&|i| p.mask[i] & g != 0))
                }
                ("rmask", [r]) => {
                    let r = region(r)?;
                    Ok(mask(&|i| r.contains(p.x[i])))
                }
                ("grmask", [g, r]) => {
                    let (g, r) = (group(g)?, region(r)?);
                    Ok(mask(&|i| p.mask[i] & g != 0 && r.contains(p.x[i])))
                }
                ("gmask" | "rmask" | "grmask", _) => Err(format!(
                    "{func}() takes {} argument(s), found {}",
                    if func == "grmask" { 2 } else { 1 },
                    args.len()
                )),
                _ => crate::output::thermo::group_function(sim, func, args).map(Resolved::Global),
            }
        })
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
        // one particle's value (`x[5]`, `v_a[5]`) is a number in any formula
        if let Some(v) = self.sim.one_particle_value(name) {
            return v;
        }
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

#[cfg(test)]
mod tests {
    use super::*;

    /// Three particles from a data file (radius 0.005, 0.004, 0.003).
    fn three() -> Simulation {
        let dir = std::env::temp_dir().join(format!(
            "granroast-atomvar-{}-{:?}",
            std::process::id(),
            std::thread::current().id()
        ));
        std::fs::create_dir_all(&dir).unwrap();
        let path = dir.join("three.data");
        std::fs::write(
            &path,
            "three\n\n3 atoms\n2 atom types\n\n0 1 xlo xhi\n0 1 ylo yhi\n0 1 zlo zhi\n\nAtoms\n\n\
             1 1 0.010 1000 0.1 0.2 0.3\n2 2 0.008 2000 0.4 0.5 0.6\n3 1 0.006 3000 0.7 0.8 0.9\n",
        )
        .unwrap();
        let mut s = Simulation::new(1, crate::output::Log::capture());
        s.command(&format!(
            "atom_style granular\nunits si\nboundary f f f\nread_data {}",
            path.display()
        ))
        .unwrap();
        s
    }

    #[test]
    fn atom_values_per_particle_and_global_parts() {
        let mut s = three();
        s.command("variable n equal 2\nvariable a atom x+10*type+v_n*r+atoms\nvariable b atom v_a-atoms+x[3]")
            .unwrap();
        let a = s.atom_values("a").unwrap();
        let want = [
            0.1 + 10.0 + 0.01 + 3.0,
            0.4 + 20.0 + 0.008 + 3.0,
            0.7 + 10.0 + 0.006 + 3.0,
        ];
        for (g, w) in a.iter().zip(want) {
            assert!((g - w).abs() < 1e-12, "{a:?}");
        }
        let b = s.atom_values("b").unwrap();
        for (g, w) in b.iter().zip(want) {
            assert!((g - (w - 3.0 + 0.7)).abs() < 1e-12, "{b:?}");
        }
        // an equal-style variable given per particle: the same value for all
        assert_eq!(s.variable_per_particle("n").unwrap(), vec![2.0; 3]);
        assert_eq!(s.variable_per_particle("a").unwrap(), a);
        // one particle's value in an equal-style formula
        assert!((s.evaluate("v_a[2]+density[3]", None).unwrap() - (want[1] + 3000.0)).abs() < 1e-9);
    }

    #[test]
    fn atom_variables_are_not_numbers() {
        let mut s = three();
        s.command("variable a atom mass").unwrap();
        for e in [
            s.variable_text("a").unwrap_err().message,
            s.equal_value("a", 0).unwrap_err().message,
            s.evaluate("v_a+1", None).unwrap_err().message,
        ] {
            assert!(e.contains("variable a is atom-style"), "{e}");
        }
        assert!(s
            .atom_values("n")
            .unwrap_err()
            .contains("undefined variable 'n'"));
        s.command("variable e equal 1\nvariable t string x")
            .unwrap();
        assert!(s
            .atom_values("e")
            .unwrap_err()
            .contains("equal-style, not atom-style"));
        let e = s.variable_per_particle("t").unwrap_err();
        assert!(e.contains("string-style"), "{e}");
        s.command("variable c atom v_c").unwrap();
        assert!(s.atom_values("c").unwrap_err().starts_with(CYCLE));
        s.command("variable z atom 1/(id-2)").unwrap();
        let e = s.atom_values("z").unwrap_err();
        assert!(
            e.contains("Divide by 0") && e.contains("particle ID 2"),
            "{e}"
        );
    }
}
