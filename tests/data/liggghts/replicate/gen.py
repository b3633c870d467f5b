# writes data.bed75 (to stdout) from data.settled, the bed in.settle writes: the Atoms and
# Velocities rows sorted by ID, so that LIGGGHTS (with atom_modify sort 0 0.0) keeps the
# particles in ID order, as granroast orients its pairs
import sys
lines = open("data.settled").read().split("\n")
out = []; i = 0
while i < len(lines):
    out.append(lines[i])
    if lines[i].startswith(("Atoms", "Velocities")):
        out.append(lines[i + 1]); j = i + 2; rows = []
        while j < len(lines) and lines[j].strip():
            rows.append(lines[j]); j += 1
        rows.sort(key=lambda r: int(r.split()[0]))
        out.extend(rows); i = j
        continue
    i += 1
sys.stdout.write("\n".join(out))
