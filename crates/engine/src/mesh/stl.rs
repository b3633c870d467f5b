//! STL files: ASCII and binary.
//!
//! A file whose first five bytes are `solid` is read as ASCII, any other as binary (LIGGGHTS
//! 3.8.0 decides the same way: a binary file whose 80-byte header starts with `solid` is
//! read as an empty ASCII file there; granroast says so).
//!
//! ASCII: one or more `solid [name] … endsolid [name]` blocks of facets
//!
//! ```text
//! facet normal nx ny nz
//!   outer loop
//!     vertex x y z      (three times)
//!   endloop
//! endfacet
//! ```
//!
//! Keywords are matched without regard to case. The facet normal is read but not used: the
//! mesh's normal is `e_0 × e_1` of the vertices, as in LIGGGHTS (a file whose normals
//! disagree gives the same mesh). LIGGGHTS reads malformed lines leniently (`vertex 0 1`
//! reads as `0 1 0`, `vertex 0 1 abc` too); granroast stops at them with `file:line`.
//!
//! Binary: an 80-byte header, the number of triangles `n` (u32, little-endian) and `n`
//! records of 50 bytes (normal, three vertices as 12 little-endian f32, 2 attribute bytes);
//! the file must hold exactly `84 + 50 n` bytes.

use super::RawTriangle;

/// The triangles of the STL file `name` (its bytes `bytes`). Errors name the file and,
/// for ASCII files, the line.
pub fn parse(name: &str, bytes: &[u8]) -> Result<Vec<RawTriangle>, String> {
    if bytes.is_empty() {
        return Err(format!(
            "mesh file {name} is empty: expected an ASCII or binary STL file"
        ));
    }
    let tris = if bytes.starts_with(b"solid") {
        let ascii = std::str::from_utf8(bytes)
            .map_err(|e| format!("mesh file {name} is not a text file: {e}"))
            .and_then(|text| parse_ascii(name, text));
        match ascii {
            Ok(t) if !t.is_empty() => t,
            _ if looks_binary(bytes) => {
                return Err(format!(
                    "mesh file {name} starts with 'solid' like an ASCII STL file but is a binary STL file: LIGGGHTS 3.8.0 reads it as an empty ASCII file; change the first five bytes of its header"
                ))
            }
            other => other?,
        }
    } else {
        parse_binary(name, bytes)?
    };
    if tris.is_empty() {
        return Err(format!("mesh file {name} holds no triangles"));
    }
    Ok(tris)
}

/// Whether `bytes` have the exact size of a binary STL file with the count in its header.
fn looks_binary(bytes: &[u8]) -> bool {
    bytes.len() >= 84 && {
        let n = u32::from_le_bytes([bytes[80], bytes[81], bytes[82], bytes[83]]) as usize;
        bytes.len() == 84 + 50 * n
    }
}

/// Binary STL.
fn parse_binary(name: &str, bytes: &[u8]) -> Result<Vec<RawTriangle>, String> {
    if bytes.len() < 84 {
        return Err(format!(
            "mesh file {name} is neither ASCII STL (it does not start with 'solid') nor binary STL ({} bytes, less than the 84 of the header and triangle count)",
            bytes.len()
        ));
    }
    let n = u32::from_le_bytes([bytes[80], bytes[81], bytes[82], bytes[83]]) as usize;
    let want = 84 + 50 * n;
    if bytes.len() != want {
        return Err(format!(
            "binary STL file {name} says it holds {n} triangles ({want} bytes), but it has {} bytes ({} whole triangles): the file is cut short or not an STL file",
            bytes.len(),
            (bytes.len() - 84) / 50
        ));
    }
    let f =
        |at: usize| f32::from_le_bytes([bytes[at], bytes[at + 1], bytes[at + 2], bytes[at + 3]]);
    let mut tris = Vec::with_capacity(n);
    for t in 0..n {
        let base = 84 + 50 * t + 12;
        let mut nodes = [[0.0; 3]; 3];
        for (k, node) in nodes.iter_mut().enumerate() {
            for (d, x) in node.iter_mut().enumerate() {
                let v = f(base + 12 * k + 4 * d);
                if !v.is_finite() {
                    return Err(format!(
                        "binary STL file {name}: vertex {} of triangle {} is not a finite number ({v})",
                        k + 1,
                        t + 1
                    ));
                }
                *x = f64::from(v);
            }
        }
        tris.push(RawTriangle { nodes, line: t + 1 });
    }
    Ok(tris)
}

