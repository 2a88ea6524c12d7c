"""Trains the paper's learned dynamics model for MPPI (after Williams et al. 2017).

A 6-32-32-4 tanh network maps (roll, v_x, v_y, yaw rate, steering angle, throttle command) to the
time derivatives of (roll, v_x, v_y, yaw rate); x, y and yaw are integrated kinematically. It is
trained first with the one-step loss on finite differences of the log, then fine-tuned through time:
rolled out open loop under the logged commands over the planning horizon, exactly as the stack
steps it (`stack::NeuralDynamics`), and the whole rollout's error back-propagated.

Data: a `rally sysid collect` directory (index.json, runs/*.csv, split by manoeuvre run).
Output: a JSON weights file the stack loads as `controller.model` (format rally-dynamics-mlp/1).

    venv/bin/python training/train_dynamics.py --data data/sysid \
        --servo vehicles/autorally-single-track.yaml --out vehicles/autorally-network.json
"""

import argparse
import csv
import json
import math
import os
import re
import time

import numpy as np
import torch
from torch import nn

INPUTS = ["roll", "vx", "vy", "yaw_rate", "steering", "throttle"]
OUTPUTS = ["roll_rate", "vx_dot", "vy_dot", "yaw_acc"]
# Columns of a run's CSV.
COLS = ["t", "x", "y", "yaw", "vx", "vy", "yaw_rate", "steer", "roll", "steering_cmd", "throttle_cmd"]


def load_runs(data):
    index = json.load(open(os.path.join(data, "index.json")))
    runs = {"train": [], "validation": [], "test": []}
    for r in index["runs"]:
        path = os.path.join(data, "runs", r["name"] + ".csv")
        with open(path) as f:
            rows = list(csv.reader(f))
        if rows[0] != COLS:
            raise SystemExit(f"{path}: the header must be {','.join(COLS)}")
        a = np.array(rows[1:], dtype=np.float64)
        if len(a) > 2:
            runs[r["split"]].append(a)
    return index, runs


def servo(steer, command, dt, rate):
    """The stack's rate-limited steering servo (stack::NeuralDynamics::servo)."""
    step = rate * dt
    return steer + torch.clamp(command - steer, -step, step)


class Net(nn.Module):
    def __init__(self, mean, std, scale):
        super().__init__()
        self.l1 = nn.Linear(6, 32)
        self.l2 = nn.Linear(32, 32)
        self.l3 = nn.Linear(32, 4)
        self.register_buffer("mean", torch.tensor(mean, dtype=torch.float32))
        self.register_buffer("std", torch.tensor(std, dtype=torch.float32))
        self.register_buffer("scale", torch.tensor(scale, dtype=torch.float32))

    def forward(self, x):
        h = torch.tanh(self.l1((x - self.mean) / self.std))
        h = torch.tanh(self.l2(h))
        return self.l3(h) * self.scale


# The mirror image of an input (roll, vx, vy, yaw rate, steering, throttle) and of an output
# (roll rate, vx dot, vy dot, yaw acc): the car is symmetric, so f(mirror x) = mirror f(x).
MIRROR_IN = torch.tensor([-1.0, 1.0, -1.0, -1.0, -1.0, 1.0])
MIRROR_OUT = torch.tensor([-1.0, 1.0, -1.0, -1.0])


def symmetry_loss(net, x, scale):
    """How far the network is from the car's left-right symmetry, in output spreads."""
    return (((net(x * MIRROR_IN) * MIRROR_OUT - net(x)) / scale) ** 2).mean()


def one_step_data(runs, dt, rate):
    xs, ys = [], []
    for a in runs:
        steer = servo(torch.tensor(a[:-1, 7]), torch.tensor(a[:-1, 9]), dt, rate).numpy()
        x = np.stack([a[:-1, 8], a[:-1, 4], a[:-1, 5], a[:-1, 6], steer, a[:-1, 10]], axis=1)
        d = (a[1:] - a[:-1]) / dt
        y = np.stack([d[:, 8], d[:, 4], d[:, 5], d[:, 6]], axis=1)
        xs.append(x)
        ys.append(y)
    return np.concatenate(xs), np.concatenate(ys)


