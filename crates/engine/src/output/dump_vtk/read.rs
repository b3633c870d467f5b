//! A small reader for the files this module writes (legacy ASCII
//! `POLYDATA` / `RECTILINEAR_GRID` and ASCII XML `.vtu .vtp .vtr` and
//! their parallel forms). It checks the structure it reads (counts,
//! sizes, cells) and says what is wrong; it is not a general VTK reader.

/// One array read back.
#[derive(Clone, Debug, PartialEq)]
pub struct Array {
    /// Name.
    pub name: String,
    /// Components per tuple.
    pub ncomp: usize,
    /// Type as written (`int`, `double`, `Int32`, `Float64`, ...).
    pub ty: String,
    /// Values, tuple by tuple (empty for the declarations of a parallel file).
    pub values: Vec<f64>,
}

/// A file read back.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct VtkData {
    /// `POLYDATA`, `RECTILINEAR_GRID` (legacy) or the XML `type`.
    pub dataset: String,
    /// Legacy header line.
    pub title: String,
    /// Points.
    pub points: Vec<[f64; 3]>,
    /// Point data arrays.
    pub arrays: Vec<Array>,
    /// Rectilinear coordinates (x, y, z).
    pub coords: Vec<Vec<f64>>,
    /// Piece files named by a parallel file.
    pub pieces: Vec<String>,
}

impl VtkData {
    /// The array called `name`.
    pub fn array(&self, name: &str) -> Option<&Array> {
        self.arrays.iter().find(|a| a.name == name)
    }

    /// Array names in file order.
    pub fn names(&self) -> Vec<&str> {
        self.arrays.iter().map(|a| a.name.as_str()).collect()
    }
}

type R<T> = std::result::Result<T, String>;

fn num(t: &str) -> R<f64> {
    match t {
        "nan" => Ok(f64::NAN),
        "inf" => Ok(f64::INFINITY),
        "-inf" => Ok(f64::NEG_INFINITY),
        _ => t.parse::<f64>().map_err(|_| format!("not a number: '{t}'")),
    }
}

fn usize_of(t: Option<&str>, what: &str) -> R<usize> {
    t.and_then(|t| t.parse().ok())
        .ok_or_else(|| format!("expected {what}, found {t:?}"))
}

fn decode(name: &str) -> String {
    let b = name.as_bytes();
    let mut out = Vec::with_capacity(b.len());
    let mut i = 0;
    while i < b.len() {
        if b[i] == b'%' && i + 3 <= b.len() {
            if let Ok(v) = u8::from_str_radix(&name[i + 1..i + 3], 16) {
                out.push(v);
                i += 3;
                continue;
            }
        }
        out.push(b[i]);
        i += 1;
    }
    String::from_utf8_lossy(&out).into_owned()
}

/// Whitespace-separated words.
struct Words<'a>(std::str::SplitWhitespace<'a>);

impl<'a> Words<'a> {
    fn next(&mut self) -> Option<&'a str> {
        self.0.next()
    }

    fn numbers(&mut self, k: usize) -> R<Vec<f64>> {
        (0..k)
            .map(|_| {
                self.next()
                    .ok_or_else(|| "file ends inside a list of numbers".to_string())
                    .and_then(num)
            })
            .collect()
    }
}

