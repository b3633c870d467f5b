# Free spheres for fix property/atom (the spheres of fix_momentum): python3 gen.py > data.props
import random

random.seed(7)
pos = [(0.099, 0.02, 0.03), (0.01, 0.05, 0.05), (0.03, 0.08, 0.02), (0.05, 0.03, 0.07),
       (0.07, 0.06, 0.04), (0.09, 0.09, 0.08), (0.02, 0.001, 0.06), (0.06, 0.04, 0.09)]
print("LIGGGHTS data file: free spheres for fix property/atom\n\n8 atoms\n2 atom types\n")
print("0.0 0.1 xlo xhi\n0.0 0.1 ylo yhi\n0.0 0.1 zlo zhi\n\nAtoms\n")
for i, p in enumerate(pos):
    t = 1 + i % 2
    r, rho = (0.002, 2500) if t == 1 else (0.003, 1200)
    print(f"{i + 1} {t} {2 * r} {rho} {p[0]} {p[1]} {p[2]}")
print("\nVelocities\n")
for i in range(8):
    v = [round(random.uniform(-1, 1), 3) for _ in range(3)]
    w = [round(random.uniform(-20, 20), 2) for _ in range(3)]
    if i == 0:
        v[0] = 2.5  # crosses the x faces
    if i == 6:
        v[1] = -1.5  # crosses the y faces
    print(f"{i + 1} {v[0]} {v[1]} {v[2]} {w[0]} {w[1]} {w[2]}")
