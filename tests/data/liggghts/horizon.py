#!/usr/bin/env python3
"""Compare two LIGGGHTS custom dumps frame by frame (pure Python).

usage: horizon.py DUMP_A DUMP_B [--tol 1e-9] [--skip x,y,ix,iy]

For each dumped step, every column after id and type (less the skipped
ones) is compared; the difference is taken relative to the largest
magnitude of that column in DUMP_A's frame.  Prints the first step where
any column differs at all, the first step where one differs by more than
tol, and per step the worst relative difference and its column.
In periodic dimensions skip x/y/ix/iy: LIGGGHTS wraps them only at
neighbor-list rebuilds, which depend on the skin.
"""
import sys


def frames(path):
    out = []
    with open(path) as f:
        lines = f.read().split("\n")
    i = 0
    while i < len(lines):
        if lines[i].startswith("ITEM: TIMESTEP"):
            step = int(lines[i + 1])
            n = int(lines[i + 3])
            j = i + 4
            while not lines[j].startswith("ITEM: ATOMS"):
                j += 1
            cols = lines[j].split()[2:]
            data = [[float(v) for v in l.split()] for l in lines[j + 1:j + 1 + n]]
            out.append((step, cols, data))
            i = j + 1 + n
        else:
            i += 1
    return out


def main():
    args = sys.argv[1:]
    tol, skip = 1e-9, set()
    if "--tol" in args:
        k = args.index("--tol"); tol = float(args[k + 1]); del args[k:k + 2]
    if "--skip" in args:
        k = args.index("--skip"); skip = set(args[k + 1].split(",")); del args[k:k + 2]
    a, b = frames(args[0]), frames(args[1])
    first_any = first_tol = last_ok = None
    report = []
    for (sa, ca, da), (sb, cb, db) in zip(a, b):
        assert sa == sb and ca == cb and len(da) == len(db), (sa, sb)
        assert all(ra[0] == rb[0] for ra, rb in zip(da, db))
        rel, worst = 0.0, "-"
        for k in range(2, len(ca)):
            if ca[k] in skip:
                continue
            scale = max(abs(r[k]) for r in da) or 1.0
            dk = max(abs(ra[k] - rb[k]) for ra, rb in zip(da, db)) / scale
            if dk > rel:
                rel, worst = dk, ca[k]
        report.append((sa, rel, worst))
        if rel > 0 and first_any is None:
            first_any = sa
        if rel > tol and first_tol is None:
            first_tol = sa
        if first_tol is None:
            last_ok = sa
    print("frames compared:", len(report), " skipped columns:", ",".join(sorted(skip)) or "none")
    print("first step with any difference:", first_any)
    print("first step over %g: %s" % (tol, first_tol))
    print("last step agreeing to %g: %s" % (tol, last_ok))
    for s, r, w in report:
        print("  step %d  max rel diff %.3g (%s)" % (s, r, w))


if __name__ == "__main__":
    main()
