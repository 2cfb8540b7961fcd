#include "reachcast/evaluation/dtw.hpp"

#include "reachcast/core/error.hpp"

namespace reachcast {

namespace {

void check_samples(const MotionSamples& s, MotionMetric metric, const char* which) {
  const Index frames = metric == MotionMetric::joint_centres ? s.points.cols() : s.palm_pose.cols();
  check_input(frames >= 1, "dtw: motion ", which, " has no frame, expected at least 1");
  if (metric == MotionMetric::joint_centres) {
    check_input(s.points.rows() == 3 * kNumEvaluatedPoints, "dtw: motion ", which, " has ",
                s.points.rows(), " point rows, expected ", 3 * kNumEvaluatedPoints);
    check_input(s.points.allFinite(), "dtw: motion ", which, " has a non-finite joint centre");
  } else {
    check_input(s.palm_pose.rows() == 7, "dtw: motion ", which, " has ", s.palm_pose.rows(),
                " palm pose rows, expected 7 (x y z qw qx qy qz)");
    check_input(s.palm_pose.allFinite(), "dtw: motion ", which, " has a non-finite palm pose");
  }
}

}  // namespace

double dtw(const MotionSamples& a, const MotionSamples& b, MotionMetric metric) {
  check_samples(a, metric, "a");
  check_samples(b, metric, "b");
  // One instantiation per metric keeps the metric switch out of the inner loop.
  if (metric == MotionMetric::joint_centres) {
    return dtw_total(a.points.cols(), b.points.cols(),
                     [&](Index i, Index j) { return joint_centre_distance(a, i, b, j); });
  }
  return dtw_total(a.palm_pose.cols(), b.palm_pose.cols(),
                   [&](Index i, Index j) { return task_space_distance(a, i, b, j); });
}

double dtw_euclidean(const Matrix& a, const Matrix& b) {
  check_input(a.cols() >= 1 && b.cols() >= 1, "dtw: sequences of ", a.cols(), " and ", b.cols(),
              " samples, expected at least 1 each");
  check_input(a.rows() == b.rows(), "dtw: samples of dimension ", a.rows(), " and ", b.rows(),
              ", expected the same dimension");
  check_input(a.allFinite() && b.allFinite(), "dtw: a sequence holds a non-finite value");
  return dtw_total(a.cols(), b.cols(),
                   [&](Index i, Index j) { return (a.col(i) - b.col(j)).norm(); });
}

}  // namespace reachcast