/// Read a legacy ASCII file.
pub fn legacy(text: &str) -> R<VtkData> {
    let mut lines = text.splitn(4, '\n');
    let head = lines.next().unwrap_or("");
    if !head.starts_with("# vtk DataFile Version") {
        return Err(format!("not a legacy VTK file: first line '{head}'"));
    }
    let mut d = VtkData {
        title: lines.next().unwrap_or("").to_string(),
        ..VtkData::default()
    };
    if lines.next().map(str::trim) != Some("ASCII") {
        return Err("expected ASCII on line 3".into());
    }
    let mut t = Words(lines.next().unwrap_or("").split_whitespace());
    if t.next() != Some("DATASET") {
        return Err("expected DATASET".into());
    }
    d.dataset = t.next().unwrap_or("").to_string();
    let mut npoints = None;
    while let Some(word) = t.next() {
        match word {
            "POINTS" => {
                let n = usize_of(t.next(), "a point count")?;
                t.next();
                let v = t.numbers(3 * n)?;
                d.points = v.chunks(3).map(|c| [c[0], c[1], c[2]]).collect();
                npoints = Some(n);
            }
            "VERTICES" => {
                let n = usize_of(t.next(), "a cell count")?;
                let size = usize_of(t.next(), "a cell list size")?;
                if size != 2 * n {
                    return Err(format!("VERTICES {n} {size}: expected size {}", 2 * n));
                }
                let v = t.numbers(size)?;
                for (k, c) in v.chunks(2).enumerate() {
                    if c[0] != 1.0 || c[1] != k as f64 {
                        return Err(format!("vertex {k} is {c:?}, expected [1, {k}]"));
                    }
                }
                if Some(n) != npoints {
                    return Err(format!("{n} vertices for {npoints:?} points"));
                }
            }
            "POINT_DATA" => {
                let n = usize_of(t.next(), "a point count")?;
                if Some(n) != npoints {
                    return Err(format!("POINT_DATA {n} for {npoints:?} points"));
                }
            }
            "FIELD" => {
                t.next();
                let k = usize_of(t.next(), "an array count")?;
                for _ in 0..k {
                    let name = decode(t.next().ok_or("missing array name")?);
                    let ncomp = usize_of(t.next(), "a component count")?;
                    let ntup = usize_of(t.next(), "a tuple count")?;
                    let ty = t.next().ok_or("missing array type")?.to_string();
                    if Some(ntup) != npoints {
                        return Err(format!(
                            "array {name}: {ntup} tuples for {npoints:?} points"
                        ));
                    }
                    let values = t.numbers(ncomp * ntup)?;
                    d.arrays.push(Array {
                        name,
                        ncomp,
                        ty,
                        values,
                    });
                }
            }
            "DIMENSIONS" => {
                for _ in 0..3 {
                    if usize_of(t.next(), "a dimension")? != 2 {
                        return Err("expected DIMENSIONS 2 2 2".into());
                    }
                }
            }
            "X_COORDINATES" | "Y_COORDINATES" | "Z_COORDINATES" => {
                let n = usize_of(t.next(), "a coordinate count")?;
                t.next();
                d.coords.push(t.numbers(n)?);
            }
            w => return Err(format!("unexpected '{w}'")),
        }
    }
    Ok(d)
}

/// One XML element: name, attributes, whether it closes itself, text after it.
struct Tag<'a> {
    name: &'a str,
    close: bool,
    empty: bool,
    attrs: Vec<(&'a str, String)>,
    text: &'a str,
}

fn unescape(v: &str) -> String {
    v.replace("&lt;", "<")
        .replace("&gt;", ">")
        .replace("&quot;", "\"")
        .replace("&apos;", "'")
        .replace("&amp;", "&")
}

fn tags(text: &str) -> R<Vec<Tag<'_>>> {
    let mut out = Vec::new();
    let mut rest = text;
    while let Some(k) = rest.find('<') {
        let r = &rest[k + 1..];
        let e = r.find('>').ok_or("unclosed '<'")?;
        let inner = &r[..e];
        let after = &r[e + 1..];
        let text_end = after.find('<').unwrap_or(after.len());
        rest = after;
        if inner.starts_with('?') || inner.starts_with('!') {
            continue;
        }
        let close = inner.starts_with('/');
        let empty = inner.ends_with('/');
        let body = inner.trim_start_matches('/').trim_end_matches('/');
        let name_end = body.find(char::is_whitespace).unwrap_or(body.len());
        let mut attrs = Vec::new();
        let mut a = &body[name_end..];
        while let Some(eq) = a.find('=') {
            let key = a[..eq].trim();
            let v = a[eq + 1..].trim_start();
            let q = v.chars().next().ok_or("attribute without value")?;
            if q != '"' && q != '\'' {
                return Err(format!("unquoted attribute {key}"));
            }
            let end = v[1..].find(q).ok_or("unterminated attribute")?;
            attrs.push((key, unescape(&v[1..1 + end])));
            a = &v[end + 2..];
        }
        out.push(Tag {
            name: &body[..name_end],
            close,
            empty,
            attrs,
            text: &after[..text_end],
        });
    }
    Ok(out)
}

impl Tag<'_> {
    fn attr(&self, k: &str) -> Option<&str> {
        self.attrs
            .iter()
            .find(|(a, _)| *a == k)
            .map(|(_, v)| v.as_str())
    }
}

