# writes data.bed from the last frame (step 6000) of ../settle/dump.settle: the settled bed of
# 384 spheres with its positions, velocities and spins, written with full precision
import sys
lines = open("../settle/dump.settle").read().split("\n")
starts = [k for k, l in enumerate(lines) if l.startswith("ITEM: TIMESTEP")]
k = starts[-1]
assert int(lines[k + 1]) == 6000
n = int(lines[k + 3])
cols = lines[k + 8].split()[2:]
assert cols == "id type x y z vx vy vz omegax omegay omegaz".split(), cols
rows = [l.split() for l in lines[k + 9:k + 9 + n]]
size = {"1": ("0.004", "2500"), "2": ("0.003", "4000")}
print("LIGGGHTS data file: settled bed of 384 spheres (last frame of the settle case)\n")
print("%d atoms\n2 atom types\n" % n)
print("-0.001 0.041 xlo xhi\n-0.001 0.041 ylo yhi\n0.0 0.08 zlo zhi\n\nAtoms\n")
for r in rows:
    d, rho = size[r[1]]
    print(" ".join([r[0], r[1], d, rho] + r[2:5]))
print("\nVelocities\n")
for r in rows:
    print(" ".join([r[0]] + r[5:11]))
