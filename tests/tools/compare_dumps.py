#!/usr/bin/env python3
"""Compare two LAMMPS text dumps column by column (developer tool; the Rust tests do the same)."""
import sys

def read(path):
    snaps = {}
    lines = open(path).read().split("\n")
    i = 0
    while i < len(lines):
        if lines[i].startswith("ITEM: TIMESTEP"):
            step = int(lines[i + 1]); n = int(lines[i + 3])
            cols = lines[i + 8].split()[2:]
            rows = [list(map(float, l.split())) for l in lines[i + 9:i + 9 + n]]
            snaps[step] = (cols, rows); i += 9 + n
        else:
            i += 1
    return snaps

a, b = read(sys.argv[1]), read(sys.argv[2])
worst = 0.0
for step in sorted(a):
    if step not in b:
        print("missing step", step); continue
    ca, ra = a[step]; cb, rb = b[step]
    for c in range(len(ca)):
        scale = max(abs(r[c]) for r in ra) or 1.0
        err = max(abs(x[c] - y[c]) for x, y in zip(ra, rb)) / scale
        worst = max(worst, err)
        if err > 1e-9:
            print(f"step {step} col {ca[c]} rel err {err:.3e}")
print("worst", worst)
