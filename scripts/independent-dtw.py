#!/usr/bin/env python3
"""Recomputes the DTW columns of an experiment's scores.csv from its files, independently.

The paper's definition (DESIGN.md, "Conventions the evaluation must follow exactly"), written
again from scratch in plain Python: full-matrix recursion D(i,j) = c(i,j) + min(D(i-1,j),
D(i,j-1), D(i-1,j-1)), unnormalised total; joint-centre cost = sum of Euclidean distances over
torso, shoulder, elbow, wrist and palm; task-space cost = |p1 - p2| + 0.1 acos(|<q1, q2>|).

Joint centres come from `reachcast joints` for the predictions and, for the recordings, from the
independently computed oracle files of ../shared/data/tro2016/joint-centres when one exists for
the motion (else from `reachcast joints` as well). Exit status 1 if any row disagrees.

usage: independent-dtw.py EXPERIMENT_DIR RECORDINGS_DIR [--reachcast BIN] [--oracle DIR]
                          [--limit N] [--tolerance T]
RECORDINGS_DIR holds the test recordings (<motion>.csv), e.g. .../test/human_one.
"""
import argparse
import csv
import math
import os
import subprocess
import sys

POINTS = ("torso", "shoulder", "elbow", "wrist", "palm")


def read_centres(text, source):
    rows = list(csv.DictReader(text.splitlines()))
    if not rows:
        sys.exit(f"{source}: no frames")
    frames = []
    for r in rows:
        points = [tuple(float(r[f"{p}_{a}"]) for a in "xyz") for p in POINTS]
        quat = tuple(float(r[f"palm_q{c}"]) for c in "wxyz")
        frames.append((points, quat))
    return frames


def joints(binary, path):
    out = subprocess.run([binary, "joints", path], capture_output=True, text=True)
    if out.returncode != 0:
        sys.exit(f"{path}: reachcast joints failed: {out.stderr.strip()}")
    return read_centres(out.stdout, path)


def dist(a, b):
    return math.sqrt(sum((x - y) ** 2 for x, y in zip(a, b)))


def joint_cost(f, g):
    return sum(dist(p, q) for p, q in zip(f[0], g[0]))


def task_cost(f, g):
    dot = abs(sum(x * y for x, y in zip(f[1], g[1])))
    return dist(f[0][4], g[0][4]) + 0.1 * math.acos(min(1.0, dot))


def dtw(a, b, cost):
    inf = float("inf")
    prev = [0.0] + [inf] * len(b)
    for f in a:
        row = [inf] * (len(b) + 1)
        for j, g in enumerate(b, start=1):
            row[j] = cost(f, g) + min(prev[j], row[j - 1], prev[j - 1])
        prev = row
    return prev[-1]


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("experiment")
    parser.add_argument("recordings")
    parser.add_argument("--reachcast", default="reachcast")
    here = os.path.dirname(os.path.abspath(__file__))
    parser.add_argument(
        "--oracle",
        default=os.path.join(here, "..", "..", "shared", "data", "tro2016", "joint-centres",
                             "human_one"))
    parser.add_argument("--limit", type=int, default=0, help="check only the first N rows")
    parser.add_argument("--tolerance", type=float, default=1e-6,
                        help="largest relative difference accepted")
    args = parser.parse_args()

    with open(os.path.join(args.experiment, "scores.csv")) as f:
        rows = list(csv.DictReader(f))
    if args.limit:
        rows = rows[:args.limit]
    recorded = {}
    worst, oracle_rows, bad = 0.0, 0, 0
    for r in rows:
        motion = r["motion"]
        if motion not in recorded:
            oracle = os.path.join(args.oracle, motion + ".csv")
            if os.path.exists(oracle):
                with open(oracle) as f:
                    recorded[motion] = (read_centres(f.read(), oracle), True)
            else:
                recorded[motion] = (joints(args.reachcast,
                                           os.path.join(args.recordings, motion + ".csv")), False)
        rec, is_oracle = recorded[motion]
        folder = f"{r['method']}-{'replan' if r['replan'] == 'yes' else 'noreplan'}"
        pred = joints(args.reachcast, os.path.join(args.experiment, "predictions", folder,
                                                   f"{motion}-run{r['run']}.csv"))
        oracle_rows += is_oracle
        for column, cost in (("dtw_joints", joint_cost), ("dtw_task", task_cost)):
            mine, theirs = dtw(rec, pred, cost), float(r[column])
            rel = abs(mine - theirs) / max(abs(mine), 1e-12)
            worst = max(worst, rel)
            if rel > args.tolerance:
                bad += 1
                print(f"{folder} {motion} run {r['run']} {column}: scores.csv {theirs:.10g}, "
                      f"independent {mine:.10g}")
    print(f"{len(rows)} rows checked ({oracle_rows} against oracle joint centres), "
          f"largest relative difference {worst:.2e}, {bad} disagreement(s)")
    return 1 if bad else 0


if __name__ == "__main__":
    sys.exit(main())
