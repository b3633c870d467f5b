//! The text of the legacy and XML files (particles and bounding box).

use super::layout::Frame;
use std::fmt::Write as _;

/// Append a number: the shortest text that reads back to the same double.
pub fn push_f64(s: &mut String, v: f64) {
    if v.is_nan() {
        s.push_str("nan");
    } else if v.is_infinite() {
        s.push_str(if v > 0.0 { "inf" } else { "-inf" });
    } else {
        let a = v.abs();
        if a == 0.0 || (1e-5..1e16).contains(&a) {
            let _ = write!(s, "{v}");
        } else {
            let _ = write!(s, "{v:e}");
        }
    }
}

fn push_value(s: &mut String, v: f64, int: bool) {
    if int {
        let _ = write!(s, "{}", v as i64);
    } else {
        push_f64(s, v);
    }
}

/// Values `ncomp` to a line.
fn push_tuples(s: &mut String, values: &[f64], ncomp: usize, int: bool, indent: &str) {
    for t in values.chunks(ncomp.max(1)) {
        s.push_str(indent);
        for (k, &v) in t.iter().enumerate() {
            if k > 0 {
                s.push(' ');
            }
            push_value(s, v, int);
        }
        s.push('\n');
    }
}

/// A name as a legacy file takes it: `%XX` for blanks, `%` and control bytes
/// (the reader decodes them).
fn legacy_name(name: &str) -> String {
    let mut s = String::with_capacity(name.len());
    for b in name.bytes() {
        if b <= b' ' || b == b'%' || b >= 0x7f {
            let _ = write!(s, "%{b:02X}");
        } else {
            s.push(b as char);
        }
    }
    if s.is_empty() {
        s.push_str("unnamed");
    }
    s
}

/// A legacy header title: one line of at most 255 characters.
fn title(label: &str) -> String {
    let t: String = label
        .chars()
        .map(|c| if c.is_control() { ' ' } else { c })
        .collect();
    t.chars().take(255).collect()
}

/// The legacy `.vtk` text of a snapshot.
pub fn legacy(frame: &Frame, label: &str) -> String {
    let n = frame.points.len();
    let per: usize = 1 + frame.arrays.iter().map(|a| a.ncomp).sum::<usize>();
    let mut s = String::with_capacity(200 + n * (per * 20 + 8));
    let _ = write!(
        s,
        "# vtk DataFile Version 4.2\n{}\nASCII\nDATASET POLYDATA\nPOINTS {n} double\n",
        title(label)
    );
    for p in &frame.points {
        push_tuples(&mut s, p, 3, false, "");
    }
    if n == 0 {
        // VTK's reader fails on `VERTICES 0 0` and drops arrays of no points
        return s;
    }
    let _ = writeln!(s, "VERTICES {n} {}", 2 * n);
    for i in 0..n {
        let _ = writeln!(s, "1 {i}");
    }
    if !frame.arrays.is_empty() {
        let _ = write!(
            s,
            "POINT_DATA {n}\nFIELD FieldData {}\n",
            frame.arrays.len()
        );
        for a in &frame.arrays {
            let _ = writeln!(
                s,
                "{} {} {n} {}",
                legacy_name(&a.name),
                a.ncomp,
                if a.int { "int" } else { "double" }
            );
            push_tuples(&mut s, &a.values, a.ncomp, a.int, "");
        }
    }
    s
}

/// Escape text for an XML attribute value.
pub fn xml_escape(t: &str) -> String {
    let mut s = String::with_capacity(t.len());
    for c in t.chars() {
        match c {
            '&' => s.push_str("&amp;"),
            '<' => s.push_str("&lt;"),
            '>' => s.push_str("&gt;"),
            '"' => s.push_str("&quot;"),
            '\'' => s.push_str("&apos;"),
            c if (c as u32) < 0x20 => {
                let _ = write!(s, "&#{};", c as u32);
            }
            c => s.push(c),
        }
    }
    s
}

