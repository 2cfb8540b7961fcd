"""The model and forward kinematics against the command line's `reachcast joints`."""

import subprocess

import numpy as np
import pytest

import reachcast


def cli_joints(cli, path):
    out = subprocess.run([cli, "joints", str(path)], check=True, capture_output=True, text=True)
    return np.loadtxt(out.stdout.splitlines()[1:], delimiter=",")


def test_version_is_the_cli_version(cli):
    out = subprocess.run([cli, "--version"], check=True, capture_output=True, text=True)
    assert out.stdout.split() == ["reachcast", reachcast.__version__]


def test_forward_kinematics_equals_cli_joints(cli, pair):
    rec = reachcast.read_recording(pair[0])
    table = cli_joints(cli, pair[0])
    centres = reachcast.joint_centres(rec.positions)
    position, quaternion = reachcast.palm_frame(rec.positions)
    assert centres.shape == (rec.num_frames, 6, 3)
    np.testing.assert_array_equal(table[:, 0], np.arange(rec.num_frames))
    np.testing.assert_allclose(table[:, 1], rec.time, rtol=0, atol=1e-12)
    np.testing.assert_allclose(centres.reshape(rec.num_frames, 18), table[:, 2:20], rtol=0, atol=1e-12)
    np.testing.assert_allclose(quaternion, table[:, 20:24], rtol=0, atol=1e-12)
    np.testing.assert_array_equal(position, centres[:, 5])


def test_palm_quaternions_are_unit_with_nonnegative_w(pair):
    _, quaternion = reachcast.palm_frame(reachcast.read_recording(pair[0]).positions)
    np.testing.assert_allclose(np.linalg.norm(quaternion, axis=1), 1.0, atol=1e-12)
    assert (quaternion[:, 0] >= 0).all()


def test_one_configuration_gives_one_frame(pair):
    q = reachcast.read_recording(pair[0]).positions
    centres = reachcast.joint_centres(q)
    np.testing.assert_array_equal(reachcast.joint_centres(q[7]), centres[7])
    position, quaternion = reachcast.palm_frame(q[7])
    assert position.shape == (3,) and quaternion.shape == (4,)


def test_segment_lengths_are_the_length_dofs(pair):
    q = reachcast.read_recording(pair[0]).positions
    names = reachcast.dof_names()
    points = dict(zip(reachcast.point_names(), np.moveaxis(reachcast.joint_centres(q), 1, 0)))
    np.testing.assert_allclose(np.linalg.norm(points["elbow"] - points["shoulder"], axis=1),
                               q[:, names.index("rArmTrans")], atol=1e-12)
    np.testing.assert_allclose(np.linalg.norm(points["wrist"] - points["elbow"], axis=1),
                               q[:, names.index("rForeArmTrans")], atol=1e-12)


def test_model_and_shapes():
    assert len(reachcast.dof_names()) == reachcast.num_dof == 23
    model = reachcast.HumanModel.load_default()
    assert model.source == reachcast.HumanModel.default_urdf_path()
    np.testing.assert_array_equal(reachcast.joint_centres(model.resting_posture, model=model),
                                  reachcast.joint_centres(model.resting_posture))
    with pytest.raises(ValueError, match=r"configurations: an array of shape \(4, 22\), expected \(N, 23\)"):
        reachcast.joint_centres(np.zeros((4, 22)))
    with pytest.raises(ValueError, match="non-finite"):
        reachcast.joint_centres(np.full(23, np.nan))


def test_missing_model_file_raises_file_not_found(tmp_path):
    missing = tmp_path / "none.urdf"
    with pytest.raises(FileNotFoundError, match=str(missing)):
        reachcast.HumanModel.load(missing)
