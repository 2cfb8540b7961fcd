#include "reachcast/planning/goal_set_projection.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>

#include "reachcast/core/error.hpp"

namespace reachcast {
namespace {

// A DoF closer than this to a bound counts as at the bound (the limit projection leaves values a
// margin of 1e−9 inside).
constexpr double kAtBound = 1e-7;

std::string format_error(double metres) {
  char buffer[32];
  std::snprintf(buffer, sizeof buffer, "%.2f mm", metres * 1e3);
  return buffer;
}

}  // namespace

std::string to_string(GoalSetStatus status) {
  switch (status) {
    case GoalSetStatus::converged:
      return "converged";
    case GoalSetStatus::max_steps:
      return "max_steps";
    case GoalSetStatus::stalled:
      return "stalled";
    case GoalSetStatus::limits_failed:
      return "limits_failed";
  }
  return "unknown";
}

const OptionTable<GoalSetOptions>& GoalSetOptions::fields() {
  static const OptionTable<GoalSetOptions> table = [] {
    using S = GoalSetOptions;
    OptionTable<S> t;
    t.field("tolerance", &S::tolerance, "palm distance at which the projection stops (m)")
        .field("step_size", &S::step_size, "step size of the projection (1 = Gauss-Newton)")
        .field("backtracking", &S::backtracking, "halve steps that do not reduce the error")
        .field("max_backtracks", &S::max_backtracks, "halvings per step")
        .field("max_steps", &S::max_steps, "cap on projection steps")
        .field("stall_window", &S::stall_window,
               "steps over which a stalled projection is judged (0 = off)")
        .field("stall_progress", &S::stall_progress,
               "relative fall of the goal error below which the projection has stalled")
        .field("damping", &S::damping, "damping of the step's normal equations (m^2)")
        .field("max_step", &S::max_step, "largest change of an entry per step (rad or m)")
        .field("movable", &S::movable, "DoFs the projection moves");
    return t;
  }();
  return table;
}

void GoalSetOptions::validate() const {
  check_option(std::isfinite(tolerance) && tolerance > 0, "GoalSetOptions::tolerance = ", tolerance,
               ". Violated constraint: tolerance > 0");
  check_option(std::isfinite(step_size) && step_size > 0 && step_size <= 1,
               "GoalSetOptions::step_size = ", step_size,
               ". Violated constraint: 0 < step_size <= 1");
  check_option(max_backtracks >= 0, "GoalSetOptions::max_backtracks = ", max_backtracks,
               ". Violated constraint: max_backtracks >= 0");
  check_option(max_steps >= 0, "GoalSetOptions::max_steps = ", max_steps,
               ". Violated constraint: max_steps >= 0");
  check_option(stall_window >= 0, "GoalSetOptions::stall_window = ", stall_window,
               ". Violated constraint: stall_window >= 0");
  check_option(std::isfinite(stall_progress) && stall_progress >= 0 && stall_progress < 1,
               "GoalSetOptions::stall_progress = ", stall_progress,
               ". Violated constraint: 0 <= stall_progress < 1");
  check_option(std::isfinite(damping) && damping >= 0, "GoalSetOptions::damping = ", damping,
               ". Violated constraint: damping >= 0");
  check_option(std::isfinite(max_step) && max_step > 0, "GoalSetOptions::max_step = ", max_step,
               ". Violated constraint: max_step > 0");
}

std::string GoalSetResult::brief_report() const {
  std::string report = "goal set: " + to_string(status) + " after " + std::to_string(steps) +
                       " step(s), error " + format_error(goal_error);
  if (!message.empty()) report += "; " + message;
  return report;
}

GoalSetProjection::GoalSetProjection(const HumanModel& model,
                                     const TrajectoryMetric& metric,
                                     GoalSetOptions options)
    : model_(&model), column_(metric.last_column()), options_(options) {
  check_argument(metric.end() != EndCondition::fixed,
                 "GoalSetProjection: the metric has a fixed end; the goal set needs a free end");
  options_.validate();
  column_max_ = column_.cwiseAbs().maxCoeff();
}

GoalSetProjection::Workspace GoalSetProjection::make_workspace() const {
  Workspace ws;
  ws.jacobian.setZero();
  return ws;
}

void GoalSetProjection::direction(const Eigen::Ref<const Matrix>& positions,
                                  const Vector3& goal,
                                  const JointLimits* limits,
                                  Workspace* ws,
                                  Vector3* e,
                                  Configuration* v) const {
  const Index n = positions.cols();
  const Configuration q = positions.col(n - 1);
  forward_kinematics(*model_, q, &ws->fk);
  *e = ws->fk.point(Point::palm) - goal;
  palm_jacobian(*model_, ws->fk, &ws->jacobian);
  auto& j = ws->jacobian;
  for (int d = 0; d < kNumDof; ++d) {
    ws->at_lower[d] = ws->at_upper[d] = false;
    if (!options_.movable[d]) {
      j.col(d).setZero();
    } else if (limits && limits->bounded(d)) {
      ws->at_lower[d] = q[d] <= limits->lower[d] + kAtBound;
      ws->at_upper[d] = q[d] >= limits->upper[d] - kAtBound;
    }
  }
  const double s = column_[column_.size() - 1];
  auto outward = [&](int d) {
    return ((*v)[d] > 0 && ws->at_upper[d]) || ((*v)[d] < 0 && ws->at_lower[d]);
  };
  // Zero the columns of DoFs the step would push through a bound, then recompute.
  for (int pass = 0; pass < 4; ++pass) {
    const Matrix3 m = s * j * j.transpose() + options_.damping * Matrix3::Identity();
    const Vector3 y = m.ldlt().solve(*e);
    *v = -(j.transpose() * y);
    if (!limits) return;
    bool changed = false;
    for (int d = 0; d < kNumDof; ++d) {
      if ((*v)[d] != 0.0 && outward(d)) {
        j.col(d).setZero();
        changed = true;
      }
    }
    if (!changed) return;
  }
  for (int d = 0; d < kNumDof; ++d) {  // still outward after the passes: drop them
    if (outward(d)) (*v)[d] = 0.0;
  }
}

double GoalSetProjection::linearized_step(const Eigen::Ref<const Matrix>& positions,
                                          const Vector3& goal,
                                          const JointLimits* limits,
                                          Workspace* ws,
                                          Eigen::Ref<Matrix> delta) const {
  const Index n = column_.size();
  check_argument(positions.rows() == kNumDof && positions.cols() == n && delta.rows() == kNumDof &&
                     delta.cols() == n,
                 "GoalSetProjection::linearized_step(): positions and delta must be ", kNumDof,
                 " x ", n);
  Vector3 e;
  Configuration v;
  direction(positions, goal, limits, ws, &e, &v);
  delta.noalias() = v * column_.transpose();
  return e.norm();
}

GoalSetResult GoalSetProjection::project(Eigen::Ref<Matrix> positions,
                                         const Vector3& goal,
                                         const JointLimits* limits,
                                         const JointLimitProjection* limit_projection,
                                         Workspace* ws) const {
  const Index n = column_.size();
  check_argument(positions.rows() == kNumDof && positions.cols() == n,
                 "GoalSetProjection::project(): positions is ", positions.rows(), " x ",
                 positions.cols(), ", expected ", kNumDof, " x ", n);
  check_argument((limits == nullptr) == (limit_projection == nullptr),
                 "GoalSetProjection::project(): pass both limits and limit_projection, or neither");
  const double s = column_[n - 1];
  GoalSetResult result;
  Vector3 e;
  Configuration v;
  // Stall test: every stall_window steps, the smallest error so far against the one at the
  // previous check.
  double smallest = INFINITY, anchor = INFINITY;
  double trust = 1.0;  // fraction of the full step the next backtracking starts at
  while (true) {
    if (limit_projection) {
      const JointLimitResult lr = limit_projection->project(positions, *limits, &ws->limits);
      if (!lr.usable()) {
        result.status = GoalSetStatus::limits_failed;
        result.message = lr.brief_report();
        break;
      }
    }
    const Configuration q = positions.col(n - 1);
    direction(positions, goal, limits, ws, &e, &v);
    result.goal_error = e.norm();
    if (result.goal_error <= options_.tolerance) {
      result.status = GoalSetStatus::converged;
      break;
    }
    if (result.steps >= options_.max_steps) {
      result.status = GoalSetStatus::max_steps;
      break;
    }
    smallest = std::min(smallest, result.goal_error);
    if (options_.stall_window > 0 && result.steps % options_.stall_window == 0) {
      if (smallest > (1.0 - options_.stall_progress) * anchor) {
        result.status = GoalSetStatus::stalled;
        char buffer[160];
        std::snprintf(buffer, sizeof buffer,
                      "the goal error fell by less than %g %% in %d steps; the goal may be out "
                      "of reach",
                      100 * options_.stall_progress, options_.stall_window);
        result.message = buffer;
        break;
      }
      anchor = smallest;
    }
    const double v_max = v.cwiseAbs().maxCoeff();
    if (!(v_max > 0.0)) {
      result.status = GoalSetStatus::stalled;
      result.message = "no movable DoF can reduce the goal error";
      break;
    }
    double alpha = std::min(options_.step_size, options_.max_step / (column_max_ * v_max));
    if (options_.backtracking) {
      // A step starts at twice the fraction of the full step the previous one was accepted at
      // (at most the full step), so a run of short steps does not halve down from the full step
      // every time; while full steps are accepted, every step is the full one.
      alpha *= trust;
      bool accepted = false;
      for (int k = 0; k <= options_.max_backtracks; ++k, alpha *= 0.5) {
        const Configuration trial = q + (alpha * s) * v;
        forward_kinematics(*model_, trial, &ws->fk);
        if ((ws->fk.point(Point::palm) - goal).norm() < result.goal_error) {
          accepted = true;
          trust = std::min(1.0, 2.0 * trust * std::ldexp(1.0, -k));
          break;
        }
      }
      if (!accepted) {
        result.status = GoalSetStatus::stalled;
        result.message = "no step along the projection direction reduces the goal error";
        break;
      }
    }
    for (int d = 0; d < kNumDof; ++d) {
      if (v[d] != 0.0) positions.row(d) += (alpha * v[d]) * column_.transpose();
    }
    ++result.steps;
  }
  return result;
}

}  // namespace reachcast
