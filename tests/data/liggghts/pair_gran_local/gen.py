# writes data.pair: 48 spheres (two materials, radii 2 and 2.1 mm) on a 4x4x3 lattice of
# spacing 4 mm in a box periodic in x and y, overlapping their neighbours (also across the
# periodic faces), with random velocities and spins
import random
random.seed(5)
L = 0.016; n = 4; s = L / n
rows = []; vels = []; i = 0
for c in range(3):
    for b in range(n):
        for a in range(n):
            i += 1
            t = 1 if random.random() < 0.6 else 2
            d, rho = (0.004, 2500) if t == 1 else (0.0042, 4000)
            x = (a + 0.5) * s + random.uniform(-1e-4, 1e-4)
            y = (b + 0.5) * s + random.uniform(-1e-4, 1e-4)
            z = 0.0022 + c * 0.004 + random.uniform(-1e-4, 1e-4)
            rows.append("%d %d %g %g %.10g %.10g %.10g" % (i, t, d, rho, x, y, z))
            v = [random.uniform(-0.3, 0.3) for _ in range(3)]
            w = [random.uniform(-20, 20) for _ in range(3)]
            vels.append("%d %.6g %.6g %.6g %.6g %.6g %.6g" % tuple([i] + v + w))
print("LIGGGHTS data file: 48 overlapping spheres, two materials, box periodic in x and y\n")
print("%d atoms\n2 atom types\n" % len(rows))
print("0.0 %g xlo xhi\n0.0 %g ylo yhi\n0.0 0.04 zlo zhi\n\nAtoms\n" % (L, L))
print("\n".join(rows))
print("\nVelocities\n")
print("\n".join(vels))
