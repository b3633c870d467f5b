"""Writes the files of the move_mesh cases (python3 gen.py, in the case folder):

drum.stl        closed horizontal drum, axis = y axis (x = z = 0), radius 0.03, y 0..0.03:
                40 side facets (80 triangles, vertices at angles 2 pi (k + 0.5) / 40 from +x
                towards +z) and two end caps of 40 triangles fanned from the centre;
                normals point into the drum.
data.drum       156 spheres (two materials, d 4 mm / 3 mm) at rest on a jittered lattice
                (spacing 4.5 mm in x and z, 4 layers 7.5 mm apart along y) in the lower part of the drum.
plate.stl       floor plate z = 0, x 0..0.06, y 0..0.03: 3 squares of 0.02, 6 coplanar triangles.
gate.stl        vertical wall x = 0.055, y 0..0.03, z 0.001..0.02 (2 triangles, normal -x).
data.plate      4 spheres: 2 resting on the plate, 1 dropped with spin, 1 rolling into the gate.
tray.stl        tray: floor z = 0 over [-0.02,0.02]^2 (2 triangles) and a back wall x = 0.02,
                z 0..0.02 (2 triangles).
data.tray       4 spheres resting on the tray floor (one of them touching the back wall).
belt.stl        conveyor: flat part z = 0, x 0.04..0.08, y -0.015..0.015 (4 triangles) and a
                ramp rising at 15 degrees from x = 0.08 to x = 0.12 (2 triangles).
turntable.stl   disc z = 0 of radius 0.03 about the origin, 24 triangles fanned from the centre.
data.conveyor   5 spheres dropped on the belt (one on the ramp), 3 on the turntable.
vib.stl         plate z = 0, x -0.04..-0.01, y -0.015..0.015 (2 triangles; viblin).
tilt.stl        plate z = 0, x 0.01..0.05, y -0.015..0.015 (2 triangles; vibrot about y
                through (0.03, 0, 0)).
data.vib        3 spheres dropped on vib.stl, 3 on tilt.stl.
"""
import math
import random


def sub(a, b):
    return [a[i] - b[i] for i in range(3)]


def cross(u, w):
    return [u[1]*w[2]-u[2]*w[1], u[2]*w[0]-u[0]*w[2], u[0]*w[1]-u[1]*w[0]]


def orient(t, d):
    """triangle t with its right-hand normal turned towards direction d"""
    n = cross(sub(t[1], t[0]), sub(t[2], t[0]))
    if sum(n[i]*d[i] for i in range(3)) < 0:
        t = (t[0], t[2], t[1])
    return t


def normal(t):
    n = cross(sub(t[1], t[0]), sub(t[2], t[0]))
    l = sum(x*x for x in n) ** 0.5
    return [x / l for x in n]


def stl(name, tris):
    out = ["solid %s" % name]
    for t in tris:
        out.append("  facet normal %.10g %.10g %.10g" % tuple(normal(t)))
        out.append("    outer loop")
        for p in t:
            out.append("      vertex %.17g %.17g %.17g" % tuple(float(x) for x in p))
        out.append("    endloop")
        out.append("  endfacet")
    out.append("endsolid %s" % name)
    return "\n".join(out) + "\n"


def quad(a, b, c, d, n):
    return [orient((a, b, c), n), orient((a, c, d), n)]


def material(t):
    return (0.004, 2500) if t == 1 else (0.003, 4000)


def data(title, box, rows, vels=None):
    s = "LIGGGHTS data file: %s\n\n%d atoms\n2 atom types\n\n" % (title, len(rows))
    s += "%g %g xlo xhi\n%g %g ylo yhi\n%g %g zlo zhi\n\nAtoms\n\n" % box
    s += "\n".join(rows) + "\n"
    if vels:
        s += "\nVelocities\n\n" + "\n".join(vels) + "\n"
    return s


def row(i, t, x, y, z, d=None):
    dd, rho = material(t)
    return "%d %d %g %g %.10g %.10g %.10g" % (i, t, d or dd, rho, x, y, z)


# ---------------------------------------------------------------- drum
R, L, N = 0.03, 0.03, 40


def drum():
    ang = [2 * math.pi * (k + 0.5) / N for k in range(N)]
    rim = [(R * math.cos(a), R * math.sin(a)) for a in ang]
    tris = []
    for k in range(N):
        (x0, z0), (x1, z1) = rim[k], rim[(k + 1) % N]
        inward = (-(x0 + x1), 0.0, -(z0 + z1))
        tris += quad((x0, 0.0, z0), (x1, 0.0, z1), (x1, L, z1), (x0, L, z0), inward)
    for y, n in ((0.0, (0, 1, 0)), (L, (0, -1, 0))):
        c = (0.0, y, 0.0)
        for k in range(N):
            (x0, z0), (x1, z1) = rim[k], rim[(k + 1) % N]
            tris.append(orient((c, (x0, y, z0), (x1, y, z1)), n))
    return tris


def drum_bed():
    random.seed(4807)
    s = 0.0045
    rows = []
    for j in range(4):
        y = 0.003 + j * 0.0075
        for b in range(8):
            z = -0.0262 + b * s
            for a in range(-6, 7):
                x = a * s
                if x * x + z * z > 0.0264 ** 2 or z > -0.008:
                    continue
                t = 1 if random.random() < 0.6 else 2
                jit = [random.uniform(-2e-4, 2e-4) for _ in range(3)]
                rows.append(row(len(rows) + 1, t, x + jit[0], y + jit[1], z + jit[2]))
    return rows


