"""The generality table of docs/sweeps/generality.md from the three generality sweeps' results.

    python3 scripts/generality-table.py [--rally target/release/rally] [--results results/sweeps]

Reads results/sweeps/{generality-truth,generality-vision,generality-vision-race}/runs/*.json
(what `rally sweep` writes), asks `rally track generate` for each track's length, and prints
markdown: one row per mode (laps, crash rate, stall rate, filter-lost rate, position error, lap
time per 100 m of centreline), then one row per track and every failed run with what happened.
"""
import argparse
import glob
import json
import os
import re
import subprocess
import tempfile


def track_length(rally, seed, cache={}):
    if seed not in cache:
        with tempfile.TemporaryDirectory() as d:
            out = subprocess.run(
                [rally, "track", "generate", "--seed", str(seed), "--out", os.path.join(d, "t.yaml")],
                check=True, capture_output=True, text=True,
            ).stdout
        cache[seed] = float(re.search(r"\): ([0-9.]+) m,", out).group(1))
    return cache[seed]


def runs(results, sweep):
    out = []
    for f in sorted(glob.glob(os.path.join(results, sweep, "runs", "*.json"))):
        with open(f) as fh:
            d = json.load(fh)
        keys = dict(zip(d["keys"], d["values"]))
        out.append((keys, d["summary"]))
    return out


def mode_of(sweep, keys):
    if sweep == "generality-truth":
        objective = keys["objective"]
        return "truth, race" if "race" in objective else "truth, 6 m/s"
    return {"generality-vision": "vision, 6 m/s", "generality-vision-race": "vision, race"}[sweep]


def failure(summary):
    """What went wrong in a run, or None."""
    what = []
    for c in summary["crashes"]:
        what.append(f"crash ({c['kind']}) at {c['time_s']:.1f} s, s = {c['s_m']:.0f} m, {c['speed_mps']:.1f} m/s")
    for s in summary["stalls"]:
        what.append(f"stalled at {s['time_s']:.1f} s, s = {s['s_m']:.0f} m")
    if summary.get("estimator_outcome") == "lost":
        what.append(f"filter lost (error mean {summary['position_error_m']['mean']:.2f} m, max {summary['position_error_m']['max']:.2f} m)")
    if summary["outcome"] != "completed" and not what:
        what.append(summary["outcome"])
    return "; ".join(what) or None


def main():
    p = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    p.add_argument("--rally", default="target/release/rally")
    p.add_argument("--results", default="results/sweeps")
    a = p.parse_args()
    rows = {}
    for sweep in ["generality-truth", "generality-vision", "generality-vision-race"]:
        for keys, s in runs(a.results, sweep):
            seed = int(keys["track.generate.seed"])
            rows.setdefault(mode_of(sweep, keys), []).append((seed, s))
    print("| mode | runs | laps (of 2) | crash rate | stall rate | filter lost | error mean (m) | lap per 100 m (s) |")
    print("| --- | ---: | ---: | ---: | ---: | ---: | ---: | ---: |")
    for mode, rs in rows.items():
        n = len(rs)
        laps = sum(s["laps_completed"] for _, s in rs)
        crash = sum(bool(s["crashes"]) for _, s in rs)
        stall = sum(bool(s["stalls"]) for _, s in rs)
        lost = sum(s.get("estimator_outcome") == "lost" for _, s in rs)
        vision = mode.startswith("vision")
        err = sum(s["position_error_m"]["mean"] for _, s in rs) / n
        per100 = [100.0 * s["best_lap_s"] / track_length(a.rally, seed) for seed, s in rs if s.get("best_lap_s")]
        lap = f"{min(per100):.2f} to {max(per100):.2f}" if per100 else "-"
        print(
            f"| {mode} | {n} | {laps} | {crash}/{n} | {stall}/{n} | "
            f"{f'{lost}/{n}' if vision else '-'} | {f'{err:.3f}' if vision else '-'} | {lap} |"
        )
    print()
    modes = list(rows)
    print("| track | length (m) | " + " | ".join(f"{m}: best lap (s)" for m in modes) + " |")
    print("| ---: | ---: | " + " | ".join("---:" for _ in modes) + " |")
    seeds = sorted({seed for rs in rows.values() for seed, _ in rs})
    for seed in seeds:
        cells = []
        for m in modes:
            s = next((s for sd, s in rows[m] if sd == seed), None)
            if s is None:
                cells.append("-")
            else:
                lap = f"{s['best_lap_s']:.2f}" if s.get("best_lap_s") else "no lap"
                cells.append(lap + (" (failed)" if failure(s) else ""))
        print(f"| {seed} | {track_length(a.rally, seed):.1f} | " + " | ".join(cells) + " |")
    print()
    failures = [(m, seed, failure(s)) for m, rs in rows.items() for seed, s in rs if failure(s)]
    print("Failed runs:" if failures else "No run failed.")
    for m, seed, what in failures:
        print(f"- {m}, track {seed}: {what}")


if __name__ == "__main__":
    main()
