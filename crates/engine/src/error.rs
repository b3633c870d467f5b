//! Errors that reach the user.
//!
//! Every problem with an input script becomes an [`InputError`]: a message plus,
//! where known, the [`Span`] of the offending word. It prints as
//!
//! ```text
//! ERROR: in.file:LINE:COL: what is wrong and what was expected
//!   the line as written
//!        ^^^^
//! ```
//!
//! The library never exits and never panics on user input; the command-line
//! program prints the error and exits with status 1.
//!
//! A warning about a script word is shown the same way without `ERROR: `
//! ([`located`]): the log adds `WARNING: ` in front. The caret line is padded
//! by display width (wide CJK characters take two columns, combining marks
//! none; tabs stay tabs), so the carets sit under the word in a terminal.

use std::fmt;
use std::sync::Arc;

/// Where a word sits in an input script: file, 1-based line and column, and
/// the length of the word (for the caret line).
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct Span {
    /// Script file name as the user gave it (or `<stdin>`).
    pub file: Arc<str>,
    /// 1-based line number (the first physical line of a `&`-continued line).
    pub line: usize,
    /// 1-based column of the first character of the word.
    pub col: usize,
    /// Number of characters to underline (at least 1).
    pub len: usize,
    /// The logical line as written, continuation lines joined by a space.
    pub text: Arc<str>,
}

impl Span {
    /// `file:line`, for messages that point at another line than their own.
    pub fn place(&self) -> String {
        format!("{}:{}", self.file, self.line)
    }
}

/// An error in the user's input, with its location when one is known.
#[derive(Clone, Debug, PartialEq, Eq, thiserror::Error)]
pub struct InputError {
    /// Location of the offending word, if the error belongs to a script word.
    pub span: Option<Span>,
    /// What is wrong and what was expected.
    pub message: String,
}

/// Result type used throughout the engine.
pub type Result<T, E = InputError> = std::result::Result<T, E>;

impl InputError {
    /// An error with no script location (e.g. a command-line problem).
    pub fn new(message: impl Into<String>) -> Self {
        InputError {
            span: None,
            message: message.into(),
        }
    }

    /// An error located at `span`.
    pub fn at(span: Span, message: impl Into<String>) -> Self {
        InputError {
            span: Some(span),
            message: message.into(),
        }
    }

    /// Attach a location if the error does not have one yet.
    pub fn or_at(mut self, span: &Span) -> Self {
        if self.span.is_none() {
            self.span = Some(span.clone());
        }
        self
    }
}

impl fmt::Display for InputError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match &self.span {
            None => write!(f, "ERROR: {}", self.message),
            Some(s) => write!(f, "ERROR: {}", located(s, &self.message)),
        }
    }
}

/// `message` located at `span`, in three lines: `FILE:LINE:COL: message`, the line as
/// written (indented by two spaces) and carets under the word. An [`InputError`] prints as
/// `ERROR: ` and this; a warning about a word is this text, given to the log's `warn`
/// (which puts `WARNING: ` in front).
pub fn located(span: &Span, message: &str) -> String {
    format!(
        "{}:{}:{}: {message}\n  {}\n  {}",
        span.file,
        span.line,
        span.col,
        span.text,
        caret_line(span)
    )
}

/// The carets under the word of `span`, after the padding that brings them under it: one
/// space per display column of the text before the word (two for a wide character, none for a
/// combining mark), a tab for a tab, and one caret per display column of the word (at least
/// one; a column past the end of the text counts one).
fn caret_line(span: &Span) -> String {
    use unicode_width::UnicodeWidthChar;
    let before = span.col.saturating_sub(1);
    let mut line = String::new();
    for c in span.text.chars().take(before) {
        if c == '\t' {
            line.push('\t');
        } else {
            line.extend(std::iter::repeat_n(' ', c.width().unwrap_or(0)));
        }
    }
    // a column past the end of the text (a word missing there) counts one
    let mut width = span.len;
    for c in span.text.chars().skip(before).take(span.len) {
        width = width - 1 + if c == '\t' { 1 } else { c.width().unwrap_or(0) };
    }
    line.extend(std::iter::repeat_n('^', width.max(1)));
    line
}

impl From<std::io::Error> for InputError {
    fn from(e: std::io::Error) -> Self {
        InputError::new(e.to_string())
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn caret_under_word() {
        let span = Span {
            file: "in.x".into(),
            line: 3,
            col: 7,
            len: 4,
            text: "units lj".into(),
        };
        let e = InputError::at(span, "bad");
        let s = e.to_string();
        assert!(s.starts_with("ERROR: in.x:3:7: bad\n"));
        assert!(s.ends_with("\n        ^^^^"));
    }

    fn span(text: &str, col: usize, len: usize) -> Span {
        Span {
            file: "in.x".into(),
            line: 17,
            col,
            len,
            text: text.into(),
        }
    }

    /// The caret line of `located` (its last line).
    fn carets(text: &str, col: usize, len: usize) -> String {
        let s = located(&span(text, col, len), "m");
        s.rsplit('\n').next().unwrap().to_string()
    }

    #[test]
    fn located_is_the_error_without_its_prefix() {
        let s = span("fix h all heat/gran", 11, 9);
        let text = located(&s, "what is wrong");
        assert_eq!(
            text,
            "in.x:17:11: what is wrong\n  fix h all heat/gran\n            ^^^^^^^^^"
        );
        assert_eq!(
            InputError::at(s, "what is wrong").to_string(),
            format!("ERROR: {text}")
        );
    }

    #[test]
    fn carets_sit_under_the_word_after_wide_characters() {
        let pad = |n: usize| " ".repeat(2 + n);
        // `print "温度" screen no`: the two CJK characters take two columns each
        assert_eq!(
            carets("print \"温度\" screen no", 12, 6),
            pad(13) + "^^^^^^"
        );
        // a wide word gets two carets per character
        assert_eq!(carets("region 温度 block", 8, 2), pad(7) + "^^^^");
        // a combining mark takes no column: e and U+0301 show as one é
        assert_eq!(carets("print \"e\u{301}\" xx", 12, 2), pad(10) + "^^");
        // a missing word just past the end of the line gets one caret
        assert_eq!(carets("温度", 4, 1), pad(4) + "^");
        // tabs stay tabs
        assert_eq!(carets("温\t\tlj", 4, 2), pad(2) + "\t\t^^");
    }
}
