#!/usr/bin/env python3
"""Read VTK files with the VTK library and print what it read.

    python3 tests/tools/check_vtk.py FILE...

Each file is opened with the VTK reader its ending calls for (.vtk:
vtkGenericDataObjectReader; .vtu: vtkXMLUnstructuredGridReader; .vtp:
vtkXMLPolyDataReader; .vtr: vtkXMLRectilinearGridReader; .pvtu, .pvtp, .pvtr:
the parallel XML readers). A file fails if VTK reports any error or warning
while reading it, or if what it read is inconsistent: a point data array whose
tuple count is not the point count, particle files whose cells are not one
VTK_VERTEX per point, a box file that is not a 2x2x2 grid. The one message
tolerated is VTK's "No points read!" warning for a legacy file that declares
POINTS 0 (what LIGGGHTS and granroast write for an empty group).

For every file the output is a block that granroast's tests parse:

    FILE <path>
    DATASET <VTK class name>
    POINTS <n>
    P <x> <y> <z>                    one line per point
    ARRAY <name> <components> <tuples> <VTK data type name>
    V <values...>                    all values of the array, one line
    COORDS <x|y|z> <values...>       rectilinear grids only
    END

Names are written with %XX for blanks and '%'. Numbers are repr() of the
doubles VTK holds. The exit status is 1 if any file failed (after a
'FAIL <path>: <why>' line), 0 otherwise.
"""

import os
import sys

try:
    import vtk
except ImportError:  # pragma: no cover - the tests check this first
    sys.stderr.write("check_vtk.py: the vtk module is missing (pip install vtk)\n")
    sys.exit(2)


READERS = {
    ".vtk": "vtkGenericDataObjectReader",
    ".vtu": "vtkXMLUnstructuredGridReader",
    ".vtp": "vtkXMLPolyDataReader",
    ".vtr": "vtkXMLRectilinearGridReader",
    ".pvtu": "vtkXMLPUnstructuredGridReader",
    ".pvtp": "vtkXMLPPolyDataReader",
    ".pvtr": "vtkXMLPRectilinearGridReader",
}


class Messages:
    """Collects every error and warning VTK reports."""

    def __init__(self):
        self.window = vtk.vtkStringOutputWindow()
        vtk.vtkOutputWindow.SetInstance(self.window)
        # messages go to the window (read below), not to the terminal
        vtk.vtkLogger.SetStderrVerbosity(vtk.vtkLogger.VERBOSITY_OFF)
        self.used = 0
        self.seen = []

    def observer(self, obj, event):
        self.seen.append(event)

    def take(self):
        text = self.window.GetOutput()
        new, self.used = text[self.used:], len(text)
        events, self.seen = self.seen, []
        return new.strip(), events


def encode(name):
    out = []
    for ch in name:
        if ch <= " " or ch == "%" or ord(ch) >= 0x7F:
            out.extend("%%%02X" % b for b in ch.encode("utf-8"))
        else:
            out.append(ch)
    return "".join(out) or "%"


def fmt(v):
    return repr(float(v))


def check(path, msgs, out):
    ext = os.path.splitext(path)[1]
    if ext not in READERS:
        raise ValueError("unknown ending %r" % ext)
    if not os.path.isfile(path):
        raise ValueError("no such file")
    reader = getattr(vtk, READERS[ext])()
    for ev in ("ErrorEvent", "WarningEvent"):
        reader.AddObserver(ev, msgs.observer)
    reader.SetFileName(path)
    if ext == ".vtk":
        reader.ReadAllFieldsOn()
        reader.ReadAllScalarsOn()
        reader.ReadAllVectorsOn()
    reader.Update()
    text, events = msgs.take()
    if ext == ".vtk" and "No points read!" in text and "ERROR" not in text:
        # VTK's only word on a legacy file of no points (an empty group)
        with open(path) as f:
            if any(line.split()[:2] == ["POINTS", "0"] for line in f):
                text, events = "", []
    if text or events:
        raise ValueError("VTK reported: %s %s" % (" ".join(events), text))
    data = reader.GetOutputDataObject(0)
    if data is None:
        raise ValueError("the reader produced no data")
    cls = data.GetClassName()
    out.append("FILE %s" % path)
    out.append("DATASET %s" % cls)
    n = data.GetNumberOfPoints()
    out.append("POINTS %d" % n)
    if isinstance(data, vtk.vtkRectilinearGrid):
        if data.GetDimensions() != (2, 2, 2):
            raise ValueError("box grid dimensions %s, expected (2, 2, 2)" % (data.GetDimensions(),))
        for axis, arr in zip("xyz", (data.GetXCoordinates(), data.GetYCoordinates(), data.GetZCoordinates())):
            vals = [arr.GetComponent(i, 0) for i in range(arr.GetNumberOfTuples())]
            out.append("COORDS %s %s" % (axis, " ".join(fmt(v) for v in vals)))
        out.append("END")
        return
    if not isinstance(data, (vtk.vtkPolyData, vtk.vtkUnstructuredGrid)):
        raise ValueError("unexpected data set %s" % cls)
    pts = data.GetPoints()
    for i in range(n):
        out.append("P %s" % " ".join(fmt(c) for c in pts.GetPoint(i)))
    # one vertex cell per point, in order
    if data.GetNumberOfCells() != n:
        raise ValueError("%d cells for %d points" % (data.GetNumberOfCells(), n))
    for i in range(n):
        if data.GetCellType(i) != vtk.VTK_VERTEX:
            raise ValueError("cell %d has type %d, expected VTK_VERTEX" % (i, data.GetCellType(i)))
        ids = vtk.vtkIdList()
        data.GetCellPoints(i, ids)
        if ids.GetNumberOfIds() != 1 or ids.GetId(0) != i:
            raise ValueError("cell %d is not the vertex of point %d" % (i, i))
    pd = data.GetPointData()
    for k in range(pd.GetNumberOfArrays()):
        arr = pd.GetAbstractArray(k)
        name = arr.GetName() or ""
        nt, nc = arr.GetNumberOfTuples(), arr.GetNumberOfComponents()
        if nt != n:
            raise ValueError("array %r has %d tuples for %d points" % (name, nt, n))
        out.append("ARRAY %s %d %d %s" % (encode(name), nc, nt, arr.GetDataTypeAsString()))
        vals = [arr.GetComponent(t, c) for t in range(nt) for c in range(nc)]
        out.append("V %s" % " ".join(fmt(v) for v in vals))
    out.append("END")


def main(argv):
    if len(argv) < 2:
        sys.stderr.write(__doc__)
        return 2
    msgs = Messages()
    failed = False
    lines = []
    for path in argv[1:]:
        block = []
        try:
            check(path, msgs, block)
            lines.extend(block)
        except Exception as e:  # report and go on with the next file
            lines.append("FAIL %s: %s" % (path, e))
            failed = True
    sys.stdout.write("\n".join(lines) + "\n")
    return 1 if failed else 0


if __name__ == "__main__":
    sys.exit(main(sys.argv))
