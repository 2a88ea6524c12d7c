"""Why each failed run of a sweep failed: the run driven again with its trace, and the moment read.

    python3 scripts/failure-causes.py [--rally target/release/rally] [--results results/sweeps]
        [--out results/failures] SWEEP_FILE [SWEEP_FILE ...]

For every run of each sweep (scenarios/sweeps/<name>.yaml, results in <results>/<name>/runs/)
that crashed, stalled or lost the filter, writes the run's scenario (the sweep's base, its
overrides and the run's grid values and seed) to <out>/<name>/<id>.yaml, drives it with
`rally run` (runs are deterministic, so this is the sweep's run: the script checks that its
summary agrees, and reads no run that does not; it then exits with an error) and reads its trace.csv against the track's centreline:

- a crash: the car's place and speed, its body slip, and where the estimate put it then and in
  the second before: how far from the barrier it hit the estimate said the car was, against the
  truth, and what the wheels read. The cause is "estimate" when the estimate was a car's width
  (CAR_WIDTH_M) or more from the car at some time in the last second before the contact (MPPI
  planned for a car that was not there), and "planner" otherwise (the estimate was good, and the
  plan itself ran out of room);
- a lost filter: when the error first grew past the lost rule, where and how fast the car was,
  the error's components along and across the track, its peak and when it was back, and what
  the wheels read against the true speed around it (locked under braking, spinning, stopped).

Prints markdown, one bullet per failed run.
"""
import argparse
import bisect
import copy
import csv
import importlib.util
import json
import math
import os
import subprocess
import sys
import tempfile

import yaml

# What counts as a failed run is the generality table's rule (scripts/generality-table.py).
_spec = importlib.util.spec_from_file_location(
    "generality_table", os.path.join(os.path.dirname(os.path.abspath(__file__)), "generality-table.py"))
generality_table = importlib.util.module_from_spec(_spec)
_spec.loader.exec_module(generality_table)

# The car's width (vehicles/autorally.yaml), m: an estimate this far off across the track puts
# a whole car's width of room between the plan and the barrier that is not there.
CAR_WIDTH_M = 0.4
# The lost rule's defaults (src/scenario/file.rs): error over this share of the local width ...
LOST_WIDTH_FRACTION = 0.5
# ... for this long, s.
LOST_AFTER_S = 1.0


def centreline(rally, track):
    """The centreline as (x, y, width) points, and cumulative s."""
    with tempfile.TemporaryDirectory() as d:
        path = os.path.join(d, "t.yaml")
        if "generate" in track:
            g = track["generate"]
            args = [rally, "track", "generate", "--seed", str(g["seed"]), "--out", path]
            for key, flag in (("length_m", "--length"), ("width_min_m", "--width-min"), ("width_max_m", "--width-max"), ("twist", "--twist")):
                if key in g:
                    args += [flag, str(g[key])]
            subprocess.run(args, check=True, capture_output=True)
        else:
            raise SystemExit(f"only generated tracks are read here, not {track}")
        with open(path) as fh:
            pts = yaml.safe_load(fh)["centreline"]
    s = [0.0]
    for a, b in zip(pts, pts[1:] + pts[:1]):
        s.append(s[-1] + math.hypot(b[0] - a[0], b[1] - a[1]))
    return pts, s


def project(pts, cum, x, y):
    """(s, lateral, width) of the nearest centreline point; lateral positive left."""
    best = None
    n = len(pts)
    for i in range(n):
        a, b = pts[i], pts[(i + 1) % n]
        dx, dy = b[0] - a[0], b[1] - a[1]
        l2 = dx * dx + dy * dy
        t = max(0.0, min(1.0, ((x - a[0]) * dx + (y - a[1]) * dy) / l2)) if l2 > 0 else 0.0
        px, py = a[0] + t * dx, a[1] + t * dy
        d2 = (x - px) ** 2 + (y - py) ** 2
        if best is None or d2 < best[0]:
            l = math.sqrt(l2) or 1.0
            lat = (dx * (y - py) - dy * (x - px)) / l
            best = (d2, cum[i] + t * l, lat, a[2] + t * (b[2] - a[2]), dx / l, dy / l)
    return best[1:]


def rows_of(trace):
    with open(trace) as fh:
        out = []
        for r in csv.DictReader(fh):
            out.append({k: (float(v) if v not in ("",) and k != "faults" else v) for k, v in r.items()})
        return out