/// The words of line `no` of an ASCII file, with its number.
struct Lines<'a> {
    name: &'a str,
    lines: std::iter::Enumerate<std::str::Lines<'a>>,
    last: usize,
}

impl<'a> Lines<'a> {
    /// The next line that is not blank: its number and words.
    fn next_words(&mut self) -> Option<(usize, Vec<&'a str>)> {
        for (i, l) in self.lines.by_ref() {
            self.last = i + 1;
            let words: Vec<&str> = l.split_whitespace().collect();
            if !words.is_empty() {
                return Some((i + 1, words));
            }
        }
        None
    }

    /// The next line, which must start with the keywords `keys`; the words after them.
    fn expect(&mut self, keys: &[&str], what: &str) -> Result<(usize, Vec<&'a str>), String> {
        let Some((no, words)) = self.next_words() else {
            return Err(format!(
                "{}:{}: the file ends where '{what}' was expected",
                self.name, self.last
            ));
        };
        let ok = words.len() >= keys.len()
            && keys
                .iter()
                .zip(&words)
                .all(|(k, w)| w.eq_ignore_ascii_case(k));
        if !ok {
            return Err(format!(
                "{}:{no}: expected '{what}', found '{}'",
                self.name,
                words.join(" ")
            ));
        }
        Ok((no, words[keys.len()..].to_vec()))
    }
}

/// Three numbers (the rest of a `vertex` or `facet normal` line).
fn three(name: &str, no: usize, rest: &[&str], what: &str) -> Result<[f64; 3], String> {
    if rest.len() != 3 {
        return Err(format!(
            "{name}:{no}: expected three numbers after '{what}', found {} ('{}')",
            rest.len(),
            rest.join(" ")
        ));
    }
    let mut v = [0.0; 3];
    for (x, w) in v.iter_mut().zip(rest) {
        *x = match w.parse::<f64>() {
            Ok(x) if x.is_finite() => x,
            _ => {
                return Err(format!(
                    "{name}:{no}: expected a number after '{what}', found '{w}'"
                ))
            }
        };
    }
    Ok(v)
}

/// ASCII STL.
fn parse_ascii(name: &str, text: &str) -> Result<Vec<RawTriangle>, String> {
    let mut lines = Lines {
        name,
        lines: text.lines().enumerate(),
        last: 0,
    };
    let mut tris = Vec::new();
    let mut in_solid = false;
    while let Some((no, words)) = lines.next_words() {
        let key = words[0].to_ascii_lowercase();
        match key.as_str() {
            "solid" if !in_solid => in_solid = true,
            "endsolid" if in_solid => in_solid = false,
            "facet" if in_solid => {
                if words.get(1).map(|w| w.to_ascii_lowercase()).as_deref() != Some("normal") {
                    return Err(format!(
                        "{name}:{no}: expected 'facet normal nx ny nz', found '{}'",
                        words.join(" ")
                    ));
                }
                three(name, no, &words[2..], "facet normal")?;
                lines.expect(&["outer", "loop"], "outer loop")?;
                let mut nodes = [[0.0; 3]; 3];
                for node in &mut nodes {
                    let (vno, rest) = lines.expect(&["vertex"], "vertex x y z")?;
                    *node = three(name, vno, &rest, "vertex")?;
                }
                lines.expect(&["endloop"], "endloop")?;
                lines.expect(&["endfacet"], "endfacet")?;
                tris.push(RawTriangle { nodes, line: no });
            }
            _ => {
                let want = if in_solid {
                    "'facet normal nx ny nz' or 'endsolid'"
                } else {
                    "'solid [name]'"
                };
                return Err(format!(
                    "{name}:{no}: expected {want}, found '{}'",
                    words.join(" ")
                ));
            }
        }
    }
    if in_solid {
        return Err(format!(
            "{name}:{}: the file ends inside a solid: expected 'endsolid'",
            lines.last
        ));
    }
    Ok(tris)
}

