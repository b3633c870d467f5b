# Generator of data.bed for the computes case: python3 gen.py > data.bed
# 96 spheres (4x4x6 jittered lattice, 2 types) in a box periodic in x and y, with
# random velocities of about 1 m/s; the first column and row sit next to the periodic
# faces x = 0 and y = 0, so that spheres cross them and touch across them; neighbours
# overlap slightly (lattice spacing 0.0058 = box / 4, diameters 0.006 and 0.005).
import random
random.seed(20261225)
L = 0.0232
rows = []
tag = 0
for k in range(6):
    for j in range(4):
        for i in range(4):
            tag += 1
            t = 2 if (i + j + k) % 3 == 0 else 1
            d = 0.006 if t == 1 else 0.005
            rho = 2500 if t == 1 else 4000
            x = 0.0004 + i * 0.0058 + random.uniform(-3e-4, 3e-4)
            y = 0.0004 + j * 0.0058 + random.uniform(-3e-4, 3e-4)
            z = 0.003 + k * 0.0058 + random.uniform(-3e-4, 3e-4)
            rows.append((tag, t, d, rho, x, y, z))
print("LIGGGHTS data file: 96 spheres, two materials, box periodic in x and y\n")
print(f"{len(rows)} atoms\n2 atom types\n")
print(f"0.0 {L} xlo xhi\n0.0 {L} ylo yhi\n0.0 0.06 zlo zhi\n")
print("Atoms\n")
for r in rows:
    print("%d %d %.10g %.10g %.10g %.10g %.10g" % r)
print("\nVelocities\n")
for r in rows:
    v = [random.uniform(-1, 1), random.uniform(-1, 1), random.uniform(-0.5, 0.5)]
    w = [random.uniform(-50, 50) for _ in range(3)]
    print("%d %.10g %.10g %.10g %.10g %.10g %.10g" % ((r[0],) + tuple(v) + tuple(w)))