def windows(runs, horizon, stride):
    """Start states (x, y, yaw, vx, vy, r, steer, roll) and command sequences of every window."""
    s0, u, truth = [], [], []
    for a in runs:
        for k in range(0, len(a) - horizon - 1, stride):
            s0.append(a[k, [1, 2, 3, 4, 5, 6, 7, 8]])
            u.append(a[k : k + horizon, [9, 10]])
            truth.append(a[k + 1 : k + horizon + 1, [1, 2, 3, 4, 5, 6, 7, 8]])
    return (
        torch.tensor(np.array(s0), dtype=torch.float32),
        torch.tensor(np.array(u), dtype=torch.float32),
        torch.tensor(np.array(truth), dtype=torch.float32),
    )


def rollout(net, s0, u, dt, rate):
    """The stack's step, in the stack's order: servo, derivatives, kinematics, then velocities."""
    x, y, yaw, vx, vy, r, steer, roll = [s0[:, i] for i in range(8)]
    out = []
    for k in range(u.shape[1]):
        steer = servo(steer, u[:, k, 0], dt, rate)
        d = net(torch.stack([roll, vx, vy, r, steer, u[:, k, 1]], dim=1))
        x = x + (vx * torch.cos(yaw) - vy * torch.sin(yaw)) * dt
        y = y + (vx * torch.sin(yaw) + vy * torch.cos(yaw)) * dt
        yaw = yaw + r * dt
        roll = roll + d[:, 0] * dt
        vx = vx + d[:, 1] * dt
        vy = vy + d[:, 2] * dt
        r = r + d[:, 3] * dt
        out.append(torch.stack([x, y, yaw, vx, vy, r, steer, roll], dim=1))
    return torch.stack(out, dim=1)


