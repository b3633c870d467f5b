//! The files behind `variable NAME file FILE` and `variable NAME atomfile FILE`.
//!
//! Both read lazily, as LAMMPS/LIGGGHTS 3.8.0 do: the file stays open, the first value (or
//! set of values) is read when the variable is defined and the next one at each `next`, so a
//! file another program appends to during a run is followed.
//!
//! Rules of a line (LIGGGHTS' `VarReader`, measured with 3.8.0):
//!
//! * everything from a `#` on is a comment; a line with nothing else is skipped;
//! * `file`: the value is the line from its start up to the end of its first word, so
//!   leading blanks are kept and what follows the first word is dropped (`  2.5   # x`
//!   gives `  2.5`, `abc def` gives `abc`);
//! * `atomfile`: a set starts with a line whose first word is its count `N`, followed by
//!   `N` lines `ID value` (blank and comment lines among them count as lines, as in
//!   LIGGGHTS, and are refused here as not holding an ID and a value); an ID must lie in
//!   1..=the largest particle ID (LIGGGHTS: "Invalid atom ID in variable file"). Particles
//!   not listed get 0.
//!
//! One difference: LIGGGHTS drops the last character of a file's last line when the file
//! does not end in a newline (it strips a newline that is not there); granroast keeps it.

use std::collections::HashMap;
use std::fs::File;
use std::io::{BufRead, BufReader};

/// An open value file.
#[derive(Debug)]
pub struct ValueFile {
    /// The file name as given.
    pub name: String,
    reader: BufReader<File>,
    /// Lines read so far (for messages).
    line_no: usize,
}

impl ValueFile {
    /// Open `name` (the message says why it cannot be).
    pub fn open(name: &str) -> Result<Self, String> {
        let f = File::open(name).map_err(|e| format!("cannot open variable file {name}: {e}"))?;
        Ok(ValueFile {
            name: name.to_string(),
            reader: BufReader::new(f),
            line_no: 0,
        })
    }

    /// The next line with its comment removed, `None` at the end of the file.
    fn raw_line(&mut self) -> Result<Option<String>, String> {
        let mut s = String::new();
        let n = self
            .reader
            .read_line(&mut s)
            .map_err(|e| format!("cannot read variable file {}: {e}", self.name))?;
        if n == 0 {
            return Ok(None);
        }
        self.line_no += 1;
        if let Some(k) = s.find('#') {
            s.truncate(k);
        }
        let trimmed_end = s.trim_end_matches(['\n', '\r']).len();
        s.truncate(trimmed_end);
        Ok(Some(s))
    }

    /// The next non-blank line cut after its first word (the `file` style's value);
    /// `None` at the end of the file.
    pub fn next_value(&mut self) -> Result<Option<String>, String> {
        while let Some(s) = self.raw_line()? {
            let blank = |c: char| matches!(c, ' ' | '\t' | '\n' | '\r' | '\x0c');
            let Some(start) = s.find(|c: char| !blank(c)) else {
                continue;
            };
            let end = s[start..].find(blank).map_or(s.len(), |k| start + k);
            return Ok(Some(s[..end].to_string()));
        }
        Ok(None)
    }

    /// The next set of per-particle values (the `atomfile` style), IDs up to `max_id`:
    /// `None` at the end of the file (also when it ends inside a set, as in LIGGGHTS).
    pub fn next_set(&mut self, max_id: i64) -> Result<Option<HashMap<i64, f64>>, String> {
        let Some(count) = self.next_value()? else {
            return Ok(None);
        };
        let at = self.line_no;
        let n: u64 = count.trim().parse().map_err(|_| {
            format!(
                "{}:{at}: expected the number of lines of the next set of values, found '{}'",
                self.name,
                count.trim()
            )
        })?;
        let mut values = HashMap::new();
        for _ in 0..n {
            let Some(line) = self.raw_line()? else {
                return Ok(None);
            };
            let mut words = line.split_whitespace();
            let id = words.next().and_then(|w| w.parse::<i64>().ok());
            let value = words.next().and_then(|w| w.parse::<f64>().ok());
            match (id, value) {
                (Some(id), Some(_)) if id > max_id => {
                    return Err(format!(
                        "{}:{}: particle ID {id} is above the largest ID, {max_id} (LIGGGHTS: Invalid atom ID in variable file)",
                        self.name, self.line_no
                    ))
                }
                (Some(id), Some(v)) if id > 0 => {
                    values.insert(id, v);
                }
                _ => return Err(format!(
                    "{}:{}: expected a particle ID (a positive integer) and a value, found '{}'",
                    self.name,
                    self.line_no,
                    line.trim()
                )),
            }
        }
        Ok(Some(values))
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn file(text: &str) -> ValueFile {
        let dir = std::env::temp_dir().join(format!(
            "granroast-var-file-{}-{}",
            std::process::id(),
            text.len()
        ));
        std::fs::create_dir_all(&dir).unwrap();
        let p = dir.join("v.txt");
        std::fs::write(&p, text).unwrap();
        ValueFile::open(p.to_str().unwrap()).unwrap()
    }

    #[test]
    fn values_as_liggghts_reads_them() {
        let mut f = file("# comment\n1.5\n  2.5   # trailing\n   \n\nabc def\nlast");
        let mut got = Vec::new();
        while let Some(v) = f.next_value().unwrap() {
            got.push(v);
        }
        assert_eq!(got, ["1.5", "  2.5", "abc", "last"]);
    }

    #[test]
    fn sets_of_particle_values() {
        let mut f = file("# two sets\n2\n1 0.5\n3 -2\n\n1\n2 7 # c\n");
        let a = f.next_set(10).unwrap().unwrap();
        assert_eq!((a.len(), a[&1], a[&3]), (2, 0.5, -2.0));
        let b = f.next_set(10).unwrap().unwrap();
        assert_eq!((b.len(), b[&2]), (1, 7.0));
        assert!(f.next_set(10).unwrap().is_none());
        let mut bad = file("1\nx 2\n");
        let e = bad.next_set(10).unwrap_err();
        assert!(
            e.ends_with(":2: expected a particle ID (a positive integer) and a value, found 'x 2'"),
            "{e}"
        );
        let mut high = file("1\n11 1\n");
        let e = high.next_set(10).unwrap_err();
        assert!(e.ends_with(":2: particle ID 11 is above the largest ID, 10 (LIGGGHTS: Invalid atom ID in variable file)"), "{e}");
        let mut short = file("3\n1 1\n");
        assert!(short.next_set(10).unwrap().is_none());
    }
}
