#include "reachcast/evaluation/scores.hpp"

#include <cmath>

#include "reachcast/core/error.hpp"

namespace reachcast {

double sal_difference_percent(double sal_predicted, double sal_recorded) {
  check_input(std::isfinite(sal_predicted) && std::isfinite(sal_recorded) && sal_recorded != 0,
              "sal_difference_percent: SAL values ", sal_predicted, " and ", sal_recorded,
              ", expected finite values and a non-zero recorded SAL");
  return 100.0 * (sal_predicted - sal_recorded) / std::abs(sal_recorded);
}

MotionScores score_prediction(const HumanModel& model,
                              const Motion& recorded,
                              const Trajectory& predicted) {
  check_input(recorded.num_frames() >= 2, "score_prediction: recording '", recorded.name, "' has ",
              recorded.num_frames(), " frames, expected at least 2");
  check_input(predicted.num_waypoints() >= 2, "score_prediction: prediction has ",
              predicted.num_waypoints(), " waypoints, expected at least 2");
  // The recording on its stored frames and times: no resampling, no filtering.
  const MotionSamples rec = sample_motion(model, recorded);
  const MotionSamples pred = sample_motion(model, predicted);

  MotionScores scores;
  scores.dtw_task = dtw(rec, pred, MotionMetric::task_space);
  scores.dtw_joints = dtw(rec, pred, MotionMetric::joint_centres);
  const auto sal = [&](const MotionSamples& m, MotionMetric metric) {
    return spectral_arc_length(uniform_speed_profile(m, metric, kSpectralTimeStep),
                               kSpectralTimeStep);
  };
  scores.sal_task = sal_difference_percent(sal(pred, MotionMetric::task_space),
                                           sal(rec, MotionMetric::task_space));
  scores.sal_joints = sal_difference_percent(sal(pred, MotionMetric::joint_centres),
                                             sal(rec, MotionMetric::joint_centres));
  return scores;
}

}  // namespace reachcast
