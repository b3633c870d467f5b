//! The argument cursor every command and style uses to read its words.
//!
//! A command gets an [`Args`] positioned after its name. Each read names what
//! it expects, so a missing or malformed word produces
//! `ERROR: file:line:col: expected <what>, found '<word>'` pointing at the word
//! (or at the end of the line when the word is missing). [`Args::finish`]
//! rejects words left over, so no argument is ever silently ignored.
//!
//! [`Seen`] keeps the keywords a command's keyword loop has read, so that a
//! keyword given twice, whose last value overrides the first (as LIGGGHTS takes
//! it, silently), gets a located warning at the second one.

use super::lexer::{Line, Word};
use crate::error::{located, InputError, Result, Span};

/// Reads the words of one command line, left to right.
#[derive(Clone)]
pub struct Args<'a> {
    line: &'a Line,
    pos: usize,
}

impl<'a> Args<'a> {
    /// A cursor over `line`, starting at word `pos` (0 is the command name).
    pub fn new(line: &'a Line, pos: usize) -> Self {
        Args { line, pos }
    }

    /// The line being read.
    pub fn line(&self) -> &'a Line {
        self.line
    }

    /// Index of the next word.
    pub fn position(&self) -> usize {
        self.pos
    }

    /// Words not read yet.
    pub fn remaining(&self) -> usize {
        self.line.words.len().saturating_sub(self.pos)
    }

    /// True when every word has been read.
    pub fn is_done(&self) -> bool {
        self.remaining() == 0
    }

    /// The next word without consuming it.
    pub fn peek(&self) -> Option<&'a Word> {
        self.line.words.get(self.pos)
    }

    /// The next word's text without consuming it.
    pub fn peek_str(&self) -> Option<&'a str> {
        self.peek().map(|w| w.text.as_str())
    }

    /// The word just read (for errors about a value after it was parsed).
    pub fn last(&self) -> &'a Word {
        let i = self
            .pos
            .saturating_sub(1)
            .min(self.line.words.len().saturating_sub(1));
        &self.line.words[i]
    }

    /// Span just past the last word: where a missing word would have been.
    pub fn end_span(&self) -> Span {
        match self.line.words.last() {
            Some(w) => {
                let mut s = w.span.clone();
                s.col += s.len + 1;
                s.len = 1;
                s
            }
            None => self.line.raw.whole(),
        }
    }

    /// An error at the word just read.
    pub fn error_last(&self, msg: impl Into<String>) -> InputError {
        InputError::at(self.last().span.clone(), msg)
    }

    /// An error at the next word (or the end of the line).
    pub fn error_next(&self, msg: impl Into<String>) -> InputError {
        match self.peek() {
            Some(w) => InputError::at(w.span.clone(), msg),
            None => InputError::at(self.end_span(), msg),
        }
    }

    /// The next word; `what` says what was expected if it is missing.
    pub fn word(&mut self, what: &str) -> Result<&'a Word> {
        match self.line.words.get(self.pos) {
            Some(w) => {
                self.pos += 1;
                Ok(w)
            }
            None => Err(InputError::at(
                self.end_span(),
                format!("missing argument: expected {what}"),
            )),
        }
    }

    /// The next word's text.
    pub fn str(&mut self, what: &str) -> Result<&'a str> {
        Ok(self.word(what)?.text.as_str())
    }

    /// Consume the next word if it equals `s`.
    pub fn eat(&mut self, s: &str) -> bool {
        if self.peek_str() == Some(s) {
            self.pos += 1;
            true
        } else {
            false
        }
    }

    /// The next word, which must be one of `choices`.
    pub fn choice(&mut self, what: &str, choices: &[&str]) -> Result<&'a str> {
        let w = self.word(&format!("{what} ({})", choices.join(", ")))?;
        if choices.contains(&w.text.as_str()) {
            Ok(w.text.as_str())
        } else {
            Err(InputError::at(
                w.span.clone(),
                format!(
                    "unknown {what} '{}': expected one of {}",
                    w.text,
                    choices.join(", ")
                ),
            ))
        }
    }

    /// `yes` or `no` (also `on`/`off`).
    pub fn yes_no(&mut self, what: &str) -> Result<bool> {
        let w = self.word(&format!("{what} (yes or no)"))?;
        match w.text.as_str() {
            "yes" | "on" => Ok(true),
            "no" | "off" => Ok(false),
            _ => Err(InputError::at(
                w.span.clone(),
                format!("expected yes or no for {what}, found '{}'", w.text),
            )),
        }
    }

    /// A floating-point number.
    pub fn f64(&mut self, what: &str) -> Result<f64> {
        let w = self.word(&format!("{what} (a number)"))?;
        parse_f64(w, what)
    }

    /// A floating-point number that must satisfy `ok`; `rule` describes the range.
    pub fn f64_where(&mut self, what: &str, rule: &str, ok: impl Fn(f64) -> bool) -> Result<f64> {
        let v = self.f64(what)?;
        if ok(v) {
            Ok(v)
        } else {
            Err(self.error_last(format!("{what} must be {rule}, found {v}")))
        }
    }

    /// A signed integer.
    pub fn i64(&mut self, what: &str) -> Result<i64> {
        let w = self.word(&format!("{what} (an integer)"))?;
        parse_i64(w, what)
    }

    /// A non-negative integer.
    pub fn usize(&mut self, what: &str) -> Result<usize> {
        let v = self.i64(what)?;
        usize::try_from(v)
            .map_err(|_| self.error_last(format!("{what} must not be negative, found {v}")))
    }

    /// A positive integer.
    pub fn positive(&mut self, what: &str) -> Result<usize> {
        let v = self.usize(what)?;
        if v == 0 {
            return Err(self.error_last(format!("{what} must be positive, found 0")));
        }
        Ok(v)
    }

    /// Fail if words are left: nothing is ever silently ignored.
    pub fn finish(&self) -> Result<()> {
        match self.peek() {
            None => Ok(()),
            Some(w) => Err(InputError::at(
                w.span.clone(),
                format!("unexpected extra argument '{}'", w.text),
            )),
        }
    }
}

