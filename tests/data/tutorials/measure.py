#!/usr/bin/env python3
"""One CSV line from a tutorial run: seed, particles inserted, bed height
(largest centre z, largest z + r, mean centre z), kinetic energy (thermo `ke`,
total translational) at the end and at the end of the second run (settled
bed of heatTransfer_1 at step 20000; grown packing at step 50001;
heatTransfer_2 at step 10000, the end of the insertion run).
If the dump has a temperature column (f_Temp[0] or f_Temp), four more
columns: heat_final (last value of the thermo column f_heattransfer, the
total thermal energy; headed heattran by LIGGGHTS, heattransfer by granroast), mean_T, min_T, max_T (particle temperatures of the
final state).
If thermo steps are given after the seed (movingMeshGran: 30000 45000 70000,
the ends of the settling run with the bucket wall, of its linear move and of
its rotation), more columns: mean_x (mean centre x of the final state), then
per step ke_STEP and erot_STEP (thermo KinEng and the rotational energy of
the tutorial's `compute 1 all erotate/sphere`, column `1` or `c_1`, in the
thermo row of that step).

usage: measure.py LOG FINAL_DUMP SEED [STEP ...]
(works on LIGGGHTS and granroast logs: reads the thermo tables and the
'inserted N particle templates' line)"""
import re
import sys

log, dump, seed = sys.argv[1:4]
steps = [int(a) for a in sys.argv[4:]]
at_step = {}  # step -> (KinEng, c_1) of the last thermo row of that step
inserted = 0
ke_by_run = []  # last KinEng of each thermo table
heat = None  # last f_heattransfer
cols = None
for line in open(log, errors="replace"):
    m = re.search(r"inserted (\d+) particle templates", line)
    if m:
        inserted += int(m.group(1))
    w = line.split()
    if w[:1] == ["Step"]:
        cols = w
        ke_by_run.append(None)
        continue
    if cols and len(w) == len(cols):
        try:
            vals = [float(v) for v in w]
        except ValueError:
            cols = None
            continue
        for k in ("KinEng", "ke"):
            if k in cols:
                ke_by_run[-1] = vals[cols.index(k)]
        if steps:
            ke_col = next(k for k in ("KinEng", "ke") if k in cols)
            rot_col = next(k for k in ("1", "c_1") if k in cols)
            at_step[int(vals[0])] = (vals[cols.index(ke_col)], vals[cols.index(rot_col)])
        # the column of f_heattransfer: LIGGGHTS cuts the name to 8 characters
        for k in ("heattran", "heattransfer", "f_heattransfer"):
            if k in cols:
                heat = vals[cols.index(k)]
    elif cols and w and not re.match(r"^-?[0-9]", w[0]):
        cols = None
lines = open(dump).read().split("ITEM: TIMESTEP")[-1].strip().split("\n")
head = lines[7].split()[2:]
rows = [dict(zip(head, map(float, l.split()))) for l in lines[8:]]
zs = [r["z"] for r in rows]
top = max(r["z"] + r["radius"] for r in rows)
ke = [k for k in ke_by_run if k is not None]
# runs: insertion (1 step), settling (heatTransfer_1, to step 20000) or growing
# (packing, to step 50001), the last run, and the appended run 0
settled = ke[1]
line = f"{seed},{inserted},{max(zs):.6g},{top:.6g},{sum(zs)/len(zs):.6g},{ke[-1]:.6g},{settled:.6g}"
tcol = next((c for c in ("f_Temp[0]", "f_Temp") if c in head), None)
if tcol:
    ts = [r[tcol] for r in rows]
    line += f",{heat:.8g},{sum(ts)/len(ts):.8g},{min(ts):.8g},{max(ts):.8g}"
if steps:
    xs = [r["x"] for r in rows]
    line += f",{sum(xs)/len(xs):.6g}"
    for st in steps:
        line += ",{:.6g},{:.6g}".format(*at_step[st])
print(line)
