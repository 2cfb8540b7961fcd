"""Online prediction: the online model learned as by `reachcast learn --online`, the predictor's
updates equal to the lines of `reachcast stream` for the same frames, the posterior's properties,
errors."""

import json
import subprocess

import numpy as np
import pytest

import reachcast

# Columns of the 23 DoFs in the 50-column CSV (docs/formats.md).
DOF_COLUMNS = list(range(1, 13)) + list(range(17, 28))
SMALL = {"sampler.samples": 8, "regularizer": 0.01, "ioc.max_iterations": 100, "threads": 2}
FAST = {"num_waypoints": 30, "iterations": 4, "first_iterations": 8}


@pytest.fixture(scope="module")
def learned(embedded):
    return reachcast.learn(embedded / "human_one", embedded / "human_two",
                           scene=embedded / "scene.json", online=True, options=SMALL)


def frames(pair):
    """(times, active, partner) as `reachcast stream` reads the two recordings' lines."""
    active = np.loadtxt(pair[0], delimiter=",", ndmin=2)
    partner = np.loadtxt(pair[1], delimiter=",", ndmin=2)
    times, t = [], 0.0
    for i, step in enumerate(active[:, 0]):
        t = t + (0.0 if i == 0 else float(step))
        times.append(t)
    return times, active[:, DOF_COLUMNS], partner[:, DOF_COLUMNS]


def replay(predictor, pair):
    updates = []
    times, active, partner = frames(pair)
    for t, q, p in zip(times, active, partner):
        predictor.observe(t, q, p)
        if predictor.update_due():
            updates.append(predictor.update())
    return updates


def test_online_model_equals_cli_learn(cli, embedded, learned, tmp_path):
    out = tmp_path / "w.json"
    sets = [arg for key, value in SMALL.items() for arg in ("--set", f"{key}={value}")]
    subprocess.run([cli, "learn", "--recordings", embedded / "human_one",
                    "--partners", embedded / "human_two", "--scene", embedded / "scene.json",
                    "--online", *sets, "-o", out], check=True, capture_output=True)
    stored = json.loads(out.read_text())["online"]
    assert json.loads(learned.weights.info["online"]) == stored
    assert stored["goals"] and stored["beta"] >= 0


def test_updates_equal_the_stream_lines(cli, pair, learned, tmp_path):
    weights = tmp_path / "w.json"
    learned.weights.save(weights)
    lines = [a.rstrip("\n") + "," + b.rstrip("\n")
             for a, b in zip(open(pair[0]), open(pair[1]))]
    sets = [arg for key, value in FAST.items() for arg in ("--set", f"{key}={value}")]
    run = subprocess.run([cli, "stream", "--weights", weights, "--scene", pair[2], *sets],
                         input="\n".join(lines) + "\n", capture_output=True, text=True,
                         check=True)
    expected = [json.loads(line) for line in run.stdout.splitlines()]
    predictor = reachcast.OnlinePredictor(weights, scene=pair[2], options=FAST)
    got = [json.loads(u.to_json()) for u in replay(predictor, pair)]
    assert len(got) == len(expected) > 3
    for g, e in zip(got, expected):
        g.pop("latency_ms")
        e.pop("latency_ms")
        assert g == e


def test_posterior_and_remainders(pair, learned):
    predictor = reachcast.OnlinePredictor(learned.weights, scene=pair[2], options=FAST)
    names = predictor.goal_names
    stored = json.loads(learned.weights.info["online"])
    prior = np.array(stored.get("prior") or [1.0 / len(names)] * len(names))
    tolerance = next(float(o["value"]) for o in reachcast.options("stream")
                     if o["key"] == "stomp.goal_tolerance")
    reached = 0
    updates = replay(predictor, pair)
    np.testing.assert_array_equal(updates[0].probabilities, prior)  # empty prefix: the prior
    _, active, _ = frames(pair)
    for u in updates:
        assert u.status == "ok", u.brief_report()
        p = u.probabilities
        assert np.all(np.isfinite(p)) and np.all(p >= 0)
        assert abs(p.sum() - 1.0) < 1e-12
        assert u.most_likely == names[int(np.argmax(p))]
        best = u.goals[int(np.argmax(p))]
        assert best.reported and best.arrival_time >= u.time
        assert best.positions.shape == (FAST["num_waypoints"], 23)
        assert best.palm.shape == (FAST["num_waypoints"], 3)
        # The remainder starts at the observed palm and, unless its plan says otherwise, ends
        # at the goal.
        observed = reachcast.palm_frame(active[u.frames - 1])[0]
        np.testing.assert_allclose(best.palm[0], observed.reshape(3), atol=1e-9)
        for g in u.goals:
            if g.reported and g.status != "goal_not_reached":
                assert np.linalg.norm(g.palm[-1] - g.position) <= tolerance + 1e-12
                reached += 1
    assert reached > 0
    assert predictor.frames == len(active)
    predictor.reset()
    assert predictor.frames == 0


def test_bad_input_is_a_value_error(pair, learned, tmp_path):
    predictor = reachcast.OnlinePredictor(learned.weights, scene=pair[2], options=FAST)
    with pytest.raises(ValueError, match="23"):
        predictor.observe(0.0, np.zeros(22))
    predictor.observe(0.1, np.zeros(23))
    with pytest.raises(ValueError, match="time"):
        predictor.observe(0.05, np.zeros(23))
    with pytest.raises(ValueError, match="num_rollouts"):
        reachcast.OnlinePredictor(learned.weights, options={"stomp.num_rollouts": 0})
    plain = tmp_path / "plain.json"
    reachcast.learn(pair[0].parent, pair[1].parent, scene=pair[2], options=SMALL).weights.save(plain)
    with pytest.raises(ValueError, match="online"):
        reachcast.OnlinePredictor(plain)
    with pytest.raises(FileNotFoundError):
        reachcast.OnlinePredictor(tmp_path / "missing.json")
