//! Where text goes: the screen (stdout), the log file, or both.

use std::fs::File;
use std::io::{BufWriter, Write};

/// The screen and log destinations.
pub struct Log {
    /// Print to stdout.
    pub screen: bool,
    /// The log file, if any.
    pub file: Option<BufWriter<File>>,
    /// Text written so far when neither screen nor file takes it (tests read this).
    pub captured: Option<String>,
}

impl Log {
    /// Screen only.
    pub fn screen_only() -> Self {
        Log {
            screen: true,
            file: None,
            captured: None,
        }
    }

    /// Nothing printed; everything kept in `captured` (for tests).
    pub fn capture() -> Self {
        Log {
            screen: false,
            file: None,
            captured: Some(String::new()),
        }
    }

    /// Open (or with `append`, extend) a log file.
    pub fn open_file(&mut self, path: &str, append: bool) -> std::io::Result<()> {
        let f = std::fs::OpenOptions::new()
            .create(true)
            .write(true)
            .append(append)
            .truncate(!append)
            .open(path)?;
        self.file = Some(BufWriter::new(f));
        Ok(())
    }

    /// Write a line to the screen and the log.
    pub fn line(&mut self, text: &str) {
        if self.screen {
            println!("{text}");
        }
        self.log_only(text);
    }

    /// Write a line to the log file only.
    pub fn log_only(&mut self, text: &str) {
        if let Some(f) = self.file.as_mut() {
            let _ = writeln!(f, "{text}");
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

    /// Flush the log file.
    pub fn flush(&mut self) {
        if let Some(f) = self.file.as_mut() {
            let _ = f.flush();
        }
        let _ = std::io::stdout().flush();
    }
}
