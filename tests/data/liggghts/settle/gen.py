# writes data.settle: 384 spheres of two materials on a jittered 8x8x6 lattice inside
# a 0.04 x 0.04 box (walls at x=0,0.04, y=0,0.04 and a floor at z=0), random velocities
import random
random.seed(2024)
rows = []; vels = []; i = 0
for c in range(6):
    for b in range(8):
        for a in range(8):
            i += 1
            t = 1 if random.random() < 0.65 else 2
            d, rho = (0.004, 2500) if t == 1 else (0.003, 4000)
            x = 0.0025 + a * 0.005 + random.uniform(-2e-4, 2e-4)
            y = 0.0025 + b * 0.005 + random.uniform(-2e-4, 2e-4)
            z = 0.0030 + c * 0.005 + random.uniform(-2e-4, 2e-4)
            rows.append("%d %d %g %g %.10g %.10g %.10g" % (i, t, d, rho, x, y, z))
            v = [random.uniform(-0.2, 0.2) for _ in range(3)]
            w = [random.uniform(-10, 10) for _ in range(3)]
            vels.append("%d %.6g %.6g %.6g %.6g %.6g %.6g" % tuple([i] + v + w))
print("LIGGGHTS data file: 384 spheres of two materials settling in a box of five plane walls\n")
print("%d atoms\n2 atom types\n" % len(rows))
print("-0.001 0.041 xlo xhi\n-0.001 0.041 ylo yhi\n0.0 0.08 zlo zhi\n\nAtoms\n")
print("\n".join(rows))
print("\nVelocities\n")
print("\n".join(vels))