def at(rows, times, t):
    i = max(0, bisect.bisect_right(times, t) - 1)
    return rows[i]


def deep_set(d, dotted, value):
    keys = dotted.split(".")
    for k in keys[:-1]:
        d = d.setdefault(k, {})
    d[keys[-1]] = value


def scenario_of(sweep_file, run):
    with open(sweep_file) as fh:
        sweep = yaml.safe_load(fh)
    text = copy.deepcopy(sweep.get("overrides") or {})
    for k, v in zip(run["keys"], run["values"]):
        deep_set(text, k, v)
    text["extends"] = os.path.abspath(os.path.join(os.path.dirname(sweep_file), sweep["base"]))
    text["seed"] = run["seed"]
    text.setdefault("output", {})["plot"] = False
    text["output"]["trace"] = True
    return text


def error_parts(pts, cum, r):
    """The estimate's error along and across the track at a trace row, and its s and lateral."""
    s_true, lat_true, width, tx, ty = project(pts, cum, r["x"], r["y"])
    ex, ey = r["est_x"] - r["x"], r["est_y"] - r["y"]
    along = ex * tx + ey * ty
    across = -ex * ty + ey * tx
    _, est_lat, _, _, _ = project(pts, cum, r["est_x"], r["est_y"])
    return along, across, est_lat, lat_true, width


def wheels(rows, t0, t1):
    """What the wheels read against the true speed between t0 and t1: the lowest front-wheel
    ratio (locked under braking), the highest rear-wheel ratio (spinning), both where the car
    moves at over 1 m/s, and the lowest speed."""
    span = [r for r in rows if t0 <= r["t"] <= t1]
    moving = [r for r in span if r["speed"] > 1.0]
    lock = min((r["wheel_front"] / r["speed"] for r in moving), default=1.0)
    spin = max((r["rear_wheel_speed"] / r["speed"] for r in moving), default=1.0)
    return lock, spin, min((r["speed"] for r in span), default=0.0)


def wheel_words(lock, spin, slowest):
    words = []
    if lock < 0.7:
        words.append(f"front wheels locked (down to {100 * lock:.0f}% of the true speed)")
    if spin > 1.3:
        words.append(f"rear wheels spinning (up to {100 * spin:.0f}%)")
    if slowest < 0.5:
        words.append(f"the car nearly stopped ({slowest:.1f} m/s)")
    return ", ".join(words)


def heading_error_deg(r):
    d = r["est_yaw"] - r["yaw"]
    return math.degrees(math.atan2(math.sin(d), math.cos(d)))


def crash_cause(pts, cum, rows, times, c):
    r = at(rows, times, c["time_s"])
    side = 1.0 if c["lateral_m"] > 0 else -1.0
    text = (f"crash ({c['kind']}) at {c['time_s']:.1f} s, s = {c['s_m']:.0f} m, {c['speed_mps']:.1f} m/s, "
            f"body slip {r['slip_deg']:.0f} deg, {'left' if side > 0 else 'right'} barrier")
    before = at(rows, times, c["time_s"] - 0.5)
    if not isinstance(before.get("est_x"), float):
        return text + "; on the true state", "planner"
    along, across, est_lat, lat_true, _ = error_parts(pts, cum, before)
    errs = [math.hypot(x["est_x"] - x["x"], x["est_y"] - x["y"]) for x in rows
            if c["time_s"] - 1.0 <= x["t"] <= c["time_s"] and isinstance(x.get("est_x"), float)]
    worst = max(errs)
    cause = "estimate" if worst >= CAR_WIDTH_M else "planner"
    text += (f"; 0.5 s before, the estimate was {along:+.2f} m along the track and {side * (lat_true - est_lat):+.2f} m "
             f"away from that barrier, heading {heading_error_deg(before):+.0f} deg; largest error in the last second "
             f"{worst:.2f} m")
    w = wheel_words(*wheels(rows, c["time_s"] - 2.0, c["time_s"]))
    if w:
        text += f"; in the last 2 s {w}"
    return text, cause