/// The keywords one command has given so far, to warn when one comes again.
///
/// LIGGGHTS reads most keyword loops one keyword at a time, so a keyword given twice keeps
/// its last value and the first is silently lost; granroast does the same and says so. A
/// loop notes each keyword once its value is read:
///
/// ```text
/// let mut seen = Seen::new();
/// while !args.is_done() {
///     let at = args.position();
///     match args.choice("keyword", &["norm", "lost"])? { ... }
///     seen.given(args, at);
/// }
/// for text in seen.take_warnings() { sim.log.warn(&text) }   // or w.warnings.push(text)
/// ```
///
/// and a repeat gives, under the second keyword,
/// `in.x:17:53: norm is given twice (first at column 25); the last value, no, is used, as in
/// LIGGGHTS`. Keywords that accumulate (several `set_property` pairs, thermo columns) are
/// not noted. Where LIGGGHTS keeps another value (heat/gran keeps its first
/// `initial_temperature`), the loop uses [`Seen::repeat`] and [`Seen::warn`] with its own
/// message; check what LIGGGHTS does before noting a keyword.
#[derive(Debug, Default)]
pub struct Seen {
    /// Each key given so far, with the span of its first keyword and its count.
    given: Vec<(String, Span, usize)>,
    /// The warnings, in the order of the line's words.
    warnings: Vec<String>,
}

impl Seen {
    /// No keyword given yet.
    pub fn new() -> Self {
        Seen::default()
    }

    /// Note the keyword at word `at` of `args`'s line, its value being the words after it
    /// that `args` has read since; warn if it was given before.
    pub fn given(&mut self, args: &Args, at: usize) {
        self.given_words(args, at, 1);
    }

    /// [`Seen::given`] for a key of `n` words from word `at` (`format 2`, `property/atom
    /// Temp`): the carets underline all of them, the value is the words after them.
    pub fn given_words(&mut self, args: &Args, at: usize, n: usize) {
        self.given_words_as(args, at, n, None);
    }

