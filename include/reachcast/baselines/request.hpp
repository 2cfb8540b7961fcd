#pragma once
/// The request every predictor answers (the baselines here and the learned Goal Set STOMP
/// predictor) and the result of a baseline prediction.

#include <cmath>
#include <cstdio>
#include <string>

#include "reachcast/core/error.hpp"
#include "reachcast/core/trajectory.hpp"
#include "reachcast/core/types.hpp"
#include "reachcast/model/human_model.hpp"
#include "reachcast/model/joint_limits.hpp"
#include "reachcast/planning/ik.hpp"

namespace reachcast {

class Scene;

/// One reach to predict: the person's state at the start, where the palm must end, how long the
/// reach takes, and what surrounds it.
struct PredictionRequest {
  /// Configuration at the start of the reach; the prediction's first waypoint. Circular DoFs in
  /// the 2π lift of `limits` (io wrap_into_limits), as the joint-limit projections compare angles
  /// as they are.
  Configuration start = Configuration::Zero();
  /// Configurations before the start, oldest first, kNumDof × H (normally H = 7, the last 0.07 s
  /// at 100 Hz); may be empty. The baselines do not use it.
  Matrix history = Matrix(kNumDof, 0);
  /// Palm goal point, world frame of the recording (m).
  Vector3 goal = Vector3::Zero();
  /// Duration of the reach (s).
  double duration = 1.0;
  /// The partner's configuration at the start (valid if has_partner).
  Configuration partner = Configuration::Zero();
  bool has_partner = false;
  /// Static obstacles; nullptr for none. Not owned. The baselines ignore the scene.
  const Scene* scene = nullptr;
  /// Joint limits the prediction stays within (default: none bounded).
  JointLimits limits;
  /// Waypoints of the predicted trajectory, first = start, last = end (≥ 3).
  int num_waypoints = 100;

  /// Time step of the prediction: duration / (num_waypoints − 1).
  double dt() const { return duration / double(num_waypoints - 1); }
};

/// Throws InputError naming the field unless the request is valid by itself: finite start, goal,
/// history (kNumDof rows) and partner, a positive finite duration, num_waypoints ≥ 3, bounded
/// limits with finite lower ≤ upper, and a goal within reach of the start (check_goal_reachable).
inline void validate_request(const HumanModel& model, const PredictionRequest& request) {
  check_input(request.start.allFinite(), "prediction request: 'start' has a non-finite value");
  check_input(request.history.cols() == 0 || request.history.rows() == kNumDof,
              "prediction request: 'history' has ", request.history.rows(), " rows, expected ",
              kNumDof, " (one column per configuration) or no column");
  check_input(request.history.allFinite(), "prediction request: 'history' has a non-finite value");
  check_input(!request.has_partner || request.partner.allFinite(),
              "prediction request: 'partner' has a non-finite value");
  check_input(std::isfinite(request.duration) && request.duration > 0,
              "prediction request: 'duration' = ", request.duration,
              " s, expected a positive finite number of seconds");
  check_input(request.num_waypoints >= 3,
              "prediction request: 'num_waypoints' = ", request.num_waypoints,
              ", expected at least 3");
  for (int d = 0; d < kNumDof; ++d) {
    if (!request.limits.bounded(d)) continue;
    const double lo = request.limits.lower[d], hi = request.limits.upper[d];
    check_input(std::isfinite(lo) && std::isfinite(hi) && lo <= hi,
                "prediction request: limits of ", dof_names()[size_t(d)], " are [", lo, ", ", hi,
                "], expected finite numbers with lower <= upper");
  }
  check_goal_reachable(model, request.start, request.goal);
}

/// Outcome of a baseline prediction.
enum class BaselineStatus {
  ok,                ///< the last waypoint's palm is within the goal tolerance
  goal_not_reached,  ///< a trajectory was produced, but its palm ends farther from the goal
};

inline std::string to_string(BaselineStatus status) {
  switch (status) {
    case BaselineStatus::ok:
      return "ok";
    case BaselineStatus::goal_not_reached:
      return "goal_not_reached";
  }
  return "unknown";
}

/// A baseline's predicted trajectory and how well it reaches the goal.
struct BaselineResult {
  /// num_waypoints waypoints at dt = duration / (num_waypoints − 1); column 0 is the start.
  Trajectory trajectory;
  BaselineStatus status = BaselineStatus::ok;
  std::string message;      ///< what the predictor did or why the goal was missed
  double goal_error = 0.0;  ///< palm distance from the goal at the last waypoint (m)

  bool usable() const { return status == BaselineStatus::ok; }
  std::string brief_report() const {
    char buffer[96];
    std::snprintf(buffer, sizeof buffer, "%s, %d waypoints over %.3f s, goal error %.2f mm",
                  to_string(status).c_str(), int(trajectory.num_waypoints()), trajectory.duration(),
                  goal_error * 1e3);
    std::string report = buffer;
    if (!message.empty()) report += "; " + message;
    return report;
  }
};

}  // namespace reachcast