def lost_cause(pts, cum, rows):
    start = None
    for r in rows:
        if not isinstance(r.get("est_x"), float):
            start = None
            continue
        err = math.hypot(r["est_x"] - r["x"], r["est_y"] - r["y"])
        _, _, width, _, _ = project(pts, cum, r["x"], r["y"]) if err > 0.5 else (0, 0, 1e9, 0, 0)
        if err > LOST_WIDTH_FRACTION * width:
            if start is None:
                start = r
            if r["t"] - start["t"] >= LOST_AFTER_S:
                break
        else:
            start = None
    else:
        return "filter lost (the trace's rule did not find the moment)"
    along, across, _, _, _ = error_parts(pts, cum, start)
    after = [r for r in rows if r["t"] > start["t"] and isinstance(r.get("est_x"), float)]
    back = next((r["t"] for r in after if math.hypot(r["est_x"] - r["x"], r["est_y"] - r["y"]) < 0.3), None)
    peak = max(math.hypot(r["est_x"] - r["x"], r["est_y"] - r["y"]) for r in after if r["t"] <= (back or 1e9))
    text = (f"filter lost from {start['t']:.1f} s, s = {start['s']:.0f} m, {start['speed']:.1f} m/s, "
            f"{start['lateral']:+.2f} m from the centreline: error {along:+.2f} m along the track, {across:+.2f} m "
            f"across, heading {heading_error_deg(start):+.0f} deg, peak {peak:.2f} m, ")
    text += f"back within 0.3 m at {back:.1f} s" if back else "never back within 0.3 m"
    w = wheel_words(*wheels(rows, start["t"] - 1.5, start["t"] + LOST_AFTER_S))
    if w:
        text += f"; around it {w}"
    return text


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--rally", default="target/release/rally")
    ap.add_argument("--results", default="results/sweeps")
    ap.add_argument("--out", default="results/failures")
    ap.add_argument("sweeps", nargs="+")
    a = ap.parse_args()
    mismatches = 0
    for sweep_file in a.sweeps:
        name = os.path.splitext(os.path.basename(sweep_file))[0]
        print(f"\n## {name}\n")
        runs_dir = os.path.join(a.results, name, "runs")
        for f in sorted(os.listdir(runs_dir)):
            with open(os.path.join(runs_dir, f)) as fh:
                run = json.load(fh)
            s = run["summary"]
            if generality_table.failure(s) is None:
                continue
            scen = scenario_of(sweep_file, run)
            out = os.path.join(a.out, name)
            os.makedirs(out, exist_ok=True)
            path = os.path.join(out, f"{run['id']}.yaml")
            with open(path, "w") as fh:
                yaml.safe_dump(scen, fh, sort_keys=False)
            res = os.path.join(out, run["id"])
            # A run already driven here is read again, not driven again; the comparison below
            # catches one driven by another binary or from another scenario.
            if not any("summary.json" in fs for _, _, fs in os.walk(res)):
                done = subprocess.run([a.rally, "run", path, "--out", res, "--quiet", "--threads", "1"],
                                      capture_output=True, text=True)
                if done.returncode == 2:  # 0 passed, 1 failed (expected here), 2 an error
                    sys.exit(f"rally run {path} failed:\n{done.stderr}")
            run_dir = next(dp for dp, _, fs in os.walk(res) if "summary.json" in fs)
            with open(os.path.join(run_dir, "summary.json")) as fh:
                again = json.load(fh)
            label = ", ".join(f"{'track' if k.endswith('generate.seed') else k} {v}" for k, v in zip(run["keys"], run["values"]))
            if (again["crashes"], again["stalls"], again["lap_times_s"], again.get("estimator_outcome")) != (
                    s["crashes"], s["stalls"], s["lap_times_s"], s.get("estimator_outcome")):
                # Not the sweep's run (another binary, or a scenario built differently): its
                # trace says nothing about the sweep's failure.
                print(f"- {label}, seed {run['seed']}: the re-run differs from the sweep's run; not read")
                mismatches += 1
                continue
            rows = rows_of(os.path.join(run_dir, "trace.csv"))
            times = [r["t"] for r in rows]
            pts, cum = centreline(a.rally, scen["track"])
            what = []
            for c in s["crashes"]:
                text, cause = crash_cause(pts, cum, rows, times, c)
                what.append(f"{text}: cause **{cause}**")
            for st in s["stalls"]:
                what.append(f"stalled at {st['time_s']:.1f} s, s = {st['s_m']:.0f} m")
            if s.get("estimator_outcome") == "lost":
                what.append(lost_cause(pts, cum, rows))
            print(f"- {label}, seed {run['seed']}: " + "; ".join(what))
    if mismatches:
        sys.exit(f"{mismatches} re-run(s) differ from the sweep's runs")


if __name__ == "__main__":
    main()