    /// [`Seen::given_words`] under the name `key` when given, for keywords with aliases
    /// (`set`'s `property/atom` and `property/peratom`): the carets and the value as there.
    pub fn given_words_as(&mut self, args: &Args, at: usize, n: usize, key: Option<&str>) {
        let words = &args.line().words;
        let Some(first) = words.get(at) else {
            return;
        };
        let last_key = (at + n.max(1)).min(words.len()) - 1;
        let keys: Vec<&str> = words[at..=last_key]
            .iter()
            .map(|w| w.text.as_str())
            .collect();
        let mut span = first.span.clone();
        let end = &words[last_key].span;
        if end.line == span.line && end.col >= span.col {
            span.len = end.col + end.len - span.col;
        }
        let value = Self::value(args, last_key + 1);
        let key = key.map_or_else(|| keys.join(" "), str::to_string);
        self.note(&key, span, &value);
    }

    /// [`Seen::given`] under the name `key` rather than the keyword's text, for keywords
    /// that set the same thing (`print`'s `file` and `append`).
    pub fn given_as(&mut self, args: &Args, at: usize, key: &str) {
        if let Some(w) = args.line().words.get(at) {
            let value = Self::value(args, at + 1);
            self.note(key, w.span.clone(), &value);
        }
    }

    /// Record `key` at `span`; if it was given before, the first occurrence's span and how
    /// many times it has been given now (2 for the second). For a caller with its own
    /// rule and message (see [`Seen::warn`]).
    pub fn repeat(&mut self, key: &str, span: &Span) -> Option<(Span, usize)> {
        match self.given.iter_mut().find(|(k, _, _)| k == key) {
            Some((_, first, count)) => {
                *count += 1;
                Some((first.clone(), *count))
            }
            None => {
                self.given.push((key.to_string(), span.clone(), 1));
                None
            }
        }
    }

    /// A warning of the caller's own, `message` located at `span`.
    pub fn warn(&mut self, span: &Span, message: &str) {
        self.warnings.push(located(span, message));
    }

    /// Whether `key` has been given.
    pub fn contains(&self, key: &str) -> bool {
        self.first(key).is_some()
    }

    /// Where `key` was first given.
    pub fn first(&self, key: &str) -> Option<&Span> {
        self.given
            .iter()
            .find(|(k, _, _)| k == key)
            .map(|(_, s, _)| s)
    }

    /// The warnings so far (each the located text for the log's `warn` or a fix's
    /// `w.warnings`), leaving none.
    pub fn take_warnings(&mut self) -> Vec<String> {
        std::mem::take(&mut self.warnings)
    }

    /// `key` given at `span` with the value `value`: the standard warning on a repeat.
    fn note(&mut self, key: &str, span: Span, value: &str) {
        if let Some((first, count)) = self.repeat(key, &span) {
            let msg = format!(
                "{key} is given {} (first at column {}); the last value{}, is used, as in LIGGGHTS",
                times(count),
                first.col,
                if value.is_empty() {
                    String::new()
                } else {
                    format!(", {value}")
                }
            );
            self.warn(&span, &msg);
        }
    }

    /// The words from `from` up to the cursor, as written (after substitution).
    fn value(args: &Args, from: usize) -> String {
        let words = &args.line().words;
        let to = args.position().min(words.len());
        words
            .get(from..to)
            .unwrap_or_default()
            .iter()
            .map(|w| w.text.as_str())
            .collect::<Vec<_>>()
            .join(" ")
    }
}

/// `twice`, `3 times`, ...
pub fn times(count: usize) -> String {
    if count == 2 {
        "twice".to_string()
    } else {
        format!("{count} times")
    }
}

/// Parse a word as a number, LAMMPS style (`1e-3`, `.5`, `-2`, `INF` is not a number here).
pub fn parse_f64(w: &Word, what: &str) -> Result<f64> {
    let t = w.text.as_str();
    let ok_chars = !t.is_empty()
        && t.chars()
            .all(|c| c.is_ascii_digit() || matches!(c, '.' | 'e' | 'E' | '+' | '-'));
    match t.parse::<f64>() {
        Ok(v) if ok_chars && v.is_finite() => Ok(v),
        _ => Err(InputError::at(
            w.span.clone(),
            format!("expected a number for {what}, found '{t}'"),
        )),
    }
}

