"""Learn feature weights from the T-RO 2016 training recordings (Goalset-PIIRL), then predict a
reach of the ICRA 2015 recordings (other people, same set-up) with them and with the
minimum-jerk baseline, and score both against the recording.

    PYTHONPATH=build/release/python /usr/bin/python3 examples/python/learn_and_predict.py
"""

import os
import pathlib

import reachcast

repo = pathlib.Path(__file__).resolve().parents[2]
data = pathlib.Path(os.environ.get("REACHCAST_DATA", repo.parent / "shared" / "data"))
training = data / "tro2016" / "training"
scene = data / "tro2016" / "scene.json"

# Few samples per demonstration and a fixed regulariser keep this to seconds.
result = reachcast.learn(training / "human_one", training / "human_two", scene=scene,
                         options={"sampler.samples": 10, "regularizer": 0.01})
print(result.brief_report())
top = sorted(result.weights.weights.items(), key=lambda item: -item[1])[:5]
print("largest weights:", ", ".join(f"{name} {w:.3g}" for name, w in top))

test = data / "icra2015" / "ten_motions_last"
active = sorted((test / "human_one").glob("*.csv"))[0]
partner = next((test / "human_two").glob(active.name.split("]")[0] + "*.csv"))
for method in ("ioc", "min-jerk"):
    prediction = reachcast.predict(active, partner=partner, scene=scene, method=method,
                                   weights=result.weights, seed=1)
    scores = reachcast.evaluate(active, prediction)
    print(f"{method:9s} {prediction.status}: DTW joint centres {scores['dtw_joints']:.2f}, "
          f"task space {scores['dtw_task']:.2f}, goal error {1000 * prediction.goal_error:.1f} mm")
