"""Features by name against the command line's `reachcast features`."""

import subprocess

import numpy as np
import pytest

import reachcast


def test_features_equal_cli_features(cli, pair):
    active, partner, scene = pair
    out = subprocess.run([cli, "features", "--recording", active, "--partner", partner,
                          "--scene", scene, "--waypoints", "50"],
                         check=True, capture_output=True, text=True)
    expected = {name: float(value) for name, value in
                (line.split(",") for line in out.stdout.splitlines()[1:])}
    values = reachcast.features(active, partner=partner, scene=reachcast.Scene.load(scene),
                                waypoints=50)
    assert list(values) == reachcast.feature_names() == list(expected)
    assert values == expected


def test_features_without_partner_are_finite(pair):
    values = reachcast.features(reachcast.read_recording(pair[0]))
    assert all(np.isfinite(v) for v in values.values())
    assert values["smoothness/config_length"] > 0


def test_groups_select_their_terms_of_the_whole_set(pair):
    active, partner, scene = pair
    everything = reachcast.features(active, partner=partner, scene=scene)
    groups = reachcast.feature_groups()
    assert len(groups) == len(set(groups)) > 1
    seen = []
    for group in groups:
        names = reachcast.feature_names([group])
        assert names and all(name in everything for name in names)
        values = reachcast.features(active, partner=partner, scene=scene, groups=[group])
        assert values == {name: everything[name] for name in names}
        seen += names
    # The groups partition the features, in Φ order.
    assert seen == reachcast.feature_names() == list(everything)
    assert reachcast.feature_names(groups[::-1]) == reachcast.feature_names()


def test_feature_errors(pair, tmp_path):
    with pytest.raises(ValueError, match="waypoints 1"):
        reachcast.features(pair[0], waypoints=1)
    missing = tmp_path / "scene.json"
    with pytest.raises(FileNotFoundError, match=str(missing)):
        reachcast.features(pair[0], scene=missing)
    with pytest.raises(ValueError, match="no-such-group"):
        reachcast.feature_names(["no-such-group"])
