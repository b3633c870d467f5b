//! Reading the tetrahedra of an ASCII legacy VTK `UNSTRUCTURED_GRID` file (for
//! `region mesh/tet`).
//!
//! The layout is the legacy VTK one: a `# vtk DataFile Version` line, a title
//! line, `ASCII`, `DATASET UNSTRUCTURED_GRID`, then `POINTS n type` with `3 n`
//! numbers, `CELLS n size` with `n` cells (a count `k` and `k` point indices
//! each, `size` numbers in all) and `CELL_TYPES n` with `n` types. Cells of
//! type 10 (VTK_TETRA) are the tetrahedra; the other cells (vertices, lines,
//! triangles of a Gmsh export) are counted and left out, as LIGGGHTS does with
//! a warning. Sections after `CELL_TYPES` (`CELL_DATA`, `POINT_DATA`) are not
//! read. Blank lines are skipped. Every error names the file and line.

/// What the file holds.
#[derive(Debug)]
pub struct TetFile {
    /// The points, in file order.
    pub points: Vec<[f64; 3]>,
    /// The tetrahedra as indices into `points`, in file order.
    pub tets: Vec<[usize; 4]>,
    /// How many cells are not tetrahedra.
    pub others: usize,
}

/// Words of the file with their line numbers.
struct Words<'a> {
    name: &'a str,
    lines: Vec<(usize, Vec<&'a str>)>,
    line: usize,
    word: usize,
}

impl<'a> Words<'a> {
    fn err(&self, line: usize, msg: impl std::fmt::Display) -> String {
        format!("{}:{line}: {msg}", self.name)
    }

    /// The line number of the next word (or of the end).
    fn here(&self) -> usize {
        self.lines
            .get(self.line)
            .map_or_else(|| self.lines.last().map_or(1, |l| l.0), |l| l.0)
    }

    fn next(&mut self, what: &str) -> Result<(usize, &'a str), String> {
        while let Some((n, words)) = self.lines.get(self.line) {
            if let Some(w) = words.get(self.word) {
                self.word += 1;
                return Ok((*n, w));
            }
            self.line += 1;
            self.word = 0;
        }
        Err(self.err(
            self.here(),
            format!("the file ends where {what} was expected"),
        ))
    }

    /// The rest of the current line, as one text (for header lines).
    fn line_text(&mut self, what: &str) -> Result<(usize, String), String> {
        if self.word > 0 {
            self.line += 1;
            self.word = 0;
        }
        let Some((n, words)) = self.lines.get(self.line) else {
            return Err(self.err(
                self.here(),
                format!("the file ends where {what} was expected"),
            ));
        };
        self.line += 1;
        Ok((*n, words.join(" ")))
    }

    fn number<T: std::str::FromStr>(&mut self, what: &str) -> Result<T, String> {
        let (n, w) = self.next(what)?;
        w.parse()
            .map_err(|_| self.err(n, format!("expected {what}, found '{w}'")))
    }

    fn keyword(&mut self, key: &str) -> Result<(), String> {
        let (n, w) = self.next(&format!("the '{key}' section"))?;
        if !w.eq_ignore_ascii_case(key) {
            return Err(self.err(n, format!("expected the '{key}' section, found '{w}'")));
        }
        Ok(())
    }
}

/// Parse the text of the VTK file `name`.
pub fn parse(name: &str, text: &str) -> Result<TetFile, String> {
    let lines = text
        .lines()
        .enumerate()
        .map(|(i, l)| (i + 1, l.split_whitespace().collect::<Vec<_>>()))
        .filter(|(_, w)| !w.is_empty())
        .collect();
    let mut w = Words {
        name,
        lines,
        line: 0,
        word: 0,
    };
    let (n, head) = w.line_text("the '# vtk DataFile Version' line")?;
    if !head.to_ascii_lowercase().starts_with("# vtk datafile") {
        return Err(w.err(
            n,
            "not a legacy VTK file: the first line must be '# vtk DataFile Version ...'",
        ));
    }
    w.line_text("the title line")?;
    let (n, format) = w.line_text("ASCII")?;
    if format.eq_ignore_ascii_case("binary") {
        return Err(w.err(n, "binary VTK files are not supported (LIGGGHTS reads only ASCII): write the mesh as ASCII"));
    }
    if !format.eq_ignore_ascii_case("ascii") {
        return Err(w.err(n, format!("expected ASCII, found '{format}'")));
    }
    w.keyword("DATASET")?;
    let (n, kind) = w.next("the dataset type")?;
    if kind != "UNSTRUCTURED_GRID" {
        return Err(w.err(
            n,
            format!("expected DATASET UNSTRUCTURED_GRID, found DATASET {kind}"),
        ));
    }
    w.keyword("POINTS")?;
    let npoints: usize = w.number("the number of points")?;
    w.next("the type of the point coordinates")?;
    let mut points = Vec::with_capacity(npoints.min(1 << 20));
    for _ in 0..npoints {
        let mut p = [0.0; 3];
        for x in &mut p {
            let (n, t) = w.next("a point coordinate")?;
            *x = t
                .parse()
                .ok()
                .filter(|v: &f64| v.is_finite())
                .ok_or_else(|| {
                    w.err(
                        n,
                        format!("expected a point coordinate (a finite number), found '{t}'"),
                    )
                })?;
        }
        points.push(p);
    }
    w.keyword("CELLS")?;
    let ncells: usize = w.number("the number of cells")?;
    let (size_line, size_word) = w.next("the size of the cell list")?;
    let mut cells = Vec::with_capacity(ncells.min(1 << 20));
    let mut size = 0usize;
    for _ in 0..ncells {
        let (n, count) = w.next("the number of points of a cell")?;
        let k: usize = count.parse().map_err(|_| {
            w.err(
                n,
                format!("expected the number of points of a cell, found '{count}'"),
            )
        })?;
        let mut ids = Vec::with_capacity(k.min(64));
        for _ in 0..k {
            let (n, t) = w.next("a point index of a cell")?;
            let id: usize = t
                .parse()
                .map_err(|_| w.err(n, format!("expected a point index, found '{t}'")))?;
            if id >= npoints {
                return Err(w.err(
                    n,
                    format!(
                        "point index {id} is out of range: the file has {npoints} points (0 to {})",
                        npoints.saturating_sub(1)
                    ),
                ));
            }
            ids.push(id);
        }
        size += k + 1;
        cells.push((n, ids));
    }
    if size_word.parse::<usize>().ok() != Some(size) {
        return Err(w.err(
            size_line,
            format!(
                "CELLS says the cell list has {size_word} numbers, the {ncells} cells have {size}"
            ),
        ));
    }
    w.keyword("CELL_TYPES")?;
    let (n, count) = w.next("the number of cell types")?;
    if count.parse::<usize>().ok() != Some(ncells) {
        return Err(w.err(
            n,
            format!("CELL_TYPES gives {count} types for {ncells} cells"),
        ));
    }
    let (mut tets, mut others) = (Vec::new(), 0);
    for (cell_line, ids) in &cells {
        let kind: u32 = w.number("a cell type")?;
        if kind != 10 {
            others += 1;
            continue;
        }
        let [a, b, c, d] = ids[..] else {
            return Err(w.err(
                *cell_line,
                format!(
                    "a tetrahedron (cell type 10) needs 4 points, this cell has {}",
                    ids.len()
                ),
            ));
        };
        tets.push([a, b, c, d]);
    }
    if tets.is_empty() {
        return Err(w.err(w.here(), "the file holds no tetrahedra (cells of type 10)"));
    }
    Ok(TetFile {
        points,
        tets,
        others,
    })
}
