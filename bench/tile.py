#!/usr/bin/env python3
"""Tile the settled bed data.bed10k n x n times in x and y: a larger settled bed.

usage: tile.py N OUT [SRC]   (N=3 gives 95832 spheres in a 0.2772 m square box,
                              N=10 gives 1064800 spheres in a 0.924 m one)

SRC defaults to tests/data/bench/data.bed10k of this repository (the 10648
spheres LIGGGHTS 3.8.0 let settle; see /work/shared/bench/README.md).
"""
import os
import sys

n, out = int(sys.argv[1]), sys.argv[2]
here = os.path.dirname(os.path.abspath(__file__))
src = sys.argv[3] if len(sys.argv) > 3 else os.path.join(here, "..", "tests", "data", "bench", "data.bed10k")
side = 0.0924
lines = open(src).read().split("\n")
start = lines.index("Atoms") + 2
rows = [l.split() for l in lines[start:] if l.strip()]
atoms = []
for a in range(n):
    for b in range(n):
        for r in rows:
            atoms.append((r[1], r[2], r[3], float(r[4]) + a * side, float(r[5]) + b * side, r[6]))
with open(out, "w") as f:
    f.write("LIGGGHTS data file: %d x %d tiling of the settled 10648-sphere bed\n\n" % (n, n))
    f.write("%d atoms\n1 atom types\n\n" % len(atoms))
    f.write("0 %g xlo xhi\n0 %g ylo yhi\n0 0.11088 zlo zhi\n\nAtoms\n\n" % (n * side, n * side))
    for i, (t, d, rho, x, y, z) in enumerate(atoms, 1):
        f.write("%d %s %s %s %.6g %.6g %s\n" % (i, t, d, rho, x, y, z))
