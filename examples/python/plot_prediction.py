"""Predict a recorded reach with re-planning against the partner's motion and plot the palm path
of the prediction against the recording (top view and height over time) to prediction.png.

    PYTHONPATH=build/release/python /usr/bin/python3 examples/python/plot_prediction.py [OUT.png]
"""

import os
import pathlib
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402

import reachcast  # noqa: E402

repo = pathlib.Path(__file__).resolve().parents[2]
data = pathlib.Path(os.environ.get("REACHCAST_DATA", repo.parent / "shared" / "data")) / "tro2016"
output = pathlib.Path(sys.argv[1] if len(sys.argv) > 1 else "prediction.png")

active = sorted((data / "training" / "human_one").glob("*.csv"))[3]
partner = next((data / "training" / "human_two").glob(active.name.split("]")[0] + "*.csv"))
recording = reachcast.read_recording(active)
prediction = reachcast.predict(recording, partner=partner, scene=data / "scene.json",
                               method="aggressive", replan=True, seed=1)
print(prediction.brief_report())

recorded_palm, _ = reachcast.palm_frame(recording.positions)
predicted_palm, _ = reachcast.palm_frame(prediction.positions)
partner_palm, _ = reachcast.palm_frame(reachcast.read_recording(partner).positions)

figure, (top, height) = plt.subplots(1, 2, figsize=(10, 4))
top.plot(recorded_palm[:, 0], recorded_palm[:, 1], label="recorded")
top.plot(predicted_palm[:, 0], predicted_palm[:, 1], label="predicted (aggressive, re-planned)")
top.plot(partner_palm[:, 0], partner_palm[:, 1], ":", label="partner")
top.set(xlabel="x (m)", ylabel="y (m)", title="palm, top view", aspect="equal")
top.legend(fontsize=8)
height.plot(recording.time, recorded_palm[:, 2], label="recorded")
height.plot(prediction.time, predicted_palm[:, 2], label="predicted")
height.set(xlabel="time (s)", ylabel="z (m)", title="palm height")
figure.tight_layout()
figure.savefig(output, dpi=100)
print(f"wrote {output}")
