#!/usr/bin/env python3
"""How far recorded palm paths leave the straight segment from their start to their goal.

usage: palm-curvature.py RECORDINGS_DIR [--reachcast BIN]
For every 50-column recording: the largest distance of the palm from the segment between its first
and last palm positions, and the vertical component of that offset. Palm positions come from
`reachcast joints`.
"""
import argparse
import csv
import math
import os
import subprocess
import sys


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("recordings")
    parser.add_argument("--reachcast", default="reachcast")
    args = parser.parse_args()
    offsets, ups, lengths = [], [], []
    for name in sorted(f for f in os.listdir(args.recordings) if f.endswith(".csv")):
        out = subprocess.run([args.reachcast, "joints", os.path.join(args.recordings, name)],
                             capture_output=True, text=True)
        if out.returncode != 0:
            sys.exit(f"{name}: {out.stderr.strip()}")
        palm = [tuple(float(r[f"palm_{a}"]) for a in "xyz")
                for r in csv.DictReader(out.stdout.splitlines())]
        a, b = palm[0], palm[-1]
        ab = [y - x for x, y in zip(a, b)]
        length = math.sqrt(sum(v * v for v in ab))
        best, up = 0.0, 0.0
        for p in palm:
            t = max(0.0, min(1.0, sum((p[i] - a[i]) * ab[i] for i in range(3)) / length**2))
            offset = [p[i] - a[i] - t * ab[i] for i in range(3)]
            d = math.sqrt(sum(v * v for v in offset))
            if d > best:
                best, up = d, offset[2]
        offsets.append(best)
        ups.append(up)
        lengths.append(length)
    n = len(offsets)
    q = sorted(offsets)
    print(f"{n} recordings: largest palm offset from the start-goal segment median {q[n // 2]:.3f} m "
          f"(quartiles {q[n // 4]:.3f}, {q[3 * n // 4]:.3f}); segment length median "
          f"{sorted(lengths)[n // 2]:.3f} m; offset upward in {sum(u > 0 for u in ups)} of {n} "
          f"(median vertical component {sorted(ups)[n // 2]:.3f} m)")


if __name__ == "__main__":
    main()
