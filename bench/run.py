#!/usr/bin/env python3
"""Run the benchmark cases with granroast and, when it is on PATH, LIGGGHTS
3.8.0, one after the other in this one invocation, and print a Markdown table.

    python3 bench/run.py                         # bed10k and bed3x3, 1 and 2 threads
    python3 bench/run.py --cases bed10k --steps 200 --threads 1
    python3 bench/run.py --large                 # adds bed10x10 (1.06 million spheres; slow)
    python3 bench/run.py --tutorial              # adds LIGGGHTS' heatTransfer_1 tutorial
    python3 bench/run.py --rebuild               # adds bed10k with the list rebuilt every 10 steps
    python3 bench/run.py --roasting              # adds bed10k with heat/gran/roasting (granroast alone)
    python3 bench/run.py --drum                  # adds drum10k (a rotating mesh drum)
    python3 bench/run.py --out docs/bench.md     # append the table and the machine
    python3 bench/run.py --repeat 5              # best of 5, and the median of the 5 rounds' ratios
    python3 bench/run.py --scaling-rounds 12     # and thread scaling from 12 extra rounds of granroast alone
    python3 bench/run.py --compare OLD --threads 2 --cases bed10k   # this build against another, paired rounds

Cases (see bench/in.bench_bed):

    bed10k     in.bench_bed on tests/data/bench/data.bed10k (10648 spheres, L 0.0924)
    bed3x3     in.bench_bed on the 3 x 3 tiling (95832 spheres, L 0.2772)
    bed10x10   in.bench_bed on the 10 x 10 tiling (1064800 spheres, L 0.924)
    rebuild10k in.bench_bed on data.bed10k with `neigh_modify delay 0 every 10
               check no`: the list rebuilt every 10 steps, as a flowing bed (a drum,
               a hopper) needs it; the settled bed itself rebuilds once in 2000 steps,
               so this case is what measures the rebuild (sort, ghosts, bins, search,
               history carried)
    heat1      Tutorials_public/heatTransfer_1/in.heatGran, its dump line removed
    drum10k    bench/in.bench_drum: 10097 spheres (d = 4 mm) in the lower half of a drum
               (radius 0.07 m, length 0.1 m, a 384-triangle mesh from bench/gen_drum.py)
               turned by fix move/mesh rotate at 60 rpm, with heat conduction from the
               drum at 600 K; the charge starts at rest on a lattice, so over the
               default 1000 steps it settles into the turning drum (mesh walls, the
               mesh's motion, and rebuilds as it moves)
    roast10k   in.bench_bed on data.bed10k with `fix heat/gran/roasting` (endothermic,
               roasting above the initial 290 K) in place of the conduction fix: the cost
               of granroast's own command; LIGGGHTS 3.8.0 has no such fix, so it is
               run by granroast alone (compare with bed10k)

The figure is the `Loop time` line: particle-steps/s = particles x steps /
loop time. LIGGGHTS runs serially (1 MPI process); granroast with each count
given by --threads. On a shared machine one run's speed can drift by a third
from one run to the next, so the ratio of two thread counts needs many rounds:
--scaling-rounds N runs granroast N more times on 1 and on the largest thread
count, the order swapped every round, and reports the median of the rounds'
ratios with its quartiles; each of those rounds also runs one one-thread
copy per CPU at once, each pinned to its CPU, for the machine's ceiling at
that moment (what it gives independent jobs: t1 x sum(1/t_copy), 2.0 on two
idle cores) and granroast's efficiency against it (--no-ceiling skips them).
A change of a few per cent is below that drift: --compare OTHER runs the
--granroast build and OTHER one right after the other, the order swapped
every round, --compare-rounds times (default 24) per case and thread count,
and prints the median of the rounds' loop-time ratios (OTHER over this build)
with its quartiles; nothing else is run.
Peak resident memory comes from /usr/bin/time -v when it
exists, else from the kernel's rusage of the child (os.wait4). Only the
Python standard library is used. Tilings are written to bench/.cache/.
"""
import argparse
import datetime
import os
import re
import shutil
import subprocess
import sys
import tempfile

