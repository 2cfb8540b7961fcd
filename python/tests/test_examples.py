"""examples/python run as plain scripts, and the README's Python example as written."""

import os
import re
import subprocess
import sys

import pytest


def run(args, cwd, data=None):
    env = dict(os.environ)
    if data is not None:
        env["REACHCAST_DATA"] = str(data)
    out = subprocess.run([sys.executable, *map(str, args)], cwd=cwd, env=env, capture_output=True,
                         text=True, timeout=120)
    assert out.returncode == 0, out.stderr
    return out.stdout


def test_learn_and_predict(source_dir, shared_data, tmp_path):
    out = run([source_dir / "examples/python/learn_and_predict.py"], tmp_path, shared_data)
    assert out.startswith("learn ok")
    assert re.search(r"^ioc +ok: DTW joint centres \d", out, re.M)
    assert re.search(r"^min-jerk +ok: DTW joint centres \d", out, re.M)


def test_plot_prediction_writes_a_png(source_dir, shared_data, tmp_path):
    out = run([source_dir / "examples/python/plot_prediction.py", "palm.png"], tmp_path, shared_data)
    assert "wrote palm.png" in out
    assert (tmp_path / "palm.png").read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"


def test_score_dtw(source_dir, shared_data, tmp_path):
    out = run([source_dir / "examples/python/score_dtw.py"], tmp_path, shared_data)
    rows = {line.split()[0]: line.split()[1:] for line in out.splitlines()[1:]}
    assert set(rows) == {"aggressive", "conservative", "min-jerk", "recorded"}
    assert all(float(v) > 0 for m in ("aggressive", "conservative", "min-jerk") for v in rows[m][:2])


def test_readme_python_example(source_dir, tmp_path):
    readme = (source_dir / "README.md").read_text()
    section = readme.split("\n## Python\n", 1)[1]
    code = re.search(r"```python\n(.*?)```", section, re.S).group(1)
    script = tmp_path / "readme_example.py"
    script.write_text(code)
    out = run([script], source_dir)
    assert "(N, 23)" not in out and re.search(r"\(\d+, 23\)", out)


def test_online_goal(source_dir, shared_data, tmp_path):
    out = run([source_dir / "examples/python/online_goal.py"], tmp_path, shared_data)
    goals = out.splitlines()[0].removeprefix("goals: ").split(", ")
    updates = re.findall(r"^t +([\d.]+) s: (\S+) +p ([\d.]+), arrives at ([\d.]+) s", out, re.M)
    assert len(goals) >= 2 and len(updates) >= 5
    for t, goal, p, arrival in updates:
        assert goal in goals and 0 < float(p) <= 1 and float(arrival) >= float(t)
    assert re.search(r"^recorded: ends at [\d.]+ s nearest (\S+)$", out, re.M).group(1) in goals
