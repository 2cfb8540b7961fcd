#include "reachcast/learning/demonstration.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>

#include "reachcast/core/error.hpp"
#include "reachcast/model/kinematics.hpp"

namespace reachcast {

namespace {

// Slack on the "at least min_remaining remain" boundary: start times k·cut_step carry rounding.
constexpr double kTimeSlack = 1e-9;

std::string start_label(double t) {
  char buffer[32];
  std::snprintf(buffer, sizeof buffer, "@%.2f", t);
  return buffer;
}

/// Name of a recording without the "_human1_.csv" suffix: the window key when there is one.
std::string base_name(const Motion& motion) {
  const std::string& name = motion.name;
  if (name.empty()) return "recording";
  const auto cut = name.find("_human");
  if (cut != std::string::npos) return name.substr(0, cut);
  const auto dot = name.rfind('.');
  return dot == std::string::npos ? name : name.substr(0, dot);
}

/// The file for messages.
std::string file_label(const Motion& motion) {
  return motion.name.empty() ? std::string("<motion in memory>") : motion.name;
}

/// Configuration at time t by linear interpolation between the frames around it, t clamped to
/// [0, duration]. (Local so demonstrations depend only on core::Motion.)
Configuration interpolate(const Motion& motion, double t) {
  const Vector& times = motion.times;
  const Index last = motion.num_frames() - 1;
  if (!(t > times[0])) return motion.positions.col(0);
  if (t >= times[last]) return motion.positions.col(last);
  const Index hi =
      Index(std::upper_bound(times.data(), times.data() + times.size(), t) - times.data());
  const Index lo = hi - 1;
  const double s = (t - times[lo]) / (times[hi] - times[lo]);
  return (1.0 - s) * motion.positions.col(lo) + s * motion.positions.col(hi);
}

/// n waypoints uniformly over [t_begin, t_end].
Trajectory interpolate(const Motion& motion, Index n, double t_begin, double t_end) {
  Trajectory out;
  out.dt = (t_end - t_begin) / double(n - 1);
  out.positions.resize(kNumDof, n);
  for (Index i = 0; i < n; ++i) {
    // The last waypoint is exactly the last frame (no rounding in t_begin + (n − 1)·dt).
    const double t = i == n - 1 ? t_end : t_begin + double(i) * out.dt;
    out.positions.col(i) = interpolate(motion, t);
  }
  return out;
}

}  // namespace

const OptionTable<DemonstrationOptions>& DemonstrationOptions::fields() {
  static const OptionTable<DemonstrationOptions> table = [] {
    using S = DemonstrationOptions;
    OptionTable<S> t;
    t.field("num_waypoints", &S::num_waypoints, "waypoints N of a demonstration")
        .field("cut", &S::cut, "also learn from the sub-motions starting every cut_step")
        .field("cut_step", &S::cut_step, "time between the starts of sub-motions (s)")
        .field("min_remaining", &S::min_remaining, "shortest sub-motion kept (s)")
        .field("history", &S::history, "configurations before a demonstration's start")
        .field("min_palm_path", &S::min_palm_path, "palm path of a recording with motion (m)");
    return t;
  }();
  return table;
}

void DemonstrationOptions::validate() const {
  check_option(num_waypoints >= 2, "DemonstrationOptions::num_waypoints = ", num_waypoints,
               ": must be ≥ 2");
  check_option(std::isfinite(cut_step) && cut_step > 0,
               "DemonstrationOptions::cut_step = ", cut_step,
               ": must be a positive number of seconds");
  check_option(std::isfinite(min_remaining) && min_remaining > 0,
               "DemonstrationOptions::min_remaining = ", min_remaining,
               ": must be a positive number of seconds");
  check_option(history >= 0, "DemonstrationOptions::history = ", history, ": must be ≥ 0");
  check_option(std::isfinite(min_palm_path) && min_palm_path >= 0,
               "DemonstrationOptions::min_palm_path = ", min_palm_path,
               ": must be a finite length ≥ 0 m");
}

std::vector<double> demonstration_start_times(double duration,
                                              const DemonstrationOptions& options) {
  options.validate();
  std::vector<double> starts{0.0};
  if (!options.cut) return starts;
  // Multiply instead of accumulating so that start k is exactly k·cut_step.
  for (int k = 1;; ++k) {
    const double t = k * options.cut_step;
    if (duration - t < options.min_remaining - kTimeSlack) break;
    starts.push_back(t);
  }
  return starts;
}

std::vector<Demonstration> make_demonstrations(const Motion& active,
                                               const Motion* partner,
                                               const HumanModel& model,
                                               const Scene* scene,
                                               const DemonstrationOptions& options,
                                               int group) {
  options.validate();
  check_input(active.num_frames() >= 2 && active.times.size() == active.num_frames(),
              file_label(active), ": no motion: ", active.num_frames(),
              " frame(s) (expected at least 2 frames)");
  check_input(partner == nullptr ||
                  (partner->num_frames() >= 1 && partner->times.size() == partner->num_frames()),
              partner ? file_label(*partner) : std::string(), ": partner recording has no frame");

  Matrix points;
  forward_kinematics_batch(model, active.positions, &points);
  const int palm_row = 3 * int(Point::palm);
  double path = 0.0;
  for (Index f = 1; f < points.cols(); ++f) {
    path += (points.block<3, 1>(palm_row, f) - points.block<3, 1>(palm_row, f - 1)).norm();
  }
  check_input(path >= options.min_palm_path, file_label(active), ": no motion: the palm travels ",
              path, " m (expected at least ", options.min_palm_path, " m)");

  const Vector3 goal = points.block<3, 1>(palm_row, points.cols() - 1);
  const int goal_obstacle =
      (scene != nullptr && !scene->empty()) ? scene->nearest_obstacle(goal) : -1;
  const double total = active.duration();
  const std::string base = base_name(active);

  std::vector<Demonstration> demos;
  for (double start : demonstration_start_times(total, options)) {
    Demonstration d;
    d.name = base + start_label(start);
    d.group = group;
    d.start_time = start;
    d.duration = total - start;
    d.trajectory = interpolate(active, options.num_waypoints, start, total);
    d.history.resize(kNumDof, options.history);
    for (int j = 0; j < options.history; ++j) {
      const double t = start - double(options.history - j) * d.trajectory.dt;
      d.history.col(j) = interpolate(active, std::max(0.0, t));
    }
    d.goal = goal;
    d.goal_obstacle = goal_obstacle;
    if (partner != nullptr) {
      d.has_partner = true;
      d.partner = interpolate(*partner, start);
    }
    demos.push_back(std::move(d));
  }
  return demos;
}

std::vector<Demonstration> make_demonstrations(const LoadedPair& pair,
                                               const HumanModel& model,
                                               const Scene* scene,
                                               const DemonstrationOptions& options,
                                               int group) {
  const Motion active = to_motion(pair.active);
  if (!pair.has_partner())
    return make_demonstrations(active, nullptr, model, scene, options, group);
  const Motion partner = to_motion(pair.partner);
  return make_demonstrations(active, &partner, model, scene, options, group);
}

std::vector<Demonstration> make_demonstrations(const std::vector<LoadedPair>& pairs,
                                               const HumanModel& model,
                                               const Scene* scene,
                                               const DemonstrationOptions& options) {
  std::vector<Demonstration> all;
  for (std::size_t i = 0; i < pairs.size(); ++i) {
    auto demos = make_demonstrations(pairs[i], model, scene, options, int(i));
    for (auto& d : demos) all.push_back(std::move(d));
  }
  return all;
}

FeatureContext feature_context(const Demonstration& demonstration,
                               const HumanModel& model,
                               const Scene* scene) {
  FeatureContext context;
  context.model = &model;
  context.scene = scene;
  if (demonstration.has_partner) {
    context.partner = human_partner_state(model, demonstration.partner);
  }
  context.history = demonstration.history;
  context.goal_obstacle = demonstration.goal_obstacle;
  return context;
}

}  // namespace reachcast