fn xml_type(int: bool) -> &'static str {
    if int {
        "Int32"
    } else {
        "Float64"
    }
}

const XML_HEAD: &str = "<?xml version=\"1.0\"?>\n";

/// The opening tag of an ASCII `DataArray` of type `ty` with `ncomp` components.
pub fn xml_open(s: &mut String, name: &str, ty: &str, ncomp: usize) {
    let comps = if ncomp > 1 {
        format!(" NumberOfComponents=\"{ncomp}\"")
    } else {
        String::new()
    };
    let _ = writeln!(
        s,
        "        <DataArray type=\"{ty}\" Name=\"{}\"{comps} format=\"ascii\">",
        xml_escape(name)
    );
}

fn xml_array(s: &mut String, name: &str, ty: &str, ncomp: usize, body: impl FnOnce(&mut String)) {
    xml_open(s, name, ty, ncomp);
    body(s);
    s.push_str("        </DataArray>\n");
}

fn xml_point_data(s: &mut String, frame: &Frame) {
    s.push_str("      <PointData>\n");
    for a in &frame.arrays {
        xml_array(s, &a.name, xml_type(a.int), a.ncomp, |s| {
            push_tuples(s, &a.values, a.ncomp, a.int, "")
        });
    }
    s.push_str("      </PointData>\n");
    s.push_str("      <Points>\n");
    xml_array(s, "Points", "Float64", 3, |s| {
        for p in &frame.points {
            push_tuples(s, p, 3, false, "");
        }
    });
    s.push_str("      </Points>\n");
}

fn xml_vertices(s: &mut String, n: usize, types: bool) {
    xml_array(s, "connectivity", "Int64", 1, |s| {
        for i in 0..n {
            let _ = writeln!(s, "{i}");
        }
    });
    xml_array(s, "offsets", "Int64", 1, |s| {
        for i in 0..n {
            let _ = writeln!(s, "{}", i + 1);
        }
    });
    if types {
        // VTK_VERTEX = 1
        xml_array(s, "types", "UInt8", 1, |s| {
            for _ in 0..n {
                s.push_str("1\n");
            }
        });
    }
}

/// The XML text of a snapshot: `.vtu` (`poly` false) or `.vtp` (`poly` true).
pub fn xml(frame: &Frame, poly: bool) -> String {
    let n = frame.points.len();
    let per: usize = 3 + frame.arrays.iter().map(|a| a.ncomp).sum::<usize>();
    let mut s = String::with_capacity(800 + n * (per * 20 + 16));
    s.push_str(XML_HEAD);
    let ty = if poly { "PolyData" } else { "UnstructuredGrid" };
    let _ = writeln!(
        s,
        "<VTKFile type=\"{ty}\" version=\"0.1\" byte_order=\"LittleEndian\">"
    );
    let _ = writeln!(s, "  <{ty}>");
    if poly {
        let _ = writeln!(
            s,
            "    <Piece NumberOfPoints=\"{n}\" NumberOfVerts=\"{n}\" NumberOfLines=\"0\" NumberOfStrips=\"0\" NumberOfPolys=\"0\">"
        );
    } else {
        let _ = writeln!(
            s,
            "    <Piece NumberOfPoints=\"{n}\" NumberOfCells=\"{n}\">"
        );
    }
    xml_point_data(&mut s, frame);
    if poly {
        s.push_str("      <Verts>\n");
        xml_vertices(&mut s, n, false);
        s.push_str("      </Verts>\n");
    } else {
        s.push_str("      <Cells>\n");
        xml_vertices(&mut s, n, true);
        s.push_str("      </Cells>\n");
    }
    s.push_str("    </Piece>\n");
    let _ = writeln!(s, "  </{ty}>");
    s.push_str("</VTKFile>\n");
    s
}

