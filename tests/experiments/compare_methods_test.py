#!/usr/bin/env python3
"""scripts/compare-methods.py on synthetic scores: a method shifted by a constant from the baseline
has exactly that paired difference with a zero-width interval; differences that cancel give an
interval around 0; rows that are not ok are left out and runs are averaged per motion; bad input is
one line with exit code 2.

Usage: compare_methods_test.py SOURCE_DIR
"""
import csv
import io
import pathlib
import subprocess
import sys
import tempfile

HEADER = "method,replan,motion,run,dtw_task,dtw_joints,sal_task,sal_joints,status"


def main():
    script = pathlib.Path(sys.argv[1]) / "scripts" / "compare-methods.py"
    lines = [HEADER]
    for k in range(12):
        motion, base_task, base_joints = f"m{k}", 10.0 + k, 30.0 + 2 * k
        lines.append(f"min-jerk,no,{motion},0,{base_task},{base_joints},0,0,ok")
        # shifted: +1.5 / -2 on every motion, split over two runs that average to it
        lines.append(f"shifted,no,{motion},0,{base_task + 1.0},{base_joints - 3.0},0,0,ok")
        lines.append(f"shifted,no,{motion},1,{base_task + 2.0},{base_joints - 1.0},0,0,ok")
        # cancelling: ±1 alternating, paired with the baseline
        sign = 1 if k % 2 == 0 else -1
        lines.append(f"cancelling,yes,{motion},0,{base_task + sign},{base_joints - sign},0,0,ok")
        # a failed row that would break the shift if it were counted
        lines.append(f"shifted,no,{motion},2,1000,1000,0,0,goal_not_reached")
    failures = []
    with tempfile.TemporaryDirectory() as tmp:
        scores = pathlib.Path(tmp) / "scores.csv"
        scores.write_text("\n".join(lines) + "\n")
        out = subprocess.run([sys.executable, str(script), str(scores), "--resamples", "500"],
                             capture_output=True, text=True, check=True).stdout
        rows = {r["condition"]: r for r in csv.DictReader(io.StringIO(out))}
        s = rows["shifted"]
        if not (s["diff_task"] == "+1.500*" and s["diff_task_low"] == s["diff_task_high"] == "+1.500"
                and s["diff_joints"] == "-2.000*" and s["paired_motions"] == "12"):
            failures.append(f"shifted: {s}")
        c = rows["cancelling-replan"]
        if not (c["diff_task"] == "+0.000" and float(c["diff_task_low"]) < 0 < float(c["diff_task_high"])):
            failures.append(f"cancelling: {c}")
        if rows["min-jerk"]["diff_task"] != "+0.000" or rows["min-jerk"]["dtw_task"] != "15.500":
            failures.append(f"baseline: {rows['min-jerk']}")
        bad = pathlib.Path(tmp) / "bad.csv"
        bad.write_text("a,b\n1,2\n")
        r = subprocess.run([sys.executable, str(script), str(bad)], capture_output=True, text=True)
        if r.returncode != 2 or "no column" not in r.stderr or len(r.stderr.strip().splitlines()) != 1:
            failures.append(f"bad input: exit {r.returncode}, {r.stderr!r}")
    for f in failures:
        print("FAIL:", f)
    return 1 if failures else 0


if __name__ == "__main__":
    sys.exit(main())
