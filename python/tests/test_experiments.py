"""The experiment runners: rows as the command line's scores.csv, options, errors."""

import csv
import subprocess

import pytest

import reachcast

# Two fast methods, one run, a short planner.
FAST = {"runs": 1, "methods": ["min-jerk", "aggressive"], "stomp.max_iterations": 15,
        "replan_rows": False, "plot_motions": 0, "threads": 2}


@pytest.fixture(scope="module")
def split(embedded, tmp_path_factory):
    """train/ and test/ folders of pairs: two embedded pairs to test, the others to train."""
    root = tmp_path_factory.mktemp("split")
    actives = sorted((embedded / "human_one").glob("*.csv"))
    for i, active in enumerate(actives):
        part = "test" if i in (0, 5) else "train"
        prefix = active.name.split("]")[0]
        partner = next((embedded / "human_two").glob(prefix + "*.csv"))
        for person, file in (("human_one", active), ("human_two", partner)):
            (root / part / person).mkdir(parents=True, exist_ok=True)
            (root / part / person / file.name).symlink_to(file)
    return root / "train", root / "test"


def test_generalization_rows_equal_cli_scores(cli, split, embedded, tmp_path):
    train, test = split
    result = reachcast.run_generalization(train, test, tmp_path / "py", scene=embedded / "scene.json",
                                          options=FAST)
    assert result.protocol == "generalization"
    assert result.failed_rows == sum(r["status"] != "ok" for r in result.rows)
    assert {(r["method"], r["motion"]) for r in result.rows} == {
        (m, f.stem) for m in FAST["methods"] for f in (test / "human_one").glob("*.csv")}
    text = {bool: lambda v: str(v).lower(), list: ",".join}
    sets = [arg for key, value in FAST.items()
            for arg in ("--set", f"{key}={text.get(type(value), str)(value)}")]
    subprocess.run([cli, "experiment", "generalization", "--train", train, "--test", test,
                    "--scene", embedded / "scene.json", *sets, "-o", tmp_path / "cli"],
                   check=True, capture_output=True)
    with open(tmp_path / "cli" / "scores.csv") as f:
        expected = list(csv.DictReader(f))
    assert len(expected) == len(result.rows)
    for row, line in zip(result.rows, expected):
        assert (row["method"], row["motion"], row["run"], row["status"]) == (
            line["method"], line["motion"], int(line["run"]), line["status"])
        for key in ("dtw_task", "dtw_joints", "sal_task", "sal_joints", "sparc_task",
                    "sparc_joints"):
            # scores.csv has 10 decimals.
            assert row[key] == pytest.approx(float(line[key]), rel=0, abs=1e-9), key


def test_shards_merge_to_the_unsharded_rows(split, embedded, tmp_path):
    train, test = split
    scene = embedded / "scene.json"
    whole = reachcast.run_generalization(train, test, tmp_path / "whole", scene=scene, options=FAST)
    parts = [tmp_path / f"part{k}" for k in (1, 2)]
    for k, part in enumerate(parts, 1):
        shard = reachcast.run_generalization(train, test, part, scene=scene,
                                             options={**FAST, "shard": f"{k}/2"})
        assert 0 < len(shard.rows) < len(whole.rows)
    merged = reachcast.merge_experiment(parts, tmp_path / "merged")
    key = ("method", "replan", "motion", "run", "status", "dtw_task", "dtw_joints", "sal_task",
           "sal_joints")
    assert [[r[k] for k in key] for r in merged.rows] == [[r[k] for k in key] for r in whole.rows]
    assert (tmp_path / "merged" / "scores.csv").read_text() == (
        tmp_path / "whole" / "scores.csv").read_text()
    with pytest.raises(ValueError, match="shard 2/2 is missing"):
        reachcast.merge_experiment(parts[:1], tmp_path / "alone")
    with pytest.raises(FileNotFoundError, match="no-part"):
        reachcast.merge_experiment([parts[0], tmp_path / "no-part"], tmp_path / "missing")


def test_leave_one_out_and_interference(split, embedded, tmp_path):
    scene = embedded / "scene.json"
    loo = reachcast.run_leave_one_out(embedded, scene, tmp_path / "loo", options=FAST)
    assert loo.protocol == "leave-one-out" and loo.rows
    assert (tmp_path / "loo" / "scores.csv").is_file()
    train, test = split
    itf = reachcast.run_interference(train, test, tmp_path / "itf", scene=scene, threshold=1.0,
                                     options=FAST)
    assert itf.protocol == "interference" and itf.rows
    with pytest.raises(ValueError, match="threshold|no motion"):
        reachcast.run_interference(train, test, tmp_path / "none", scene=scene, threshold=1e-6,
                                   options=FAST)


def test_experiment_errors(split, tmp_path):
    train, test = split
    (tmp_path / "exists").mkdir()
    (tmp_path / "exists" / "scores.csv").write_text("")
    with pytest.raises(ValueError, match="force"):
        reachcast.run_generalization(train, test, tmp_path / "exists", options=FAST)
    with pytest.raises(ValueError, match="runs"):
        reachcast.run_generalization(train, test, tmp_path / "bad", options={"runs": 0})
    missing = tmp_path / "no-train"
    with pytest.raises(FileNotFoundError, match=str(missing)):
        reachcast.run_generalization(missing, test, tmp_path / "out", options=FAST)
