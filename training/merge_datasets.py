"""Merges `rally dataset` directories into one (symbolic links to the runs, one index.json).

    python training/merge_datasets.py --out data/gtarf-all data/gtarf data/gtarf-b

Runs keep their splits and are renumbered in the order given; the leave-one-direction-out
lists are merged the same way. The datasets must share frame and map shapes and frame rate.
"""

import argparse
import json
import os


def main():
    p = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    p.add_argument("--out", required=True)
    p.add_argument("datasets", nargs="+")
    a = p.parse_args()
    merged, renamed = None, {}
    os.makedirs(a.out, exist_ok=True)
    for root in a.datasets:
        with open(os.path.join(root, "index.json")) as f:
            index = json.load(f)
        if merged is None:
            merged = dict(index, runs=[], leave_direction_out={"train": [], "test": []})
        for key in ("format", "track", "frame_shape", "cost_small_shape", "cost_large_shape", "frame_hz"):
            if index[key] != merged[key]:
                raise SystemExit(f"{root}/index.json: {key} is {index[key]}, the first dataset has {merged[key]}")
        for run in index["runs"]:
            name = f"run{len(merged['runs']):03d}"
            renamed[(root, run["name"])] = name
            link = os.path.join(a.out, name)
            if os.path.lexists(link):
                os.remove(link)
            os.symlink(os.path.abspath(os.path.join(root, run["name"])), link)
            merged["runs"].append(dict(run, name=name, source=os.path.join(root, run["name"])))
        for part in ("train", "test"):
            merged["leave_direction_out"][part] += [renamed[(root, n)] for n in index["leave_direction_out"][part]]
    with open(os.path.join(a.out, "index.json"), "w") as f:
        json.dump(merged, f, indent=1)
    print(f"{len(merged['runs'])} runs in {a.out}")


if __name__ == "__main__":
    main()
