"""The pipelined closed loop beside the bound its kernels allow on this machine.

    python3 scripts/loop-bound.py --floor ../shared/floor [--rounds N (1)] [--seconds S (20)]

The bound is the arithmetic of the pipelined loop's issue, with tight kernels in place of rally's
own: per simulated second of the default vision scenario (gtarf-6ms-pf-edrs), the 50 MPPI
optimisations and the 20 image updates (the 35 x 25 crop) at the yardstick's two-thread speed,
plus half of the stages that run on one core (rally's own camera, network and physics as the
sequential loop measures them, and the 200 propagations at the yardstick's one-thread speed), as
if those overlapped the two-core stages perfectly. The ratio of the loop's wall time to it says
how much the loop loses to its kernels and to imperfect overlap. A ratio below 1 means the
machine was faster while the loop ran than while the yardstick did.

Each round runs the yardstick (a stand-alone benchmark of tight kernels, not part of rally:
`--floor` names its directory, built here into target/floor) for the three cases the bound
needs, then `cargo bench --bench closed_loop` (RALLY_BENCH_SECONDS=--seconds), and prints one
markdown row, and at the end the median ratio. On a machine whose speed moves with other
tenants, run several rounds: the yardstick and the loop run a few seconds apart, and each row is
only as steady as the machine was for that round.
"""
import argparse
import os
import statistics
import subprocess
import sys

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))

# Rates of the default vision scenario (scenarios/gtarf-6ms-pf-edrs.yaml), per simulated second:
# the controller's, the measurement's and the propagation's defaults (scenarios/README.md). They
# must follow those defaults, as the yardstick's cases follow MPPI's 1920 x 100 and the filter's
# 6400 particles.
PLANS_HZ = 50
IMAGE_UPDATES_HZ = 20
PROPAGATIONS_HZ = 200

# The yardstick's cases: MPPI and the image update at two threads (rally runs them on a pool of
# two), the propagation at one (rally propagates on the calling thread).
MPPI_CASE = "mppi Lanes"
UPDATE_CASE = "pf 35x25 near flat"
PROPAGATE_CASE = "pf propagate fast"

LOOP_COLUMNS = ["loop", "real-time factor", "wall", "camera", "perceive", "estimate", "plan",
                "physics", "rest", "cores busy"]


def run(cmd, env=None):
    out = subprocess.run(cmd, cwd=ROOT, env=env, capture_output=True, text=True)
    if out.returncode != 0:
        sys.exit(f"`{' '.join(cmd)}` failed ({out.returncode}):\n{out.stdout}\n{out.stderr}")
    return out.stdout + out.stderr


def build_floor(floor_dir):
    floor_dir = os.path.abspath(floor_dir)
    manifest = os.path.join(floor_dir, "Cargo.toml")
    if not os.path.isfile(manifest):
        sys.exit(f"--floor {floor_dir}: no Cargo.toml there (the yardstick's directory)")
    env = dict(os.environ, RUSTFLAGS="-C target-cpu=native")
    run(["cargo", "build", "--release", "--locked", "--manifest-path", manifest,
         "--target-dir", "target/floor"], env)
    return os.path.join(ROOT, "target", "floor", "release", "floor")


def floor_median_ms(binary, case, threads):
    """The median ms of `case` at `threads`: the row `| case | threads | median | min | ...`."""
    text = run([binary, case])
    for line in text.splitlines():
        cells = [c.strip() for c in line.strip().strip("|").split("|")]
        if len(cells) >= 4 and cells[0] == case and cells[1] == str(threads):
            return float(cells[2])
    sys.exit(f"the yardstick printed no {threads}-thread row for `{case}`:\n{text}")


def closed_loop(seconds):
    """The bench's pipelined and sequential rows, each a dict by column."""
    env = dict(os.environ, RALLY_BENCH_SECONDS=str(seconds))
    text = run(["cargo", "bench", "--bench", "closed_loop"], env)
    rows = {}
    for line in text.splitlines():
        cells = [c.strip() for c in line.strip().strip("|").split("|")]
        if cells and cells[0] in ("pipelined", "sequential") and len(cells) == len(LOOP_COLUMNS):
            rows[cells[0]] = dict(zip(LOOP_COLUMNS, cells))
    missing = {"pipelined", "sequential"} - set(rows)
    if missing:
        sys.exit(f"the closed-loop bench printed no {' and no '.join(sorted(missing))} row of "
                 f"{len(LOOP_COLUMNS)} columns:\n{text}")
    return rows


def bound_ms(mppi, update, propagate, sequential):
    one_core = (float(sequential["camera"]) + float(sequential["perceive"])
                + float(sequential["physics"]) + PROPAGATIONS_HZ * propagate)
    return PLANS_HZ * mppi + IMAGE_UPDATES_HZ * update + 0.5 * one_core


def main():
    p = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    p.add_argument("--floor", required=True, help="the yardstick's directory (its Cargo.toml)")
    p.add_argument("--rounds", type=int, default=1)
    p.add_argument("--seconds", type=float, default=20.0, help="simulated seconds of each loop")
    a = p.parse_args()
    if a.rounds < 1 or not a.seconds > 0:
        sys.exit("--rounds must be at least 1 and --seconds above 0")
    floor = build_floor(a.floor)
    print(f"| round | `{MPPI_CASE}` | `{UPDATE_CASE}` | `{PROPAGATE_CASE}` (one thread) | bound, ms per "
          "simulated s | loop, ms per simulated s | loop / bound | real-time factor | "
          "bound's real-time factor | cores busy |")
    print("| --- |" + " ---: |" * 9)
    ratios, factors = [], []
    for r in range(1, a.rounds + 1):
        mppi = floor_median_ms(floor, MPPI_CASE, 2)
        update = floor_median_ms(floor, UPDATE_CASE, 2)
        propagate = floor_median_ms(floor, PROPAGATE_CASE, 1)
        rows = closed_loop(a.seconds)
        bound = bound_ms(mppi, update, propagate, rows["sequential"])
        wall = float(rows["pipelined"]["wall"])
        print(f"| {r} | {mppi:.3f} | {update:.3f} | {propagate:.3f} | {bound:.0f} | {wall:.0f} | "
              f"{wall / bound:.2f} | {rows['pipelined']['real-time factor']} | "
              f"{1000 / bound:.2f} | {rows['pipelined']['cores busy']} |", flush=True)
        ratios.append(wall / bound)
        factors.append(float(rows["pipelined"]["real-time factor"]))
    print(f"\nloop / bound: median {statistics.median(ratios):.2f} ({min(ratios):.2f} to "
          f"{max(ratios):.2f}); real-time factor {min(factors):.2f} to {max(factors):.2f}, "
          f"{sum(f >= 5.0 for f in factors)} of {len(factors)} rounds at 5 or more")


if __name__ == "__main__":
    main()