/// The `.pvtu` / `.pvtp` text naming the one piece `source`.
pub fn parallel(frame: &Frame, poly: bool, source: &str) -> String {
    let mut s = String::from(XML_HEAD);
    let ty = if poly {
        "PPolyData"
    } else {
        "PUnstructuredGrid"
    };
    let _ = writeln!(
        s,
        "<VTKFile type=\"{ty}\" version=\"0.1\" byte_order=\"LittleEndian\">"
    );
    let _ = writeln!(s, "  <{ty} GhostLevel=\"0\">");
    s.push_str("    <PPointData>\n");
    for a in &frame.arrays {
        let comps = if a.ncomp > 1 {
            format!(" NumberOfComponents=\"{}\"", a.ncomp)
        } else {
            String::new()
        };
        let _ = writeln!(
            s,
            "      <PDataArray type=\"{}\" Name=\"{}\"{comps}/>",
            xml_type(a.int),
            xml_escape(&a.name)
        );
    }
    s.push_str("    </PPointData>\n");
    s.push_str("    <PPoints>\n");
    s.push_str("      <PDataArray type=\"Float64\" Name=\"Points\" NumberOfComponents=\"3\"/>\n");
    s.push_str("    </PPoints>\n");
    let _ = writeln!(s, "    <Piece Source=\"{}\"/>", xml_escape(source));
    let _ = writeln!(s, "  </{ty}>");
    s.push_str("</VTKFile>\n");
    s
}

/// The legacy bounding-box file.
pub fn box_legacy(lo: [f64; 3], hi: [f64; 3], label: &str) -> String {
    let mut s = format!(
        "# vtk DataFile Version 4.2\n{}\nASCII\nDATASET RECTILINEAR_GRID\nDIMENSIONS 2 2 2\n",
        title(label)
    );
    for (d, axis) in ["X", "Y", "Z"].iter().enumerate() {
        let _ = writeln!(s, "{axis}_COORDINATES 2 double");
        push_f64(&mut s, lo[d]);
        s.push(' ');
        push_f64(&mut s, hi[d]);
        s.push('\n');
    }
    s
}

/// The XML `.vtr` bounding-box file.
pub fn box_vtr(lo: [f64; 3], hi: [f64; 3]) -> String {
    let mut s = String::from(XML_HEAD);
    s.push_str("<VTKFile type=\"RectilinearGrid\" version=\"0.1\" byte_order=\"LittleEndian\">\n");
    s.push_str("  <RectilinearGrid WholeExtent=\"0 1 0 1 0 1\">\n");
    s.push_str("    <Piece Extent=\"0 1 0 1 0 1\">\n");
    s.push_str("      <Coordinates>\n");
    for (d, axis) in ["x", "y", "z"].iter().enumerate() {
        xml_array(&mut s, axis, "Float64", 1, |s| {
            push_f64(s, lo[d]);
            s.push(' ');
            push_f64(s, hi[d]);
            s.push('\n');
        });
    }
    s.push_str("      </Coordinates>\n");
    s.push_str("    </Piece>\n");
    s.push_str("  </RectilinearGrid>\n");
    s.push_str("</VTKFile>\n");
    s
}

/// The `.pvtr` bounding-box file naming the one piece `source`.
pub fn box_pvtr(source: &str) -> String {
    let mut s = String::from(XML_HEAD);
    s.push_str("<VTKFile type=\"PRectilinearGrid\" version=\"0.1\" byte_order=\"LittleEndian\">\n");
    s.push_str("  <PRectilinearGrid WholeExtent=\"0 1 0 1 0 1\" GhostLevel=\"0\">\n");
    s.push_str("    <PCoordinates>\n");
    for axis in ["x", "y", "z"] {
        let _ = writeln!(s, "      <PDataArray type=\"Float64\" Name=\"{axis}\"/>");
    }
    s.push_str("    </PCoordinates>\n");
    let _ = writeln!(
        s,
        "    <Piece Extent=\"0 1 0 1 0 1\" Source=\"{}\"/>",
        xml_escape(source)
    );
    s.push_str("  </PRectilinearGrid>\n");
    s.push_str("</VTKFile>\n");
    s
}
