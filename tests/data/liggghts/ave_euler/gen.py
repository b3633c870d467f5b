# granroast test case ave_euler: a loose, slightly overlapping jittered lattice of
# 12 x 12 x 4 spheres (two materials, radii 1.0 and 0.85 mm) with random velocities in a
# 0.04 x 0.04 x 0.03 box; writes the data file to stdout (python3 gen.py > data.bed)
import random
random.seed(26)
nx, ny, nz = 12, 12, 4
sp = 0.00195
atoms = []
vels = []
tag = 0
for k in range(nz):
    for j in range(ny):
        for i in range(nx):
            tag += 1
            t = 1 if random.random() < 0.7 else 2
            r = 0.001 if t == 1 else 0.00085
            rho = 2500 if t == 1 else 4000
            x = 0.00098 + i * sp + random.uniform(-5e-5, 5e-5)
            y = 0.00098 + j * sp + random.uniform(-5e-5, 5e-5)
            z = 0.0012 + k * sp + random.uniform(-5e-5, 5e-5)
            atoms.append((tag, t, 2 * r, rho, x, y, z))
            v = [random.uniform(-0.05, 0.05) + (0.03 if i < nx // 2 else -0.02) for _ in range(3)]
            w = [random.uniform(-20, 20) for _ in range(3)]
            vels.append((tag, *v, *w))
print("LIGGGHTS data file: ave_euler bed (gen.py, seed 26)\n")
print(f"{len(atoms)} atoms\n2 atom types\n")
print("0.0 0.04 xlo xhi\n0.0 0.04 ylo yhi\n0.0 0.03 zlo zhi\n")
print("Atoms\n")
for a in atoms:
    print("%d %d %.10g %.10g %.12g %.12g %.12g" % a)
print("\nVelocities\n")
for v in vels:
    print("%d %.10g %.10g %.10g %.10g %.10g %.10g" % v)