HERE = os.path.dirname(os.path.abspath(__file__))
ROOT = os.path.dirname(HERE)
CACHE = os.path.join(HERE, ".cache")
BED10K = os.path.join(ROOT, "tests", "data", "bench", "data.bed10k")
SCRIPT = os.path.join(HERE, "in.bench_bed")
DRUM_SCRIPT = os.path.join(HERE, "in.bench_drum")
TUTORIAL = "/usr/share/doc/liggghts/examples/LIGGGHTS/Tutorials_public/heatTransfer_1"
SIDE = 0.0924

# name: (tiling n or None for the tutorial, default steps)
CASES = {
    "bed10k": (1, 1000),
    "bed3x3": (3, 200),
    "bed10x10": (10, 20),
    "rebuild10k": (1, 1000),
    "heat1": (None, None),
    "roast10k": (1, 1000),
    "drum10k": ("drum", 1000),
}
# cases that run in.bench_bed with lines replaced: the line starting with the key by the value
EDITS = {
    "rebuild10k": {"neigh_modify": "neigh_modify delay 0 every 10 check no"},
    "roast10k": {"fix ht all heat/gran/conduction": "\n".join([
        "fix rh all property/global roastHeat peratomtype -2.0e5",
        "fix rt all property/global roastTemp peratomtype 290",
        "fix ht all heat/gran/roasting initial_temperature 290"])},
}
# cases LIGGGHTS 3.8.0 cannot run (granroast's own commands)
GRANROAST_ONLY = {"roast10k"}
DEFAULT_CASES = ["bed10k", "bed3x3"]

# granroast's warning after a run some of whose steps went to one thread (cores busy)
ONE_THREAD_RE = re.compile(r"(\d+) of this run's (\d+) steps ran on one thread")
# runs of this invocation that went to one thread for some steps: (label, steps, of)
ONE_THREAD_RUNS = []
LOOP_RE = re.compile(r"^Loop time of ([0-9.eE+-]+) on (\d+) procs for (\d+) steps with (\d+) atoms", re.M)


def case_script(case):
    """in.bench_bed, or for a case of EDITS a copy in bench/.cache with its lines
    replaced."""
    if case not in EDITS:
        return SCRIPT
    with open(SCRIPT) as f:
        lines = f.read().split("\n")
    out = lines
    for start, repl in EDITS[case].items():
        edited = [repl if l.startswith(start) else l for l in out]
        if edited == out:
            sys.exit("%s has no line starting with '%s' to replace" % (SCRIPT, start))
        out = edited
    os.makedirs(CACHE, exist_ok=True)
    path = os.path.join(CACHE, "in.bench_bed.%s" % case)
    with open(path, "w") as f:
        f.write("\n".join(out))
    return path


def data_file(n):
    """The data file of an n x n tiling (generated once into the cache)."""
    if n == 1:
        return BED10K
    path = os.path.join(CACHE, "data.bed%dx%d" % (n, n))
    if not os.path.exists(path):
        os.makedirs(CACHE, exist_ok=True)
        tmp = path + ".tmp"
        subprocess.run([sys.executable, os.path.join(HERE, "tile.py"), str(n), tmp, BED10K], check=True)
        os.replace(tmp, path)
    return path


def drum_args(steps):
    """The folder (made once in the cache by gen_drum.py) and the arguments (less the
    program and -threads) of the drum case for `steps` steps."""
    d = os.path.join(CACHE, "drum")
    if not os.path.exists(os.path.join(d, "data.drum10k")):
        subprocess.run([sys.executable, os.path.join(HERE, "gen_drum.py"), d], check=True)
    return d, ["-in", DRUM_SCRIPT, "-var", "nsteps", str(steps), "-log", "none"]


def tutorial_dir(src):
    """A copy of the heatTransfer_1 tutorial with its VTK dump removed, in the cache."""
    script = os.path.join(src, "in.heatGran")
    if not os.path.exists(script):
        return None
    d = os.path.join(CACHE, "heatTransfer_1")
    os.makedirs(os.path.join(d, "post"), exist_ok=True)
    lines = open(script).read().split("\n")
    out = [("# (removed by bench/run.py) " + l) if l.split()[:1] == ["dump"] else l for l in lines]
    with open(os.path.join(d, "in.heatGran"), "w") as f:
        f.write("\n".join(out))
    return d


