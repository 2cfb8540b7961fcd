#!/usr/bin/env python3
"""Person-aware train/test splits of a folder of pairs (human_one/, human_two/ of 50-column CSVs).

The recordings name no person, but the model's forearm length (column 24, rForeArmTrans) is fitted
per person: within one person it varies by a few millimetres between files, between people by
centimetres. Each file's median forearm length is clustered in one dimension, a new person starting
wherever the sorted values jump by more than --gap metres. Partners are matched to the active people
by the same gap; people linked as active and partner form one pair (two people recorded together,
possibly with the roles swapped).

Writes, with symbolic links as scripts/split.sh does:
  OUT/persons.csv                 every file: forearm lengths, active person, partner match, pair
  OUT/person-P/{train,test}/...   leave-one-person-out: test = the pairs whose active person is P
  OUT/pair-K/{train,test}/...     leave-one-pair-out: test = the pairs whose active person is in pair K

  scripts/person-splits.py ../shared/data/tro2016/training /tmp/persons
"""
import argparse
import csv
import os
import statistics
import sys
from pathlib import Path

FOREARM_COLUMN = 24


def fail(message):
    print(f"person-splits: {message}", file=sys.stderr)
    sys.exit(2)


def forearm(path):
    values = []
    with open(path) as f:
        for number, line in enumerate(f, 1):
            if not line.strip():
                continue
            fields = line.split(",")
            if len(fields) != 50:
                fail(f"{path}:{number}: found {len(fields)} fields, expected 50 (configuration CSV)")
            try:
                values.append(float(fields[FOREARM_COLUMN]))
            except ValueError:
                fail(f"{path}:{number}:{FOREARM_COLUMN + 1}: not a number: {fields[FOREARM_COLUMN]!r}")
    if not values:
        fail(f"{path}: no frames")
    return statistics.median(values)


def cluster(values, gap):
    """Labels 0, 1, ... in increasing order of value; a new label where sorted values jump > gap."""
    order = sorted(range(len(values)), key=lambda i: values[i])
    labels = [0] * len(values)
    label = 0
    for previous, current in zip(order, order[1:]):
        if values[current] - values[previous] > gap:
            label += 1
        labels[current] = label
    return labels


def main():
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("data", type=Path, help="folder with human_one/ and human_two/")
    parser.add_argument("out", type=Path, help="output folder (created)")
    parser.add_argument("--gap", type=float, default=0.01,
                        help="forearm-length jump (m) that starts a new person (default 0.01)")
    args = parser.parse_args()
    if not args.gap > 0:
        fail(f"--gap {args.gap}: expected a positive length in metres")
    active_dir, partner_dir = args.data / "human_one", args.data / "human_two"
    if not active_dir.is_dir():
        fail(f"{active_dir}: not a folder (expected a folder of pairs with human_one/, human_two/)")
    actives = sorted(active_dir.glob("*.csv"))
    if not actives:
        fail(f"{active_dir}: no .csv recordings in this folder")

    rows = []
    for a in actives:
        prefix = a.name.split("]")[0] + "]"
        partners = sorted(f for f in partner_dir.glob("*.csv")
                          if f.name.startswith(prefix)) if partner_dir.is_dir() else []
        rows.append({"active": a, "partner": partners[0] if partners else None})
    for r in rows:
        r["active_forearm"] = forearm(r["active"])
        r["partner_forearm"] = forearm(r["partner"]) if r["partner"] else None
    labels = cluster([r["active_forearm"] for r in rows], args.gap)
    people = sorted(set(labels))
    centre = {p: statistics.median(r["active_forearm"] for r, l in zip(rows, labels) if l == p)
              for p in people}

    # Pairs: union of each active person with the active person its partners match (if any).
    parent = {p: p for p in people}

    def root(p):
        while parent[p] != p:
            p = parent[p]
        return p

    for r, p in zip(rows, labels):
        r["person"] = p
        r["partner_match"] = None
        if r["partner_forearm"] is not None:
            nearest = min(people, key=lambda q: abs(centre[q] - r["partner_forearm"]))
            if abs(centre[nearest] - r["partner_forearm"]) <= args.gap:
                r["partner_match"] = nearest
                parent[root(nearest)] = root(p)
    pair_of = {p: root(p) for p in people}
    pairs = sorted(set(pair_of.values()))
    for r in rows:
        r["pair"] = pairs.index(pair_of[r["person"]])

    args.out.mkdir(parents=True, exist_ok=True)
    with open(args.out / "persons.csv", "w", newline="") as f:
        w = csv.writer(f)
        w.writerow(["file", "active_forearm_m", "person", "partner_file", "partner_forearm_m",
                    "partner_matches_person", "pair"])
        for r in rows:
            w.writerow([r["active"].name, f"{r['active_forearm']:.4f}", r["person"],
                        r["partner"].name if r["partner"] else "",
                        f"{r['partner_forearm']:.4f}" if r["partner_forearm"] is not None else "",
                        "" if r["partner_match"] is None else r["partner_match"], r["pair"]])

    def lay_out(folder, is_test):
        for part in ("train", "test"):
            for side in ("human_one", "human_two"):
                (folder / part / side).mkdir(parents=True, exist_ok=True)
        for r in rows:
            part = "test" if is_test(r) else "train"
            for side, key in (("human_one", "active"), ("human_two", "partner")):
                if r[key] is None:
                    continue
                link = folder / part / side / r[key].name
                if link.is_symlink() or link.exists():
                    link.unlink()
                os.symlink(r[key].resolve(), link)

    for p in people:
        lay_out(args.out / f"person-{p}", lambda r, p=p: r["person"] == p)
    if len(pairs) > 1:
        for k in range(len(pairs)):
            lay_out(args.out / f"pair-{k}", lambda r, k=k: r["pair"] == k)
    for p in people:
        n = sum(1 for r in rows if r["person"] == p)
        print(f"person {p}: forearm {centre[p]:.3f} m, {n} pairs, pair {pairs.index(pair_of[p])}")
    print(f"{len(people)} leave-one-person-out and "
          f"{len(pairs) if len(pairs) > 1 else 0} leave-one-pair-out splits in {args.out}")


if __name__ == "__main__":
    main()
