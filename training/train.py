"""Trains one of the paper's cost-map networks on a dataset written by `rally dataset`, reports
its accuracy (the paper's A_t: 100 x (1 - per-frame mean absolute error), the recurrent state
carried through each run) on the train, test and validation runs, and exports it to ONNX.

    python training/train.py --data data/gtarf --net ed-s --epochs 8 --out models/ed-s
    python training/train.py --data data/gtarf --net ed-r-s --init models/ed-s/ed-s.pt --epochs 8 --out models/ed-r-s

`--data` takes several datasets (trained on together, each split its own way); `--eval` names
datasets held out whole (tracks no training run used), reported on all their runs.
"""
import argparse
import json
import math
import os
import random
import time

import numpy as np
import torch
from torch import nn

import nets

BURN_IN, SEQUENCE = 8, 16


class Dataset:
    """The runs of one or more `rally dataset` directories, memory-mapped."""

    def __init__(self, roots, small):
        self.runs = []
        self.lodo = {"train": set(), "test": set()}
        key = "cost_small" if small else "cost_large"
        for root in roots:
            with open(os.path.join(root, "index.json")) as f:
                index = json.load(f)
            h, w, _ = index["frame_shape"]
            mh, mw = index[key + "_shape"]
            for r in index["runs"]:
                n = r["frames"]
                d = os.path.join(root, r["name"])
                frames = np.memmap(os.path.join(d, "frames.u8"), np.uint8, "r", shape=(n, h, w, 3))
                maps = np.memmap(os.path.join(d, key + ".u8"), np.uint8, "r", shape=(n, mh, mw))
                self.runs.append(((root, r), frames, maps))
            for part in ("train", "test"):
                self.lodo[part] |= {(root, name) for name in index["leave_direction_out"][part]}

    def split(self, name, lodo=False):
        """Runs of a split: `train`, `val`, `test`, or `all`; with lodo, `train` is the
        clockwise runs and `test` the counter-clockwise ones."""
        if name == "all":
            return list(self.runs)
        if lodo:
            names = self.lodo["train" if name == "train" else "test"]
            return [r for r in self.runs if (r[0][0], r[0][1]["name"]) in names]
        return [r for r in self.runs if r[0][1]["split"] == name]


def to_input(frames, jitter):
    x = torch.from_numpy(np.ascontiguousarray(frames)).float().div_(255.0).permute(0, 3, 1, 2)
    if jitter:
        # White-balance jitter: each channel of each image times U(0.9, 1.1).
        x = x * (0.9 + 0.2 * torch.rand(x.shape[0], 3, 1, 1))
    return x.clamp_(0.0, 1.0)


def to_target(maps):
    return torch.from_numpy(np.ascontiguousarray(maps)).float().div_(255.0)


def set_normalisation(model, runs):
    rng = np.random.default_rng(0)
    sample = []
    for _, frames, _ in runs:
        idx = rng.choice(len(frames), size=min(60, len(frames)), replace=False)
        sample.append(np.asarray(frames[np.sort(idx)], dtype=np.float32) / 255.0)
    s = np.concatenate(sample).reshape(-1, 3)
    # In float64: a float32 sum down the strided axis stops growing at 2^24, so over more than
    # about 30 million pixels every channel's "mean" came out as 2^24 / N (0.251 for the gtarf +
    # generated datasets).
    mean = s.mean(0, dtype=np.float64).astype(np.float32)
    std = (s.std(0, dtype=np.float64) + 1e-3).astype(np.float32)
    norm = model.encoder.norm if hasattr(model, "encoder") else model.norm
    norm.mean.copy_(torch.tensor(mean).view(1, 3, 1, 1))
    norm.std.copy_(torch.tensor(std).view(1, 3, 1, 1))
    return mean.tolist(), std.tolist()


@torch.no_grad()
def accuracy(model, runs, batch=32):
    """Mean over frames of 100 x (1 - mean absolute error), state carried through each run."""
    model.eval()
    scores = []
    for _, frames, maps in runs:
        if model.recurrent:
            h = torch.zeros(1, nets.HIDDEN)
            c = torch.zeros(1, nets.HIDDEN)
            for i in range(len(frames)):
                y, h, c = model(to_input(frames[i : i + 1], False), h, c)
                scores.append(100.0 * (1.0 - (y - to_target(maps[i : i + 1])).abs().mean().item()))
        else:
            for i in range(0, len(frames), batch):
                y = model(to_input(frames[i : i + batch], False))
                err = (y - to_target(maps[i : i + batch])).abs().flatten(1).mean(1)
                scores.extend((100.0 * (1.0 - err)).tolist())
    return float(np.mean(scores)) if scores else float("nan")


def train_single(model, runs, epochs, deadline, log):
    opt = torch.optim.Adam(model.parameters(), lr=1e-3)
    items = [(k, i) for k, (_, f, _) in enumerate(runs) for i in range(len(f))]
    steps = 0
    for epoch in range(epochs):
        model.train()
        random.shuffle(items)
        total, n = 0.0, 0
        for b in range(0, len(items) - 15, 16):
            batch = items[b : b + 16]
            x = torch.cat([to_input(runs[k][1][i : i + 1], True) for k, i in batch])
            t = torch.cat([to_target(runs[k][2][i : i + 1]) for k, i in batch])
            loss = (model(x) - t).abs().mean()
            opt.zero_grad()
            loss.backward()
            opt.step()
            total, n, steps = total + loss.item(), n + 1, steps + 1
            if time.time() > deadline:
                log(f"epoch {epoch}: time limit after {steps} steps, L1 {total / max(n, 1):.4f}")
                return
        log(f"epoch {epoch}: L1 {total / max(n, 1):.4f} ({steps} steps)")


