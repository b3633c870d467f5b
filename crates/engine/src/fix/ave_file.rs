//! The output file of fix ave/spatial and ave/histo (and ave/spatial's `std` file): created
//! or emptied with its header lines once the simulation has claimed the name
//! ([`Fix::checks_passed`](super::Fix::checks_passed)), then one section per output; with
//! `overwrite` each section replaces the one before it, after the header.

use super::FixHeader;
use crate::error::{InputError, Result};
use crate::script::Word;
use std::io::{Seek, SeekFrom, Write};

/// One output file of a fix.
pub struct AveFile {
    /// The name as written on the fix's line.
    pub name: Word,
    /// Open once the name is claimed.
    handle: Option<std::fs::File>,
    /// Where the header ends (`overwrite` writes from there).
    header_end: u64,
}

impl AveFile {
    /// The file `name`, not open yet.
    pub fn new(name: &Word) -> Self {
        AveFile {
            name: name.clone(),
            handle: None,
            header_end: 0,
        }
    }

    /// Create (or empty) the file and write `header`.
    pub fn open(&mut self, fix: &FixHeader, header: &str) -> Result<()> {
        let mut h =
            std::fs::File::create(&self.name.text).map_err(|e| self.error(fix, "", "open", e))?;
        h.write_all(header.as_bytes())
            .map_err(|e| self.error(fix, "", "write", e))?;
        self.header_end = header.len() as u64;
        self.handle = Some(h);
        Ok(())
    }

    /// Write the section `text` of the output at `step` (after the header only, with
    /// `overwrite`); nothing while the file is not open.
    pub fn write(&self, fix: &FixHeader, step: i64, text: &str, overwrite: bool) -> Result<()> {
        let Some(mut h) = self.handle.as_ref() else {
            return Ok(());
        };
        let written = (|| {
            if overwrite {
                h.seek(SeekFrom::Start(self.header_end))?;
            }
            h.write_all(text.as_bytes())?;
            if overwrite {
                let end = h.stream_position()?;
                h.set_len(end)?;
            }
            Ok(())
        })();
        written.map_err(|e| self.error(fix, &format!(" at step {step}"), "write", e))
    }

    fn error(&self, fix: &FixHeader, when: &str, what: &str, e: std::io::Error) -> InputError {
        InputError::at(
            self.name.span.clone(),
            format!(
                "fix {} ({}){when}: cannot {what} {}: {e}",
                fix.id, fix.style, self.name.text
            ),
        )
    }
}
