#include "reachcast/planning/ik.hpp"

#include <cmath>
#include <cstdio>

#include "reachcast/core/error.hpp"

namespace reachcast {
namespace {

constexpr double kAtBound = 1e-9;

bool at_bound_outward(const JointLimits& limits, const Configuration& q, int d, double step) {
  if (!limits.bounded(d)) return false;
  return (q[d] >= limits.upper[d] - kAtBound && step > 0) ||
         (q[d] <= limits.lower[d] + kAtBound && step < 0);
}

}  // namespace

std::string to_string(IkStatus status) {
  switch (status) {
    case IkStatus::converged:
      return "converged";
    case IkStatus::iteration_limit:
      return "iteration_limit";
    case IkStatus::stalled:
      return "stalled";
  }
  return "unknown";
}

const OptionTable<IkOptions>& IkOptions::fields() {
  static const OptionTable<IkOptions> table = [] {
    using S = IkOptions;
    OptionTable<S> t;
    t.field("damping", &S::damping, "damping of the pseudo-inverse (m^2)")
        .field("max_step", &S::max_step, "largest change of a DoF per iteration (rad or m)")
        .field("max_iterations", &S::max_iterations, "iteration cap")
        .field("tolerance", &S::tolerance, "palm distance at which IK stops (m)")
        .field("movable", &S::movable, "DoFs IK moves");
    return t;
  }();
  return table;
}

void IkOptions::validate() const {
  check_option(std::isfinite(damping) && damping >= 0, "IkOptions::damping = ", damping,
               ". Violated constraint: damping >= 0");
  check_option(std::isfinite(max_step) && max_step > 0, "IkOptions::max_step = ", max_step,
               ". Violated constraint: max_step > 0");
  check_option(max_iterations >= 0, "IkOptions::max_iterations = ", max_iterations,
               ". Violated constraint: max_iterations >= 0");
  check_option(std::isfinite(tolerance) && tolerance > 0, "IkOptions::tolerance = ", tolerance,
               ". Violated constraint: tolerance > 0");
}

std::string IkResult::brief_report() const {
  char buffer[96];
  std::snprintf(buffer, sizeof buffer, "IK: %s after %d iteration(s), error %.2f mm",
                to_string(status).c_str(), iterations, goal_error * 1e3);
  std::string report = buffer;
  if (!message.empty()) report += "; " + message;
  return report;
}

double arm_reach(const HumanModel& model, const Configuration& q) {
  return std::abs(q[dof::kArmTrans]) + std::abs(q[dof::kForeArmTrans]) + model.palm_offset().norm();
}

double held_pelvis_reach(const HumanModel& model, const Configuration& q) {
  KinematicsData fk;
  forward_kinematics(model, q, &fk);
  return (fk.point(Point::shoulder) - fk.point(Point::torso)).norm() + arm_reach(model, q);
}

void check_goal_reachable(const HumanModel& model,
                          const Configuration& start,
                          const Vector3& goal,
                          double slack) {
  check_input(start.allFinite(),
              "start configuration has a non-finite value; every DoF must be "
              "a finite number");
  check_input(goal.allFinite(), "goal point (", goal.x(), ", ", goal.y(), ", ", goal.z(),
              ") is not finite");
  KinematicsData fk;
  forward_kinematics(model, start, &fk);
  const double distance = (goal - fk.point(Point::torso)).norm();
  const double reach = held_pelvis_reach(model, start);
  check_input(distance <= reach + slack, "goal point (", goal.x(), ", ", goal.y(), ", ", goal.z(),
              ") is ", distance,
              " m from the torso at the start configuration, but the arm "
              "reaches at most ",
              reach,
              " m from there (torso-to-shoulder + upper arm + forearm + "
              "hand) plus ",
              slack,
              " m of pelvis travel; check the goal and that it is in the "
              "world frame of the recording");
}

IkResult solve_ik(const HumanModel& model,
                  const Configuration& start,
                  const Vector3& goal,
                  const JointLimits& limits,
                  const IkOptions& options) {
  options.validate();
  check_goal_reachable(model, start, goal);
  KinematicsData fk;
  Eigen::Matrix<double, 3, kNumDof> jacobian;
  IkResult result;
  Configuration q = limits.clamp(start);
  // Held DoFs keep their start value even if it lies outside the limits.
  for (int d = 0; d < kNumDof; ++d) {
    if (!options.movable[d]) q[d] = start[d];
  }
  forward_kinematics(model, q, &fk);
  Vector3 e = goal - fk.point(Point::palm);
  double error = e.norm();
  while (true) {
    if (error <= options.tolerance) {
      result.status = IkStatus::converged;
      break;
    }
    if (result.iterations >= options.max_iterations) {
      result.status = IkStatus::iteration_limit;
      break;
    }
    palm_jacobian(model, fk, &jacobian);
    for (int d = 0; d < kNumDof; ++d) {
      if (!options.movable[d]) jacobian.col(d).setZero();
    }
    Configuration dq;
    for (int pass = 0; pass < 4; ++pass) {
      const Matrix3 m = jacobian * jacobian.transpose() + options.damping * Matrix3::Identity();
      dq = jacobian.transpose() * m.ldlt().solve(e);
      bool changed = false;
      for (int d = 0; d < kNumDof; ++d) {
        if (dq[d] != 0.0 && at_bound_outward(limits, q, d, dq[d])) {
          jacobian.col(d).setZero();
          changed = true;
        }
      }
      if (!changed) break;
    }
    const double dq_max = dq.cwiseAbs().maxCoeff();
    if (!(dq_max > 0.0)) {
      result.status = IkStatus::stalled;
      result.message = "every movable DoF is held by a joint limit";
      break;
    }
    double alpha = std::min(1.0, options.max_step / dq_max);
    bool accepted = false;
    for (int k = 0; k < 12; ++k, alpha *= 0.5) {
      Configuration trial = q + alpha * dq;
      for (int d = 0; d < kNumDof; ++d) {
        if (options.movable[d] && limits.bounded(d)) {
          trial[d] = std::clamp(trial[d], limits.lower[d], limits.upper[d]);
        }
      }
      forward_kinematics(model, trial, &fk);
      const Vector3 e_trial = goal - fk.point(Point::palm);
      if (e_trial.norm() < error) {
        q = trial;
        e = e_trial;
        error = e_trial.norm();
        accepted = true;
        break;
      }
    }
    ++result.iterations;
    if (!accepted) {
      forward_kinematics(model, q, &fk);
      result.status = IkStatus::stalled;
      result.message = "no damped step reduces the palm error";
      break;
    }
  }
  result.configuration = q;
  result.goal_error = error;
  return result;
}

double min_jerk_timing(double tau) {
  const double t = std::clamp(tau, 0.0, 1.0);
  return t * t * t * (10.0 + t * (-15.0 + 6.0 * t));
}

Trajectory straight_line(const Configuration& start,
                         const Configuration& end,
                         int num_waypoints,
                         double duration,
                         bool minimum_jerk_timing) {
  check_input(num_waypoints >= 2, "straight_line(): num_waypoints = ", num_waypoints,
              ", expected at least 2");
  check_input(std::isfinite(duration) && duration > 0, "straight_line(): duration = ", duration,
              " s, expected a positive finite number of seconds");
  check_input(start.allFinite() && end.allFinite(),
              "straight_line(): start or end configuration is not finite");
  Trajectory t;
  t.dt = duration / double(num_waypoints - 1);
  t.positions.resize(kNumDof, num_waypoints);
  for (int i = 0; i < num_waypoints; ++i) {
    const double tau = double(i) / double(num_waypoints - 1);
    const double s = minimum_jerk_timing ? min_jerk_timing(tau) : tau;
    t.positions.col(i) = (1.0 - s) * start + s * end;
  }
  t.positions.col(num_waypoints - 1) = end;
  return t;
}

}  // namespace reachcast
