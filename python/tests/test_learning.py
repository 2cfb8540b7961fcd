"""Learning from folders: the command line's weights for the same options, the weights file,
options and profiles, errors."""

import json
import subprocess

import numpy as np
import pytest

import reachcast

# A small, fast learning run on the embedded recordings.
SMALL = {"sampler.samples": 8, "regularizer": 0.01, "ioc.max_iterations": 100, "threads": 2}


@pytest.fixture(scope="module")
def learned(embedded):
    return reachcast.learn(embedded / "human_one", embedded / "human_two",
                           scene=embedded / "scene.json", options=SMALL)


def test_learned_weights_equal_cli_learn(cli, embedded, learned, tmp_path):
    out = tmp_path / "w.json"
    sets = [arg for key, value in SMALL.items() for arg in ("--set", f"{key}={value}")]
    subprocess.run([cli, "learn", "--recordings", embedded / "human_one",
                    "--partners", embedded / "human_two", "--scene", embedded / "scene.json",
                    *sets, "-o", out], check=True, capture_output=True)
    assert learned.weights.weights == json.loads(out.read_text())["weights"]


def test_learn_result(learned):
    assert learned.usable, learned.brief_report()
    assert learned.status == "ok" and learned.brief_report()
    assert set(learned.weights.weights) <= set(reachcast.feature_names())
    assert all(np.isfinite(w) and w >= 0 for w in learned.weights.weights.values())
    assert 0 < learned.num_used_demonstrations <= learned.num_demonstrations
    assert learned.regularizer == 0.01
    assert "joint_limits" in learned.weights.info


def test_weights_file_round_trip_and_ioc_prediction(learned, pair, tmp_path):
    path = tmp_path / "weights.json"
    learned.weights.save(path)
    loaded = reachcast.load_weights(path)
    assert loaded.weights == learned.weights.weights and loaded.source == str(path)
    from_object = reachcast.predict(pair[0], partner=pair[1], scene=pair[2],
                                    weights=learned.weights, options={"stomp.max_iterations": 30})
    from_file = reachcast.predict(pair[0], partner=pair[1], scene=pair[2], weights=path,
                                  options={"stomp.max_iterations": 30})
    np.testing.assert_array_equal(from_object.positions, from_file.positions)


def test_learn_options_profiles_and_errors(embedded, tmp_path):
    keys = [o["key"] for o in reachcast.options("learn")]
    assert set(SMALL) <= set(keys)
    assert any(not o["is_default"] for o in reachcast.options("learn", "original-2016"))
    with pytest.raises(ValueError, match="sampler.no_such_key"):
        reachcast.learn(embedded / "human_one", embedded / "human_two",
                        options={"sampler.no_such_key": 1})
    with pytest.raises(ValueError, match="regularizer"):
        reachcast.learn(embedded / "human_one", embedded / "human_two",
                        options={"regularizer": "some"})
    missing = tmp_path / "human_one"
    with pytest.raises(FileNotFoundError, match=str(missing)):
        reachcast.learn(missing, embedded / "human_two")
    with pytest.raises(ValueError, match="expected predict, learn, stream or experiment"):
        reachcast.options("plan")


def test_learn_with_the_2016_profile(embedded):
    result = reachcast.learn(embedded / "human_one", embedded / "human_two",
                             scene=embedded / "scene.json", options=SMALL, profile="original-2016")
    assert result.num_demonstrations > 0
