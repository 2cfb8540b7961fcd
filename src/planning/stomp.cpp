#include "reachcast/planning/stomp.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <numeric>

#include "reachcast/core/error.hpp"
#include "reachcast/core/parallel.hpp"
#include "reachcast/core/random.hpp"

namespace reachcast {
namespace {

TrajectoryMetric make_metric(const StompOptions& o) {
  o.validate();
  if (o.end == EndCondition::free) {
    return TrajectoryMetric::stomp(o.num_waypoints, o.free_end_ratio, o.held_end, o.noise_order);
  }
  return TrajectoryMetric(o.num_waypoints, o.noise_order, o.end, 0, o.held_end);
}

// One rollout (or the current trajectory) with its per-waypoint costs.
struct Rollout {
  Trajectory trajectory;
  Matrix noise;  // kNumDof × N: θ − ξ
  Vector costs;  // per waypoint
  double total = 0.0;
  bool valid = true;  // projections succeeded
};

// Per-worker scratch.
struct Worker {
  std::unique_ptr<CostWorkspace> cost;
  GoalSetProjection::Workspace goal;
  JointLimitProjection::Workspace limits;
};

double palm_error(const HumanModel& model, const Configuration& q, const Vector3& goal) {
  KinematicsData fk;
  forward_kinematics(model, q, &fk);
  return (fk.point(Point::palm) - goal).norm();
}

}  // namespace

std::string to_string(StompStatus status) {
  switch (status) {
    case StompStatus::converged:
      return "converged";
    case StompStatus::iteration_limit:
      return "iteration_limit";
    case StompStatus::goal_not_reached:
      return "goal_not_reached";
    case StompStatus::start_in_collision:
      return "start_in_collision";
    case StompStatus::invalid_start:
      return "invalid_start";
  }
  return "unknown";
}

StompOptions StompOptions::original_2016() {
  StompOptions o;
  o.seed_timing = SeedTiming::uniform;
  o.limits_in_sampling_metric = false;
  return o;
}

const OptionTable<StompOptions>& StompOptions::fields() {
  static const OptionTable<StompOptions> table = [] {
    using S = StompOptions;
    OptionTable<S> t;
    t.field("num_waypoints", &S::num_waypoints, "waypoints N of a plan")
        .field("max_iterations", &S::max_iterations, "iteration cap of a plan")
        .field("num_rollouts", &S::num_rollouts, "rollouts per iteration, reused ones included")
        .field("num_reused_rollouts", &S::num_reused_rollouts,
               "best rollouts carried into the next iteration")
        .field("sensitivity", &S::sensitivity, "h of the per-time-step rollout weighting")
        .field("noise_stddev", &S::noise_stddev, "exploration noise: x range/6 per DoF")
        .field("free_end_ratio", &S::free_end_ratio,
               "free variables after a free end: N / free_end_ratio")
        .field("end", &S::end, "the last waypoint: " + enum_choices<EndCondition>())
        .field("held_end", &S::held_end,
               "how the metric meets a held end: " + enum_choices<HeldEnd>())
        .field("noise_order", &S::noise_order,
               "derivative of the sampling metric: " + enum_choices<SmoothnessOrder>())
        .field("limits_in_sampling_metric", &S::limits_in_sampling_metric,
               "joint-limit projection in the sampling metric (false: fixed-end metric)")
        .field("use_cost_to_go", &S::use_cost_to_go, "weight rollouts by cost-to-go")
        .field("convergence_window", &S::convergence_window,
               "iterations over which convergence is judged")
        .field("convergence_tolerance", &S::convergence_tolerance,
               "relative improvement below which a plan has converged (0: never)")
        .field("goal_tolerance", &S::goal_tolerance, "palm error of a usable plan (m)")
        .field("planned", &S::planned, "DoFs that get noise")
        .field("check_start_collision", &S::check_start_collision,
               "refuse a start the cost reports colliding")
        .nested("goal_set", &S::goal_set_options)
        .nested("limits", &S::limit_options)
        .nested("ik", &S::ik)
        .field("ik_pelvis_fallback", &S::ik_pelvis_fallback,
               "retry the seed's IK with the pelvis translations free")
        .field("seed_timing", &S::seed_timing,
               "timing of the seed's line: " + enum_choices<SeedTiming>())
        .field("num_threads", &S::num_threads, "threads of one plan (0 = all cores)");
    return t;
  }();
  return table;
}

void StompOptions::validate() const {
  auto check = [](bool ok, const char* field, double value, const char* constraint) {
    check_option(ok, "stomp.", field, " = ", value, ": expected ", constraint);
  };
  check(num_waypoints >= 3, "num_waypoints", num_waypoints, "num_waypoints >= 3");
  check(max_iterations >= 0, "max_iterations", max_iterations, "max_iterations >= 0");
  check(num_rollouts > 0, "num_rollouts", num_rollouts, "num_rollouts > 0");
  check(num_reused_rollouts >= 0 && num_reused_rollouts < num_rollouts, "num_reused_rollouts",
        num_reused_rollouts, "0 <= num_reused_rollouts < num_rollouts");
  check(std::isfinite(sensitivity) && sensitivity > 0, "sensitivity", sensitivity,
        "sensitivity > 0");
  check(std::isfinite(noise_stddev) && noise_stddev >= 0, "noise_stddev", noise_stddev,
        "noise_stddev >= 0");
  check(std::isfinite(free_end_ratio) && free_end_ratio > 0, "free_end_ratio", free_end_ratio,
        "free_end_ratio > 0");
  check(convergence_window > 0, "convergence_window", convergence_window, "convergence_window > 0");
  check(std::isfinite(convergence_tolerance) && convergence_tolerance >= 0, "convergence_tolerance",
        convergence_tolerance, "convergence_tolerance >= 0");
  check(std::isfinite(goal_tolerance) && goal_tolerance > 0, "goal_tolerance", goal_tolerance,
        "goal_tolerance > 0");
  check(num_threads >= 0 && num_threads <= kMaxThreads, "num_threads", num_threads,
        "0 (all cores) to 1024");
  check_option(noise_order == SmoothnessOrder::acceleration || held_end == HeldEnd::at_rest,
               "stomp.noise_order = jerk with held_end = free-velocity: expected held_end = "
               "at-rest (a free-velocity end is defined for the acceleration metric only)");
  goal_set_options.validate();
  limit_options.validate();
  ik.validate();
}

std::string StompResult::brief_report() const {
  char buffer[256];
  std::snprintf(
      buffer, sizeof buffer,
      "STOMP: %s after %d iteration(s), cost %.6g, goal error %.2f mm, %.1f ms, seed %llu",
      to_string(status).c_str(), iterations, cost, goal_error * 1e3, elapsed_seconds * 1e3,
      static_cast<unsigned long long>(seed));
  std::string report = buffer;
  if (!message.empty()) report += "; " + message;
  return report;
}

GoalSetStomp::GoalSetStomp(const HumanModel& model, StompOptions options)
    : model_(&model),
      options_(std::move(options)),
      metric_(make_metric(options_)),
      limit_projection_(
          options_.limits_in_sampling_metric ? metric_.precision() : metric_.fixed_end_precision(),
          options_.limit_options) {
  if (options_.end != EndCondition::fixed) {
    goal_projection_.emplace(model, metric_, options_.goal_set_options);
  }
}

StompResult GoalSetStomp::plan(const StompProblem& problem, const TrajectoryCost& cost) const {
  const auto started = std::chrono::steady_clock::now();
  const int n = options_.num_waypoints, k_total = options_.num_rollouts;
  check_input(problem.limits != nullptr, "StompProblem::limits is not set; pass the joint limits");
  check_input(problem.start.allFinite(), "StompProblem::start has a non-finite value");
  check_input(problem.goal.allFinite(), "StompProblem::goal (", problem.goal.x(), ", ",
              problem.goal.y(), ", ", problem.goal.z(), ") is not finite");
  check_input(std::isfinite(problem.duration) && problem.duration > 0,
              "StompProblem::duration = ", problem.duration,
              " s, expected a positive finite duration");
  if (problem.initial) {
    check_input(problem.initial->positions.rows() == kNumDof &&
                    problem.initial->num_waypoints() == n && problem.initial->positions.allFinite(),
                "StompProblem::initial is ", problem.initial->positions.rows(), " x ",
                problem.initial->num_waypoints(), ", expected ", kNumDof, " x ", n,
                " finite values (resample the warm start to StompOptions::num_waypoints)");
  }
  const JointLimits& limits = *problem.limits;
  const bool goal_set = options_.end != EndCondition::fixed;
  if (goal_set || !problem.initial) check_goal_reachable(*model_, problem.start, problem.goal);

  StompResult result;
  const std::uint64_t seed = problem.seed;
  const int max_iterations = problem.max_iterations.value_or(options_.max_iterations);
  result.seed = seed;
  const double dt = problem.duration / double(n - 1);
  auto finish = [&](StompStatus status, std::string message) {
    result.status = status;
    result.message = std::move(message);
    result.elapsed_seconds =
        std::chrono::duration<double>(std::chrono::steady_clock::now() - started).count();
    return result;
  };

  // Workers: one cost workspace and projection scratch each.
  const int threads = resolve_threads(options_.num_threads);
  std::vector<Worker> workers(threads);
  for (auto& w : workers) {
    w.cost = cost.make_workspace(n);
    if (goal_projection_) w.goal = goal_projection_->make_workspace();
    w.limits = limit_projection_.make_workspace();
  }
  Worker& main = workers[0];

  if (!limits.contains(problem.start, 1e-9)) {
    result.trajectory = straight_line(problem.start, problem.start, n, problem.duration);
    return finish(StompStatus::invalid_start, "the start configuration is outside the limits");
  }
  if (options_.check_start_collision && cost.in_collision(problem.start, main.cost.get())) {
    result.trajectory = straight_line(problem.start, problem.start, n, problem.duration);
    return finish(StompStatus::start_in_collision, "the cost reports the start in collision");
  }

  // Seed: warm start, or the straight line to the IK solution.
  Rollout current;
  if (problem.initial) {
    current.trajectory = *problem.initial;
    current.trajectory.dt = dt;
    current.trajectory.positions.col(0) = problem.start;
  } else {
    IkResult ik = solve_ik(*model_, problem.start, problem.goal, limits, options_.ik);
    if (!ik.usable() && options_.ik_pelvis_fallback) {
      IkOptions leaning = options_.ik;
      for (int d : {dof::kPelvisTransX, dof::kPelvisTransY, dof::kPelvisTransZ}) {
        leaning.movable[d] = true;
      }
      const IkResult second = solve_ik(*model_, problem.start, problem.goal, limits, leaning);
      if (second.usable() || second.goal_error < ik.goal_error) ik = second;
    }
    current.trajectory = straight_line(problem.start, ik.configuration, n, problem.duration,
                                       options_.seed_timing == SeedTiming::minimum_jerk);
    if (!ik.usable()) result.message = ik.brief_report();
  }
  current.costs.resize(n);
  current.noise = Matrix::Zero(kNumDof, n);

  // Projects a trajectory (limits, then goal set); false if a projection failed.
  // The goal-set projection starts with the same limit projection (on the same input, so with the
  // same result, and it fails if that fails), so it is not run a second time before it.
  auto project = [&](Matrix& positions, Worker& w) {
    if (!goal_projection_) return limit_projection_.project(positions, limits, &w.limits).usable();
    return goal_projection_->project(positions, problem.goal, &limits, &limit_projection_, &w.goal)
        .usable();
  };
  current.valid = project(current.trajectory.positions, main);
  current.total = cost.evaluate(current.trajectory, main.cost.get(), current.costs);

  // Best so far among trajectories that satisfy the projections (+∞ until there is one).
  Trajectory best = current.trajectory;
  double best_cost = current.valid ? current.total : INFINITY;
  result.cost_history.push_back(current.total);
  result.best_cost_history.push_back(best_cost);

  Vector sigma = Vector::Zero(kNumDof);
  const Configuration span = limits.span();
  for (int d = 0; d < kNumDof; ++d) {
    if (options_.planned[d]) sigma[d] = options_.noise_stddev * span[d] / 6.0;
  }

  // Two sets of rollout buffers: reused rollouts move between them by swapping.
  std::vector<Rollout> rollouts(k_total), spare(k_total);
  for (auto* set : {&rollouts, &spare}) {
    for (auto& r : *set) {
      r.trajectory.positions.resize(kNumDof, n);
      r.trajectory.dt = dt;
      r.noise.resize(kNumDof, n);
      r.costs.resize(n);
    }
  }
  std::vector<int> order(k_total);
  Matrix cost_to_go(n, k_total), weights(n, k_total);
  Matrix update(kNumDof, n);
  int num_previous = 0;  // rollouts of the previous iteration available for reuse

  StompStatus status = StompStatus::iteration_limit;
  for (int it = 0; it < max_iterations; ++it) {
    // Carry the best rollouts of the previous iteration into the last slots (swaps only).
    const int reused = std::min(options_.num_reused_rollouts, num_previous);
    const int fresh = k_total - reused;
    if (reused > 0) {
      std::iota(order.begin(), order.end(), 0);
      std::stable_sort(order.begin(), order.begin() + num_previous, [&](int a, int b) {
        if (rollouts[a].valid != rollouts[b].valid) return rollouts[a].valid;
        return rollouts[a].total < rollouts[b].total;
      });
      for (int r = 0; r < reused; ++r) std::swap(spare[fresh + r], rollouts[order[r]]);
      std::swap(rollouts, spare);
    }

    parallel_for(fresh, threads, [&](int k, int worker) {
      Rollout& r = rollouts[k];
      Worker& w = workers[worker];
      RandomStream rng(seed, std::uint64_t(it), std::uint64_t(k));
      metric_.sample(rng, sigma, r.noise);
      r.trajectory.positions = current.trajectory.positions + r.noise;
      r.valid = project(r.trajectory.positions, w);
      r.total = cost.evaluate(r.trajectory, w.cost.get(), r.costs);
    });

    // Noise after projection, relative to the current ξ (also for reused rollouts).
    int num_valid = 0;
    for (int k = 0; k < k_total; ++k) {
      Rollout& r = rollouts[k];
      r.noise = r.trajectory.positions - current.trajectory.positions;
      num_valid += r.valid;
    }
    const bool use_all = num_valid == 0;  // nothing valid: weight them all rather than stop

    // Per-time-step probabilities.
    for (int k = 0; k < k_total; ++k) {
      double acc = 0.0;
      for (int i = n - 1; i >= 0; --i) {
        acc = options_.use_cost_to_go ? acc + rollouts[k].costs[i] : rollouts[k].costs[i];
        cost_to_go(i, k) = acc;
      }
    }
    for (int i = 0; i < n; ++i) {
      double lo = INFINITY, hi = -INFINITY;
      for (int k = 0; k < k_total; ++k) {
        if (!use_all && !rollouts[k].valid) continue;
        lo = std::min(lo, cost_to_go(i, k));
        hi = std::max(hi, cost_to_go(i, k));
      }
      const double range = hi - lo;
      double sum = 0.0;
      for (int k = 0; k < k_total; ++k) {
        double p = 0.0;
        if (use_all || rollouts[k].valid) {
          p = range > 1e-300 ? std::exp(-options_.sensitivity * (cost_to_go(i, k) - lo) / range)
                             : 1.0;
        }
        weights(i, k) = p;
        sum += p;
      }
      for (int k = 0; k < k_total; ++k) weights(i, k) /= sum;
    }
    update.setZero();
    for (int k = 0; k < k_total; ++k) {
      const Matrix& eps = rollouts[k].noise;
      for (int i = 0; i < n; ++i) update.col(i) += weights(i, k) * eps.col(i);
    }
    metric_.smooth(update);

    current.trajectory.positions += update;
    current.valid = project(current.trajectory.positions, main);
    current.total = cost.evaluate(current.trajectory, main.cost.get(), current.costs);
    if (current.valid && current.total < best_cost) {
      best = current.trajectory;
      best_cost = current.total;
    }
    result.cost_history.push_back(current.total);
    result.best_cost_history.push_back(best_cost);
    result.iterations = it + 1;
    num_previous = k_total;

    const int window = options_.convergence_window;
    if (options_.convergence_tolerance > 0 && it + 1 >= window) {
      const double before = result.best_cost_history[result.best_cost_history.size() - 1 - window];
      const double improvement = (before - best_cost) / std::max(std::abs(before), 1e-300);
      if (std::isfinite(before) && improvement < options_.convergence_tolerance) {
        status = StompStatus::converged;
        break;
      }
    }
  }

  if (!std::isfinite(best_cost)) {  // nothing satisfied the projections: return the last ξ
    best = current.trajectory;
    best_cost = current.total;
  }
  result.trajectory = std::move(best);
  result.cost = best_cost;
  result.goal_error = palm_error(*model_, result.trajectory.positions.col(n - 1), problem.goal);
  if (goal_set && result.goal_error > options_.goal_tolerance) {
    status = StompStatus::goal_not_reached;
    if (result.message.empty()) result.message = "the goal-set projection did not reach the goal";
  }
  return finish(status, result.message);
}

}  // namespace reachcast
