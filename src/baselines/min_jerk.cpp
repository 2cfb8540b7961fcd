#include "reachcast/baselines/min_jerk.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>

#include <Eigen/Cholesky>

#include "reachcast/core/error.hpp"
#include "reachcast/model/kinematics.hpp"

namespace reachcast {
namespace {

constexpr double kAtBound = 1e-9;
constexpr int kMaxBacktracks = 8;

bool at_bound_outward(const JointLimits& limits, const Configuration& q, int d, double step) {
  if (!limits.bounded(d)) return false;
  return (q[d] >= limits.upper[d] - kAtBound && step > 0) ||
         (q[d] <= limits.lower[d] + kAtBound && step < 0);
}

/// Palm-following IK state of one waypoint.
struct Follower {
  const HumanModel& model;
  const JointLimits& limits;
  const MinJerkOptions& options;
  const Configuration& start;
  KinematicsData fk;
  Eigen::Matrix<double, 3, kNumDof> jacobian;

  /// Damped Gauss–Newton iterations on `q` toward `target` until the palm is within `tolerance`
  /// or `max_iterations` are spent or no step helps. `fk` holds q's kinematics on entry and exit.
  /// Returns the palm error.
  double follow(const Vector3& target, int max_iterations, double tolerance, Configuration* q) {
    Vector3 e = target - fk.point(Point::palm);
    double error = e.norm();
    for (int it = 0; it < max_iterations && error > tolerance; ++it) {
      palm_jacobian(model, fk, &jacobian);
      Configuration pull = Configuration::Zero();
      for (int d = 0; d < kNumDof; ++d) {
        if (!options.movable[d]) {
          jacobian.col(d).setZero();
        } else if (options.null_space) {
          pull[d] = options.null_space_gain * (start[d] - (*q)[d]);
        }
      }
      Configuration dq;
      for (int pass = 0; pass < 4; ++pass) {
        const Eigen::LDLT<Matrix3> m(jacobian * jacobian.transpose() +
                                     options.damping * Matrix3::Identity());
        dq = jacobian.transpose() * m.solve(e);
        // (I − J⁺J)·pull with the same damped J⁺: leaves the palm (to first order) where it is.
        if (options.null_space) dq += pull - jacobian.transpose() * m.solve(jacobian * pull);
        bool changed = false;
        for (int d = 0; d < kNumDof; ++d) {
          if (dq[d] != 0.0 && at_bound_outward(limits, *q, d, dq[d])) {
            jacobian.col(d).setZero();
            pull[d] = 0.0;
            changed = true;
          }
        }
        if (!changed) break;
      }
      const double dq_max = dq.cwiseAbs().maxCoeff();
      if (!(dq_max > 0.0)) break;
      double alpha = std::min(1.0, options.max_step / dq_max);
      bool accepted = false;
      for (int k = 0; k <= kMaxBacktracks && !accepted; ++k, alpha *= 0.5) {
        Configuration trial = *q + alpha * dq;
        for (int d = 0; d < kNumDof; ++d) {
          if (options.movable[d] && limits.bounded(d)) {
            trial[d] = std::clamp(trial[d], limits.lower[d], limits.upper[d]);
          }
        }
        forward_kinematics(model, trial, &fk);
        const Vector3 e_trial = target - fk.point(Point::palm);
        if (e_trial.norm() < error) {
          *q = trial;
          e = e_trial;
          error = e_trial.norm();
          accepted = true;
        }
      }
      if (!accepted) {
        forward_kinematics(model, *q, &fk);
        break;
      }
    }
    return error;
  }
};

}  // namespace

DofMask min_jerk_dofs() {
  DofMask mask = arm_dofs();
  mask[dof::kWristZ] = mask[dof::kWristX] = mask[dof::kWristY] = false;
  return mask;
}

void MinJerkOptions::validate() const {
  check_option(std::isfinite(damping) && damping >= 0, "MinJerkOptions::damping = ", damping,
               ". Violated constraint: damping >= 0");
  check_option(iterations_per_waypoint >= 1,
               "MinJerkOptions::iterations_per_waypoint = ", iterations_per_waypoint,
               ". Violated constraint: iterations_per_waypoint >= 1");
  check_option(std::isfinite(path_tolerance) && path_tolerance > 0,
               "MinJerkOptions::path_tolerance = ", path_tolerance,
               ". Violated constraint: path_tolerance > 0");
  check_option(final_iterations >= 1, "MinJerkOptions::final_iterations = ", final_iterations,
               ". Violated constraint: final_iterations >= 1");
  check_option(std::isfinite(final_tolerance) && final_tolerance > 0,
               "MinJerkOptions::final_tolerance = ", final_tolerance,
               ". Violated constraint: final_tolerance > 0");
  check_option(std::isfinite(goal_tolerance) && goal_tolerance >= final_tolerance,
               "MinJerkOptions::goal_tolerance = ", goal_tolerance,
               ". Violated constraint: goal_tolerance >= final_tolerance (", final_tolerance, ")");
  check_option(std::isfinite(max_step) && max_step > 0, "MinJerkOptions::max_step = ", max_step,
               ". Violated constraint: max_step > 0");
  check_option(std::isfinite(null_space_gain) && null_space_gain >= 0 && null_space_gain <= 1,
               "MinJerkOptions::null_space_gain = ", null_space_gain,
               ". Violated constraint: 0 <= null_space_gain <= 1");
  check_option(std::any_of(movable.begin(), movable.end(), [](bool m) { return m; }),
               "MinJerkOptions::movable has no DoF. Violated constraint: at least one DoF moves");
}

Matrix min_jerk_palm_path(const Vector3& from, const Vector3& to, int num_waypoints) {
  check_input(num_waypoints >= 2, "min_jerk_palm_path(): num_waypoints = ", num_waypoints,
              ", expected at least 2");
  Matrix path(3, num_waypoints);
  for (int i = 0; i < num_waypoints; ++i) {
    const double s = min_jerk_timing(double(i) / double(num_waypoints - 1));
    path.col(i) = from + s * (to - from);
  }
  path.col(num_waypoints - 1) = to;
  return path;
}

Prediction predict_min_jerk(const HumanModel& model,
                            const PredictionRequest& request,
                            const MinJerkOptions& options) {
  options.validate();
  validate_request(model, request);
  const int n = request.num_waypoints;
  Follower follower{model, request.limits, options, request.start, {}, {}};
  forward_kinematics(model, request.start, &follower.fk);
  const Matrix path = min_jerk_palm_path(follower.fk.point(Point::palm), request.goal, n);

  Prediction result;
  result.trajectory.dt = request.dt();
  result.trajectory.positions.resize(kNumDof, n);
  result.trajectory.positions.col(0) = request.start;
  // The start is kept as given; later waypoints are clamped into the limits (held DoFs keep
  // their start values even outside them, as in solve_ik).
  Configuration q = request.start;
  for (int d = 0; d < kNumDof; ++d) {
    if (options.movable[d] && request.limits.bounded(d)) {
      q[d] = std::clamp(q[d], request.limits.lower[d], request.limits.upper[d]);
    }
  }
  forward_kinematics(model, q, &follower.fk);
  double max_path_error = 0.0;
  int worst = 0;
  for (int i = 1; i < n - 1; ++i) {
    const double error =
        follower.follow(path.col(i), options.iterations_per_waypoint, options.path_tolerance, &q);
    if (error > max_path_error) {
      max_path_error = error;
      worst = i;
    }
    result.trajectory.positions.col(i) = q;
  }
  result.goal_error =
      follower.follow(request.goal, options.final_iterations, options.final_tolerance, &q);
  result.trajectory.positions.col(n - 1) = q;

  result.status = result.goal_error <= options.goal_tolerance ? "ok" : "goal_not_reached";
  char buffer[160];
  std::snprintf(buffer, sizeof buffer,
                "min-jerk: largest palm distance from the straight path %.2f mm (waypoint %d)",
                max_path_error * 1e3, worst);
  result.message = buffer;
  if (!result.usable()) {
    result.message +=
        "; the last waypoint stays farther than the goal tolerance (limits or "
        "reach with the pelvis and wrist held)";
  }
  return result;
}

MinJerkPredictor::MinJerkPredictor(const HumanModel& model, MinJerkOptions options)
    : model_(&model), options_(std::move(options)) {
  options_.validate();
}

Prediction MinJerkPredictor::predict(const PredictionRequest& request) const {
  return predict_min_jerk(*model_, request, options_);
}

PredictorEntry min_jerk_entry() {
  PredictorEntry e;
  e.name = "min-jerk";
  e.help = "minimum-jerk palm path to the goal followed by IK (no learning)";
  e.make = [](const std::string&, bool, const PredictorContext& context, std::string*) {
    return std::make_unique<MinJerkPredictor>(*context.model);
  };
  return e;
}

}  // namespace reachcast
