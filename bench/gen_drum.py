#!/usr/bin/env python3
"""Write the drum benchmark's files (used by bench/run.py, case drum10k):

    python3 bench/gen_drum.py DIR

DIR/drum.stl: a closed drum about the y axis, radius 0.07 m, from y = -0.05 to 0.05,
96 mantle facets (192 triangles) and end plates of 96 triangles each fanned from the
axis (384 triangles). DIR/data.drum10k: spheres (d = 4 mm, 2500 kg/m3, type 1; type 2
is the drum's material) on a cubic lattice of spacing 3.96 mm (slightly overlapping,
so the charge is in contact from the first step) filling the drum below its axis, at
least one diameter from the wall, at rest. Plain Python, deterministic.
"""
import math
import os
import sys

R, Y0, Y1, N = 0.07, -0.05, 0.05, 96
D, SPACING = 0.004, 0.00396


def facet(a, b, c):
    v = "\n".join("      vertex %.10g %.10g %.10g" % p for p in (a, b, c))
    return "  facet normal 0 0 0\n    outer loop\n%s\n    endloop\n  endfacet" % v


def drum():
    ring = [(R * math.cos(2 * math.pi * k / N), R * math.sin(2 * math.pi * k / N)) for k in range(N)]
    facets = []
    for k in range(N):
        (x0, z0), (x1, z1) = ring[k], ring[(k + 1) % N]
        a, b, c, d = (x0, Y0, z0), (x1, Y0, z1), (x1, Y1, z1), (x0, Y1, z0)
        facets += [facet(a, b, c), facet(a, c, d)]
    for y in (Y0, Y1):
        for k in range(N):
            (x0, z0), (x1, z1) = ring[k], ring[(k + 1) % N]
            facets.append(facet((0.0, y, 0.0), (x0, y, z0), (x1, y, z1)))
    return "solid drum\n%s\nendsolid drum\n" % "\n".join(facets)


def spheres():
    rows = []
    n = int(R / SPACING) + 1
    for i in range(-n, n + 1):
        for j in range(-n, n + 1):
            for k in range(-n, 1):
                x, y, z = i * SPACING, j * SPACING, k * SPACING - 0.5 * SPACING
                if math.hypot(x, z) > R - D or abs(y) > (Y1 - Y0) / 2 - D:
                    continue
                rows.append((x, y, z))
    lines = ["%d 1 %g 2500 %.10g %.10g %.10g" % (t + 1, D, x, y, z) for t, (x, y, z) in enumerate(rows)]
    head = ("LIGGGHTS data file: %d spheres (d = 4 mm) in the lower half of a drum of radius 0.07 m\n\n"
            "%d atoms\n2 atom types\n\n-0.08 0.08 xlo xhi\n-0.06 0.06 ylo yhi\n-0.08 0.08 zlo zhi\n\nAtoms\n\n"
            % (len(rows), len(rows)))
    return head + "\n".join(lines) + "\n"


def main():
    out = sys.argv[1]
    os.makedirs(out, exist_ok=True)
    with open(os.path.join(out, "drum.stl"), "w") as f:
        f.write(drum())
    with open(os.path.join(out, "data.drum10k"), "w") as f:
        f.write(spheres())


if __name__ == "__main__":
    main()
