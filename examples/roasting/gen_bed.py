#!/usr/bin/env python3
"""Write the packed coffee-bean bed of the roasting examples as a LIGGGHTS data file.

    python3 gen_bed.py [--chaff] > data.bed

A jittered simple-cubic packing of 8 x 8 x 8 beans (d = 6.4 mm, 1170 kg/m3),
neighbours overlapping by about 2 % of a diameter so every bean touches its six
neighbours and the floor layer touches the floor at z = 0. Types are drawn at
random (fixed seed): 1 = drying (endothermic), 2 = roasting (exothermic);
type 3 is the steel of the floor (no particles). With --chaff, 40 lattice
sites hold chaff/fines (type 4, d = 2 mm) instead,
which `delete_below` removes in the second example.
"""
import random
import sys

random.seed(20261212)
d = 0.0064
rho = 1170.0
spacing = 0.98 * d
n = 8
chaff = "--chaff" in sys.argv
atoms = []
sites = [(i, j, k) for k in range(n) for j in range(n) for i in range(n)]
chaff_sites = set(random.sample(range(len(sites)), 40)) if chaff else set()
for tag, (i, j, k) in enumerate(sites, start=1):
    jit = lambda: random.uniform(-0.002, 0.002) * d
    x = (i + 0.5) * spacing + jit()
    y = (j + 0.5) * spacing + jit()
    z = 0.49 * d + k * spacing
    if tag - 1 in chaff_sites:
        atoms.append((tag, 4, 0.002, 300.0, x, y, z))
    else:
        atoms.append((tag, random.choice((1, 2)), d, rho, x, y, z))
L = n * spacing
ntypes = 4
print("granroast roasting example: packed coffee-bean bed%s\n" % (" with chaff" if chaff else ""))
print("%d atoms\n%d atom types\n" % (len(atoms), ntypes))
print("0 %.6f xlo xhi\n0 %.6f ylo yhi\n0 %.6f zlo zhi\n" % (L, L, L + d))
print("Atoms\n")
for a in atoms:
    print("%d %d %.6g %.6g %.9f %.9f %.9f" % a)
