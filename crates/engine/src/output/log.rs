//! Where text goes: the screen (stdout), the log file, or both.
//!
//! Writing never panics and never drops text without saying so. The first
//! write that fails is kept, the destination that failed takes no more text,
//! and [`Log::check`] reports it: the run checks after the output of every
//! step and the interpreter after every command, so the script stops at the
//! step or command where the write failed. Two kinds of failure:
//!
//! - **Standard output closed by its reader** (a broken pipe, as in
//!   `granroast -in in.x | head -3`). This is no error of the run, but nobody
//!   reads the screen any more: granroast stops as a Unix program killed by
//!   `SIGPIPE` does, quietly, at the next check. The command-line program
//!   writes where it stopped to the log file and exits with status 141 (what
//!   a shell shows for `SIGPIPE`); see [`SCREEN_CLOSED`] and
//!   [`Log::stopped_by_closed_screen`].
//! - **Any other failed write** to standard output or to the log file (a full
//!   disk, `/dev/full`): an error naming the destination and the system's
//!   reason, e.g. `cannot write log file log.x: No space left on device`.
//!   A write error outranks a closed screen.
//!
//! The log file is buffered: its errors show at the write that spills the
//! buffer or at [`Log::flush`] (the end of each run, the `log` command, the
//! end of the script). Standard output is line-buffered by Rust, so a screen
//! error shows at the line that failed.

use std::fs::File;
use std::io::{BufWriter, ErrorKind, Write};

/// The message of the stop when the reader of standard output went away.
pub const SCREEN_CLOSED: &str = "standard output was closed (broken pipe)";

/// The screen and log destinations.
pub struct Log {
    /// Print to stdout.
    pub screen: bool,
    /// The log file, if any.
    file: Option<LogFile>,
    /// Text written so far when neither screen nor file takes it (tests read this).
    pub captured: Option<String>,
    /// The first write that failed (a write error replaces a closed screen).
    failure: Option<Failure>,
}

/// An open log file.
struct LogFile {
    /// The name as given (for messages).
    path: String,
    /// The file name's word in the `log` command that opened it (none for `-log`).
    at: Option<crate::error::Span>,
    out: BufWriter<File>,
}

/// Why text could not be written.
#[derive(Clone, Debug)]
enum Failure {
    /// The reader of standard output went away (broken pipe).
    ScreenClosed,
    /// A write failed: the message names the destination and the system's reason.
    Write(String),
}

impl Log {
    /// Screen only.
    pub fn screen_only() -> Self {
        Log {
            screen: true,
            file: None,
            captured: None,
            failure: None,
        }
    }

    /// Nothing written anywhere (for measurements).
    pub fn silent() -> Self {
        Log {
            screen: false,
            file: None,
            captured: None,
            failure: None,
        }
    }

    /// Nothing printed; everything kept in `captured` (for tests).
    pub fn capture() -> Self {
        Log {
            screen: false,
            file: None,
            captured: Some(String::new()),
            failure: None,
        }
    }

    /// Open (or with `append`, extend) a log file in place of the current one
    /// (close that first with [`Log::close_file`] to hear of its errors).
    pub fn open_file(&mut self, path: &str, append: bool) -> std::io::Result<()> {
        let f = std::fs::OpenOptions::new()
            .create(true)
            .write(true)
            .append(append)
            .truncate(!append)
            .open(path)?;
        self.file = Some(LogFile {
            path: path.to_string(),
            at: None,
            out: BufWriter::new(f),
        });
        Ok(())
    }

    /// Write what is buffered of the log file and close it; Err if a write to
    /// the screen or the log has failed (see [`Log::check`]).
    pub fn close_file(&mut self) -> std::result::Result<(), String> {
        self.flush()?;
        self.file = None;
        Ok(())
    }

    /// The name of the open log file, as given.
    pub fn file_path(&self) -> Option<&str> {
        self.file.as_ref().map(|f| f.path.as_str())
    }

    /// Where the script named the open log file (the `log` command's file name).
    pub fn file_at(&self) -> Option<&crate::error::Span> {
        self.file.as_ref().and_then(|f| f.at.as_ref())
    }

    /// Record where the script named the open log file (see [`Log::file_at`]).
    pub fn set_file_at(&mut self, at: crate::error::Span) {
        if let Some(f) = self.file.as_mut() {
            f.at = Some(at);
        }
    }

    /// Whether a log file is open.
    pub fn has_file(&self) -> bool {
        self.file.is_some()
    }

