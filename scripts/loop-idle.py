"""Where the pipelined closed loop leaves a core idle, from the scheduler's own record.

    python3 scripts/loop-idle.py [--seconds 10] [--cpus 0,1] [--bench PATH]

Runs `cargo bench --bench closed_loop` (the default vision scenario, pipelined then sequential)
under `perf sched record`, keeps the pipelined run's stretch of wall time (from the first to the
last switch of its `rally-planner` thread, which only the pipelined loop has), and prints:

- each thread's CPU time in that stretch (the run's pools are `rally-plan-*` and
  `rally-filter-*`, its stages `rally-planner` and `rally-vision`, the loop the bench's main
  thread);
- the cores' idle time, and for every idle moment what the other cores were running then. Idle
  while only `rally-vision` runs means the loop waits for a frame's map (the planner's next job
  needs the estimate that map updates); idle while only a pool runs means a serial or
  unbalanced part of that stage is what the loop waits for.

Only the bench's own threads count as the loop's; anything else shows as "other". The cores
are those the bench may run on: `--cpus` pins it (with `taskset`) and records only those, which a
machine with more cores than the loop's two needs for the idle time to mean anything.

Needs `perf` (linux-perf) with the right to record scheduler events (root, or
kernel.perf_event_paranoid at -1). Timing only: results never depend on it.
"""
import argparse
import bisect
import collections
import glob
import os
import re
import subprocess
import sys
import tempfile

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))


def bench_binary():
    """The closed-loop bench, built if needed (the newest executable cargo left)."""
    subprocess.run(["cargo", "bench", "--bench", "closed_loop", "--no-run"], cwd=ROOT, check=True)
    found = [
        f for f in glob.glob(os.path.join(ROOT, "target/release/deps/closed_loop-*"))
        if os.access(f, os.X_OK) and not f.endswith(".d")
    ]
    if not found:
        sys.exit("loop-idle: cargo built no closed_loop bench under target/release/deps")
    return max(found, key=os.path.getmtime)


def switches(data):
    """(end s, cpu, task, tid, pid, run s) for every scheduler switch in `perf sched timehist`
    (pid None where the line names none: a process's main thread, the idle task)."""
    out = subprocess.run(
        ["perf", "sched", "timehist", "-i", data], capture_output=True, text=True, check=True
    ).stdout
    row = re.compile(r"\s*([\d.]+)\s+\[(\d+)\]\s+(.+?)\s+([\d.]+)\s+([\d.]+)\s+([\d.]+)\s*$")
    recs = []
    for line in out.splitlines():
        m = row.match(line)
        if not m:
            continue
        t, cpu, name, _wait, _delay, run = m.groups()
        name = name.strip()
        task = re.sub(r"\[.*", "", name)
        ids = re.search(r"\[(-?\d+)(?:/(-?\d+))?\]", name)
        tid = int(ids.group(1)) if ids else None
        pid = int(ids.group(2)) if ids and ids.group(2) else None
        if task.startswith("<idle>"):
            task = "<idle>"
        recs.append((float(t), int(cpu), task, tid, pid, float(run) / 1e3))
    return recs


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("--seconds", type=float, default=10.0, help="simulated seconds each way (RALLY_BENCH_SECONDS)")
    ap.add_argument("--cpus", help="CPUs to pin the bench to and record, as taskset takes them (default: every CPU this process may use)")
    ap.add_argument("--bench", help="the closed_loop bench binary (default: build it)")
    args = ap.parse_args()
    if args.cpus and not re.fullmatch(r"\d+(-\d+)?(,\d+(-\d+)?)*", args.cpus):
        sys.exit(f"loop-idle: --cpus {args.cpus!r} is not a CPU list such as 0,1 or 0-1")
    bench = args.bench or bench_binary()
    env = dict(os.environ, RALLY_BENCH_SECONDS=str(args.seconds))
    env.setdefault("LP_NUM_THREADS", "0")
    with tempfile.TemporaryDirectory() as d:
        data = os.path.join(d, "sched.data")
        pin = ["-C", args.cpus, "--", "taskset", "-c", args.cpus] if args.cpus else ["--"]
        rec = subprocess.run(
            ["perf", "sched", "record", "-o", data, *pin, bench, "--bench"],
            cwd=ROOT, env=env, capture_output=True, text=True,
        )
        if rec.returncode != 0:
            sys.exit(f"loop-idle: perf sched record failed (perf installed, and allowed to record?):\n{rec.stderr}")
        for line in rec.stdout.splitlines():
            if line.startswith("| pipelined") or line.startswith("| loop"):
                print(line)
        recs = switches(data)
    planner = [r for r in recs if r[2] == "rally-planner" and r[4] is not None]
    if not planner:
        sys.exit("loop-idle: no rally-planner thread in the record (was the loop pipelined?)")
    bench_pid = planner[0][4]
    t0, t1 = min(r[0] for r in planner), max(r[0] for r in planner)
    wall = t1 - t0

    def label(task, tid, pid):
        """The bench's threads by name, the idle task, and everything else as "other"."""
        if task == "<idle>":
            return task
        return task if bench_pid in (pid, tid) else "other"

    if args.cpus:
        cpus = sorted({r[1] for r in recs})
    else:
        cpus = sorted(os.sched_getaffinity(0))
    # Each switch closes a slice [end - run, end] of its task on its CPU.
    lanes = {
        c: sorted((t - r, t, label(task, tid, pid)) for t, cc, task, tid, pid, r in recs if cc == c)
        for c in cpus
    }
    starts = {c: [s for s, _, _ in lanes[c]] for c in cpus}

    def on(c, t):
        i = bisect.bisect_right(starts[c], t) - 1
        if i >= 0 and lanes[c][i][0] <= t <= lanes[c][i][1]:
            return lanes[c][i][2]
        return "<none>"

    cpu_time = collections.Counter()
    idle_with = collections.Counter()
    for c in cpus:
        for s, e, task in lanes[c]:
            s, e = max(s, t0), min(e, t1)
            if e <= s:
                continue
            cpu_time[task] += e - s
            if task != "<idle>":
                continue
            n = max(1, int((e - s) / 50e-6))
            for j in range(n):
                t = s + (j + 0.5) * (e - s) / n
                # The loop's threads running on the other cores at that moment.
                others = sorted({on(o, t) for o in cpus if o != c} - {"<idle>", "<none>", "other"})
                idle_with[" + ".join(others) or "(none of the loop's)"] += (e - s) / n
    idle = cpu_time.pop("<idle>", 0.0)
    print(f"\npipelined stretch: {wall * 1e3:.0f} ms of wall on {len(cpus)} cores")
    print("\n| thread | CPU ms | share of the cores |\n| --- | ---: | ---: |")
    for task, t in cpu_time.most_common(10):
        print(f"| {task} | {t * 1e3:.0f} | {t / (wall * len(cpus)):.1%} |")
    print(f"| (idle) | {idle * 1e3:.0f} | {idle / (wall * len(cpus)):.1%} |")
    print("\n| a core idle while the others ran | ms | share of the idle time |\n| --- | ---: | ---: |")
    for task, t in idle_with.most_common(8):
        print(f"| {task} | {t * 1e3:.0f} | {t / max(idle, 1e-12):.1%} |")


if __name__ == "__main__":
    main()
