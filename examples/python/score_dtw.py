"""Score predictions of a few recorded reaches with the paper's DTW metrics (joint centres and
task space) and the spectral arc length (SAL), for the two hand-tuned costs, which differ in how
far they keep from the partner, and the minimum-jerk baseline.

    PYTHONPATH=build/release/python /usr/bin/python3 examples/python/score_dtw.py
"""

import os
import pathlib

import numpy as np

import reachcast

repo = pathlib.Path(__file__).resolve().parents[2]
data = pathlib.Path(os.environ.get("REACHCAST_DATA", repo.parent / "shared" / "data")) / "tro2016"
scene = reachcast.Scene.load(data / "scene.json")
actives = sorted((data / "training" / "human_one").glob("*.csv"))[:4]


def sal(positions, time):
    """SAL of the task-space speed (closer to 0 is smoother)."""
    return reachcast.spectral_arc_length(reachcast.speed_profile(positions, time, "task_space"))


methods = ("aggressive", "conservative", "min-jerk")
scores = {m: [] for m in methods}
recorded_sal = []
for active in actives:
    partner = next((data / "training" / "human_two").glob(active.name.split("]")[0] + "*.csv"))
    recording = reachcast.read_recording(active)
    recorded_sal.append(sal(recording.positions, recording.time))
    for method in methods:
        prediction = reachcast.predict(recording, partner=partner, scene=scene, method=method,
                                       seed=1, options={"stomp.max_iterations": 100})
        scores[method].append((
            reachcast.dtw(recording.positions, prediction.positions, "joint_centres"),
            reachcast.dtw(recording.positions, prediction.positions, "task_space"),
            sal(prediction.positions, prediction.time)))

print(f"mean over {len(actives)} motions  DTW joints  DTW task     SAL")
for method, rows in scores.items():
    dtw_joints, dtw_task, smoothness = np.mean(rows, axis=0)
    print(f"{method:22s} {dtw_joints:10.2f} {dtw_task:9.2f} {smoothness:7.3f}")
print(f"{'recorded':22s} {'':10s} {'':9s} {np.mean(recorded_sal):7.3f}")
