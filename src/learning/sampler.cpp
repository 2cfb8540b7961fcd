#include "reachcast/learning/sampler.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>

#include "reachcast/core/error.hpp"
#include "reachcast/core/parallel.hpp"
#include "reachcast/core/random.hpp"
#include "reachcast/model/kinematics.hpp"
#include "reachcast/planning/joint_limit_projection.hpp"

namespace reachcast {
namespace {

// Largest goal-set tolerance that still counts as "on the goal" for learning (m).
constexpr double kMaxGoalTolerance = 5e-3;
// Demonstrations per parallel batch: progress is reported between batches, and a batch of
// 8 × 300 samples keeps both threads busy.
constexpr int kBatchDemonstrations = 8;

/// Outcome of one sample slot.
struct Slot {
  SamplingCounts counts;
  bool accepted = false;
  Vector3 palm_before = Vector3::Zero();  // palm − goal before the goal-set projection
  double palm_after = 0.0;
  Configuration end_before = Configuration::Zero();  // q_N − demo q_N before / after
  Configuration end_after = Configuration::Zero();
};

/// Per-thread scratch.
struct Worker {
  Matrix noise;
  Trajectory trajectory;
  FeatureWorkspace features;
  JointLimitProjection::Workspace limits;
  GoalSetProjection::Workspace goal;
  KinematicsData fk;
};

std::string format_seconds(double s) {
  char buffer[32];
  std::snprintf(buffer, sizeof buffer, "%.2f s", s);
  return buffer;
}

}  // namespace

const char* to_string(DemonstrationSamplingStatus status) {
  switch (status) {
    case DemonstrationSamplingStatus::complete:
      return "complete";
    case DemonstrationSamplingStatus::incomplete:
      return "incomplete";
    case DemonstrationSamplingStatus::no_samples:
      return "no_samples";
  }
  return "unknown";
}

const char* to_string(SamplerResult::Status status) {
  switch (status) {
    case SamplerResult::Status::ok:
      return "ok";
    case SamplerResult::Status::demonstrations_skipped:
      return "demonstrations_skipped";
    case SamplerResult::Status::no_samples:
      return "no_samples";
  }
  return "unknown";
}

SamplerOptions SamplerOptions::original_2016() {
  SamplerOptions o;
  o.limits_in_sampling_metric = false;
  return o;
}

const OptionTable<SamplerOptions>& SamplerOptions::fields() {
  static const OptionTable<SamplerOptions> table = [] {
    using S = SamplerOptions;
    OptionTable<S> t;
    t.field("samples", &S::samples, "samples per demonstration")
        .field("sigma", &S::sigma, "sampling noise: x range/3 per DoF")
        .field("limits_in_sampling_metric", &S::limits_in_sampling_metric,
               "joint-limit projection in the sampling metric (false: fixed-end metric)")
        .field("order", &S::order,
               "metric of noise and projections: " + enum_choices<SmoothnessOrder>())
        .field("free_offset", &S::free_offset, "free variables after the end (-1 = N)")
        .field("max_attempts", &S::max_attempts, "attempts per sample slot")
        .field("project_goal_set", &S::project_goal_set, "project samples onto the goal set")
        .field("moving", &S::moving, "DoFs that get noise and that the goal-set projection moves")
        .nested("goal_set", &S::goal_set, {"movable"})
        .field("seed", &S::seed, "seed of the sampler")
        .field("threads", &S::threads, "threads (0 = all cores)")
        .field("strict_collision", &S::strict_collision, "reject every colliding sample")
        .field("penetration_tolerance", &S::penetration_tolerance,
               "deeper penetration than the demonstration's that rejects a sample (m)")
        .field("keep_trajectories", &S::keep_trajectories, "keep the accepted trajectories");
    return t;
  }();
  return table;
}

void SamplerOptions::validate() const {
  check_option(samples >= 1, "SamplerOptions::samples = ", samples, ": must be ≥ 1");
  check_option(std::isfinite(sigma) && sigma > 0, "SamplerOptions::sigma = ", sigma,
               ": must be a positive number");
  check_option(free_offset >= -1, "SamplerOptions::free_offset = ", free_offset,
               ": must be ≥ 0, or −1 for N");
  check_option(std::isfinite(penetration_tolerance) && penetration_tolerance >= 0,
               "SamplerOptions::penetration_tolerance = ", penetration_tolerance,
               ": must be a length ≥ 0 m");
  check_option(max_attempts >= 1, "SamplerOptions::max_attempts = ", max_attempts, ": must be ≥ 1");
  check_option(threads >= 0 && threads <= kMaxThreads, "SamplerOptions::threads = ", threads,
               ": must be in [0, ", kMaxThreads, "]");
  check_option(std::any_of(moving.begin(), moving.end(), [](bool b) { return b; }),
               "SamplerOptions::moving: no DoF may move (expected at least one)");
  goal_set.validate();
  check_option(goal_set.tolerance <= kMaxGoalTolerance,
               "SamplerOptions::goal_set.tolerance = ", goal_set.tolerance, " m: must be ≤ ",
               kMaxGoalTolerance, " m (samples must end on the goal)");
}

SamplingCounts& SamplingCounts::operator+=(const SamplingCounts& other) {
  attempts += other.attempts;
  accepted += other.accepted;
  rejected_collision += other.rejected_collision;
  rejected_projection += other.rejected_projection;
  empty_slots += other.empty_slots;
  return *this;
}

std::string SampleSpread::brief_report() const {
  char buffer[256];
  std::snprintf(buffer, sizeof buffer,
                "spread over %lld samples: palm before goal set %.3f m (x %.3f y %.3f z %.3f), "
                "after %.4f m; moving DoFs at the end %.3f before, %.3f after",
                static_cast<long long>(samples), palm_before_norm, palm_before.x(), palm_before.y(),
                palm_before.z(), palm_after_norm, moving_before, moving_after);
  return buffer;
}

std::string SamplerResult::brief_report() const {
  int with_samples = 0;
  for (const auto& d : demonstrations) with_samples += d.data_index >= 0 ? 1 : 0;
  const double rate = seconds > 0 ? double(total.attempts) / seconds : 0.0;
  char buffer[320];
  std::snprintf(buffer, sizeof buffer,
                "sampling %s: %d/%d demonstrations, %lld accepted of %lld attempts (%lld in "
                "collision, %lld projection failed, %lld empty slots), %s, %.0f attempts/s on "
                "%d thread(s)",
                to_string(status), with_samples, int(demonstrations.size()),
                static_cast<long long>(total.accepted), static_cast<long long>(total.attempts),
                static_cast<long long>(total.rejected_collision),
                static_cast<long long>(total.rejected_projection),
                static_cast<long long>(total.empty_slots), format_seconds(seconds).c_str(), rate,
                threads);
  std::string report = buffer;
  int colliding = 0;
  for (const auto& d : demonstrations) colliding += d.demonstration_in_collision ? 1 : 0;
  if (colliding > 0) {
    report += "; " + std::to_string(colliding) + " demonstration(s) collide themselves";
  }
  if (!message.empty()) report += "; " + message;
  return report;
}

SamplerResult sample_demonstrations(const std::vector<Demonstration>& demonstrations,
                                    const HumanModel& model,
                                    const Scene* scene,
                                    const JointLimits& limits,
                                    const FeatureSet& features,
                                    const SamplerOptions& options,
                                    const SamplerProgress& progress) {
  options.validate();
  const auto t0 = std::chrono::steady_clock::now();
  SamplerResult result;
  result.data.names = features.names();
  result.demonstrations.resize(demonstrations.size());
  if (options.keep_trajectories) result.trajectories.resize(demonstrations.size());
  const int num_demos = int(demonstrations.size());
  if (num_demos == 0) {
    result.message = "no demonstration";
    return result;
  }

  const Index n = demonstrations.front().trajectory.num_waypoints();
  check_argument(n >= 3, "sample_demonstrations(): ", demonstrations.front().name, " has ", n,
                 " waypoints (expected at least 3)");
  for (const auto& d : demonstrations) {
    check_argument(d.trajectory.num_waypoints() == n && d.trajectory.positions.rows() == kNumDof,
                   "sample_demonstrations(): ", d.name, " has ", d.trajectory.num_waypoints(),
                   " waypoints, ", demonstrations.front().name, " has ", n,
                   " (expected the same number)");
  }

  const int free_offset = options.free_offset < 0 ? int(n) : options.free_offset;
  const TrajectoryMetric metric(int(n), options.order, EndCondition::free, free_offset);
  const JointLimitProjection limit_projection(
      options.limits_in_sampling_metric ? metric.precision() : metric.fixed_end_precision());
  GoalSetOptions goal_options = options.goal_set;
  goal_options.movable = options.moving;
  const GoalSetProjection goal_projection(model, metric, goal_options);

  Vector sigma = Vector::Zero(kNumDof);
  const Configuration range = limits.range();
  for (int j = 0; j < kNumDof; ++j) {
    if (options.moving[size_t(j)]) sigma[j] = options.sigma * range[j] / 3.0;
  }

  const int threads =
      std::min(resolve_threads(options.threads), std::max(1, num_demos * options.samples));
  result.threads = threads;
  std::vector<Worker> workers(static_cast<std::size_t>(threads));
  for (auto& w : workers) {
    w.noise.resize(kNumDof, n);
    w.trajectory.positions.resize(kNumDof, n);
    w.features = features.make_workspace(n);
    w.limits = limit_projection.make_workspace();
    w.goal = goal_projection.make_workspace();
  }

  const int num_features = features.size();
  const int samples = options.samples;
  Matrix demo_phi(num_features, num_demos);
  std::vector<FeatureContext> contexts;
  contexts.reserve(size_t(num_demos));
  // Per demonstration, the penetration a sample may reach at each waypoint (evaluate_within).
  std::vector<std::vector<double>> allowed_depth(demonstrations.size());
  for (const Demonstration& demo : demonstrations) {
    contexts.push_back(feature_context(demo, model, scene));
  }

  // Work of one batch: slot (d, s) writes only its own column and record.
  Matrix phi;
  std::vector<Slot> slots;
  std::vector<Matrix> kept;    // accepted trajectories of the batch (keep_trajectories)
  std::vector<Matrix> blocks;  // per kept demonstration: its Φ and its samples' Φ
  std::vector<int> groups;
  SampleSpread& spread = result.spread;
  Vector3 palm_sq = Vector3::Zero();
  Configuration end_before_sq = Configuration::Zero(), end_after_sq = Configuration::Zero();
  double palm_norm_sq = 0.0, palm_after_sq = 0.0;

  for (int begin = 0; begin < num_demos; begin += kBatchDemonstrations) {
    const int end = std::min(num_demos, begin + kBatchDemonstrations);
    const int count = (end - begin) * samples;
    phi.resize(num_features, count);
    slots.assign(size_t(count), Slot{});
    if (options.keep_trajectories) kept.assign(size_t(count), Matrix());

    parallel_for(end - begin, threads, [&](int item, int worker) {
      const int d = begin + item;
      Worker& w = workers[size_t(worker)];
      const Demonstration& demo = demonstrations[size_t(d)];
      features.evaluate(demo.trajectory, contexts[size_t(d)], &w.features, demo_phi.col(d));
      DemonstrationSampling& report = result.demonstrations[size_t(d)];
      report.demonstration_in_collision = w.features.in_collision;
      // A sample collides if it penetrates anything; of a demonstration that collides itself,
      // only if it penetrates deeper than the demonstration at the same waypoint (+ tolerance).
      std::vector<double>& allowed = allowed_depth[size_t(d)];
      allowed.assign(size_t(n), 0.0);
      if (!w.features.in_collision || options.strict_collision) return;
      const std::vector<double>& penetration = w.features.penetration;
      for (Index i = 0; i < n; ++i) {
        allowed[size_t(i)] = penetration[size_t(i)] + options.penetration_tolerance;
      }
      report.demonstration_penetration = *std::max_element(penetration.begin(), penetration.end());
    });

    parallel_for(count, threads, [&](int item, int worker) {
      Worker& w = workers[size_t(worker)];
      const int d = begin + item / samples;
      const int s = item % samples;
      const Demonstration& demo = demonstrations[size_t(d)];
      const Matrix& xi = demo.trajectory.positions;
      Slot& slot = slots[size_t(item)];
      Matrix& q = w.trajectory.positions;
      w.trajectory.dt = demo.trajectory.dt;
      for (int a = 0; a < options.max_attempts && !slot.accepted; ++a) {
        ++slot.counts.attempts;
        RandomStream rng(options.seed, std::uint64_t(d), std::uint64_t(s), std::uint64_t(a));
        metric.sample(rng, sigma, w.noise);
        q = xi + w.noise;
        q.col(0) = xi.col(0);
        const JointLimitResult lr = limit_projection.project(q, limits, &w.limits);
        if (!lr.usable()) {
          ++slot.counts.rejected_projection;
          continue;
        }
        forward_kinematics(model, q.col(n - 1), &w.fk);
        const Vector3 palm_before = w.fk.point(Point::palm) - demo.goal;
        const Configuration end_before = q.col(n - 1) - xi.col(n - 1);
        double palm_after = palm_before.norm();
        if (options.project_goal_set) {
          const GoalSetResult gr =
              goal_projection.project(q, demo.goal, &limits, &limit_projection, &w.goal);
          if (!gr.usable()) {
            ++slot.counts.rejected_projection;
            continue;
          }
          palm_after = gr.goal_error;
        }
        if (!features.evaluate_within(w.trajectory, contexts[size_t(d)], &w.features, phi.col(item),
                                      allowed_depth[size_t(d)])) {
          ++slot.counts.rejected_collision;
          continue;
        }
        ++slot.counts.accepted;
        slot.accepted = true;
        slot.palm_before = palm_before;
        slot.palm_after = palm_after;
        slot.end_before = end_before;
        slot.end_after = q.col(n - 1) - xi.col(n - 1);
        if (options.keep_trajectories) kept[size_t(item)] = q;
      }
      if (!slot.accepted) slot.counts.empty_slots = 1;
    });

    // Gather in (demonstration, sample) order: independent of the thread count.
    for (int d = begin; d < end; ++d) {
      DemonstrationSampling& report = result.demonstrations[size_t(d)];
      report.name = demonstrations[size_t(d)].name;
      std::vector<Index> accepted;
      for (int s = 0; s < samples; ++s) {
        const Index item = Index(d - begin) * samples + s;
        const Slot& slot = slots[size_t(item)];
        report.counts += slot.counts;
        if (!slot.accepted) continue;
        accepted.push_back(item);
        palm_sq += slot.palm_before.cwiseAbs2();
        palm_norm_sq += slot.palm_before.squaredNorm();
        palm_after_sq += slot.palm_after * slot.palm_after;
        end_before_sq += slot.end_before.cwiseAbs2();
        end_after_sq += slot.end_after.cwiseAbs2();
        ++spread.samples;
        if (options.keep_trajectories) {
          Trajectory t;
          t.dt = demonstrations[size_t(d)].trajectory.dt;
          t.positions = std::move(kept[size_t(item)]);
          result.trajectories[size_t(d)].push_back(std::move(t));
        }
      }
      result.total += report.counts;
      if (accepted.empty()) {
        report.status = DemonstrationSamplingStatus::no_samples;
        continue;
      }
      report.status = Index(accepted.size()) == samples ? DemonstrationSamplingStatus::complete
                                                        : DemonstrationSamplingStatus::incomplete;
      // Demonstration first, then its samples (FeatureData's layout), assembled at the end.
      Matrix block(num_features, Index(accepted.size()) + 1);
      block.col(0) = demo_phi.col(d);
      for (std::size_t k = 0; k < accepted.size(); ++k)
        block.col(Index(k) + 1) = phi.col(accepted[k]);
      report.data_index = int(blocks.size());
      blocks.push_back(std::move(block));
      groups.push_back(demonstrations[size_t(d)].group);
    }
    if (progress) progress(end, num_demos);
  }

  Index columns = 0;
  for (const auto& b : blocks) columns += b.cols();
  result.data.phi.resize(num_features, columns);
  result.data.offsets.assign(1, 0);
  for (const auto& b : blocks) {
    result.data.phi.middleCols(result.data.offsets.back(), b.cols()) = b;
    result.data.offsets.push_back(result.data.offsets.back() + b.cols());
  }
  result.data.groups = std::move(groups);

  if (spread.samples > 0) {
    const double m = double(spread.samples);
    spread.palm_before = (palm_sq / m).cwiseSqrt();
    spread.palm_before_norm = std::sqrt(palm_norm_sq / m);
    spread.palm_after_norm = std::sqrt(palm_after_sq / m);
    spread.configuration_before = (end_before_sq / m).cwiseSqrt();
    spread.configuration_after = (end_after_sq / m).cwiseSqrt();
    double before = 0.0, after = 0.0;
    int moving = 0;
    for (int j = 0; j < kNumDof; ++j) {
      if (!options.moving[size_t(j)]) continue;
      before += end_before_sq[j] / m;
      after += end_after_sq[j] / m;
      ++moving;
    }
    spread.moving_before = std::sqrt(before / moving);
    spread.moving_after = std::sqrt(after / moving);
  }

  std::vector<std::string> skipped;
  for (const auto& d : result.demonstrations) {
    if (d.data_index < 0) skipped.push_back(d.name);
  }
  if (result.data.num_demonstrations() == 0) {
    result.status = SamplerResult::Status::no_samples;
    result.message = "no demonstration has an accepted sample";
  } else if (!skipped.empty()) {
    result.status = SamplerResult::Status::demonstrations_skipped;
    result.message = std::to_string(skipped.size()) + " demonstration(s) without sample left out:";
    for (std::size_t k = 0; k < skipped.size() && k < 5; ++k) result.message += " " + skipped[k];
    if (skipped.size() > 5) result.message += " …";
  } else {
    result.status = SamplerResult::Status::ok;
  }
  result.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  return result;
}

}  // namespace reachcast
