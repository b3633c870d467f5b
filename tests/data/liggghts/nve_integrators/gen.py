# writes the data files of nve_integrators: python3 gen.py KIND > data.KIND for KIND
# loose, pairs, packed. 36 spheres of two materials on a jittered 4x3x3 lattice in a
# 0.03 x 0.03 box with a floor at z = 0; random velocities, every third sphere spinning.
# "pairs": the loose lattice with every second sphere of a row moved 2.9 mm towards the
# one before it, so they overlap in pairs (by up to 0.7 mm); "packed": lattice spacing
# 3.4 mm for diameters 4 and 3.6 mm, so all neighbours overlap at the start (by up to 0.9 mm).
import random
import sys
kind = sys.argv[1]
random.seed({"loose": 38, "pairs": 38, "packed": 380}[kind])
step = 0.0034 if kind == "packed" else 0.0065
shift = 0.0029 if kind == "pairs" else 0.0
rows = []; vels = []; i = 0
for c in range(3):
    for b in range(3):
        for a in range(4):
            i += 1
            t = 1 if i % 3 else 2
            d, rho = (0.004, 2500) if t == 1 else (0.0036, 4000)
            x = 0.006 + a * step - (a % 2) * shift + random.uniform(-2e-4, 2e-4)
            y = 0.006 + b * step + random.uniform(-2e-4, 2e-4)
            z = 0.0025 + c * step + random.uniform(-2e-4, 2e-4)
            rows.append("%d %d %g %g %.10g %.10g %.10g" % (i, t, d, rho, x, y, z))
            v = [random.uniform(-0.2, 0.2) for _ in range(3)]
            w = [random.uniform(-20, 20) for _ in range(3)] if i % 3 == 0 else [0.0] * 3
            vels.append("%d %.6g %.6g %.6g %.6g %.6g %.6g" % tuple([i] + v + w))
print("LIGGGHTS data file: 36 spheres of two materials (%s lattice)\n" % kind)
print("%d atoms\n2 atom types\n" % len(rows))
print("0.0 0.03 xlo xhi\n0.0 0.03 ylo yhi\n0.0 0.06 zlo zhi\n\nAtoms\n")
print("\n".join(rows))
print("\nVelocities\n")
print("\n".join(vels))
