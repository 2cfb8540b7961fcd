#!/usr/bin/env python3
"""scripts/person-splits.py on the T-RO training pairs: every fold partitions the pairs, no test
person is on the training side of its fold, the clustering separates the people by more than the gap
it uses, and bad input is one line with exit code 2.

Usage: person_splits_test.py SOURCE_DIR. Reads $REACHCAST_DATA (default SOURCE_DIR/../shared/data);
exit 77 (skipped) without it, unless CI=true, where it is a failure.
"""
import csv
import os
import pathlib
import statistics
import subprocess
import sys
import tempfile


def names(folder):
    return {p.name for p in folder.glob("*.csv")}


def main():
    source = pathlib.Path(sys.argv[1])
    data = pathlib.Path(os.environ.get("REACHCAST_DATA", source.parent / "shared" / "data"))
    training = data / "tro2016" / "training"
    if not training.is_dir():
        print(f"shared data not found at {data} (set REACHCAST_DATA)")
        return 1 if os.environ.get("CI") == "true" else 77
    script = source / "scripts" / "person-splits.py"
    failures = []

    def check(condition, message):
        if not condition:
            failures.append(message)

    with tempfile.TemporaryDirectory() as tmp:
        out = pathlib.Path(tmp) / "splits"
        gap = 0.01
        subprocess.run([sys.executable, str(script), str(training), str(out), "--gap", str(gap)],
                       check=True, capture_output=True, text=True)
        rows = list(csv.DictReader(open(out / "persons.csv")))
        everything = names(training / "human_one")
        check({r["file"] for r in rows} == everything and len(rows) == len(everything),
              "persons.csv does not list every active file exactly once")
        person = {r["file"]: int(r["person"]) for r in rows}
        pair = {r["file"]: int(r["pair"]) for r in rows}
        people = sorted(set(person.values()))

        # The clustering certificate: each person's forearm lengths lie within a span the gap does
        # not split, and the people are farther apart than the gap.
        lengths = {p: sorted(float(r["active_forearm_m"]) for r in rows if int(r["person"]) == p)
                   for p in people}
        for p in people:
            steps = [b - a for a, b in zip(lengths[p], lengths[p][1:])]
            check(all(s <= gap for s in steps), f"person {p} has a jump above the gap inside it")
        for p, q in zip(people, people[1:]):
            check(lengths[q][0] - lengths[p][-1] > gap, f"persons {p} and {q} are not separated")
        check(len(people) >= 2, "fewer than two people found in the T-RO training pairs")

        folds = sorted(out.glob("person-*")) + sorted(out.glob("pair-*"))
        check(len(list(out.glob("person-*"))) == len(people), "not one fold per person")
        for fold in folds:
            train, test = names(fold / "train" / "human_one"), names(fold / "test" / "human_one")
            check(train | test == everything and not train & test,
                  f"{fold.name}: train and test do not partition the pairs")
            check(len(test) > 0 and len(train) > 0, f"{fold.name}: an empty side")
            for side in ("train", "test"):
                ones = names(fold / side / "human_one")
                twos = names(fold / side / "human_two")
                check({n.split("]")[0] for n in ones} == {n.split("]")[0] for n in twos},
                      f"{fold.name}/{side}: partners do not follow their active files")
            key = person if fold.name.startswith("person-") else pair
            test_groups = {key[n] for n in test}
            check(len(test_groups) == 1, f"{fold.name}: more than one held-out group in test")
            check(not test_groups & {key[n] for n in train},
                  f"{fold.name}: a held-out person or pair is also on the training side")
            if fold.name.startswith("pair-"):
                check(not {person[n] for n in test} & {person[n] for n in train},
                      f"{fold.name}: a test person is also a training person")
        # The assignment the folds follow is the file's: person-P holds exactly person P's pairs.
        for p in people:
            held = names(out / f"person-{p}" / "test" / "human_one")
            check(held == {n for n, q in person.items() if q == p}, f"person-{p}: wrong test pairs")
        # A partner that matches an active person links the two into one pair.
        for r in rows:
            if r["partner_matches_person"] != "":
                check(pair[r["file"]] == pair[next(n for n, q in person.items()
                                                   if q == int(r["partner_matches_person"]))],
                      f"{r['file']}: its partner's person is in another pair")
        check(statistics.mean(len(lengths[p]) for p in people) > 1, "single-file people")

        # Bad input: one line naming the folder, exit code 2.
        bad = subprocess.run([sys.executable, str(script), str(pathlib.Path(tmp) / "nowhere"),
                              str(out / "x")], capture_output=True, text=True)
        check(bad.returncode == 2 and "nowhere/human_one: not a folder" in bad.stderr
              and len(bad.stderr.strip().splitlines()) == 1,
              f"bad input: exit {bad.returncode}, stderr {bad.stderr!r}")

    for f in failures:
        print("FAIL:", f)
    return 1 if failures else 0


if __name__ == "__main__":
    sys.exit(main())