/// Parse a word as an integer.
pub fn parse_i64(w: &Word, what: &str) -> Result<i64> {
    w.text.parse::<i64>().map_err(|e| {
        use std::num::IntErrorKind;
        let t = &w.text;
        let msg = match e.kind() {
            IntErrorKind::PosOverflow | IntErrorKind::NegOverflow => format!(
                "{what} {t} is too large: an integer here must lie between {} and {}",
                i64::MIN,
                i64::MAX
            ),
            // `1e6`, `100.0`: a whole number written as a real one
            _ if t.parse::<f64>().is_ok_and(|v| v.is_finite() && v.fract() == 0.0) => format!(
                "expected an integer for {what}, found '{t}' (write it without a decimal point or exponent)"
            ),
            _ => format!("expected an integer for {what}, found '{t}'"),
        };
        InputError::at(w.span.clone(), msg)
    })
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::script::lexer::{logical_lines, parse_line, Substitution};

    fn line(src: &str) -> Line {
        let raw = logical_lines("in.t", src);
        let mut s = |_r: Substitution<'_>| -> Result<String> { Ok(String::new()) };
        parse_line(&raw[0], &mut s).unwrap()
    }

    #[test]
    fn reads_and_reports() {
        let l = line("timestep 1e-5 extra");
        let mut a = Args::new(&l, 1);
        assert_eq!(a.f64("timestep").unwrap(), 1e-5);
        let e = a.finish().unwrap_err();
        assert_eq!(e.span.unwrap().col, 15);
        let l = line("timestep abc");
        let e = Args::new(&l, 1).f64("timestep").unwrap_err();
        assert!(e.message.contains("'abc'"));
        let l = line("timestep");
        let e = Args::new(&l, 1).f64("timestep").unwrap_err();
        assert!(e.message.contains("missing argument"));
        assert_eq!(e.span.unwrap().col, 10);
    }

    #[test]
    fn choice_lists_options() {
        let l = line("units lj");
        let e = Args::new(&l, 1)
            .choice("unit style", &["si", "cgs"])
            .unwrap_err();
        assert!(e.message.contains("si, cgs"));
    }

    /// Read `src` as `cmd k v k v ...` (every keyword one value) through a `Seen`.
    fn warnings_of(src: &str) -> Vec<String> {
        let l = line(src);
        let mut a = Args::new(&l, 1);
        let mut seen = Seen::new();
        while !a.is_done() {
            let at = a.position();
            a.word("keyword").unwrap();
            a.word("value").unwrap();
            seen.given(&a, at);
        }
        seen.take_warnings()
    }

    #[test]
    fn a_keyword_given_twice_warns_at_the_second() {
        let w = warnings_of("cmd norm yes lost warn norm no");
        assert_eq!(
            w,
            ["in.t:1:24: norm is given twice (first at column 5); the last value, no, is used, as in LIGGGHTS\n  cmd norm yes lost warn norm no\n                         ^^^^"]
        );
        assert!(warnings_of("cmd norm yes lost warn").is_empty());
        let w = warnings_of("cmd a 1 a 2 a 3");
        assert_eq!(w.len(), 2);
        assert!(w[1].contains("a is given 3 times (first at column 5); the last value, 3,"));
    }

    #[test]
    fn a_key_of_two_words_underlines_both() {
        let l = line("thermo_modify format 2 %g format 3 %g format 2 %f");
        let mut a = Args::new(&l, 1);
        let mut seen = Seen::new();
        while !a.is_done() {
            let at = a.position();
            for what in ["format", "column", "string"] {
                a.word(what).unwrap();
            }
            seen.given_words(&a, at, 2);
        }
        let w = seen.take_warnings();
        assert_eq!(w.len(), 1, "{w:?}");
        assert!(w[0].starts_with(
            "in.t:1:39: format 2 is given twice (first at column 15); the last value, %f, is used"
        ));
        assert!(w[0].ends_with(&format!("\n  {}^^^^^^^^", " ".repeat(38))));
    }
}
