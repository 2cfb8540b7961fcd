#include "reachcast/evaluation/scores.hpp"

#include <cmath>
#include <limits>
#include <vector>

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
  for (const MotionMetric metric : {MotionMetric::task_space, MotionMetric::joint_centres}) {
    const std::vector<double> speed_pred = uniform_speed_profile(pred, metric, kSpectralTimeStep);
    const std::vector<double> speed_rec = uniform_speed_profile(rec, metric, kSpectralTimeStep);
    const double sal = sal_difference_percent(spectral_arc_length(speed_pred, kSpectralTimeStep),
                                              spectral_arc_length(speed_rec, kSpectralTimeStep));
    // SPARC is 0 when its adaptive range holds one bin: no relative difference then.
    const double sparc_rec = sparc(speed_rec, kSpectralTimeStep);
    const double sparc_diff =
        sparc_rec == 0.0
            ? std::numeric_limits<double>::quiet_NaN()
            : 100.0 * (sparc(speed_pred, kSpectralTimeStep) - sparc_rec) / std::abs(sparc_rec);
    if (metric == MotionMetric::task_space) {
      scores.sal_task = sal;
      scores.sparc_task = sparc_diff;
    } else {
      scores.sal_joints = sal;
      scores.sparc_joints = sparc_diff;
    }
  }
  return scores;
}

}  // namespace reachcast
