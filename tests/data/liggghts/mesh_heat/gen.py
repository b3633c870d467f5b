"""Writes the files of the mesh_heat case (python3 gen.py, in the case folder):

floor.stl  floor z = 0 over [0,0.024]^2: 3x3 squares of 0.008, two triangles each
           (diagonals alternating), normals +z (mesh/surface with temperature 500)
side.stl   the wall x = 0 (y 0..0.024, z 0..0.025), two triangles, normal +x (no temperature)
data.bed   150 spheres (d = 4 mm, two materials) on a jittered 6x5x5 lattice of spacing
           3.9 mm: they overlap each other, the bottom layer overlaps the floor by ~0.05 mm
           and the x = 0 column overlaps the side wall by ~0.05 mm.
"""
import random


def sub(a, b):
    return [a[i] - b[i] for i in range(3)]


def cross(u, w):
    return [u[1]*w[2]-u[2]*w[1], u[2]*w[0]-u[0]*w[2], u[0]*w[1]-u[1]*w[0]]


def stl(name, tris):
    out = ["solid %s" % name]
    for t in tris:
        n = cross(sub(t[1], t[0]), sub(t[2], t[0]))
        l = sum(x*x for x in n) ** 0.5
        out.append("  facet normal %.10g %.10g %.10g" % tuple(x / l for x in n))
        out.append("    outer loop")
        for p in t:
            out.append("      vertex %.10g %.10g %.10g" % tuple(float(x) for x in p))
        out.append("    endloop")
        out.append("  endfacet")
    out.append("endsolid %s" % name)
    return "\n".join(out) + "\n"


def floor():
    g = [0.0, 0.008, 0.016, 0.024]
    tris = []
    for j in range(3):
        for i in range(3):
            p00 = (g[i], g[j], 0); p10 = (g[i+1], g[j], 0)
            p11 = (g[i+1], g[j+1], 0); p01 = (g[i], g[j+1], 0)
            if (i + j) % 2 == 0:
                tris += [(p00, p10, p11), (p00, p11, p01)]
            else:
                tris += [(p00, p10, p01), (p10, p11, p01)]
    return tris


def side():
    a, b, c, d = (0, 0, 0), (0, 0.024, 0), (0, 0.024, 0.025), (0, 0, 0.025)
    return [(a, c, b), (a, d, c)]


def bed():
    random.seed(31)
    s = 0.0039
    rows = []
    for c in range(5):
        for b in range(5):
            for a in range(6):
                t = 1 if random.random() < 0.6 else 2
                rho = 2500 if t == 1 else 4000
                x = 0.00195 + a * s + (random.uniform(-2e-5, 2e-5) if a else 0.0)
                y = 0.0025 + b * s + random.uniform(-2e-5, 2e-5)
                z = 0.00195 + c * s + (random.uniform(-2e-5, 2e-5) if c else 0.0)
                rows.append("%d %d 0.004 %g %.10g %.10g %.10g" % (len(rows) + 1, t, rho, x, y, z))
    return rows


if __name__ == "__main__":
    open("floor.stl", "w").write(stl("floor", floor()))
    open("side.stl", "w").write(stl("side", side()))
    rows = bed()
    open("data.bed", "w").write(
        "LIGGGHTS data file: static bed of overlapping spheres on a hot mesh floor, two materials\n\n"
        "%d atoms\n2 atom types\n\n-0.001 0.025 xlo xhi\n-0.001 0.025 ylo yhi\n-0.001 0.026 zlo zhi\n\n"
        "Atoms\n\n%s\n" % (len(rows), "\n".join(rows)))
