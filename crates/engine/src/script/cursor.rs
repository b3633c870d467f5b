//! The argument cursor every command and style uses to read its words.
//!
//! A command gets an [`Args`] positioned after its name. Each read names what
//! it expects, so a missing or malformed word produces
//! `ERROR: file:line:col: expected <what>, found '<word>'` pointing at the word
//! (or at the end of the line when the word is missing). [`Args::finish`]
//! rejects words left over, so no argument is ever silently ignored.

use super::lexer::{Line, Word};
use crate::error::{InputError, Result, Span};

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
}
