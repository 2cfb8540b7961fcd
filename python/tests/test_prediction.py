"""Prediction through the registry: the command line's results for the same seed, starts and
goals, seeds, errors, and the GIL released while predicting."""

import subprocess
import threading
import time

import numpy as np
import pytest

import reachcast

# Columns of the 23 DoFs in the 50-column CSV (docs/formats.md).
DOF_COLUMNS = list(range(1, 13)) + list(range(17, 28))


def cli_prediction(cli, tmp_path, *args):
    out = tmp_path / "cli.csv"
    subprocess.run([cli, "predict", *map(str, args), "-o", out], check=True, capture_output=True)
    return np.loadtxt(out, delimiter=",", ndmin=2)[:, DOF_COLUMNS]


def test_methods_are_the_registry():
    names = [m["name"] for m in reachcast.methods()]
    assert {"ioc", "aggressive", "conservative", "min-jerk", "nearest-neighbour"} <= set(names)
    assert [m["learns"] for m in reachcast.methods() if m["name"] == "ioc"] == [True]
    assert "min-jerk" in reachcast.default_methods()


def test_same_seed_as_cli_gives_the_same_trajectory(cli, pair, tmp_path):
    active, partner, scene = pair
    expected = cli_prediction(cli, tmp_path, "--recording", active, "--partner", partner,
                              "--scene", scene, "--preset", "aggressive", "--seed", 3)
    p = reachcast.predict(active, partner=partner, scene=scene, method="aggressive", seed=3)
    np.testing.assert_array_equal(p.positions, expected)


def test_replanning_with_options_equals_cli(cli, pair, tmp_path):
    active, partner, scene = pair
    expected = cli_prediction(cli, tmp_path, "--recording", active, "--partner", partner,
                              "--scene", scene, "--method", "conservative", "--replan",
                              "--seed", 5, "--set", "stomp.max_iterations=40",
                              "--set", "replan_options.step=0.2")
    p = reachcast.predict(active, partner=partner, scene=scene, method="conservative",
                          replan=True, seed=5,
                          options={"stomp.max_iterations": 40, "replan_options.step": 0.2})
    assert p.plans > 1
    np.testing.assert_array_equal(p.positions, expected)


def test_prediction_starts_at_the_start_and_ends_at_the_goal(pair):
    active, partner, scene = pair
    rec = reachcast.read_recording(active)
    p = reachcast.predict(rec, partner=partner, scene=scene, method="aggressive")
    assert p.usable, p.brief_report()
    np.testing.assert_allclose(p.time[-1], rec.duration, atol=1e-9)
    # The start may be shifted by whole turns into the limits: compare its kinematics.
    np.testing.assert_allclose(reachcast.joint_centres(p.positions[0]),
                               reachcast.joint_centres(rec.positions[0]), atol=1e-12)
    goal = reachcast.palm_frame(rec.positions[-1])[0]
    end = reachcast.palm_frame(p.positions[-1])[0]
    assert np.linalg.norm(end - goal) == pytest.approx(p.goal_error, abs=1e-12)
    tolerance = next(float(o["value"]) for o in reachcast.options("predict")
                     if o["key"] == "stomp.goal_tolerance")
    assert p.goal_error <= tolerance


def test_seed_decides_a_stochastic_prediction(pair):
    active, _, scene = pair
    runs = [reachcast.predict(active, scene=scene, method="aggressive", seed=s,
                              options={"stomp.max_iterations": 20}) for s in (1, 1, 2)]
    np.testing.assert_array_equal(runs[0].positions, runs[1].positions)
    assert not np.array_equal(runs[0].positions, runs[2].positions)


def test_data_driven_method_with_training(pair, embedded):
    training = reachcast.load_training(embedded / "human_one", embedded / "human_two")
    assert training.num_pairs == len(list((embedded / "human_one").glob("*.csv")))
    p = reachcast.predict(pair[0], partner=pair[1], method="nearest-neighbour", training=training)
    q = reachcast.predict(pair[0], partner=pair[1], method="nearest-neighbour", training=embedded)
    assert p.positions.shape[1] == 23
    np.testing.assert_array_equal(p.positions, q.positions)


def test_prediction_errors(pair, tmp_path):
    active = pair[0]
    with pytest.raises(ValueError, match="ioc"):
        reachcast.predict(active)  # no weights
    with pytest.raises(ValueError, match="aggressive"):
        reachcast.predict(active, method="no-such-method")
    with pytest.raises(ValueError, match="stomp.no_such_key"):
        reachcast.predict(active, method="aggressive", options={"stomp.no_such_key": 1})
    with pytest.raises(ValueError, match="stomp.max_iterations"):
        reachcast.predict(active, method="aggressive", options={"stomp.max_iterations": "many"})
    with pytest.raises(ValueError, match="does not re-plan"):
        reachcast.predict(active, method="min-jerk", replan=True)
    with pytest.raises(ValueError, match="original-2016"):
        reachcast.predict(active, method="aggressive", profile="2016")
    missing = tmp_path / "weights.json"
    with pytest.raises(FileNotFoundError, match=str(missing)):
        reachcast.predict(active, weights=missing)


def test_original_2016_profile_changes_the_planner(pair):
    changed = [o["key"] for o in reachcast.options("predict", "original-2016") if not o["is_default"]]
    assert changed, "the profile sets no option"
    p = reachcast.predict(pair[0], scene=pair[2], method="aggressive", profile="original-2016",
                          options={"stomp.max_iterations": 20})
    assert p.positions.shape[1] == 23


def test_prediction_releases_the_gil(pair):
    """Python code runs in another thread while a prediction is inside the library."""
    active, partner, scene = pair
    span, ticks = {}, []

    def run():
        span["start"] = time.perf_counter()
        reachcast.predict(active, partner=partner, scene=scene, method="aggressive", replan=True)
        span["end"] = time.perf_counter()

    worker = threading.Thread(target=run)
    worker.start()
    while worker.is_alive():
        ticks.append(time.perf_counter())
        time.sleep(0.001)
    worker.join()
    margin = 0.25 * (span["end"] - span["start"])
    inside = [t for t in ticks if span["start"] + margin < t < span["end"] - margin]
    assert len(inside) >= 5