def run_measured(cmd, cwd):
    """Run cmd; return (stdout+stderr text, exit code, peak RSS in KiB, user+sys CPU s, wall s)."""
    timev = "/usr/bin/time" if os.path.exists("/usr/bin/time") else None
    t0 = datetime.datetime.now()
    if timev:
        fd, tf = tempfile.mkstemp(prefix="time-", suffix=".txt")
        os.close(fd)
        p = subprocess.run([timev, "-v", "-o", tf] + cmd, cwd=cwd, stdout=subprocess.PIPE,
                           stderr=subprocess.STDOUT, text=True, errors="replace")
        wall = (datetime.datetime.now() - t0).total_seconds()
        rep = open(tf).read()
        os.unlink(tf)
        m = re.search(r"Maximum resident set size \(kbytes\): (\d+)", rep)
        u = re.search(r"User time \(seconds\): ([0-9.]+)", rep)
        s = re.search(r"System time \(seconds\): ([0-9.]+)", rep)
        rss = int(m.group(1)) if m else None
        cpu = float(u.group(1)) + float(s.group(1)) if u and s else None
        return p.stdout, p.returncode, rss, cpu, wall
    p = subprocess.Popen(cmd, cwd=cwd, stdout=subprocess.PIPE, stderr=subprocess.STDOUT)
    out = p.stdout.read().decode(errors="replace")
    _, status, ru = os.wait4(p.pid, 0)
    p.returncode = os.waitstatus_to_exitcode(status)
    wall = (datetime.datetime.now() - t0).total_seconds()
    # ru_maxrss is in KiB on Linux
    return out, p.returncode, ru.ru_maxrss, ru.ru_utime + ru.ru_stime, wall


def parse_loop(text):
    """The last `Loop time` line: (seconds, steps, atoms), or None."""
    m = list(LOOP_RE.finditer(text))
    if not m:
        return None
    g = m[-1]
    return float(g.group(1)), int(g.group(3)), int(g.group(4))


def last_thermo(text):
    """The last thermo row before the last Loop line (to check both programs agree)."""
    head = text[: list(LOOP_RE.finditer(text))[-1].start()] if LOOP_RE.search(text) else text
    rows = [l.split() for l in head.split("\n") if l.strip()]
    for r in reversed(rows):
        if r and re.fullmatch(r"-?\d+", r[0]):
            return r
    return None


def one(program, exe_args, cwd, label):
    out, rc, rss, cpu, wall = run_measured(exe_args, cwd)
    loop = parse_loop(out)
    if rc != 0 or loop is None:
        tail = "\n".join(out.strip().split("\n")[-6:])
        print("  %s %s failed (exit %s):\n%s" % (program, label, rc, tail), file=sys.stderr)
        return {"ok": False, "error": tail, "rc": rc}
    secs, steps, atoms = loop
    rate = atoms * steps / secs if secs > 0 else float("nan")
    one_thread = list(ONE_THREAD_RE.finditer(out))
    busy = ""
    if one_thread:
        n, of = sum(int(m.group(1)) for m in one_thread), sum(int(m.group(2)) for m in one_thread)
        ONE_THREAD_RUNS.append(("%s %s" % (program, label), n, of))
        busy = " (%d of %d steps on one thread: cores busy)" % (n, of)
    print("  %-9s %-8s %8.3f s loop, %8.3f s CPU, %s KiB peak, %.4g particle-steps/s%s"
          % (program, label, secs, cpu or float("nan"), rss, rate, busy), file=sys.stderr)
    return {"ok": True, "loop": secs, "steps": steps, "atoms": atoms, "rate": rate,
            "rss": rss, "cpu": cpu, "wall": wall, "thermo": last_thermo(out)}


def best(runs):
    """Of repeated runs, the one with the shortest loop time (peak memory: the largest)."""
    ok = [r for r in runs if r["ok"]]
    if not ok:
        return runs[-1]
    b = dict(min(ok, key=lambda r: r["loop"]))
    b["rss"] = max(r["rss"] or 0 for r in ok) or None
    b["repeats"] = len(ok)
    return b


