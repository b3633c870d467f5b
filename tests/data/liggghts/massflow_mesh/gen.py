"""Writes the files of the massflow_mesh case (python3 gen.py, in the case folder):

plate.stl   measuring plane z = 0.03 over [-0.03,0.03]^2, 4 squares of 2 triangles
            (normals +z), coordinates exact decimals
cyl.stl     open z-cylinder radius 0.02 about (0,0), z 0.0..0.04, 24 segments (2 triangles
            each), for point_at_outlet
kinked.stl  half the plate tilted up by 0.01 over x 0..0.03: not planar (error tests)
xplane.stl  plane x = 0 spanning the periodic box y,z [-0.02,0.02] (2 triangles)
data.plate  60 spheres, 2 types alternating (r 0.002 / 0.0025, density 2500 / 7800),
            random in x,y [-0.045,0.045], z [0.04,0.095], small random velocities
data.periodic 30 spheres in a periodic box, random velocities mostly along +-x
data.cyl    40 spheres inside the cylinder moving out radially and 20 outside moving in
Every file is written by one run in this order (fixed seed 2024).
"""
import math
import random

random.seed(2024)


def facet(f, a, b, c):
    f.write("  facet normal 0 0 0\n    outer loop\n")
    for p in (a, b, c):
        f.write("      vertex %r %r %r\n" % tuple(p))
    f.write("    endloop\n  endfacet\n")


def plate():
    with open("plate.stl", "w") as f:
        f.write("solid plate\n")
        g = [-0.03, 0.0, 0.03]
        for i in range(2):
            for j in range(2):
                x0, x1, y0, y1 = g[i], g[i + 1], g[j], g[j + 1]
                z = 0.03
                facet(f, (x0, y0, z), (x1, y0, z), (x1, y1, z))
                facet(f, (x0, y0, z), (x1, y1, z), (x0, y1, z))
        f.write("endsolid plate\n")
    with open("kinked.stl", "w") as f:
        f.write("solid kinked\n")
        facet(f, (-0.03, -0.03, 0.03), (0.0, -0.03, 0.03), (0.0, 0.03, 0.03))
        facet(f, (-0.03, -0.03, 0.03), (0.0, 0.03, 0.03), (-0.03, 0.03, 0.03))
        facet(f, (0.0, -0.03, 0.03), (0.03, -0.03, 0.04), (0.03, 0.03, 0.04))
        facet(f, (0.0, -0.03, 0.03), (0.03, 0.03, 0.04), (0.0, 0.03, 0.03))
        f.write("endsolid kinked\n")


def cyl():
    n, R = 24, 0.02
    with open("cyl.stl", "w") as f:
        f.write("solid cyl\n")
        for k in range(n):
            a0, a1 = 2 * math.pi * k / n, 2 * math.pi * (k + 1) / n
            p = lambda a, z: (round(R * math.cos(a), 12), round(R * math.sin(a), 12), z)
            facet(f, p(a0, 0.0), p(a1, 0.0), p(a1, 0.04))
            facet(f, p(a0, 0.0), p(a1, 0.04), p(a0, 0.04))
        f.write("endsolid cyl\n")


def xplane():
    with open("xplane.stl", "w") as f:
        f.write("solid xplane\n")
        L = 0.02
        facet(f, (0.0, -L, -L), (0.0, L, -L), (0.0, L, L))
        facet(f, (0.0, -L, -L), (0.0, L, L), (0.0, -L, L))
        f.write("endsolid xplane\n")


def data(name, box, atoms):
    with open(name, "w") as f:
        f.write("LIGGGHTS data file: massflow_mesh\n\n%d atoms\n2 atom types\n\n" % len(atoms))
        for d, ax in enumerate("xyz"):
            f.write("%r %r %slo %shi\n" % (box[d][0], box[d][1], ax, ax))
        f.write("\nAtoms\n\n")
        for i, a in enumerate(atoms):
            f.write("%d %d %r %r %r %r %r\n" % ((i + 1, a[0], 2 * a[1], a[2]) + tuple(a[3])))
        f.write("\nVelocities\n\n")
        for i, a in enumerate(atoms):
            f.write("%d %r %r %r 0 0 0\n" % ((i + 1,) + tuple(a[4])))


def r6(v):
    return round(v, 6)


def plate_atoms():
    atoms = []
    while len(atoms) < 60:
        t = 1 + (len(atoms) % 2)
        r = 0.002 if t == 1 else 0.0025
        rho = 2500 if t == 1 else 7800
        x = [r6(random.uniform(-0.045, 0.045)), r6(random.uniform(-0.045, 0.045)),
             r6(random.uniform(0.04, 0.095))]
        if any(sum((x[d] - b[3][d]) ** 2 for d in range(3)) < (r + b[1] + 0.001) ** 2 for b in atoms):
            continue
        v = [r6(random.uniform(-0.1, 0.1)), r6(random.uniform(-0.1, 0.1)), r6(random.uniform(-0.2, 0.0))]
        atoms.append((t, r, rho, x, v))
    return atoms


def periodic_atoms():
    atoms = []
    while len(atoms) < 30:
        t = 1 + (len(atoms) % 2)
        r = 0.002 if t == 1 else 0.0025
        rho = 2500 if t == 1 else 7800
        x = [r6(random.uniform(-0.02, 0.02)) for _ in range(3)]
        if any(sum((x[d] - b[3][d]) ** 2 for d in range(3)) < (r + b[1] + 0.001) ** 2 for b in atoms):
            continue
        s = 1 if random.random() < 0.7 else -1
        v = [r6(s * random.uniform(0.2, 0.5)), r6(random.uniform(-0.05, 0.05)), r6(random.uniform(-0.05, 0.05))]
        atoms.append((t, r, rho, x, v))
    return atoms


def cyl_atoms():
    atoms = []
    while len(atoms) < 60:
        t = 1 + (len(atoms) % 2)
        r = 0.002 if t == 1 else 0.0025
        rho = 2500 if t == 1 else 7800
        inside = len(atoms) < 40
        rad = random.uniform(0.004, 0.014) if inside else random.uniform(0.026, 0.034)
        a = random.uniform(0, 2 * math.pi)
        x = [r6(rad * math.cos(a)), r6(rad * math.sin(a)), r6(random.uniform(0.006, 0.034))]
        if any(sum((x[d] - b[3][d]) ** 2 for d in range(3)) < (r + b[1] + 0.001) ** 2 for b in atoms):
            continue
        sp = random.uniform(0.2, 0.4) * (1 if inside else -1)
        v = [r6(sp * math.cos(a)), r6(sp * math.sin(a)), r6(random.uniform(-0.02, 0.02))]
        atoms.append((t, r, rho, x, v))
    return atoms


plate()
cyl()
xplane()
data("data.plate", [(-0.06, 0.06), (-0.06, 0.06), (-0.01, 0.15)], plate_atoms())
data("data.periodic", [(-0.02, 0.02), (-0.02, 0.02), (-0.02, 0.02)], periodic_atoms())
data("data.cyl", [(-0.1, 0.1), (-0.1, 0.1), (-0.1, 0.1)], cyl_atoms())
