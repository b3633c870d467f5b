//! `thermo_log FILE`: the thermo output (each run's header and rows, as printed on the
//! screen) also written to `FILE`, as LIGGGHTS 3.8.0 does with its undocumented
//! `thermo_log` command.
//!
//! What LIGGGHTS 3.8.0 does (measured): `thermo_log FILE` creates or empties `FILE`; from
//! the next run on, each run's thermo header and rows go to it as well as to the screen
//! and the log, in the thermo format of the time; a later `thermo_style` or
//! `thermo_modify` changes what is written but not where. A second `thermo_log` starts
//! another file (the first keeps what it got), and `thermo_log none` stops the writing
//! (no file is named `none`). Without a file name LIGGGHTS crashes, with two words it
//! stops ("Illegal thermo_log command"), and a file it cannot open aborts it without a
//! message; granroast names each of these.
//!
//! The file is an output like a dump's (see [`crate::output::files`]): no other output may
//! write it. Each line is written at once (one write a thermo row); a write that fails
//! stops the run with the step named. `clear` closes the file, as it forgets the thermo settings.

use crate::script::Word;
use std::fs::File;
use std::io::Write;

/// The open file of `thermo_log`.
pub struct ThermoLog {
    /// The file name as written on the command's line (for errors and the output checks).
    pub name: Word,
    out: File,
}

impl ThermoLog {
    /// Create or empty the file named by `name`.
    pub fn create(name: &Word) -> std::io::Result<ThermoLog> {
        Ok(ThermoLog {
            name: name.clone(),
            out: File::create(&name.text)?,
        })
    }

    /// Write one line (a header or a row, without its newline), at once: the rows
    /// before an error that stops the run are in the file.
    pub fn line(&mut self, text: &str) -> Result<(), String> {
        self.out
            .write_all(format!("{text}\n").as_bytes())
            .map_err(|e| format!("thermo_log cannot write {}: {e}", self.name.text))
    }
}
