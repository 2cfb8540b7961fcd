"""Online prediction: learn a cost and the online model (candidate goals, duration model,
temperature) from the T-RO 2016 training recordings, then replay one of their reaches frame by
frame, as a robot would see it, and print at every update which goal the person is reaching for
and when the reach will end.

    PYTHONPATH=build/release/python /usr/bin/python3 examples/python/online_goal.py
"""

import os
import pathlib

import numpy as np

import reachcast

repo = pathlib.Path(__file__).resolve().parents[2]
data = pathlib.Path(os.environ.get("REACHCAST_DATA", repo.parent / "shared" / "data"))
training = data / "tro2016" / "training"
scene = data / "tro2016" / "scene.json"

# Few samples per demonstration and a fixed regulariser keep this to seconds.
result = reachcast.learn(training / "human_one", training / "human_two", scene=scene, online=True,
                         options={"sampler.samples": 10, "regularizer": 0.01})
predictor = reachcast.OnlinePredictor(result.weights, scene=scene)
print("goals:", ", ".join(predictor.goal_names))

active = reachcast.read_recording(sorted((training / "human_one").glob("*.csv"))[20])
partner = reachcast.read_recording(sorted((training / "human_two").glob("*.csv"))[20])
for t, q, p in zip(active.time, active.positions, partner.positions):
    predictor.observe(t, q, p)
    if not predictor.update_due():
        continue
    u = predictor.update()
    best = u.goals[int(np.argmax(u.probabilities))]
    print(f"t {u.time:4.2f} s: {u.most_likely:12s} p {best.probability:4.2f}, "
          f"arrives at {best.arrival_time:4.2f} s, {u.latency_ms:5.1f} ms")
final = reachcast.palm_frame(active.positions[-1])[0].reshape(3)
nearest = min(u.goals, key=lambda g: np.linalg.norm(g.position - final))
print(f"recorded: ends at {active.time[-1]:4.2f} s nearest {nearest.name}")
