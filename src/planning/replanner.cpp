#include "reachcast/planning/replanner.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>

#include "reachcast/core/error.hpp"
#include "reachcast/core/random.hpp"

namespace reachcast {

ReplanOptions ReplanOptions::original_2016() {
  ReplanOptions o;
  o.replan_iterations = 0;
  o.partner_velocity_horizon = 0.0;
  return o;
}

const OptionTable<ReplanOptions>& ReplanOptions::fields() {
  static const OptionTable<ReplanOptions> table = [] {
    using S = ReplanOptions;
    OptionTable<S> t;
    t.field("replan", &S::replan, "re-plan every step against the partner's motion")
        .field("step", &S::step, "time executed between re-plans (s)")
        .field("history", &S::history, "executed configurations handed to each re-plan")
        .field("output_dt", &S::output_dt, "time step of the executed motion (s)")
        .field("replan_iterations", &S::replan_iterations,
               "iterations of the re-plans after the first (0 = the plan's cap)")
        .field("partner_velocity_horizon", &S::partner_velocity_horizon,
               "move a partner of unknown future at its current velocity for up to this long "
               "(s; 0 holds it)");
    return t;
  }();
  return table;
}

void ReplanOptions::validate() const {
  check_option(std::isfinite(step) && step > 0, "ReplanOptions::step = ", step,
               ". Violated constraint: step > 0");
  check_option(history >= 0, "ReplanOptions::history = ", history,
               ". Violated constraint: history >= 0");
  check_option(std::isfinite(output_dt) && output_dt > 0 && output_dt <= step,
               "ReplanOptions::output_dt = ", output_dt,
               ". Violated constraint: 0 < output_dt <= step");
  check_option(replan_iterations >= 0, "ReplanOptions::replan_iterations = ", replan_iterations,
               ". Violated constraint: replan_iterations >= 0");
  check_option(std::isfinite(partner_velocity_horizon) && partner_velocity_horizon >= 0,
               "ReplanOptions::partner_velocity_horizon = ", partner_velocity_horizon,
               ". Violated constraint: partner_velocity_horizon >= 0");
}

std::string to_string(ReplanStatus status) {
  switch (status) {
    case ReplanStatus::ok:
      return "ok";
    case ReplanStatus::goal_not_reached:
      return "goal_not_reached";
    case ReplanStatus::plan_failed:
      return "plan_failed";
  }
  return "unknown";
}

std::string ReplanResult::brief_report() const {
  double worst = 0, total = 0;
  for (double s : plan_seconds) {
    worst = std::max(worst, s);
    total += s;
  }
  char text[256];
  std::snprintf(text, sizeof text,
                "re-planning: %s, %d plan(s), goal error %.2f mm, %.1f ms (slowest plan %.1f ms), "
                "seed %llu",
                to_string(status).c_str(), plans, goal_error * 1e3, elapsed_seconds * 1e3,
                worst * 1e3, static_cast<unsigned long long>(seed));
  return message.empty() ? text : std::string(text) + ": " + message;
}

namespace {

// The executed motion: plan k is followed from its start time until the next plan's start.
struct Executed {
  std::vector<double> starts;
  std::vector<Trajectory> plans;