def rollout_loss(pred, truth, weights):
    e = pred - truth
    # Heading error wrapped to [-pi, pi].
    wrapped = torch.atan2(torch.sin(e[..., 2]), torch.cos(e[..., 2]))
    e = torch.cat([e[..., :2], wrapped.unsqueeze(-1), e[..., 3:]], dim=-1)
    return ((e * e) * weights).mean()


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--data", required=True)
    ap.add_argument("--servo", required=True, help="single-track model file whose steer_rate the servo uses")
    ap.add_argument("--out", required=True)
    ap.add_argument("--epochs", type=int, default=100, help="one-step epochs")
    ap.add_argument("--bptt-iters", type=int, default=600, help="fine-tuning iterations per horizon stage")
    ap.add_argument("--seed", type=int, default=1)
    ap.add_argument(
        "--symmetry",
        type=float,
        default=1.0,
        help="weight of the left-right symmetry penalty (a network that turns with the wheels straight cannot drive a straight)",
    )
    args = ap.parse_args()
    torch.manual_seed(args.seed)
    np.random.seed(args.seed)
    torch.set_num_threads(max(1, os.cpu_count() or 1))
    t0 = time.time()

    m = re.search(r"steer_rate:\s*([0-9.eE+-]+)", open(args.servo).read())
    if not m:
        raise SystemExit(f"{args.servo}: no `steer_rate`")
    rate = float(m.group(1))
    index, runs = load_runs(args.data)
    dt = 1.0 / index["rate_hz"]

    x, y = one_step_data(runs["train"], dt, rate)
    xv, yv = one_step_data(runs["validation"], dt, rate)
    mean, std = x.mean(0), x.std(0) + 1e-6
    scale = y.std(0) + 1e-6
    net = Net(mean, std, scale)
    xt = torch.tensor(x, dtype=torch.float32)
    yt = torch.tensor(y, dtype=torch.float32)
    xvt = torch.tensor(xv, dtype=torch.float32)
    yvt = torch.tensor(yv, dtype=torch.float32)
    sc = torch.tensor(scale, dtype=torch.float32)
    opt = torch.optim.Adam(net.parameters(), lr=3e-3)
    sched = torch.optim.lr_scheduler.CosineAnnealingLR(opt, args.epochs)
    log = []
    for epoch in range(args.epochs):
        perm = torch.randperm(len(xt))
        for i in range(0, len(xt), 512):
            b = perm[i : i + 512]
            loss = (((net(xt[b]) - yt[b]) / sc) ** 2).mean() + args.symmetry * symmetry_loss(net, xt[b], sc)
            opt.zero_grad()
            loss.backward()
            opt.step()
        sched.step()
        with torch.no_grad():
            v = (((net(xvt) - yvt) / sc) ** 2).mean().item()
        if epoch % 10 == 9 or epoch == args.epochs - 1:
            print(f"one-step epoch {epoch + 1}: validation loss {v:.4f}", flush=True)
    one_step_val = v
    log.append(("one_step_validation_loss", v))

    # Through time: the rollout's error in each state, weighted by the state's spread so that
    # no one unit dominates; positions count at a tenth (they follow from the velocities).
    state_std = torch.tensor(
        np.concatenate([r[:, [1, 2, 3, 4, 5, 6, 7, 8]] for r in runs["train"]]).std(0), dtype=torch.float32
    )
    weights = 1.0 / state_std**2
    weights[0:2] = 0.0
    weights[7] *= 0.3
    # Positions relative to the start, in metres: a small weight.
    pos_w = 0.02

    def full_loss(pred, truth):
        l = rollout_loss(pred, truth, weights)
        e = pred[..., 0:2] - truth[..., 0:2]
        return l + pos_w * (e * e).mean()

    best_state = {k: v.clone() for k, v in net.state_dict().items()}
    best_val = None
    # A curriculum of horizons up to the planning horizon (100 steps, 2 s), the step size falling.
    stages = [(25, args.bptt_iters, 1e-3), (50, args.bptt_iters // 2, 3e-4), (100, args.bptt_iters // 2, 1.5e-4)]
    for horizon, iters, lr in stages:
        s0, u, truth = windows(runs["train"], horizon, 5)
        vs0, vu, vtruth = windows(runs["validation"], horizon, 10)
        opt = torch.optim.Adam(net.parameters(), lr=lr)
        best_val = None
        for it in range(iters):
            b = torch.randint(0, len(s0), (256,))
            pred = rollout(net, s0[b], u[b], dt, rate)
            loss = full_loss(pred, truth[b]) + args.symmetry * symmetry_loss(net, xt[torch.randint(0, len(xt), (1024,))], sc)
            opt.zero_grad()
            loss.backward()
            torch.nn.utils.clip_grad_norm_(net.parameters(), 1.0)
            opt.step()
            if it % 50 == 49 or it == iters - 1:
                with torch.no_grad():
                    v = full_loss(rollout(net, vs0, vu, dt, rate), vtruth).item()
                if best_val is None or v < best_val:
                    best_val = v
                    best_state = {k: t.clone() for k, t in net.state_dict().items()}
                print(f"through time, {horizon} steps, iteration {it + 1}: validation loss {v:.4f}", flush=True)
        net.load_state_dict(best_state)
        log.append((f"bptt_{horizon}_validation_loss", best_val))

    layers = []
    for l in [net.l1, net.l2, net.l3]:
        layers.append({"weights": l.weight.detach().double().tolist(), "bias": l.bias.detach().double().tolist()})
    out = {
        "format": "rally-dynamics-mlp/1",
        "inputs": INPUTS,
        "outputs": OUTPUTS,
        "input_mean": [float(v) for v in mean],
        "input_std": [float(v) for v in std],
        "output_scale": [float(v) for v in scale],
        "layers": layers,
        "steer_rate": rate,
        "dt": dt,
        "training": {
            "command": "training/train_dynamics.py --data %s --servo %s --out %s --epochs %d --bptt-iters %d --seed %d --symmetry %g"
            % (args.data, args.servo, args.out, args.epochs, args.bptt_iters, args.seed, args.symmetry),
            "data": index["command"],
            "train_samples": int(len(x)),
            "validation_samples": int(len(xv)),
            "one_step_validation_loss": one_step_val,
            **{k: float(v) for k, v in log[1:]},
            "torch": torch.__version__,
            "seconds": round(time.time() - t0, 1),
        },
    }
    with open(args.out + ".tmp", "w") as f:
        json.dump(out, f, indent=1)
    os.replace(args.out + ".tmp", args.out)
    print(f"wrote {args.out} in {time.time() - t0:.0f} s")


if __name__ == "__main__":
    main()