# ---------------------------------------------------------------- plate
def plate():
    tris = []
    for i in range(3):
        x0, x1 = 0.02 * i, 0.02 * (i + 1)
        tris += quad((x0, 0, 0), (x1, 0, 0), (x1, 0.03, 0), (x0, 0.03, 0), (0, 0, 1))
    return tris


def gate():
    x = 0.055
    return quad((x, 0, 0.001), (x, 0.03, 0.001), (x, 0.03, 0.02), (x, 0, 0.02), (-1, 0, 0))


def plate_bed():
    rows = [row(1, 1, 0.015, 0.005, 0.002),
            row(2, 2, 0.025, 0.012, 0.0015),
            row(3, 1, 0.035, 0.019, 0.012),
            row(4, 2, 0.045, 0.026, 0.0015 + 1e-5)]
    vels = ["1 0 0 0 0 0 0", "2 0 0 0 0 0 0", "3 0.02 0 -0.1 0 30 10", "4 0.15 0 0 0 0 0"]
    return rows, vels


# ---------------------------------------------------------------- tray
def tray():
    a = 0.02
    return (quad((-a, -a, 0), (a, -a, 0), (a, a, 0), (-a, a, 0), (0, 0, 1))
            + quad((a, -a, 0), (a, a, 0), (a, a, 0.02), (a, -a, 0.02), (-1, 0, 0)))


def tray_bed():
    rows = [row(1, 1, -0.01, -0.01, 0.002),
            row(2, 2, 0.0, 0.0, 0.0015),
            row(3, 1, 0.018, 0.008, 0.002),      # touches the back wall x = 0.02
            row(4, 2, 0.008, -0.012, 0.0015)]
    return rows


# ---------------------------------------------------------------- conveyor
def belt():
    w = 0.015
    h = 0.04 * math.tan(math.radians(15))
    return (quad((0.04, -w, 0), (0.06, -w, 0), (0.06, w, 0), (0.04, w, 0), (0, 0, 1))
            + quad((0.06, -w, 0), (0.08, -w, 0), (0.08, w, 0), (0.06, w, 0), (0, 0, 1))
            + quad((0.08, -w, 0), (0.12, -w, h), (0.12, w, h), (0.08, w, 0), (0, 0, 1)))


def turntable():
    n, r = 24, 0.03
    tris = []
    for k in range(n):
        a0, a1 = 2 * math.pi * k / n, 2 * math.pi * (k + 1) / n
        tris.append(orient(((0, 0, 0), (r * math.cos(a0), r * math.sin(a0), 0),
                            (r * math.cos(a1), r * math.sin(a1), 0)), (0, 0, 1)))
    return tris


def conveyor_bed():
    t15 = math.tan(math.radians(15))
    rows = [row(1, 1, 0.045, -0.010, 0.004),
            row(2, 2, 0.050, -0.003, 0.0025),
            row(3, 1, 0.060, 0.004, 0.006),
            row(4, 2, 0.070, 0.011, 0.0016),
            row(5, 1, 0.095, 0.000, 0.015 * t15 + 0.002 / math.cos(math.radians(15)) + 1e-4),
            row(6, 1, 0.008, 0.0, 0.0021),
            row(7, 2, -0.007, 0.012, 0.0016),
            row(8, 2, -0.004, -0.019, 0.0016)]
    vels = ["%d 0 0 0 0 0 0" % i for i in range(1, 9)]
    vels[2] = "3 -0.05 0.02 0 0 0 20"
    return rows, vels


# ---------------------------------------------------------------- vib
def vib():
    w = 0.015
    return quad((-0.04, -w, 0), (-0.01, -w, 0), (-0.01, w, 0), (-0.04, w, 0), (0, 0, 1))


def tilt():
    w = 0.015
    return quad((0.01, -w, 0), (0.05, -w, 0), (0.05, w, 0), (0.01, w, 0), (0, 0, 1))


def vib_bed():
    rows = [row(1, 1, -0.035, -0.008, 0.003),
            row(2, 2, -0.025, 0.0, 0.0025),
            row(3, 1, -0.015, 0.008, 0.005),
            row(4, 1, 0.015, -0.008, 0.004),
            row(5, 2, 0.031, 0.0, 0.003),
            row(6, 1, 0.045, 0.008, 0.0035)]
    return rows


if __name__ == "__main__":
    open("drum.stl", "w").write(stl("drum", drum()))
    open("data.drum", "w").write(data("spheres at rest in the lower part of a rotating drum",
                                      (-0.032, 0.032, -0.002, 0.032, -0.032, 0.032), drum_bed()))
    open("plate.stl", "w").write(stl("plate", plate()))
    open("gate.stl", "w").write(stl("gate", gate()))
    r, v = plate_bed()
    open("data.plate", "w").write(data("4 spheres on a moving plate",
                                       (-0.005, 0.09, -0.005, 0.035, -0.005, 0.04), r, v))
    open("tray.stl", "w").write(stl("tray", tray()))
    open("data.tray", "w").write(data("4 spheres on a tray moved between runs",
                                      (-0.06, 0.06, -0.04, 0.04, -0.04, 0.08), tray_bed()))
    open("belt.stl", "w").write(stl("belt", belt()))
    open("turntable.stl", "w").write(stl("turntable", turntable()))
    r, v = conveyor_bed()
    open("data.conveyor", "w").write(data("spheres on a conveyor belt and a turntable",
                                          (-0.035, 0.125, -0.035, 0.035, -0.005, 0.04), r, v))
    open("vib.stl", "w").write(stl("vib", vib()))
    open("tilt.stl", "w").write(stl("tilt", tilt()))
    open("data.vib", "w").write(data("spheres on a viblin plate and a vibrot plate",
                                     (-0.045, 0.055, -0.02, 0.02, -0.01, 0.03), vib_bed()))