  Configuration at(double t) const {
    const Index k = std::max<Index>(
        0, Index(std::upper_bound(starts.begin(), starts.end(), t) - starts.begin()) - 1);
    return sample_trajectory(plans[k], std::max(0.0, t - starts[k]));
  }
};

// `count` configurations before time t at spacing dt, oldest first: the smoothness history of a
// plan starting at t (the demonstrations use the same rule, so learning and prediction agree).
// Before the prediction's start the caller's history is used, assumed at the same spacing.
Matrix history_before(const Executed& executed,
                      const Configuration& start,
                      const Matrix& initial_history,
                      double t,
                      double dt,
                      int count) {
  Matrix h(kNumDof, count);
  for (int k = 0; k < count; ++k) {
    const double tk = t - dt * double(count - k);
    if (tk >= 0) {
      h.col(k) = executed.plans.empty() ? start : executed.at(tk);
    } else if (initial_history.cols() == 0) {
      h.col(k) = start;
    } else {
      const Index back = Index(std::ceil(-tk / dt - 1e-9));
      h.col(k) = initial_history.col(std::max<Index>(0, initial_history.cols() - back));
    }
  }
  return h;
}

// The remainder of `plan` from time t (relative to the plan's start) resampled to n waypoints.
Trajectory remainder(const Trajectory& plan, double t, int n) {
  Trajectory out;
  out.dt = (plan.duration() - t) / double(n - 1);
  out.positions.resize(kNumDof, n);
  for (int i = 0; i < n; ++i) out.positions.col(i) = sample_trajectory(plan, t + out.dt * i);
  return out;
}

}  // namespace

ReplanResult predict_motion(const GoalSetStomp& stomp,
                            const PredictionRequest& request,
                            const CostFactory& costs,
                            const ReplanOptions& options) {
  options.validate();
  const auto started = std::chrono::steady_clock::now();
  check_input(std::isfinite(request.duration) && request.duration > 0,
              "prediction request: duration = ", request.duration,
              " s, expected a positive duration");
  const int n = stomp.options().num_waypoints;
  const double duration = request.duration;

  ReplanResult result;
  result.seed = request.seed;
  Executed executed;
  bool failed = false;
  double t = 0;
  Configuration current = request.start;
  for (int k = 0;; ++k) {
    // Plan the rest of the motion from time t, with the partner and history of that moment.
    const double remaining = duration - t;
    PlanContext plan;
    plan.model = &stomp.model();
    plan.scene = request.scene;
    plan.goal_obstacle = request.goal_obstacle;
    plan.partner = request.partner;
    plan.time = t;
    plan.duration = remaining;
    plan.num_waypoints = n;
    plan.partner_velocity_horizon = options.partner_velocity_horizon;
    plan.velocity_window = options.step;
    plan.history = history_before(executed, request.start, request.history, t,
                                  remaining / double(n - 1), options.history);
    const std::unique_ptr<TrajectoryCost> plan_cost = costs.make(plan);

    StompProblem sp;
    sp.start = current;
    sp.goal = request.goal;
    sp.duration = remaining;
    sp.limits = &request.limits;
    sp.history = plan.history;
    sp.seed = RandomStream(request.seed, std::uint64_t(k)).next_u64();
    Trajectory warm;
    if (k > 0) {
      warm = remainder(executed.plans.back(), t - executed.starts.back(), n);
      warm.positions.col(0) = current;
      sp.initial = &warm;
      if (options.replan_iterations > 0) sp.max_iterations = options.replan_iterations;
    }
    StompResult planned = stomp.plan(sp, *plan_cost);
    result.plans++;
    result.plan_status.push_back(planned.status);
    result.plan_seconds.push_back(planned.elapsed_seconds);
    result.plan_iterations.push_back(planned.iterations);
    if (!planned.usable()) {
      failed = true;
      if (result.message.empty()) {
        result.message = "plan " + std::to_string(k) + ": " + planned.message;
      }
    }
    // A failed re-plan keeps following the previous plan; the first plan is used regardless.
    if (planned.usable() || k == 0) {
      executed.starts.push_back(t);
      executed.plans.push_back(std::move(planned.trajectory));
    }

    // Execute one step; no re-plan when less than half a step would remain.
    const double next = t + options.step;
    if (!options.replan || duration - next < 0.5 * options.step) break;
    current = executed.at(next);
    t = next;
  }

  // The executed motion on a uniform grid of about output_dt whose last sample is the duration.
  const Index steps = std::max<Index>(1, Index(std::llround(duration / options.output_dt)));
  result.executed.dt = duration / double(steps);
  result.executed.positions.resize(kNumDof, steps + 1);
  for (Index i = 0; i <= steps; ++i) {
    result.executed.positions.col(i) = executed.at(i == steps ? duration : result.executed.dt * i);
  }
  const Configuration final_q = result.executed.positions.col(steps);

  KinematicsData fk;
  forward_kinematics(stomp.model(), final_q, &fk);
  result.goal_error = (fk.point(Point::palm) - request.goal).norm();
  if (failed) {
    result.status = ReplanStatus::plan_failed;
  } else if (result.goal_error > stomp.options().goal_tolerance) {
    result.status = ReplanStatus::goal_not_reached;
  }
  result.elapsed_seconds =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - started).count();
  return result;
}

}  // namespace reachcast