def train_recurrent(model, runs, epochs, deadline, log, batch=8):
    opt = torch.optim.Adam(model.parameters(), lr=5e-4)
    starts = [(k, i) for k, (_, f, _) in enumerate(runs) for i in range(0, len(f) - SEQUENCE, 4)]
    steps = 0
    for epoch in range(epochs):
        model.train()
        random.shuffle(starts)
        total, n = 0.0, 0
        for b in range(0, len(starts) - batch + 1, batch):
            seqs = starts[b : b + batch]
            h = torch.zeros(batch, nets.HIDDEN)
            c = torch.zeros(batch, nets.HIDDEN)
            loss = 0.0
            for t in range(SEQUENCE):
                x = torch.cat([to_input(runs[k][1][i + t : i + t + 1], True) for k, i in seqs])
                y, h, c = model(x, h, c)
                if t >= BURN_IN:
                    target = torch.cat([to_target(runs[k][2][i + t : i + t + 1]) for k, i in seqs])
                    loss = loss + (y - target).abs().mean()
            loss = loss / (SEQUENCE - BURN_IN)
            opt.zero_grad()
            loss.backward()
            nn.utils.clip_grad_norm_(model.parameters(), 5.0)
            opt.step()
            total, n, steps = total + loss.item(), n + 1, steps + 1
            if time.time() > deadline:
                log(f"epoch {epoch}: time limit after {steps} steps, L1 {total / max(n, 1):.4f}")
                return
        log(f"epoch {epoch}: L1 {total / max(n, 1):.4f} ({steps} steps)")


def export(model, name, path, small):
    model.eval()
    x = torch.zeros(1, 3, 128, 160)
    if model.recurrent:
        h = torch.zeros(1, nets.HIDDEN)
        c = torch.zeros(1, nets.HIDDEN)
        torch.onnx.export(
            model, (x, h, c), path, input_names=["image", "h_in", "c_in"],
            output_names=["cost", "h_out", "c_out"], opset_version=17, dynamo=False,
        )
    else:
        torch.onnx.export(
            model, (x,), path, input_names=["image"], output_names=["cost"], opset_version=17,
            dynamo=False,
        )


def main():
    p = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    p.add_argument("--data", required=True, nargs="+", help="dataset directories to train on")
    p.add_argument("--eval", nargs="*", default=[], help="datasets held out whole: accuracy on all their runs")
    p.add_argument("--net", required=True, choices=["flat", "ed", "ed-s", "ed-r", "ed-r-s"])
    p.add_argument("--epochs", type=int, default=8)
    p.add_argument("--init", help="single-frame checkpoint to start a recurrent network from")
    p.add_argument("--out", required=True)
    p.add_argument("--lodo", action="store_true", help="train on clockwise runs only, test on counter-clockwise")
    p.add_argument("--minutes", type=float, default=60.0, help="stop training after this long")
    p.add_argument("--threads", type=int, default=2)
    p.add_argument("--seed", type=int, default=1)
    a = p.parse_args()
    torch.set_num_threads(a.threads)
    torch.manual_seed(a.seed)
    random.seed(a.seed)
    os.makedirs(a.out, exist_ok=True)
    small = nets.is_small(a.net)
    data = Dataset(a.data, small)
    train = data.split("train", a.lodo)
    log_path = os.path.join(a.out, "train.log")

    def log(msg):
        print(msg, flush=True)
        with open(log_path, "a") as f:
            f.write(msg + "\n")

    model = nets.make(a.net)
    mean, std = set_normalisation(model, train)
    if a.init:
        state = torch.load(a.init)
        # Encoder and decoder from the single-frame twin; the LSTM starts fresh.
        missing = model.load_state_dict({k: v for k, v in state.items() if not k.startswith("bottleneck")}, strict=False)
        log(f"initialised from {a.init}; fresh: {missing.missing_keys}")
    log(f"{a.net}: {sum(p.numel() for p in model.parameters())} parameters, {sum(len(r[1]) for r in train)} training frames")
    t0 = time.time()
    deadline = t0 + 60.0 * a.minutes
    if model.recurrent:
        train_recurrent(model, train, a.epochs, deadline, log)
    else:
        train_single(model, train, a.epochs, deadline, log)
    minutes = (time.time() - t0) / 60.0
    torch.save(model.state_dict(), os.path.join(a.out, f"{a.net}.pt"))
    results = {
        "net": a.net,
        "lodo": a.lodo,
        "train_minutes": minutes,
        "normalisation": {"mean": mean, "std": std},
        "accuracy": {
            "train": accuracy(model, train),
            "test": accuracy(model, data.split("test", a.lodo)),
            "val": accuracy(model, data.split("val") if not a.lodo else data.split("test", True)),
        },
        "held_out": {
            root: accuracy(model, Dataset([root], small).split("all")) for root in a.eval
        },
    }
    log(json.dumps(results))
    export(model, a.net, os.path.join(a.out, f"{a.net}.onnx"), small)
    with open(os.path.join(a.out, "results.json"), "w") as f:
        json.dump(results, f, indent=2)


if __name__ == "__main__":
    main()