    /// Write a line to the screen and the log.
    pub fn line(&mut self, text: &str) {
        self.screen_line(text);
        self.log_only(text);
    }

    /// Write a line to the screen only (if the screen is on).
    pub fn screen_line(&mut self, text: &str) {
        if !self.screen {
            return;
        }
        if let Err(e) = writeln!(std::io::stdout().lock(), "{text}") {
            self.screen_failed(e);
        }
    }

    /// Write a line to the log file only.
    pub fn log_only(&mut self, text: &str) {
        if let Some(f) = self.file.as_mut() {
            if let Err(e) = writeln!(f.out, "{text}") {
                self.file_failed(e);
            }
        }
        if let Some(c) = self.captured.as_mut() {
            c.push_str(text);
            c.push('\n');
        }
    }

    /// A warning, on screen and in the log.
    pub fn warn(&mut self, text: &str) {
        self.line(&format!("WARNING: {text}"));
    }

    /// Flush the log file and the screen; Err if a write to either has failed
    /// (now or before, see [`Log::check`]).
    pub fn flush(&mut self) -> std::result::Result<(), String> {
        if let Some(f) = self.file.as_mut() {
            if let Err(e) = f.out.flush() {
                self.file_failed(e);
            }
        }
        if self.screen {
            if let Err(e) = std::io::stdout().flush() {
                self.screen_failed(e);
            }
        }
        self.check()
    }

    /// Err with the message of the first failed write, if one failed: the
    /// system's error for a write error, [`SCREEN_CLOSED`] for a closed screen.
    pub fn check(&self) -> std::result::Result<(), String> {
        match &self.failure {
            None => Ok(()),
            Some(Failure::ScreenClosed) => Err(SCREEN_CLOSED.to_string()),
            Some(Failure::Write(msg)) => Err(msg.clone()),
        }
    }

    /// Whether the reader of standard output went away (and no write failed).
    pub fn screen_closed(&self) -> bool {
        matches!(self.failure, Some(Failure::ScreenClosed))
    }

    /// Whether the error `e` is the stop that [`Log::check`] asked for because
    /// the reader of standard output went away, not an error of the run.
    pub fn stopped_by_closed_screen(&self, e: &crate::InputError) -> bool {
        self.screen_closed() && e.message.ends_with(SCREEN_CLOSED)
    }

    /// Standard output failed: no more text goes there.
    fn screen_failed(&mut self, e: std::io::Error) {
        self.screen = false;
        self.fail(if e.kind() == ErrorKind::BrokenPipe {
            Failure::ScreenClosed
        } else {
            Failure::Write(format!("cannot write to standard output: {e}"))
        });
    }

    /// The log file failed: it is dropped without trying its buffer again.
    fn file_failed(&mut self, e: std::io::Error) {
        if let Some(f) = self.file.take() {
            let (_file, _unwritten) = f.out.into_parts();
            self.fail(Failure::Write(format!(
                "cannot write log file {}: {e}",
                f.path
            )));
        }
    }

    /// Keep the first failure; a write error replaces a closed screen.
    fn fail(&mut self, failure: Failure) {
        if !matches!(self.failure, Some(Failure::Write(_))) {
            self.failure = Some(failure);
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[cfg(target_os = "linux")]
    #[test]
    fn a_failed_log_file_is_reported_once_and_dropped() {
        let mut log = Log::capture();
        log.open_file("/dev/full", false).expect("open /dev/full");
        log.line("some text");
        let msg = log.flush().expect_err("/dev/full takes nothing");
        assert!(
            msg.starts_with("cannot write log file /dev/full: "),
            "{msg}"
        );
        assert!(!log.has_file());
        // the text still reaches the other destinations, the error stays
        log.line("more");
        assert_eq!(log.captured.as_deref(), Some("some text\nmore\n"));
        assert_eq!(log.check(), Err(msg));
    }

    #[test]
    fn a_write_error_outranks_a_closed_screen() {
        let mut log = Log::capture();
        log.fail(Failure::ScreenClosed);
        assert!(log.screen_closed());
        assert_eq!(log.check(), Err(SCREEN_CLOSED.to_string()));
        log.fail(Failure::Write("cannot write log file x: full".into()));
        log.fail(Failure::ScreenClosed);
        assert!(!log.screen_closed());
        assert_eq!(log.check(), Err("cannot write log file x: full".into()));
    }
}