/// Read an ASCII XML file (`.vtu .vtp .vtr .pvtu .pvtp .pvtr`).
pub fn xml(text: &str) -> R<VtkData> {
    let tags = tags(text)?;
    let mut d = VtkData::default();
    let mut stack: Vec<&str> = Vec::new();
    let mut npoints: Option<usize> = None;
    let mut ncells: Option<usize> = None;
    let mut cells: Vec<(String, Vec<f64>)> = Vec::new();
    let mut i = 0;
    while i < tags.len() {
        let t = &tags[i];
        if t.close {
            if stack.pop() != Some(t.name) {
                return Err(format!("</{}> does not close the open element", t.name));
            }
            i += 1;
            continue;
        }
        match t.name {
            "VTKFile" => {
                d.dataset = t.attr("type").ok_or("VTKFile without type")?.to_string();
                if t.attr("byte_order").is_none() {
                    return Err("VTKFile without byte_order".into());
                }
            }
            "Piece" => {
                if let Some(s) = t.attr("Source") {
                    d.pieces.push(s.to_string());
                }
                npoints = t.attr("NumberOfPoints").and_then(|v| v.parse().ok());
                ncells = t
                    .attr("NumberOfCells")
                    .or(t.attr("NumberOfVerts"))
                    .and_then(|v| v.parse().ok());
            }
            "DataArray" | "PDataArray" => {
                let name = t.attr("Name").unwrap_or("").to_string();
                let ty = t.attr("type").ok_or("DataArray without type")?.to_string();
                let ncomp: usize = t
                    .attr("NumberOfComponents")
                    .map(|v| v.parse().map_err(|_| "bad NumberOfComponents"))
                    .transpose()?
                    .unwrap_or(1);
                if t.name == "DataArray" && t.attr("format") != Some("ascii") {
                    return Err(format!("array {name}: format is not ascii"));
                }
                let values: Vec<f64> = t.text.split_whitespace().map(num).collect::<R<_>>()?;
                if ncomp == 0 || !values.chunks_exact(ncomp).remainder().is_empty() {
                    return Err(format!(
                        "array {name}: {} values for {ncomp} components",
                        values.len()
                    ));
                }
                let parent = stack.last().copied().unwrap_or("");
                match parent {
                    "Points" => {
                        if ncomp != 3 {
                            return Err("Points must have 3 components".into());
                        }
                        d.points = values.chunks(3).map(|c| [c[0], c[1], c[2]]).collect();
                        if npoints.is_some_and(|n| n != d.points.len()) {
                            return Err(format!(
                                "{} points, NumberOfPoints {npoints:?}",
                                d.points.len()
                            ));
                        }
                    }
                    "PointData" | "PPointData" => {
                        if t.name == "DataArray"
                            && npoints.is_some_and(|n| n * ncomp != values.len())
                        {
                            return Err(format!(
                                "array {name}: {} values for {npoints:?} points",
                                values.len()
                            ));
                        }
                        d.arrays.push(super::read::Array {
                            name,
                            ncomp,
                            ty,
                            values,
                        });
                    }
                    "Cells" | "Verts" => cells.push((name, values)),
                    "Coordinates" => d.coords.push(values),
                    "PPoints" | "PCoordinates" => {}
                    p => return Err(format!("DataArray inside <{p}>")),
                }
            }
            _ => {}
        }
        if !t.empty {
            stack.push(t.name);
        }
        i += 1;
    }
    if !stack.is_empty() {
        return Err(format!("unclosed elements {stack:?}"));
    }
    if !cells.is_empty() {
        let get = |n: &str| cells.iter().find(|(k, _)| k == n).map(|(_, v)| v);
        let conn = get("connectivity").ok_or("no connectivity")?;
        let offs = get("offsets").ok_or("no offsets")?;
        let n = d.points.len();
        if ncells != Some(n) || conn.len() != n || offs.len() != n {
            return Err(format!("cells do not match the {n} points"));
        }
        for k in 0..n {
            if conn[k] != k as f64 || offs[k] != (k + 1) as f64 {
                return Err(format!("cell {k} is not the vertex of point {k}"));
            }
        }
        if let Some(ty) = get("types") {
            if ty.len() != n || ty.iter().any(|&t| t != 1.0) {
                return Err("cell types must all be VTK_VERTEX (1)".into());
            }
        }
    }
    Ok(d)
}

/// Read a file, by its ending.
pub fn file(path: &std::path::Path) -> R<VtkData> {
    let text = std::fs::read_to_string(path).map_err(|e| format!("{}: {e}", path.display()))?;
    let r = if path.extension().is_some_and(|e| e == "vtk") {
        legacy(&text)
    } else {
        xml(&text)
    };
    r.map_err(|e| format!("{}: {e}", path.display()))
}
