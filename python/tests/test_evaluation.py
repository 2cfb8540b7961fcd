"""DTW, SAL and SPARC: identities, symmetry, an independent DTW, the reference SPARC value."""

import numpy as np
import pytest

import reachcast

EVALUATED = ["torso", "shoulder", "elbow", "wrist", "palm"]


def numpy_dtw(cost):
    """Classic DTW total over a cost matrix (independent implementation)."""
    n, m = cost.shape
    d = np.full((n + 1, m + 1), np.inf)
    d[0, 0] = 0.0
    for i in range(1, n + 1):
        for j in range(1, m + 1):
            d[i, j] = cost[i - 1, j - 1] + min(d[i - 1, j], d[i, j - 1], d[i - 1, j - 1])
    return d[n, m]


@pytest.fixture(scope="module")
def motions(pair):
    a = reachcast.read_recording(pair[0]).positions
    b = reachcast.read_recording(pair[1]).positions
    return a[::3], b[::4]


@pytest.mark.parametrize("metric", ["joint_centres", "task_space"])
def test_dtw_of_a_motion_with_itself_is_zero_and_symmetric(motions, metric):
    a, b = motions
    assert reachcast.dtw(a, a, metric) == 0.0
    assert reachcast.dtw(a, b, metric) == pytest.approx(reachcast.dtw(b, a, metric), rel=1e-12)
    assert reachcast.dtw(a, b, metric) > 0


def test_joint_centre_dtw_equals_an_independent_implementation(motions):
    a, b = motions
    idx = [reachcast.point_names().index(n) for n in EVALUATED]
    pa, pb = reachcast.joint_centres(a)[:, idx], reachcast.joint_centres(b)[:, idx]
    cost = np.linalg.norm(pa[:, None] - pb[None, :], axis=3).sum(axis=2)
    assert reachcast.dtw(a, b, "joint_centres") == pytest.approx(numpy_dtw(cost), rel=1e-12)


def test_task_space_dtw_equals_an_independent_implementation(motions):
    a, b = motions
    (xa, qa), (xb, qb) = reachcast.palm_frame(a), reachcast.palm_frame(b)
    dot = np.clip(np.abs(qa @ qb.T), 0, 1)
    cost = np.linalg.norm(xa[:, None] - xb[None, :], axis=2) + 0.1 * np.arccos(dot)
    assert reachcast.dtw(a, b, "task_space") == pytest.approx(numpy_dtw(cost), rel=1e-6)


def test_dtw_points_equals_an_independent_implementation():
    rng = np.random.default_rng(4)
    a, b = rng.normal(size=(30, 4)), rng.normal(size=(41, 4))
    cost = np.linalg.norm(a[:, None] - b[None, :], axis=2)
    assert reachcast.dtw_points(a, b) == pytest.approx(numpy_dtw(cost), rel=1e-12)


def test_sparc_reference_value():
    # The reference implementation (Balasubramanian et al. 2015) gives -1.41403.
    t = np.arange(-1, 1, 0.01)
    assert reachcast.sparc(np.exp(-5 * t**2), 0.01) == pytest.approx(-1.41403, abs=1e-5)


def test_sal_is_scale_invariant_and_prefers_smooth_speed():
    t = np.arange(0, 1, 0.01)
    bell = np.sin(np.pi * t) ** 2
    shaky = bell * (1 + 0.3 * np.sin(2 * np.pi * 8 * t))
    assert reachcast.spectral_arc_length(3 * bell) == pytest.approx(reachcast.spectral_arc_length(bell), rel=1e-12)
    assert reachcast.spectral_arc_length(bell) <= -1
    assert reachcast.spectral_arc_length(shaky) < reachcast.spectral_arc_length(bell)
    assert reachcast.sparc(shaky) < reachcast.sparc(bell)
    with pytest.raises(ValueError, match="no motion|sum"):
        reachcast.spectral_arc_length(np.zeros(50))


def test_speed_profile_of_a_recording(pair):
    rec = reachcast.read_recording(pair[0])
    speed = reachcast.speed_profile(rec.positions, rec.time, "task_space")
    assert len(speed) == int(np.floor(rec.duration / 0.01 + 1e-9)) + 1
    assert (speed >= 0).all() and speed.max() > 0
    with pytest.raises(ValueError, match="joint_centres or task_space"):
        reachcast.speed_profile(rec.positions, rec.time, "palm")


def test_evaluate_uses_the_same_dtw(pair):
    rec = reachcast.read_recording(pair[0])
    p = reachcast.predict(rec, scene=pair[2], method="min-jerk")
    scores = reachcast.evaluate(rec, p)
    assert set(scores) == {"dtw_task", "dtw_joints", "sal_task", "sal_joints", "sparc_task",
                           "sparc_joints"}
    assert scores["dtw_joints"] == reachcast.dtw(rec.positions, p.positions, "joint_centres")
    assert scores["dtw_task"] == reachcast.dtw(rec.positions, p.positions, "task_space")
    assert reachcast.evaluate(pair[0], p.positions, dt=p.dt) == scores
