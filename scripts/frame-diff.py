"""How two builds' camera frames differ, pixel by pixel.

    python3 scripts/frame-diff.py BEFORE.raw AFTER.raw [--levels 8]

Reads two dumps of the render bench's fixed frames, written by
`RALLY_RENDER_FRAMES=300 RALLY_RENDER_DUMP=FILE target/release/deps/render-<hash> --bench`
(160 x 128 RGB frames, one after another), and prints the share of pixels that differ at all,
the share that differ by more than `--levels` in some channel, the mean absolute difference per
channel in 8-bit levels, and the frames that differ most.
"""
import argparse
import sys

WIDTH, HEIGHT = 160, 128


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("before")
    parser.add_argument("after")
    parser.add_argument("--levels", type=int, default=8)
    args = parser.parse_args()
    a = open(args.before, "rb").read()
    b = open(args.after, "rb").read()
    frame = WIDTH * HEIGHT * 3
    if len(a) != len(b) or len(a) % frame:
        sys.exit(f"the dumps hold {len(a)} and {len(b)} bytes: not the same number of {WIDTH}x{HEIGHT} frames")
    pixels = len(a) // 3
    differ = large = total = 0
    per_frame = []
    for f in range(len(a) // frame):
        fa, fb = a[f * frame:(f + 1) * frame], b[f * frame:(f + 1) * frame]
        big = 0
        if fa != fb:
            for p in range(0, frame, 3):
                d = max(abs(fa[p] - fb[p]), abs(fa[p + 1] - fb[p + 1]), abs(fa[p + 2] - fb[p + 2]))
                if d:
                    differ += 1
                    total += abs(fa[p] - fb[p]) + abs(fa[p + 1] - fb[p + 1]) + abs(fa[p + 2] - fb[p + 2])
                    if d > args.levels:
                        big += 1
        large += big
        per_frame.append((big, f))
    print(f"{len(a) // frame} frames: {100 * differ / pixels:.2f}% of pixels differ, "
          f"{100 * large / pixels:.2f}% by more than {args.levels} levels, "
          f"mean absolute difference {total / len(a):.3f} levels")
    worst = sorted(per_frame, reverse=True)[:3]
    print("most changed frames (pixels over the threshold): "
          + ", ".join(f"{f} ({n})" for n, f in worst))


if __name__ == "__main__":
    main()
