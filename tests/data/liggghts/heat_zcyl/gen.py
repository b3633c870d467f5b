# writes data.zcyl: static jittered 6x6x5 lattice of overlapping spheres (d = 4 mm, spacing
# 3.9 mm) centred on the z axis, corner columns removed, inside a zcylinder of radius 0.0133:
# the 8 spheres per layer at radial distance ~0.01137 overlap the cylinder wall
import random
random.seed(9)
s = 0.0039; d = 0.004
rows = []; i = 0
for c in range(5):
    for b in range(6):
        for a in range(6):
            x0 = (a - 2.5) * s; y0 = (b - 2.5) * s
            if (x0 * x0 + y0 * y0) ** 0.5 > 0.0133:
                continue
            i += 1
            t = 1 if random.random() < 0.6 else 2
            rho = 2500 if t == 1 else 4000
            x = x0 + random.uniform(-2e-5, 2e-5)
            y = y0 + random.uniform(-2e-5, 2e-5)
            z = 0.00195 + c * s + random.uniform(-2e-5, 2e-5)
            rows.append("%d %d %g %g %.10g %.10g %.10g" % (i, t, d, rho, x, y, z))
print("LIGGGHTS data file: static bed of overlapping spheres in a zcylinder, two materials\n")
print("%d atoms\n2 atom types\n" % len(rows))
print("-0.015 0.015 xlo xhi\n-0.015 0.015 ylo yhi\n0.0 0.025 zlo zhi\n\nAtoms\n")
print("\n".join(rows))
