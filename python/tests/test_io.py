"""Reading and writing recordings in both formats; errors carry the command line's messages."""

import subprocess

import numpy as np
import pytest

import reachcast


def cli_error(cli, *args):
    out = subprocess.run([cli, *map(str, args)], capture_output=True, text=True)
    assert out.returncode == 2
    return out.stderr.strip().removeprefix("reachcast: ")


def test_recording_has_increasing_times_from_zero(pair):
    rec = reachcast.read_recording(pair[0])
    assert rec.positions.shape == (rec.num_frames, 23)
    assert rec.time[0] == 0 and (np.diff(rec.time) > 0).all()
    assert rec.duration == rec.time[-1]
    assert str(pair[0]) == rec.path


def test_written_recording_reads_back_exactly(pair, tmp_path):
    rec = reachcast.read_recording(pair[0])
    out = tmp_path / "copy.csv"
    reachcast.write_recording(out, rec.positions, dt=0.01)
    back = reachcast.read_recording(out)
    np.testing.assert_array_equal(back.positions, rec.positions)
    np.testing.assert_allclose(back.time, 0.01 * np.arange(rec.num_frames), atol=1e-12)


def test_recording_from_arrays(pair):
    rec = reachcast.read_recording(pair[0])
    made = reachcast.Recording(rec.positions, rec.time, "made")
    np.testing.assert_array_equal(made.positions, rec.positions)
    with pytest.raises(ValueError, match="strictly increasing"):
        reachcast.Recording(rec.positions[:3], np.array([0.0, 0.2, 0.1]))
    with pytest.raises(ValueError, match="one per frame"):
        reachcast.Recording(rec.positions[:3], np.array([0.0, 0.1]))


def test_missing_file_raises_file_not_found_with_cli_message(cli, tmp_path):
    missing = tmp_path / "missing.csv"
    with pytest.raises(FileNotFoundError) as error:
        reachcast.read_recording(missing)
    assert str(missing) in str(error.value)
    assert str(error.value) == cli_error(cli, "inspect", missing)


def test_malformed_file_raises_value_error_with_cli_message(cli, tmp_path):
    bad = tmp_path / "bad.csv"
    bad.write_text("0,1,2\n")
    with pytest.raises(ValueError) as error:
        reachcast.read_recording(bad)
    assert str(bad) in str(error.value) and "expected 50" in str(error.value)
    assert str(error.value) == cli_error(cli, "inspect", bad)


def joint_centres_of(positions):
    """Shoulder, elbow, wrist and a hand marker 5 cm from the wrist towards the palm."""
    points = reachcast.joint_centres(positions)
    names = reachcast.point_names()
    shoulder, elbow, wrist, palm = (points[:, names.index(n)] for n in ("shoulder", "elbow", "wrist", "palm"))
    direction = (palm - wrist) / np.linalg.norm(palm - wrist, axis=1, keepdims=True)
    return np.stack([shoulder, elbow, wrist, wrist + 0.05 * direction], axis=1)


def test_joint_centres_round_trip_and_fit(pair, tmp_path):
    rec = reachcast.read_recording(pair[0])
    points = joint_centres_of(rec.positions)
    out = tmp_path / "centres.csv"
    reachcast.write_joint_centres(out, reachcast.JointCentreRecording(points, rate=100.0))
    back = reachcast.read_joint_centres(out, rate=100.0)
    np.testing.assert_array_equal(back.points, points)
    np.testing.assert_allclose(back.time, np.arange(rec.num_frames) / 100.0)

    fitted = reachcast.fit_configurations(back)
    assert fitted.fit["fitted"] and fitted.fit["unconverged_frames"] == 0
    # Points made by the model's own kinematics are reached: FK of the fit gives them back.
    refit = joint_centres_of(fitted.positions)
    np.testing.assert_allclose(refit[:, 1:3], points[:, 1:3], atol=1e-6)
    assert fitted.fit["wrist_max"] < 1e-6 and fitted.fit["direction_max"] < 1e-6


def test_joint_centre_errors(tmp_path):
    missing = tmp_path / "none.csv"
    with pytest.raises(FileNotFoundError, match=str(missing)):
        reachcast.read_joint_centres(missing)
    bad = tmp_path / "bad.csv"
    bad.write_text("1,2,3\n")
    with pytest.raises(ValueError, match="expected 12"):
        reachcast.read_joint_centres(bad)
    with pytest.raises(ValueError, match="rate"):
        reachcast.JointCentreRecording(np.zeros((2, 4, 3)), rate=0.0)


def test_reads_the_uola_joint_centre_recordings(shared_data):
    rec = reachcast.read_joint_centres(shared_data / "uola" / "traj_1.csv", rate=120.0)
    assert rec.points.shape == (rec.num_frames, 4, 3) and rec.rate == 120.0
    raw = np.loadtxt(shared_data / "uola" / "traj_1.csv", delimiter=",")
    np.testing.assert_array_equal(rec.points.reshape(-1, 12), raw)


def test_read_recording_fits_a_joint_centre_file_as_the_command_line_does(shared_data):
    path = shared_data / "uola" / "traj_1.csv"
    rec = reachcast.read_recording(path)
    raw = np.loadtxt(path, delimiter=",")
    assert rec.num_frames == len(raw) and rec.fit["fitted"]
    np.testing.assert_allclose(rec.time, np.arange(len(raw)) / 100.0, rtol=0, atol=1e-12)
    fitted = reachcast.fit_configurations(reachcast.read_joint_centres(path))
    np.testing.assert_array_equal(rec.positions, fitted.positions)
