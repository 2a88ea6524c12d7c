"""How well each wheel model of the particle filter predicts what the front wheels read.

    python3 scripts/wheel-model-fit.py TRACE.csv [--cg-to-front 0.31] [--max-steer-deg 21]

Reads a run's trace.csv (a run on the true state, so that v_x, v_y and the yaw rate are the
truth; for example `rally run` of gtarf-race-truth.yaml with `laps: 2`) and prints, for the
front wheels' mean speed, each model's bias (prediction minus reading) and spread in m/s, by
whether the command braked and by body slip angle:

- `body_forward`: |v_x|, the paper's;
- `front_axle`: sqrt(v_x^2 + (v_y + l_f r)^2) signed by v_x;
- `front_wheel`: v_x cos(delta) + (v_y + l_f r) sin(delta), delta from the trace's steering
  command times the steering lock (the command, not the servo's lagging angle, which the trace
  does not have: the filter's own figure, with the servo's angle, can only be closer).

Rows below 2 m/s are left out (standing, the models agree and the readings are noise).
"""
import argparse
import csv
import math
import statistics
import sys


def models(vx, vy, r, steer_rad, lf):
    side = vy + lf * r
    return {
        "body_forward": abs(vx),
        "front_axle": math.copysign(math.hypot(vx, side), vx),
        "front_wheel": vx * math.cos(steer_rad) + side * math.sin(steer_rad),
    }


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("trace", help="a run's trace.csv")
    ap.add_argument("--cg-to-front", type=float, default=0.31, help="l_f, m (vehicle.chassis.cg_to_front)")
    ap.add_argument("--max-steer-deg", type=float, default=21.0, help="the steering lock, deg")
    args = ap.parse_args()
    lock = math.radians(args.max_steer_deg)
    bins = [(0.0, 5.0), (5.0, 15.0), (15.0, 90.0)]
    errors = {}
    with open(args.trace) as f:
        for row in csv.DictReader(f):
            try:
                w = float(row["wheel_front"])
                vx, vy, r = float(row["vx"]), float(row["vy"]), float(row["yaw_rate"])
                steer, throttle = float(row["steering"]), float(row["throttle"])
                slip = abs(float(row["slip_deg"]))
            except (KeyError, ValueError) as e:
                sys.exit(f"wheel-model-fit: {args.trace}: not a rally trace ({e})")
            if math.isnan(w) or vx < 2.0:
                continue
            side = "braking" if throttle < 0.0 else "off the brakes"
            b = next((b for b in bins if b[0] <= slip < b[1]), None)
            if b is None:
                continue
            for name, predicted in models(vx, vy, r, steer * lock, args.cg_to_front).items():
                errors.setdefault((side, b, name), []).append(predicted - w)
    if not errors:
        sys.exit(f"wheel-model-fit: {args.trace}: no wheel samples above 2 m/s")
    print("| command | body slip (deg) | model | samples | bias (m/s) | spread (m/s) |")
    print("| --- | --- | --- | ---: | ---: | ---: |")
    for side in ["off the brakes", "braking"]:
        for b in bins:
            for name in ["body_forward", "front_axle", "front_wheel"]:
                e = errors.get((side, b, name))
                if not e:
                    continue
                print(f"| {side} | {b[0]:.0f} to {b[1]:.0f} | `{name}` | {len(e)} | "
                      f"{statistics.mean(e):.3f} | {statistics.pstdev(e):.3f} |")


if __name__ == "__main__":
    main()
