#!/usr/bin/env python3
"""How well can the goal of a reach be told from the first part of its palm path? Two plain
classifiers on the recordings, as a reference for the online predictor's goal accuracy.

Each reach's goal is the scene box nearest its final palm (as the online experiment's truth). A
prefix is the palm at 6 instants evenly spaced over the first FRACTION of the reach's duration,
relative to the first: the duration is given, which the online predictor does not know, so these
figures are optimistic. Classifiers: 1-nearest neighbour (squared distance of the prefixes) among
other reaches of any person, of the same person only, and of other people only; and multinomial
logistic regression (standardised features, L2 penalty LAMBDA, gradient descent), trained with
the test person left out and with only the test reach left out. People come from the persons.csv
of scripts/person-splits.py.

  scripts/person-splits.py ../shared/data/tro2016/training /tmp/persons
  PYTHONPATH=build/release/python /usr/bin/python3 scripts/prefix-classifiers.py \\
      ../shared/data/tro2016/training ../shared/data/tro2016/scene.json /tmp/persons/persons.csv
"""
import argparse
import csv
import json
import sys
from pathlib import Path

import numpy as np

import reachcast


def rotation(rpy):
    r, p, y = rpy
    rz = np.array([[np.cos(y), -np.sin(y), 0], [np.sin(y), np.cos(y), 0], [0, 0, 1]])
    ry = np.array([[np.cos(p), 0, np.sin(p)], [0, 1, 0], [-np.sin(p), 0, np.cos(p)]])
    rx = np.array([[1, 0, 0], [0, np.cos(r), -np.sin(r)], [0, np.sin(r), np.cos(r)]])
    return rz @ ry @ rx


def nearest_box(boxes, point):
    def distance(box):
        _, centre, rot, half = box
        q = np.abs(rot.T @ (point - centre)) - half
        return np.linalg.norm(np.maximum(q, 0)) + min(q.max(), 0)
    return min(boxes, key=distance)[0]


def prefix(reach, fraction, instants=6):
    times = np.linspace(0, fraction * reach["time"][-1], instants)
    points = np.stack([np.interp(times, reach["time"], reach["palm"][:, c]) for c in range(3)], 1)
    return (points - points[0]).ravel()


def logistic(x_train, y_train, x_test, penalty, iterations=3000, rate=0.5):
    mean, scale = x_train.mean(0), x_train.std(0) + 1e-9
    a = np.hstack([(x_train - mean) / scale, np.ones((len(x_train), 1))])
    b = np.hstack([(x_test - mean) / scale, np.ones((len(x_test), 1))])
    classes = sorted(set(y_train))
    target = np.array([[c == v for c in classes] for v in y_train], float)
    w = np.zeros((a.shape[1], len(classes)))
    for _ in range(iterations):
        z = a @ w
        z -= z.max(1, keepdims=True)
        p = np.exp(z)
        p /= p.sum(1, keepdims=True)
        gradient = a.T @ (p - target) / len(a)
        gradient[:-1] += penalty * w[:-1]
        w -= rate * gradient
    return np.array([classes[i] for i in np.argmax(b @ w, 1)])


def main():
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("training", type=Path, help="folder with human_one/ (50-column CSVs)")
    parser.add_argument("scene", type=Path, help="scene JSON (the boxes are the goal classes)")
    parser.add_argument("persons", type=Path, help="persons.csv of scripts/person-splits.py")
    parser.add_argument("--fractions", default="0.1,0.2,0.3,0.5")
    parser.add_argument("--penalties", default="0.001,0.01,0.1")
    args = parser.parse_args()
    try:
        boxes = [(o["name"], np.array(o["xyz"], float), rotation(o.get("rpy", [0, 0, 0])),
                  np.array(o["size"], float) / 2)
                 for o in json.loads(args.scene.read_text())["obstacles"] if o["shape"] == "box"]
        people = {r["file"]: int(r["person"]) for r in csv.DictReader(args.persons.open())}
    except (OSError, KeyError, ValueError) as e:
        sys.exit(f"prefix-classifiers: {e}")
    reaches = []
    for path in sorted((args.training / "human_one").glob("*.csv")):
        if path.name not in people:
            sys.exit(f"prefix-classifiers: {path.name} is not in {args.persons}")
        recording = reachcast.read_recording(path)
        palm = reachcast.palm_frame(recording.positions)[0]
        time = np.asarray(recording.time) - recording.time[0]
        reaches.append({"time": time, "palm": palm, "person": people[path.name],
                        "goal": nearest_box(boxes, palm[-1])})
    y = np.array([r["goal"] for r in reaches])
    person = np.array([r["person"] for r in reaches])
    counts = ", ".join(f"{g} {int((y == g).sum())}" for g in sorted(set(y)))
    print(f"{len(reaches)} reaches of {len(set(person))} people; goals: {counts}")
    print("observed,classifier,accuracy_percent")
    for fraction in map(float, args.fractions.split(",")):
        x = np.stack([prefix(r, fraction) for r in reaches])
        d = ((x[:, None, :] - x[None, :, :]) ** 2).sum(-1)
        np.fill_diagonal(d, np.inf)
        for name, keep in (("1-NN any other reach", lambda i: np.ones(len(y), bool)),
                           ("1-NN same person", lambda i: person == person[i]),
                           ("1-NN other people", lambda i: person != person[i])):
            correct = []
            for i in range(len(y)):
                mask = keep(i)
                mask[i] = False
                correct.append(y[i] == y[np.where(mask)[0][np.argmin(d[i][mask])]])
            print(f"{fraction},{name},{100 * np.mean(correct):.0f}")
        for penalty in map(float, args.penalties.split(",")):
            lopo = np.zeros(len(y), bool)
            for p in sorted(set(person)):
                test = person == p
                lopo[test] = logistic(x[~test], y[~test], x[test], penalty) == y[test]
            loo = np.array([logistic(np.delete(x, i, 0), np.delete(y, i), x[i:i + 1], penalty,
                                     iterations=1500)[0] == y[i] for i in range(len(y))])
            print(f"{fraction},logistic {penalty:g} test person left out,{100 * lopo.mean():.0f}")
            print(f"{fraction},logistic {penalty:g} test reach left out,{100 * loo.mean():.0f}")


if __name__ == "__main__":
    main()
