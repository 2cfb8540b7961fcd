#!/usr/bin/env python3
"""Paired comparison of an experiment's conditions against a baseline, from its scores.csv.

For each condition (method, replan) and DTW metric: the mean over test motions (each motion's runs
averaged first, rows with status ok only), and the mean paired difference to the baseline over the
motions both have, with a 95 % percentile bootstrap interval over motions (seeded, so reproducible).
A difference whose interval excludes 0 is marked with *.

  scripts/compare-methods.py OUT/scores.csv [--baseline min-jerk] [--resamples 10000] [--seed 1]
"""
import argparse
import csv
import random
import sys
from collections import defaultdict

METRICS = ("dtw_task", "dtw_joints")


def fail(message):
    print(f"compare-methods: {message}", file=sys.stderr)
    sys.exit(2)


def per_motion_means(path):
    """{(method, replan): {motion: (mean dtw_task, mean dtw_joints)}} over the ok rows."""
    sums = defaultdict(lambda: defaultdict(lambda: [0.0, 0.0, 0]))
    try:
        with open(path, newline="") as f:
            reader = csv.DictReader(f)
            missing = {"method", "replan", "motion", "status", *METRICS} - set(reader.fieldnames or [])
            if missing:
                fail(f"{path}: no column {', '.join(sorted(missing))} (expected an experiment's scores.csv)")
            for line, row in enumerate(reader, 2):
                if row["status"] != "ok":
                    continue
                try:
                    values = [float(row[m]) for m in METRICS]
                except ValueError:
                    fail(f"{path}:{line}: a DTW value is not a number")
                s = sums[(row["method"], row["replan"])][row["motion"]]
                s[0] += values[0]
                s[1] += values[1]
                s[2] += 1
    except OSError as e:
        fail(f"{path}: {e.strerror}")
    return {c: {m: (s[0] / s[2], s[1] / s[2]) for m, s in motions.items()}
            for c, motions in sums.items()}


def bootstrap_interval(diffs, resamples, rng):
    n = len(diffs)
    means = sorted(sum(rng.choice(diffs) for _ in range(n)) / n for _ in range(resamples))
    return means[int(0.025 * resamples)], means[min(resamples - 1, int(0.975 * resamples))]


def main():
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("scores", help="an experiment's scores.csv")
    parser.add_argument("--baseline", default="min-jerk", help="method compared against (single plan)")
    parser.add_argument("--resamples", type=int, default=10000, help="bootstrap resamples")
    parser.add_argument("--seed", type=int, default=1, help="bootstrap seed")
    args = parser.parse_args()
    if args.resamples < 100:
        fail(f"--resamples {args.resamples}: expected at least 100")
    conditions = per_motion_means(args.scores)
    base = conditions.get((args.baseline, "no"))
    if not base:
        fail(f"{args.scores}: no ok single-plan rows of the baseline '{args.baseline}'")
    print("condition,motions,dtw_task,dtw_joints,paired_motions,"
          "diff_task,diff_task_low,diff_task_high,diff_joints,diff_joints_low,diff_joints_high")
    for (method, replan), motions in sorted(conditions.items()):
        name = method + ("-replan" if replan == "yes" else "")
        means = [sum(v[i] for v in motions.values()) / len(motions) for i in (0, 1)]
        common = sorted(m for m in motions if m in base)
        cells = []
        for i in (0, 1):
            diffs = [motions[m][i] - base[m][i] for m in common]
            if not diffs:
                cells += ["", "", ""]
                continue
            low, high = bootstrap_interval(diffs, args.resamples, random.Random(args.seed))
            mark = "*" if low > 0 or high < 0 else ""
            cells += [f"{sum(diffs) / len(diffs):+.3f}{mark}", f"{low:+.3f}", f"{high:+.3f}"]
        print(",".join([name, str(len(motions)), f"{means[0]:.3f}", f"{means[1]:.3f}",
                        str(len(common))] + cells))


if __name__ == "__main__":
    main()
