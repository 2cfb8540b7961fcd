#include "reachcast/evaluation/motion_samples.hpp"

#include "reachcast/core/error.hpp"
#include "reachcast/model/kinematics.hpp"

namespace reachcast {

namespace {
constexpr Point kEvaluatedPoints[kNumEvaluatedPoints] = {Point::torso, Point::shoulder,
                                                         Point::elbow, Point::wrist, Point::palm};
}  // namespace

MotionSamples sample_motion(const HumanModel& model,
                            const Matrix& positions,
                            std::vector<double> time) {
  check_input(positions.rows() == kNumDof, "sample_motion: positions have ", positions.rows(),
              " rows, expected ", kNumDof, " (one configuration per column)");
  check_input(positions.cols() >= 1, "sample_motion: the motion has no frame, expected at least 1");
  check_input(Index(time.size()) == positions.cols(), "sample_motion: ", time.size(), " times for ",
              positions.cols(), " frames, expected one time per frame");
  check_input(positions.allFinite(), "sample_motion: positions hold a non-finite value");
  for (size_t t = 0; t < time.size(); ++t) {
    check_input(std::isfinite(time[t]), "sample_motion: time[", t, "] = ", time[t],
                ", expected a finite value");
    check_input(t == 0 || time[t] > time[t - 1], "sample_motion: time[", t, "] = ", time[t],
                " after ", time[t - 1], ", expected strictly increasing times");
  }
  MotionSamples samples;
  const Index n = positions.cols();
  samples.points.resize(3 * kNumEvaluatedPoints, n);
  samples.palm_pose.resize(7, n);
  KinematicsData data;
  for (Index i = 0; i < n; ++i) {
    forward_kinematics(model, positions.col(i), &data);
    for (int k = 0; k < kNumEvaluatedPoints; ++k) {
      samples.points.block<3, 1>(3 * k, i) = data.point(kEvaluatedPoints[k]);
    }
    const Quaternion q = data.palm_orientation();
    samples.palm_pose.col(i) << data.point(Point::palm), q.w(), q.x(), q.y(), q.z();
  }
  samples.time = std::move(time);
  return samples;
}

MotionSamples sample_motion(const HumanModel& model, const Motion& motion) {
  return sample_motion(
      model, motion.positions,
      std::vector<double>(motion.times.data(), motion.times.data() + motion.times.size()));
}

MotionSamples sample_motion(const HumanModel& model, const Trajectory& trajectory) {
  check_input(trajectory.dt > 0 && std::isfinite(trajectory.dt),
              "sample_motion: trajectory dt = ", trajectory.dt, ", expected a positive time step");
  std::vector<double> time(static_cast<size_t>(trajectory.num_waypoints()));
  for (size_t k = 0; k < time.size(); ++k) time[k] = double(k) * trajectory.dt;
  return sample_motion(model, trajectory.positions, std::move(time));
}

}  // namespace reachcast
