// evaluation: DTW of both metrics, speed profiles, SAL and SPARC, and the scores of a prediction.
#include "bindings.hpp"
#include "reachcast/evaluation/dtw.hpp"
#include "reachcast/evaluation/scores.hpp"
#include "reachcast/evaluation/spectral.hpp"
#include "reachcast/pipeline.hpp"

namespace reachcast::python {
namespace {

MotionMetric metric_from(const std::string& name) {
  if (name == "joint_centres") return MotionMetric::joint_centres;
  check_input(name == "task_space", "metric '", excerpt(name),
              "': expected joint_centres or task_space");
  return MotionMetric::task_space;
}

/// The evaluated samples of configurations (N, 23) at `time` (default: frames 0.01 s apart).
MotionSamples samples_of(const HumanModel& model,
                         const Array& configurations,
                         const py::object& time) {
  const Matrix q = columns_from(configurations, kNumDof, "configurations");
  std::vector<double> t(size_t(q.cols()));
  if (time.is_none()) {
    for (size_t f = 0; f < t.size(); ++f) t[f] = double(f) * kSpectralTimeStep;
  } else {
    t = time.cast<std::vector<double>>();
  }
  return sample_motion(model, q, std::move(t));
}

std::vector<double> values_of(const Array& array, const char* what) {
  check_input(array.ndim() == 1, what, ": expected a 1-D array");
  return std::vector<double>(array.data(), array.data() + array.size());
}

py::dict scores_dict(const MotionScores& s) {
  py::dict d;
  d["dtw_task"] = s.dtw_task;
  d["dtw_joints"] = s.dtw_joints;
  d["sal_task"] = s.sal_task;
  d["sal_joints"] = s.sal_joints;
  d["sparc_task"] = s.sparc_task;
  d["sparc_joints"] = s.sparc_joints;
  return d;
}

}  // namespace

void bind_evaluation(py::module_& m) {
  m.def(
      "dtw",
      [](const Array& a, const Array& b, const std::string& metric, const HumanModel* model) {
        const MotionMetric mm = metric_from(metric);
        const HumanModel& hm = model_or_default(model);
        const MotionSamples sa = samples_of(hm, a, py::none()), sb = samples_of(hm, b, py::none());
        py::gil_scoped_release release;
        return dtw(sa, sb, mm);
      },
      py::arg("a"), py::arg("b"), py::arg("metric") = "joint_centres", py::arg("model") = nullptr,
      "Unnormalised DTW total of two motions, configurations (N, 23) and (M, 23), on their "
      "frames as given: metric joint_centres (sum of the distances of torso, shoulder, elbow, "
      "wrist and palm) or task_space (palm position + 0.1 * palm rotation angle).");
  m.def(
      "dtw_points",
      [](const Array& a, const Array& b) {
        check_input(a.ndim() == 2 && b.ndim() == 2, "dtw_points: expected arrays (N, D), (M, D)");
        const Matrix ma = columns_from(a, a.shape(1), "a"), mb = columns_from(b, b.shape(1), "b");
        py::gil_scoped_release release;
        return dtw_euclidean(ma, mb);
      },
      py::arg("a"), py::arg("b"),
      "DTW total of two sequences of points (N, D), (M, D) under the Euclidean distance.");
  m.def(
      "speed_profile",
      [](const Array& configurations, const py::object& time, const std::string& metric, double dt,
         const HumanModel* model) {
        const MotionSamples s = samples_of(model_or_default(model), configurations, time);
        return vector_of(uniform_speed_profile(s, metric_from(metric), dt));
      },
      py::arg("configurations"), py::arg("time") = py::none(), py::arg("metric") = "task_space",
      py::arg("dt") = kSpectralTimeStep, py::arg("model") = nullptr,
      "Speed of a motion under a DTW metric at its frame times (default 0.01 s apart), "
      "resampled to a uniform step dt: the input of spectral_arc_length and sparc.");
  m.def(
      "spectral_arc_length",
      [](const Array& speed, double dt, int padded_length, double cutoff) {
        SalOptions o;
        o.padded_length = padded_length;
        o.cutoff = cutoff;
        return spectral_arc_length(values_of(speed, "speed"), dt, o);
      },
      py::arg("speed"), py::arg("dt") = kSpectralTimeStep, py::arg("padded_length") = 1000,
      py::arg("cutoff") = 20.0,
      "SAL (2012) of a uniformly sampled speed profile: <= -1, closer to 0 is smoother.");
  m.def(
      "sparc",
      [](const Array& speed, double dt, int pad_level, double cutoff, double threshold) {
        SparcOptions o;
        o.pad_level = pad_level;
        o.cutoff = cutoff;
        o.amplitude_threshold = threshold;
        return sparc(values_of(speed, "speed"), dt, o);
      },
      py::arg("speed"), py::arg("dt") = kSpectralTimeStep, py::arg("pad_level") = 4,
      py::arg("cutoff") = 10.0, py::arg("amplitude_threshold") = 0.05,
      "SPARC (2015) of a uniformly sampled speed profile.");
  m.def(
      "evaluate",
      [](const py::object& recorded, const py::object& predicted, double dt,
         const HumanModel* model) {
        const Motion motion = to_motion(recording_from(recorded));
        Trajectory trajectory;
        if (py::isinstance<Prediction>(predicted)) {
          trajectory = predicted.cast<const Prediction&>().trajectory;
        } else {
          trajectory.positions = columns_from(predicted.cast<Array>(), kNumDof, "predicted");
          trajectory.dt = dt;
        }
        const HumanModel& hm = model_or_default(model);
        MotionScores scores;
        {
          py::gil_scoped_release release;
          scores = evaluate(hm, motion, trajectory);
        }
        return scores_dict(scores);
      },
      py::arg("recorded"), py::arg("predicted"), py::arg("dt") = kSpectralTimeStep,
      py::arg("model") = nullptr,
      "The scores of a prediction (a Prediction, or configurations (N, 23) at step dt) against "
      "its recording (object or path), as the experiments compute them: {dtw_task, dtw_joints, "
      "sal_task, sal_joints, sparc_task, sparc_joints} (SAL and SPARC as the relative "
      "difference in %, > 0: the prediction is smoother).");
}

}  // namespace reachcast::python
