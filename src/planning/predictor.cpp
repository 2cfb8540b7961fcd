#include "reachcast/planning/predictor.hpp"

#include <cmath>
#include <cstdio>

#include "reachcast/core/error.hpp"
#include "reachcast/model/kinematics.hpp"
#include "reachcast/planning/ik.hpp"

namespace reachcast {

Predictor::~Predictor() = default;

void validate_request(const HumanModel& model, const PredictionRequest& request) {
  const std::string where =
      "prediction request" + (request.name.empty() ? std::string() : " " + request.name);
  check_input(request.start.allFinite(), where, ": 'start' has a non-finite value");
  check_input(request.history.cols() == 0 || request.history.rows() == kNumDof, where,
              ": 'history' has ", request.history.rows(), " rows, expected ", kNumDof,
              " (one column per configuration) or no column");
  check_input(request.history.allFinite(), where, ": 'history' has a non-finite value");
  check_input(request.goal.allFinite(), where, ": 'goal' has a non-finite value");
  check_input(std::isfinite(request.duration) && request.duration > 0, where,
              ": 'duration' = ", request.duration,
              " s, expected a positive finite number of seconds");
  check_input(request.num_waypoints >= 3, where, ": 'num_waypoints' = ", request.num_waypoints,
              ", expected at least 3");
  for (int d = 0; d < kNumDof; ++d) {
    if (!request.limits.bounded(d)) continue;
    const double lo = request.limits.lower[d], hi = request.limits.upper[d];
    check_input(std::isfinite(lo) && std::isfinite(hi) && lo <= hi, where, ": limits of ",
                dof_names()[size_t(d)], " are [", lo, ", ", hi,
                "], expected finite numbers with lower <= upper");
  }
  check_goal_reachable(model, request.start, request.goal);
}

double final_goal_error(const HumanModel& model,
                        const Trajectory& trajectory,
                        const Vector3& goal) {
  KinematicsData fk;
  forward_kinematics(model, trajectory.positions.col(trajectory.num_waypoints() - 1), &fk);
  return (fk.point(Point::palm) - goal).norm();
}

std::string Prediction::brief_report() const {
  char buffer[128];
  std::snprintf(buffer, sizeof buffer, "%s, %d waypoints over %.3f s, goal error %.2f mm, %.1f ms",
                status.c_str(), int(trajectory.num_waypoints()), trajectory.duration(),
                goal_error * 1e3, seconds * 1e3);
  std::string report = buffer;
  if (!message.empty()) report += "; " + message;
  return report;
}

}  // namespace reachcast