#[cfg(test)]
mod tests {
    use super::*;

    const ONE: &str = "solid t\n facet normal 0 0 1\n  outer loop\n   vertex 0 0 0\n   vertex 1 0 0\n   vertex 0 1 0\n  endloop\n endfacet\nendsolid t\n";

    #[test]
    fn reads_ascii() {
        let t = parse("a.stl", ONE.as_bytes()).unwrap();
        assert_eq!(t.len(), 1);
        assert_eq!(t[0].line, 2);
        assert_eq!(
            t[0].nodes,
            [[0.0, 0.0, 0.0], [1.0, 0.0, 0.0], [0.0, 1.0, 0.0]]
        );
    }

    #[test]
    fn ascii_errors_name_the_line() {
        let bad = ONE.replace("vertex 1 0 0", "vertex 1 0");
        assert_eq!(
            parse("a.stl", bad.as_bytes()).unwrap_err(),
            "a.stl:5: expected three numbers after 'vertex', found 2 ('1 0')"
        );
        let bad = ONE.replace("vertex 1 0 0", "vertex 1 0 abc");
        assert_eq!(
            parse("a.stl", bad.as_bytes()).unwrap_err(),
            "a.stl:5: expected a number after 'vertex', found 'abc'"
        );
        let bad = ONE.replace("outer loop", "outer lop");
        assert_eq!(
            parse("a.stl", bad.as_bytes()).unwrap_err(),
            "a.stl:3: expected 'outer loop', found 'outer lop'"
        );
        let bad = ONE.replace("endsolid t\n", "");
        assert!(parse("a.stl", bad.as_bytes())
            .unwrap_err()
            .contains("ends inside a solid"));
        assert_eq!(
            parse("a.stl", b"solid x\nendsolid x\n").unwrap_err(),
            "mesh file a.stl holds no triangles"
        );
        assert!(parse("a.stl", b"").unwrap_err().contains("is empty"));
    }

    fn binary(n_said: u32, tris: &[[f32; 9]]) -> Vec<u8> {
        let mut b = vec![b' '; 80];
        b.extend(n_said.to_le_bytes());
        for t in tris {
            b.extend([0u8; 12]);
            for x in t {
                b.extend(x.to_le_bytes());
            }
            b.extend([0u8; 2]);
        }
        b
    }

    #[test]
    fn reads_binary_and_checks_the_count() {
        let t = [0.0, 0.0, 0.0, 1.0, 0.0, 0.0, 0.0, 0.1, 0.0];
        let tris = parse("b.stl", &binary(1, &[t])).unwrap();
        assert_eq!(tris[0].nodes[2][1], f64::from(0.1f32));
        let e = parse("b.stl", &binary(2, &[t])).unwrap_err();
        assert_eq!(e, "binary STL file b.stl says it holds 2 triangles (184 bytes), but it has 134 bytes (1 whole triangles): the file is cut short or not an STL file");
        assert_eq!(
            parse("b.stl", &binary(0, &[])).unwrap_err(),
            "mesh file b.stl holds no triangles"
        );
        let mut solid = binary(1, &[t]);
        solid[..5].copy_from_slice(b"solid");
        solid[60] = 0xff;
        assert!(parse("b.stl", &solid)
            .unwrap_err()
            .contains("starts with 'solid' like an ASCII STL file but is a binary STL file"));
    }
}