def median(xs):
    xs = sorted(xs)
    n = len(xs)
    if n == 0:
        return None
    return xs[n // 2] if n % 2 else 0.5 * (xs[n // 2 - 1] + xs[n // 2])


def round_ratios(a_runs, b_runs):
    """Per round (the runs of one repeat, made one right after the other): b's loop time over
    a's, i.e. how many times faster a ran in that round; rounds where either failed are left out."""
    return [b["loop"] / a["loop"] for a, b in zip(a_runs, b_runs)
            if a["ok"] and b["ok"] and a["loop"] > 0]


def quartiles(xs):
    """The first and third quartiles of `xs` (the medians of its lower and upper halves)."""
    xs = sorted(xs)
    h = len(xs) // 2
    return median(xs[:h] or xs), median(xs[len(xs) - h:] or xs)


def copies_at_once(gr, args, cwd, cpus):
    """One one-thread granroast per CPU of `cpus`, each pinned to its CPU, all started at once:
    their loop times (None when one failed)."""
    procs = []
    for c in cpus:
        procs.append(subprocess.Popen([gr] + args + ["-threads", "1"], cwd=cwd, stdout=subprocess.PIPE,
                                      stderr=subprocess.STDOUT, text=True, errors="replace",
                                      preexec_fn=lambda c=c: os.sched_setaffinity(0, {c})))
    times = []
    for p in procs:
        out = p.communicate()[0]
        loop = parse_loop(out)
        times.append(loop[0] if p.returncode == 0 and loop and loop[0] > 0 else None)
    return None if None in times else times


# the cross-core round trip (crates/bench/src/bin/core_round_trip.rs) above which the two
# vCPUs count as far apart: 80-200 ns near, 350-680 ns far on the 2026-12-17/18 machine
FAR_NS = 250.0


def round_trip(gr):
    """The cross-core round trip in ns from core_round_trip, next to granroast or in the
    workspace's release build (built once with cargo when neither has it), or None."""
    target = os.environ.get("CARGO_TARGET_DIR") or os.path.join(ROOT, "target")
    places = [os.path.join(os.path.dirname(gr), "core_round_trip"),
              os.path.join(target, "release", "core_round_trip")]
    found = [p for p in places if os.path.exists(p)]
    if not found and not getattr(round_trip, "tried", False):
        round_trip.tried = True
        subprocess.run(["cargo", "build", "--release", "-p", "granroast-bench", "--bin", "core_round_trip"],
                       cwd=ROOT, capture_output=True)
        found = [p for p in places if os.path.exists(p)]
    if not found:
        return None
    try:
        out = subprocess.run([found[0]], capture_output=True, text=True, timeout=30).stdout
        return float(out.strip())
    except (OSError, ValueError, subprocess.TimeoutExpired):
        return None


def scaling(gr, args, cwd, label, top, rounds, ceiling):
    """`rounds` rounds of granroast on 1 and on `top` threads, the order swapped every round: the
    note with the median of the rounds' ratios (one thread's loop time over `top` threads').

    With `ceiling`, each round also runs `top` one-thread copies at once, one pinned to each of
    `top` CPUs: what the machine gives `top` independent jobs at that moment,
    `t1 * sum(1 / t_copy)` times one job's throughput (2.0 on two idle cores), and the note adds
    its median and the median of the rounds' efficiencies (ratio over ceiling).

    Each round first times a cache line's round trip between two cores (`core_round_trip`,
    built with the workspace); the note gives the ratio of the rounds with the cores near each
    other and of those with them far apart (above FAR_NS), when both kinds occur."""
    print("%s, thread scaling:" % label, file=sys.stderr)
    cpus = sorted(os.sched_getaffinity(0))[:top] if hasattr(os, "sched_getaffinity") else []
    ceiling = ceiling and len(cpus) == top
    ratios, ceilings, effs, trips = [], [], [], []
    for r in range(rounds):
        trip = round_trip(gr)
        if trip is not None:
            print("  cores: a line's round trip %.0f ns (%s)" % (trip, "far" if trip > FAR_NS else "near"),
                  file=sys.stderr)
        order = [1, top] if r % 2 == 0 else [top, 1]
        got = {t: one("granroast", [gr] + args + ["-threads", str(t)], cwd, "%d thr" % t) for t in order}
        if not (got[1]["ok"] and got[top]["ok"] and got[top]["loop"] > 0):
            continue
        ratio = got[1]["loop"] / got[top]["loop"]
        ratios.append(ratio)
        trips.append(trip)
        if ceiling:
            times = copies_at_once(gr, args, cwd, cpus)
            if times:
                c = got[1]["loop"] * sum(1.0 / t for t in times)
                ceilings.append(c)
                effs.append(ratio / c)
                print("  %d one-thread copies at once: %s s loop; ceiling %.2fx, efficiency %.2f"
                      % (top, ", ".join("%.3f" % t for t in times), c, ratio / c), file=sys.stderr)
    if not ratios:
        return "%s: thread scaling not measured (the runs failed)" % label
    q1, q3 = quartiles(ratios)
    note = ("%s: %d threads against 1 over %d alternating rounds of granroast alone: %.2fx (median of the rounds' "
            "ratios; quartiles %.2fx and %.2fx)" % (label, top, len(ratios), median(ratios), q1, q3))
    if ceilings:
        c1, c3 = quartiles(ceilings)
        note += ("; %d one-thread copies pinned one per CPU, at once, in the same rounds: ceiling %.2fx (quartiles "
                 "%.2fx and %.2fx), efficiency %.2f (median of the rounds' ratio over ceiling)"
                 % (top, median(ceilings), c1, c3, median(effs)))
    return note + by_mode(ratios, trips, "%.2fx")


def by_mode(values, trips, fmt):
    """The note's part with the median of `values` over the rounds with the cores near each
    other and over those with them far apart (`trips`: each round's round trip in ns, None
    when not measured), each with `fmt`; empty when no round was measured."""
    near = [x for x, t in zip(values, trips) if t is not None and t <= FAR_NS]
    far = [x for x, t in zip(values, trips) if t is not None and t > FAR_NS]
    if not (near or far):
        return ""
    note = "; by the cores' round trip (above %.0f ns: far):" % FAR_NS
    for name, group in (("near", near), ("far", far)):
        if group:
            note += (" %s %d round(s) " + fmt) % (name, len(group), median(group))
    return note


def bed_args(case, n, steps):
    """The command-line arguments (less the program and -threads) of bed case `case` on the
    n x n tiling for `steps` steps, run in CACHE (which this makes)."""
    os.makedirs(CACHE, exist_ok=True)
    return ["-in", case_script(case), "-var", "datafile", data_file(n), "-var", "L", "%g" % (n * SIDE),
            "-var", "nsteps", str(steps), "-log", "none"]


def compare(gr, other, args, cwd, label, threads, rounds):
    """`rounds` paired rounds of the builds `gr` and `other` on `threads` threads, the order
    swapped every round: the note with the median of the rounds' ratios of `other`'s loop time
    over `gr`'s (below 1: `other` is faster) and its quartiles. On more than one thread each
    round first times the cores' round trip, and the note gives the near and far rounds'
    medians apart (the two-thread step depends on it, see docs/performance.md, Noise)."""
    print("%s, %d thread(s), %s against %s:" % (label, threads, other, gr), file=sys.stderr)
    ratios, trips = [], []
    for r in range(rounds):
        trip = round_trip(gr) if threads > 1 else None
        if trip is not None:
            print("  cores: a line's round trip %.0f ns (%s)" % (trip, "far" if trip > FAR_NS else "near"),
                  file=sys.stderr)
        order = [("this", gr), ("other", other)]
        if r % 2:
            order.reverse()
        got = {name: one(name, [exe] + args + ["-threads", str(threads)], cwd, "%d thr" % threads)
               for name, exe in order}
        if got["this"]["ok"] and got["other"]["ok"] and got["this"]["loop"] > 0:
            ratios.append(got["other"]["loop"] / got["this"]["loop"])
            trips.append(trip)
    if not ratios:
        return "%s, %d thread(s): not compared (the runs failed)" % (label, threads)
    q1, q3 = quartiles(ratios)
    return ("%s, %d thread(s): %s takes %.4f of %s's loop time (median of %d paired rounds; "
            "quartiles %.4f and %.4f)" % (label, threads, other, median(ratios), gr, len(ratios), q1, q3)
            + by_mode(ratios, trips, "%.4f"))


def machine_info(commit=""):
    info = {}
    try:
        lscpu = subprocess.run(["lscpu"], stdout=subprocess.PIPE, text=True).stdout
        for key in ("Model name", "CPU(s)", "Thread(s) per core", "Core(s) per socket", "Socket(s)", "Hypervisor vendor"):
            m = re.search(r"^%s:\s*(.+)$" % re.escape(key), lscpu, re.M)
            if m:
                info[key] = m.group(1).strip()
    except OSError:
        pass
    if commit:
        info["commit"] = commit
    else:
        try:
            info["commit"] = subprocess.run(["git", "rev-parse", "--short", "HEAD"], cwd=ROOT,
                                            stdout=subprocess.PIPE, stderr=subprocess.DEVNULL,
                                            text=True).stdout.strip() or "?"
            dirty = subprocess.run(["git", "status", "--porcelain", "--untracked-files=no"], cwd=ROOT,
                                   stdout=subprocess.PIPE, stderr=subprocess.DEVNULL, text=True).stdout.strip()
            if dirty:
                info["commit"] += " (with uncommitted changes)"
        except OSError:
            pass
    info["date"] = datetime.datetime.now().astimezone().strftime("%Y-%m-%d %H:%M %Z")
    try:
        info["load"] = open("/proc/loadavg").read().split()[0]
    except OSError:
        pass
    return info


def fmt_rate(r):
    return "%.3g M" % (r / 1e6) if r >= 1e6 else "%.3g k" % (r / 1e3)


def mib(kib):
    return "%.1f" % (kib / 1024.0) if kib else "?"


def per_particle(kib, n):
    return "%.0f" % (kib * 1024.0 / n) if kib and n else "?"


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--steps", default="",
                    help="steps: one number for every bed case, or CASE=N,... (defaults bed10k=1000, bed3x3=200, bed10x10=20)")
    ap.add_argument("--threads", default="1,2", help="granroast thread counts, comma-separated (default 1,2)")
    ap.add_argument("--cases", default="", help="comma-separated case names (default bed10k,bed3x3; see --help)")
    ap.add_argument("--large", action="store_true", help="also run bed10x10 (1.06 million spheres; slow)")
    ap.add_argument("--tutorial", action="store_true", help="also run LIGGGHTS' heatTransfer_1 tutorial (heat1)")
    ap.add_argument("--rebuild", action="store_true", help="also run rebuild10k (bed10k, the list rebuilt every 10 steps)")
    ap.add_argument("--roasting", action="store_true", help="also run roast10k (bed10k with heat/gran/roasting; granroast alone)")
    ap.add_argument("--drum", action="store_true", help="also run drum10k (a rotating mesh drum)")
    ap.add_argument("--tutorial-dir", default=TUTORIAL, help="where heatTransfer_1/in.heatGran is")
    ap.add_argument("--repeat", type=int, default=1, help="run each program this many times per case and keep the fastest")
    ap.add_argument("--granroast", default=os.path.join(ROOT, "target", "release", "granroast"),
                    help="granroast executable (default target/release/granroast)")
    ap.add_argument("--liggghts", default=shutil.which("liggghts") or "",
                    help="LIGGGHTS executable (default: liggghts on PATH; empty: skip it)")
    ap.add_argument("--no-liggghts", action="store_true", help="run granroast only")
    ap.add_argument("--commit", default="",
                    help="label for the measured source (default: git rev-parse --short HEAD, marked when the tree has changes)")
    ap.add_argument("--out", default="", help="append the table and the machine info to this file")
    ap.add_argument("--scaling-rounds", type=int, default=0,
                    help="also run granroast this many rounds on 1 and on the largest --threads count (order "
                         "swapped every round) and report the median ratio of the two (the bed cases)")
    ap.add_argument("--no-ceiling", action="store_true",
                    help="in the scaling rounds, skip the one-thread copies run at once (the machine's ceiling)")
    ap.add_argument("--compare", default="",
                    help="another granroast executable: run it and --granroast in paired rounds (order swapped "
                         "every round) on each bed case and --threads count, print the median ratio of their "
                         "loop times, and nothing else")
    ap.add_argument("--compare-rounds", type=int, default=24, help="rounds of --compare (default 24)")
    a = ap.parse_args()

    cases = [c for c in a.cases.split(",") if c] or list(DEFAULT_CASES)
    if a.large and "bed10x10" not in cases:
        cases.append("bed10x10")
    if a.rebuild and "rebuild10k" not in cases:
        cases.append("rebuild10k")
    if a.roasting and "roast10k" not in cases:
        cases.append("roast10k")
    if a.drum and "drum10k" not in cases:
        cases.append("drum10k")
    if a.tutorial and "heat1" not in cases:
        cases.append("heat1")
    for c in cases:
        if c not in CASES:
            ap.error("unknown case %s (known: %s)" % (c, ", ".join(CASES)))
    steps = {k: v[1] for k, v in CASES.items()}
    if a.steps:
        if "=" in a.steps:
            for kv in a.steps.split(","):
                k, v = kv.split("=")
                steps[k] = int(v)
        else:
            for k in ("bed10k", "bed3x3", "bed10x10", "rebuild10k", "roast10k", "drum10k"):
                steps[k] = int(a.steps)
    threads = [int(t) for t in a.threads.split(",") if t]
    gr = os.path.abspath(a.granroast)
    if not os.path.exists(gr):
        sys.exit("no granroast at %s: build it with cargo build --release" % gr)
    lg = "" if a.no_liggghts else a.liggghts
    if a.compare:
        other = os.path.abspath(a.compare)
        if not os.path.exists(other):
            sys.exit("no granroast at %s (--compare)" % other)
        for case in cases:
            n, _ = CASES[case]
            if n is None:
                print("%s: not compared (only the bed cases are)" % case)
                continue
            cwd, args = drum_args(steps[case]) if n == "drum" else (CACHE, bed_args(case, n, steps[case]))
            for t in threads:
                print("- " + compare(gr, other, args, cwd, case, t, max(1, a.compare_rounds)))
        return

    rows, notes = [], []
    for case in cases:
        n, _ = CASES[case]
        if n is None:
            d = tutorial_dir(a.tutorial_dir)
            if d is None:
                notes.append("heat1: skipped, no in.heatGran under %s" % a.tutorial_dir)
                continue
            cwd, args, label = d, ["-in", "in.heatGran", "-log", "none"], "heat1"
        elif n == "drum":
            cwd, args = drum_args(steps[case])
            label = case
        else:
            cwd = CACHE
            args = bed_args(case, n, steps[case])
            label = case
        print("%s:" % label, file=sys.stderr)
        g_runs = {t: [] for t in threads}
        l_runs = []
        for _ in range(max(1, a.repeat)):
            for t in threads:
                g_runs[t].append(one("granroast", [gr] + args + ["-threads", str(t)], cwd, "%d thr" % t))
            if lg and case not in GRANROAST_ONLY:
                l_runs.append(one("LIGGGHTS", [lg] + args, cwd, "1 proc"))
        lb = best(l_runs) if l_runs else None
        for t in threads:
            gb = best(g_runs[t])
            if not gb["ok"]:
                if case == "heat1":
                    notes.append("heat1: skipped, granroast rejects the script: %s"
                                 % gb["error"].strip().split("\n")[-1])
                    break
                notes.append("%s: granroast failed with %d thread(s): %s" % (case, t, gb["error"].strip().split("\n")[-1]))
                continue
            gb["rounds_vs_liggghts"] = median(round_ratios(g_runs[t], l_runs)) if l_runs else None
            gb["rounds_vs_1thr"] = (median(round_ratios(g_runs[t], g_runs[1]))
                                    if t != 1 and 1 in g_runs else None)
            rows.append((case, t, gb, lb))
        if lb is not None and not lb["ok"]:
            notes.append("%s: LIGGGHTS failed: %s" % (case, lb["error"].strip().split("\n")[-1]))
        top = max(threads)
        if a.scaling_rounds > 0 and n is not None and top > 1:
            notes.append(scaling(gr, args, cwd, label, top, a.scaling_rounds, not a.no_ceiling))

    info = machine_info(a.commit)
    out = []
    out.append("| case | particles | steps | threads | granroast particle-steps/s | LIGGGHTS particle-steps/s (1 proc) "
               "| ratio granroast/LIGGGHTS | ratio, median of rounds | granroast loop s | LIGGGHTS loop s | granroast process CPU s | LIGGGHTS process CPU s | granroast peak RSS MiB "
               "| LIGGGHTS peak RSS MiB | granroast B/particle | LIGGGHTS B/particle | final thermo equal |")
    out.append("|---|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|:---:|")
    for case, t, g, l in rows:
        lok = l is not None and l["ok"]
        same = "n/a"
        if lok and g.get("thermo") and l.get("thermo"):
            same = "yes" if g["thermo"] == l["thermo"] else "no"
        rr = g.get("rounds_vs_liggghts")
        out.append("| %s | %d | %d | %d | %s | %s | %s | %s | %.3f | %s | %s | %s | %s | %s | %s | %s | %s |" % (
            case, g["atoms"], g["steps"], t, fmt_rate(g["rate"]),
            fmt_rate(l["rate"]) if lok else "-",
            "%.2f" % (g["rate"] / l["rate"]) if lok else "-",
            "%.2f" % rr if lok and rr else "-",
            g["loop"], "%.3f" % l["loop"] if lok else "-",
            "%.2f" % g["cpu"] if g.get("cpu") is not None else "?",
            ("%.2f" % l["cpu"] if l.get("cpu") is not None else "?") if lok else "-",
            mib(g["rss"]), mib(l["rss"]) if lok else "-",
            per_particle(g["rss"], g["atoms"]), per_particle(l["rss"], l["atoms"]) if lok else "-",
            same))
    # marginal memory per particle between the smallest and the largest bed case
    beds = {}
    for case, t, g, l in rows:
        if case.startswith("bed"):
            beds.setdefault(case, (g, l))
    if len(beds) >= 2:
        ks = sorted(beds, key=lambda k: beds[k][0]["atoms"])
        (g0, l0), (g1, l1) = beds[ks[0]], beds[ks[-1]]
        dn = g1["atoms"] - g0["atoms"]
        if g0["rss"] and g1["rss"] and dn > 0:
            s = "Marginal memory per particle (%s -> %s): granroast %.0f B" % (
                ks[0], ks[-1], (g1["rss"] - g0["rss"]) * 1024.0 / dn)
            if l0 and l1 and l0["ok"] and l1["ok"] and l0["rss"] and l1["rss"]:
                s += ", LIGGGHTS %.0f B" % ((l1["rss"] - l0["rss"]) * 1024.0 / dn)
            notes.append(s)
    best_1 = {case: g for case, t, g, l in rows if t == 1}
    for case, t, g, l in rows:
        if g.get("rounds_vs_1thr") and case in best_1:
            notes.append("%s: %d threads against 1: %.2fx (best runs), %.2fx (median of rounds)" % (
                case, t, g["rate"] / best_1[case]["rate"], g["rounds_vs_1thr"]))
    for case, t, g, l in rows:
        notes.append("%s, %d thread(s): granroast %.1f ns/particle-step%s" % (
            case, t, 1e9 / g["rate"],
            (", LIGGGHTS %.1f ns/particle-step" % (1e9 / l["rate"])) if l and l["ok"] else ""))
    rep = max([r[2].get("repeats", 1) for r in rows] or [1])
    machine = ("Machine: %s, %s CPU(s) (%s core(s)/socket, %s socket(s))%s; load average at the end %s; %s; commit %s; "
               "best of %d run(s) per program (a round: each program once, one right after the other; the median of the "
               "rounds' ratios is steadier than the ratio of the best runs when the machine's speed drifts); granroast and "
               "LIGGGHTS measured one after the other in this one run of bench/run.py.") % (
                  info.get("Model name", "?"), info.get("CPU(s)", "?"), info.get("Core(s) per socket", "?"),
                  info.get("Socket(s)", "?"),
                  (", %s guest" % info["Hypervisor vendor"]) if "Hypervisor vendor" in info else "",
                  info.get("load", "?"), info.get("date", "?"), info.get("commit", "?"), rep)
    if ONE_THREAD_RUNS:
        notes.append("runs in which granroast found a core shared and ran some steps on one thread: %s" % "; ".join(
            "%s %d of %d steps" % r for r in ONE_THREAD_RUNS))
    else:
        notes.append("no granroast run found a core shared (every multi-thread run used all its threads)")
    text = "\n".join(out) + "\n\n" + machine + "\n" + "".join("\n- " + s for s in notes) + "\n"
    print(text)
    if a.out:
        with open(a.out, "a") as f:
            f.write("\n" + text)


if __name__ == "__main__":
    main()
