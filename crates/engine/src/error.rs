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
            Some(s) => {
                writeln!(
                    f,
                    "ERROR: {}:{}:{}: {}",
                    s.file, s.line, s.col, self.message
                )?;
                writeln!(f, "  {}", s.text)?;
                let pad: String = s
                    .text
                    .chars()
                    .take(s.col.saturating_sub(1))
                    .map(|c| if c == '\t' { '\t' } else { ' ' })
                    .collect();
                write!(f, "  {}{}", pad, "^".repeat(s.len.max(1)))
            }
        }
    }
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
}
