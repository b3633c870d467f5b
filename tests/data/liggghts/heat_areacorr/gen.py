# writes data.bed: static jittered simple-cubic bed of 6x6x6 overlapping spheres (d = 4 mm,
# spacing 3.9 mm), two materials; the bottom layer overlaps the floor z = 0
import random
random.seed(5)
n = 6; s = 0.0039; d = 0.004
rows = []; i = 0
for c in range(n):
    for b in range(n):
        for a in range(n):
            i += 1
            t = 1 if random.random() < 0.7 else 2
            rho = 2500 if t == 1 else 4000
            x = a * s + random.uniform(-2e-5, 2e-5)
            y = b * s + random.uniform(-2e-5, 2e-5)
            z = 0.00195 + c * s + random.uniform(-2e-5, 2e-5)
            rows.append("%d %d %g %g %.10g %.10g %.10g" % (i, t, d, rho, x, y, z))
print("LIGGGHTS data file: jittered 6x6x6 lattice of overlapping spheres, two materials\n")
print("%d atoms\n2 atom types\n" % len(rows))
print("-0.004 0.026 xlo xhi\n-0.004 0.026 ylo yhi\n0.0 0.03 zlo zhi\n\nAtoms\n")
print("\n".join(rows))
