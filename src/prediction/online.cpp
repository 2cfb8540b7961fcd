#include "reachcast/prediction/online.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <limits>
#include <map>
#include <sstream>

#include <nlohmann/json.hpp>

#include "reachcast/core/error.hpp"
#include "reachcast/core/input.hpp"
#include "reachcast/core/parallel.hpp"
#include "reachcast/core/random.hpp"
#include "reachcast/model/kinematics.hpp"
#include "reachcast/planning/feature_cost.hpp"
#include "reachcast/planning/ik.hpp"
#include "reachcast/planning/predictor_registry.hpp"

namespace reachcast {
namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();
constexpr double kSpeedWindow = 0.05;  // s, backward difference of the observed speed

// Linear interpolation of frames (times ascending) at t, clamped to their span.
template <class Column>
Column sample_frames(const std::vector<double>& times,
                     const std::vector<Column>& frames,
                     double t) {
  if (t <= times.front()) return frames.front();
  if (t >= times.back()) return frames.back();
  const size_t k = size_t(std::upper_bound(times.begin(), times.end(), t) - times.begin());
  const double a = (t - times[k - 1]) / (times[k] - times[k - 1]);
  return (1.0 - a) * frames[k - 1] + a * frames[k];
}

// Backward difference over kSpeedWindow (or what has been seen of it); zero with one frame.
template <class Column>
Column backward_velocity(const std::vector<double>& times, const std::vector<Column>& frames) {
  const double t = times.back();
  const double t0 = std::max(times.front(), t - kSpeedWindow);
  if (t - t0 <= 0) return Column::Zero(frames.back().size());
  return (frames.back() - sample_frames(times, frames, t0)) / (t - t0);
}

std::array<double, 3> vector3_json(const nlohmann::json& j, const std::string& where) {
  check_input(j.is_array() && j.size() == 3, where, ": expected 3 numbers [x, y, z] (m)");
  std::array<double, 3> v{};
  for (size_t i = 0; i < 3; ++i) {
    check_input(j[i].is_number(), where, "[", i, "]: expected a number");
    v[i] = j[i].get<double>();
    check_input(std::isfinite(v[i]) && std::abs(v[i]) <= kMaxCoordinate, where, "[", i, "]: ", v[i],
                ", expected a finite coordinate in [-100, 100] m");
  }
  return v;
}

std::vector<NamedGoal> goals_from_json(const nlohmann::json& j, const std::string& where) {
  check_input(j.is_array() && !j.empty(), where,
              ": expected a non-empty array of {\"name\", \"position\"}");
  std::vector<NamedGoal> goals;
  for (size_t i = 0; i < j.size(); ++i) {
    const std::string at = where + "[" + std::to_string(i) + "]";
    check_input(j[i].is_object() && j[i].contains("name") && j[i]["name"].is_string() &&
                    j[i].contains("position"),
                at, ": expected {\"name\": text, \"position\": [x, y, z]}");
    NamedGoal g;
    g.name = j[i]["name"].get<std::string>();
    check_input(!g.name.empty(), at, ".name: empty, expected a name");
    const auto p = vector3_json(j[i]["position"], at + ".position");
    g.position = Vector3(p[0], p[1], p[2]);
    goals.push_back(std::move(g));
  }
  return goals;
}

}  // namespace

double DurationModel::remaining(double distance, double speed, double elapsed) const {
  const auto& c = coefficients;
  const double r = c[0] + c[1] * distance + c[2] * speed + c[3] * elapsed;
  return std::isfinite(r) ? std::clamp(r, minimum, maximum) : maximum;
}

Vector OnlineModel::prior_or_uniform() const {
  const Index n = Index(goals.size());
  if (prior.size() == n) return prior;
  return Vector::Constant(n, n > 0 ? 1.0 / double(n) : 0.0);
}

std::string OnlineModel::to_json() const {
  nlohmann::ordered_json j;
  j["goals"] = nlohmann::ordered_json::array();
  for (const auto& g : goals) {
    j["goals"].push_back(
        {{"name", g.name}, {"position", {g.position.x(), g.position.y(), g.position.z()}}});
  }
  const Vector p = prior_or_uniform();
  j["prior"] = std::vector<double>(p.data(), p.data() + p.size());
  j["beta"] = beta;
  j["duration"] = {{"coefficients", duration.coefficients},
                   {"terms", {"1", "distance_m", "speed_m_per_s", "elapsed_s"}},
                   {"minimum_s", duration.minimum},
                   {"maximum_s", duration.maximum}};
  return j.dump();
}

OnlineModel OnlineModel::from_json(const std::string& text, const std::string& source) {
  nlohmann::json j;
  try {
    j = nlohmann::json::parse(text);
  } catch (const nlohmann::json::exception&) {
    throw InputError(source + ": invalid JSON");
  }
  check_input(j.is_object(), source, ": expected an object with goals, prior, beta, duration");
  OnlineModel m;
  check_input(j.contains("goals"), source, ".goals: missing, expected the candidate goals");
  m.goals = goals_from_json(j["goals"], source + ".goals");
  if (j.contains("prior")) {
    const auto& p = j["prior"];
    check_input(p.is_array() && p.size() == m.goals.size(), source,
                ".prior: expected one probability per goal (", m.goals.size(), ")");
    m.prior.resize(Index(p.size()));
    double sum = 0;
    for (size_t i = 0; i < p.size(); ++i) {
      check_input(p[i].is_number() && p[i].get<double>() >= 0, source, ".prior[", i,
                  "]: expected a probability >= 0");
      m.prior[Index(i)] = p[i].get<double>();
      sum += m.prior[Index(i)];
    }
    check_input(sum > 0 && std::isfinite(sum), source, ".prior: sums to ", sum,
                ", expected a positive sum");
    m.prior /= sum;
  }
  if (j.contains("beta")) {
    check_input(j["beta"].is_number() && std::isfinite(j["beta"].get<double>()) &&
                    j["beta"].get<double>() >= 0,
                source, ".beta: expected a number >= 0");
    m.beta = j["beta"].get<double>();
  }
  if (j.contains("duration")) {
    const auto& d = j["duration"];
    check_input(d.is_object() && d.contains("coefficients") && d["coefficients"].is_array() &&
                    d["coefficients"].size() == 4,
                source, ".duration.coefficients: expected 4 numbers");
    for (size_t i = 0; i < 4; ++i) {
      check_input(d["coefficients"][i].is_number(), source, ".duration.coefficients[", i,
                  "]: expected a number");
      m.duration.coefficients[i] = d["coefficients"][i].get<double>();
    }
    if (d.contains("minimum_s")) m.duration.minimum = d["minimum_s"].get<double>();
    if (d.contains("maximum_s")) m.duration.maximum = d["maximum_s"].get<double>();
    check_input(m.duration.minimum > 0 && m.duration.maximum >= m.duration.minimum, source,
                ".duration: expected 0 < minimum_s <= maximum_s");
  }
  return m;
}

Vector3 final_palm(const HumanModel& model, const Recording& recording) {
  check_input(recording.num_frames() >= 1, recording.path, ": no frame, expected a reach");
  return palm_point(model, recording.positions.col(recording.num_frames() - 1));
}

std::vector<NamedGoal> candidate_goals(const HumanModel& model,
                                       const std::vector<Recording>& actives,
                                       const Scene* scene,
                                       double radius) {
  check_input(!actives.empty(), "candidate goals: no training recording, expected at least one");
  std::vector<NamedGoal> goals;
  if (scene && !scene->empty()) {
    std::map<int, std::pair<Vector3, int>> sums;
    for (const auto& r : actives) {
      const Vector3 p = final_palm(model, r);
      auto& s = sums.try_emplace(scene->nearest_obstacle(p), Vector3::Zero(), 0).first->second;
      s.first += p;
      s.second++;
    }
    for (const auto& [index, s] : sums) {
      goals.push_back({scene->obstacles()[size_t(index)].name, s.first / double(s.second)});
    }
    return goals;
  }
  std::vector<std::pair<Vector3, int>> clusters;
  for (const auto& r : actives) {
    const Vector3 p = final_palm(model, r);
    bool joined = false;
    for (auto& [sum, count] : clusters) {
      if ((sum / double(count) - p).norm() <= radius) {
        sum += p;
        count++;
        joined = true;
        break;
      }
    }
    if (!joined) clusters.emplace_back(p, 1);
  }
  for (size_t k = 0; k < clusters.size(); ++k) {
    goals.push_back(
        {"goal-" + std::to_string(k + 1), clusters[k].first / double(clusters[k].second)});
  }
  return goals;
}

int nearest_goal(const std::vector<NamedGoal>& goals, const Vector3& point) {
  int best = -1;
  double best_distance = kInf;
  for (size_t i = 0; i < goals.size(); ++i) {
    const double d = (goals[i].position - point).norm();
    if (d < best_distance) {
      best_distance = d;
      best = int(i);
    }
  }
  return best;
}

DurationModel fit_duration_model(const HumanModel& model, const std::vector<Recording>& actives) {
  check_input(!actives.empty(), "duration model: no training recording, expected at least one");
  std::vector<std::array<double, 5>> rows;  // 1, distance, speed, elapsed | remaining
  for (const auto& r : actives) {
    if (r.num_frames() < 2) continue;
    const std::vector<double>& times = r.time;
    std::vector<Vector> palms;
    for (Index f = 0; f < r.num_frames(); ++f)
      palms.push_back(palm_point(model, r.positions.col(f)));
    const double duration = times.back();
    const Vector goal = palms.back();
    for (double t = 0; t < duration - 1e-9; t += 0.1) {
      const Vector p = sample_frames(times, palms, t);
      const double t0 = std::max(0.0, t - kSpeedWindow);
      const double speed = t > t0 ? (p - sample_frames(times, palms, t0)).norm() / (t - t0) : 0.0;
      rows.push_back({1.0, (goal - p).norm(), speed, t, duration - t});
    }
  }
  DurationModel m;
  if (rows.size() < 4) return m;
  Matrix a(Index(rows.size()), 4);
  Vector b(Index(rows.size()));
  for (size_t i = 0; i < rows.size(); ++i) {
    for (int k = 0; k < 4; ++k) a(Index(i), k) = rows[i][size_t(k)];
    b[Index(i)] = rows[i][4];
  }
  const Vector c = a.colPivHouseholderQr().solve(b);
  if (c.allFinite()) {
    for (int k = 0; k < 4; ++k) m.coefficients[size_t(k)] = c[k];
  }
  return m;
}

std::vector<NamedGoal> parse_goals(const std::string& text, const std::string& source) {
  check_json_nesting(text, source);
  nlohmann::json j;
  try {
    j = nlohmann::json::parse(text);
  } catch (const nlohmann::json::exception&) {
    throw InputError(source + ": invalid JSON, expected {\"goals\": [{\"name\", \"position\"}]}");
  }
  check_input(j.is_object() && j.contains("goals"), source,
              ": expected an object with a `goals` array");
  return goals_from_json(j["goals"], source + ": goals");
}

std::vector<NamedGoal> load_goals(const std::string& path) {
  return parse_goals(read_input_file(path, "goals JSON", InputFileLimits{}), path);
}

bool online_model_from_weights(const FeatureWeights& weights, OnlineModel* model) {
  const auto it = weights.info.find("online");
  if (it == weights.info.end()) return false;
  *model = OnlineModel::from_json(it->second, weights.source + ": online");
  return true;
}

void store_online_model(const OnlineModel& online, FeatureWeights* weights) {
  weights->info["online"] = online.to_json();
}

Vector goal_posterior(const Vector& prior, const Vector& delta, double beta) {
  const Index n = prior.size();
  Vector logp(n);
  bool any = false;
  for (Index i = 0; i < n; ++i) {
    const bool ok = std::isfinite(delta[i]) && prior[i] > 0;
    logp[i] = ok ? std::log(prior[i]) - beta * delta[i] : -kInf;
    any |= ok;
  }
  if (!any) return prior;
  const double top = logp.maxCoeff();
  Vector p(n);
  for (Index i = 0; i < n; ++i) p[i] = std::isfinite(logp[i]) ? std::exp(logp[i] - top) : 0.0;
  return p / p.sum();
}

double fit_beta(const std::vector<Vector>& deltas, const std::vector<int>& truth) {
  check_argument(deltas.size() == truth.size(), "fit_beta: ", deltas.size(), " samples and ",
                 truth.size(), " labels");
  double spread = 0;
  int count = 0;
  for (size_t s = 0; s < deltas.size(); ++s) {
    double lo = kInf, hi = -kInf;
    for (Index i = 0; i < deltas[s].size(); ++i) {
      if (!std::isfinite(deltas[s][i])) continue;
      lo = std::min(lo, deltas[s][i]);
      hi = std::max(hi, deltas[s][i]);
    }
    if (hi > lo) {
      spread += hi - lo;
      count++;
    }
  }
  if (count == 0) return 0.0;
  spread /= count;
  auto loss = [&](double beta) {
    double total = 0;
    int used = 0;
    for (size_t s = 0; s < deltas.size(); ++s) {
      const int t = truth[s];
      if (t < 0 || t >= deltas[s].size() || !std::isfinite(deltas[s][t])) continue;
      const Vector prior = Vector::Constant(deltas[s].size(), 1.0 / double(deltas[s].size()));
      total -= std::log(std::max(goal_posterior(prior, deltas[s], beta)[t], 1e-300));
      used++;
    }
    return used > 0 ? total / used : 0.0;
  };
  double a = std::log(1e-3 / spread), b = std::log(1e3 / spread);
  const double r = 0.5 * (std::sqrt(5.0) - 1.0);
  double c = b - r * (b - a), d = a + r * (b - a);
  double fc = loss(std::exp(c)), fd = loss(std::exp(d));
  for (int k = 0; k < 60; ++k) {
    if (fc < fd) {
      b = d;
      d = c;
      fd = fc;
      c = b - r * (b - a);
      fc = loss(std::exp(c));
    } else {
      a = c;
      c = d;
      fc = fd;
      d = a + r * (b - a);
      fd = loss(std::exp(d));
    }
  }
  const double beta = std::exp(0.5 * (a + b));
  return loss(beta) < loss(0.0) ? beta : 0.0;
}

Matrix quintic_to_rest(const Vector& from,
                       const Vector& velocity,
                       const Vector& acceleration,
                       const Vector& to,
                       double duration,
                       int num_waypoints) {
  check_argument(num_waypoints >= 2, "quintic_to_rest: num_waypoints = ", num_waypoints);
  const double T = duration;
  const Vector B = velocity * T, C = 0.5 * acceleration * T * T;
  Matrix3 m;
  m << 1, 1, 1, 3, 4, 5, 6, 12, 20;
  const Matrix3 inv = m.inverse();
  Matrix c(from.size(), 3);
  for (Index d = 0; d < from.size(); ++d) {
    const Vector3 rhs(to[d] - from[d] - B[d] - C[d], -B[d] - 2 * C[d], -2 * C[d]);
    c.row(d) = (inv * rhs).transpose();
  }
  Matrix out(from.size(), num_waypoints);
  for (int i = 0; i < num_waypoints; ++i) {
    const double s = double(i) / double(num_waypoints - 1);
    out.col(i) = from + B * s + C * s * s + c.col(0) * std::pow(s, 3) + c.col(1) * std::pow(s, 4) +
                 c.col(2) * std::pow(s, 5);
  }
  return out;
}

OnlineOptions OnlineOptions::original_2016() {
  OnlineOptions o;
  const StompOptions original = StompOptions::original_2016();
  o.stomp.seed_timing = original.seed_timing;
  o.stomp.limits_in_sampling_metric = original.limits_in_sampling_metric;
  return o;
}

const OptionTable<OnlineOptions>& OnlineOptions::fields() {
  static const OptionTable<OnlineOptions> table = [] {
    using S = OnlineOptions;
    OptionTable<S> t;
    t.field("update_period", &S::update_period, "recording time between updates (s)")
        .field("num_waypoints", &S::num_waypoints, "waypoints of each plan")
        .field("first_iterations", &S::first_iterations,
               "STOMP iterations of a goal's plan from the start (its cost is C*(start -> g))")
        .field("start_iterations", &S::start_iterations,
               "iterations of that plan per update until it has first_iterations (0 = all at the "
               "first update)")
        .field("iterations", &S::iterations, "STOMP iterations of a warm-started plan")
        .field("history", &S::history, "observed configurations handed to each plan")
        .field("report_probability", &S::report_probability,
               "goals at least this likely get their remainder in the update")
        .field("partner_decay", &S::partner_decay,
               "time constant of the partner forecast's velocity decay (s)")
        .field("seed", &S::seed, "seed of the plans")
        .field("threads", &S::threads, "plans of one update in parallel (0 = all cores)")
        .nested("stomp", &S::stomp, {"num_waypoints", "num_threads", "max_iterations"})
        .flag("seed", {"--seed"})
        .flag("iterations", {"--iterations"})
        .flag("num_waypoints", {"--waypoints"})
        .flag("threads", {"--threads"});
    return t;
  }();
  return table;
}

void OnlineOptions::validate() const {
  auto check = [](bool ok, const char* field, double value, const char* constraint) {
    check_option(ok, "OnlineOptions::", field, " = ", value, ". Violated constraint: ", constraint);
  };
  check(std::isfinite(update_period) && update_period > 0, "update_period", update_period,
        "update_period > 0");
  check(num_waypoints >= 3, "num_waypoints", num_waypoints, "num_waypoints >= 3");
  check(first_iterations >= 1, "first_iterations", first_iterations, "first_iterations >= 1");
  check(start_iterations >= 0, "start_iterations", start_iterations, "start_iterations >= 0");
  check(iterations >= 1, "iterations", iterations, "iterations >= 1");
  check(history >= 0, "history", history, "history >= 0");
  check(report_probability >= 0 && report_probability <= 1, "report_probability",
        report_probability, "0 <= report_probability <= 1");
  check(std::isfinite(partner_decay) && partner_decay > 0, "partner_decay", partner_decay,
        "partner_decay > 0");
  check(threads >= 0 && threads <= kMaxThreads, "threads", threads, "0 <= threads <= 1024");
  stomp.validate();
}

std::string OnlineUpdate::brief_report() const {
  char text[256];
  std::snprintf(text, sizeof text,
                "online update at %.3f s (%d frames): %s, most likely %s, %.1f ms", time, frames,
                status.c_str(), most_likely >= 0 ? goals[size_t(most_likely)].name.c_str() : "none",
                latency_seconds * 1e3);
  return text;
}

struct OnlinePredictor::Impl {
  Impl(const HumanModel& model, const FeatureWeights& weights, const StompOptions& stomp_options)
      : stomp(model, stomp_options), costs(feature_costs(weights)) {}

  struct GoalState {
    bool started = false;
    bool valid = true;
    double start_cost = 0.0;
    Trajectory plan;  // the last plan, from plan_time
    double plan_time = 0.0;
    std::string status = "ok";
    // The plan from the start, refined over the first updates until it has first_iterations:
    // its problem as posed at the first update, and the iterations it has had.
    std::unique_ptr<FeatureCost> start_problem_cost;
    JointLimits start_limits;
    Configuration start_q = Configuration::Zero();
    Matrix start_history;
    double start_duration = 0.0, start_time = 0.0;
    Trajectory start_plan;
    int start_iterations = 0;
  };

  GoalSetStomp stomp;
  std::shared_ptr<const FeatureCostFactory> costs;
  const Scene* scene = nullptr;
  JointLimits limits;
  std::vector<int> goal_obstacles;
  std::vector<GoalState> states;
  int updates = 0;
};

OnlinePredictor::OnlinePredictor(const HumanModel& model,
                                 const FeatureWeights& weights,
                                 const Scene* scene,
                                 OnlineModel online,
                                 JointLimits limits,
                                 OnlineOptions options)
    : model_(&model), online_(std::move(online)), options_(std::move(options)) {
  options_.validate();
  check_input(!online_.goals.empty(),
              "online prediction: no candidate goal, expected at least one");
  check_input(online_.prior.size() == 0 || online_.prior.size() == Index(online_.goals.size()),
              "online prediction: prior has ", online_.prior.size(), " entries, expected ",
              online_.goals.size());
  StompOptions stomp = options_.stomp;
  stomp.num_waypoints = options_.num_waypoints;
  impl_ = std::make_unique<Impl>(model, weights, stomp);
  impl_->scene = scene && !scene->empty() ? scene : nullptr;
  impl_->limits = std::move(limits);
  for (const auto& g : online_.goals) {
    impl_->goal_obstacles.push_back(impl_->scene ? impl_->scene->nearest_obstacle(g.position) : -1);
  }
  reset();
}

OnlinePredictor::~OnlinePredictor() = default;

void OnlinePredictor::reset() {
  times_.clear();
  active_.clear();
  partner_.clear();
  next_update_ = 0.0;
  impl_->states.clear();
  impl_->states.resize(online_.goals.size());
  impl_->updates = 0;
}

void OnlinePredictor::observe(double time,
                              const Configuration& active,
                              const Configuration* partner) {
  check_input(std::isfinite(time) && active.allFinite() && (!partner || partner->allFinite()),
              "online prediction: frame ", times_.size() + 1,
              ": non-finite time or configuration, expected finite numbers");
  check_input(times_.empty() || time > times_.back(), "online prediction: frame ",
              times_.size() + 1, ": time ", time, " s, expected after the previous frame's ",
              times_.empty() ? 0.0 : times_.back(), " s");
  Configuration q = active;
  const JointLimits& limits = impl_->limits;
  for (int d = 0; d < kNumDof; ++d) {
    if (!model_->is_circular(d)) continue;
    if (!active_.empty()) {
      // Unwrap onto the previous frame's lift.
      q[d] = active_.back()[d] + std::remainder(q[d] - active_.back()[d], 2 * M_PI);
    } else if (limits.bounded[size_t(d)] && limits.circular[size_t(d)]) {
      // The lift nearest the middle of the limits' arc.
      const double mid = 0.5 * (limits.lower[d] + limits.upper[d]);
      q[d] = mid + std::remainder(q[d] - mid, 2 * M_PI);
    }
  }
  if (times_.empty()) next_update_ = time;
  times_.push_back(time);
  active_.push_back(q);
  if (partner) {
    Configuration p = *partner;
    if (!partner_.empty()) {
      for (int d = 0; d < kNumDof; ++d) {
        if (model_->is_circular(d)) {
          p[d] = partner_.back()[d] + std::remainder(p[d] - partner_.back()[d], 2 * M_PI);
        }
      }
    }
    partner_.push_back(p);
  } else if (!partner_.empty()) {
    partner_.push_back(partner_.back());  // the partner's last known configuration
  }
}

bool OnlinePredictor::update_due() const {
  return !times_.empty() && times_.back() >= next_update_ - 1e-9;
}

OnlineUpdate OnlinePredictor::update(std::optional<double> remaining_override) {
  const auto started = std::chrono::steady_clock::now();
  OnlineUpdate u;
  u.frames = int(times_.size());
  const int num_goals = int(online_.goals.size());
  u.goals.resize(size_t(num_goals));
  for (int g = 0; g < num_goals; ++g) {
    u.goals[size_t(g)].name = online_.goals[size_t(g)].name;
    u.goals[size_t(g)].position = online_.goals[size_t(g)].position;
  }
  const Vector prior = online_.prior_or_uniform();
  if (times_.empty()) {
    for (int g = 0; g < num_goals; ++g) u.goals[size_t(g)].probability = prior[g];
    u.status = "no_frames";
    return u;
  }
  const double t = times_.back();
  u.time = t;
  while (next_update_ <= t + 1e-9) next_update_ += options_.update_period;

  const Configuration q = active_.back();
  const Configuration qdot = backward_velocity(times_, active_);
  const Vector3 palm = palm_point(*model_, q);
  const Vector3 palm_before = palm_point(
      *model_, sample_frames(times_, active_, std::max(times_.front(), t - kSpeedWindow)));
  const double window = t - std::max(times_.front(), t - kSpeedWindow);
  const double speed = window > 0 ? (palm - palm_before).norm() / window : 0.0;
  const double elapsed = t - times_.front();
  const JointLimits limits = limits_including(impl_->limits, q, 0.01);
  const bool has_partner = !partner_.empty();
  Configuration partner_q = Configuration::Zero(), partner_v = Configuration::Zero();
  if (has_partner) {
    partner_q = partner_.back();
    partner_v = backward_velocity(times_, partner_);
  }
  const int n = options_.num_waypoints;
  const int update_index = impl_->updates++;

  parallel_for(num_goals, options_.threads, [&](int g, int) {
    Impl::GoalState& state = impl_->states[size_t(g)];
    GoalForecast& out = u.goals[size_t(g)];
    const Vector3& goal = online_.goals[size_t(g)].position;
    double remaining = remaining_override
                           ? std::max(*remaining_override, 0.02)
                           : online_.duration.remaining((goal - palm).norm(), speed, elapsed);
    out.arrival_time = t + remaining;
    if (!state.valid) {
      out.delta = kInf;
      out.status = state.status;
      return;
    }
    const double dt = remaining / double(n - 1);

    // The smoothness history: observed configurations before now at the plan's spacing.
    PlanContext plan;
    plan.model = model_;
    plan.scene = impl_->scene;
    plan.goal_obstacle = impl_->goal_obstacles[size_t(g)];
    plan.duration = remaining;
    plan.history.resize(kNumDof, options_.history);
    for (int k = 0; k < options_.history; ++k) {
      plan.history.col(k) = sample_frames(times_, active_, t - dt * double(options_.history - k));
    }
    std::vector<PartnerState> forecast;
    if (has_partner) {
      const double tau = options_.partner_decay;
      for (int i = 0; i < n; ++i) {
        const double s = dt * double(i);
        forecast.push_back(human_partner_state(
            *model_, Configuration(partner_q + partner_v * tau * (1.0 - std::exp(-s / tau)))));
      }
    }
    const FeatureCostFactory& costs = *impl_->costs;
    auto cost =
        std::make_unique<FeatureCost>(costs.features(), costs.feature_context(plan),
                                      costs.weights(), costs.options(), std::move(forecast));

    // The plan from the start gets start_iterations more iterations per update until it has
    // first_iterations: C*(start → g) improves over the first updates instead of all at once.
    const int slice =
        options_.start_iterations > 0 ? options_.start_iterations : options_.first_iterations;
    const bool refined_start = state.started && state.start_iterations < options_.first_iterations;
    if (refined_start) {
      StompProblem sp;
      sp.start = state.start_q;
      sp.goal = goal;
      sp.duration = state.start_duration;
      sp.limits = &state.start_limits;
      sp.initial = &state.start_plan;
      sp.history = state.start_history;
      sp.seed =
          RandomStream(options_.seed, std::uint64_t(update_index), std::uint64_t(g), 1).next_u64();
      sp.max_iterations = std::min(slice, options_.first_iterations - state.start_iterations);
      try {
        const StompResult r = impl_->stomp.plan(sp, *state.start_problem_cost);
        state.start_iterations += *sp.max_iterations;
        if (std::isfinite(r.cost) && r.trajectory.positions.allFinite()) {
          state.start_cost = r.cost;
          state.start_plan = r.trajectory;
        }
      } catch (const InputError&) {
        state.start_iterations = options_.first_iterations;  // keep the cost it has
      }
    }

    // Warm start: the previous plan's rest re-timed to `remaining`, blended onto q; the first
    // plan starts from a quintic at the observed velocity to the IK solution of the goal.
    Trajectory warm;
    warm.dt = dt;
    warm.positions.resize(kNumDof, n);
    // While the start plan is being refined, the plan from now continues it (so that the two
    // costs of C*(now → g) − C*(start → g) come from one chain of iterations); then the previous
    // update's plan.
    const Trajectory& previous = refined_start ? state.start_plan : state.plan;
    const double rest_from = t - (refined_start ? state.start_time : state.plan_time);
    if (state.started && previous.duration() - rest_from > 1e-6) {
      const double span = previous.duration() - rest_from;
      for (int i = 0; i < n; ++i) {
        warm.positions.col(i) =
            sample_trajectory(previous, rest_from + span * double(i) / double(n - 1));
      }
      const Configuration offset = q - warm.positions.col(0);
      for (int i = 0; i < n; ++i) {
        warm.positions.col(i) += (1.0 - min_jerk_timing(double(i) / double(n - 1))) * offset;
      }
    } else {
      Configuration end;
      try {
        end = solve_ik(*model_, q, goal, limits, options_.stomp.ik).configuration;
      } catch (const InputError& e) {
        state.valid = false;
        state.status = "unreachable";
        out.delta = kInf;
        out.status = state.status;
        return;
      }
      warm.positions = quintic_to_rest(q, qdot, Vector::Zero(kNumDof), end, remaining, n);
    }

    StompProblem sp;
    sp.start = q;
    sp.goal = goal;
    sp.duration = remaining;
    sp.limits = &limits;
    sp.initial = &warm;
    sp.history = plan.history;
    sp.seed = RandomStream(options_.seed, std::uint64_t(update_index), std::uint64_t(g)).next_u64();
    sp.max_iterations =
        state.started ? options_.iterations : std::min(slice, options_.first_iterations);
    StompResult r;
    try {
      r = impl_->stomp.plan(sp, *cost);
    } catch (const InputError&) {
      state.valid = false;
      state.status = "unreachable";
      out.delta = kInf;
      out.status = state.status;
      return;
    }
    out.status = to_string(r.status);
    if (!std::isfinite(r.cost) || !r.trajectory.positions.allFinite()) {
      out.delta = kInf;
      out.status = "no_plan";
      return;
    }
    if (!state.started) {
      state.started = true;
      state.start_cost = r.cost;
      state.start_problem_cost = std::move(cost);
      state.start_limits = limits;
      state.start_q = q;
      state.start_history = sp.history;
      state.start_duration = remaining;
      state.start_time = t;
      state.start_plan = r.trajectory;
      state.start_iterations = *sp.max_iterations;
      out.delta = 0.0;  // now is the start: C*(now → g) − C*(start → g) = 0 by definition
    } else {
      out.delta = r.cost - state.start_cost;
    }
    state.plan = r.trajectory;
    state.plan_time = t;
    out.remainder = std::move(r.trajectory);
  });

  Vector delta(num_goals);
  for (int g = 0; g < num_goals; ++g) delta[g] = u.goals[size_t(g)].delta;
  const Vector p = update_index == 0 ? prior : goal_posterior(prior, delta, online_.beta);
  bool any_plan = false;
  for (int g = 0; g < num_goals; ++g) {
    u.goals[size_t(g)].probability = p[g];
    any_plan |= u.goals[size_t(g)].remainder.num_waypoints() > 0;
  }
  Index best = 0;
  p.maxCoeff(&best);
  u.most_likely = int(best);
  for (int g = 0; g < num_goals; ++g) {
    GoalForecast& f = u.goals[size_t(g)];
    f.reported = f.remainder.num_waypoints() > 0 &&
                 (g == u.most_likely || f.probability >= options_.report_probability);
    if (!f.reported) {
      f.remainder = Trajectory{};
      continue;
    }
    f.palm.resize(3, f.remainder.num_waypoints());
    for (Index i = 0; i < f.remainder.num_waypoints(); ++i) {
      f.palm.col(i) = palm_point(*model_, f.remainder.positions.col(i));
    }
  }
  u.status = any_plan ? "ok" : "no_plan";
  u.latency_seconds =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - started).count();
  return u;
}

std::vector<OnlineUpdate> replay_recording(OnlinePredictor* predictor,
                                           const Recording& active,
                                           const Recording* partner) {
  check_input(!partner || partner->num_frames() == active.num_frames(),
              "online replay: ", partner ? partner->path : std::string(), " has ",
              partner ? partner->num_frames() : 0, " frames, ", active.path, " has ",
              active.num_frames(), "; expected the partner's recording of the same window");
  std::vector<OnlineUpdate> updates;
  for (Index f = 0; f < active.num_frames(); ++f) {
    const Configuration q = partner ? Configuration(partner->positions.col(f)) : Configuration();
    predictor->observe(active.time[size_t(f)], active.positions.col(f), partner ? &q : nullptr);
    if (predictor->update_due()) updates.push_back(predictor->update());
  }
  return updates;
}

OnlineModel fit_online_model(const HumanModel& model,
                             const std::vector<LoadedPair>& training,
                             const Scene* scene,
                             const FeatureWeights& weights,
                             const JointLimits& limits,
                             const OnlineOptions& options) {
  std::vector<Recording> actives;
  for (const auto& p : training) actives.push_back(p.active);
  OnlineModel online;
  online.goals = candidate_goals(model, actives, scene);
  online.duration = fit_duration_model(model, actives);

  // The goal costs of every update of every training reach, replayed at the update period.
  std::vector<std::vector<Vector>> deltas(training.size());
  std::vector<int> truth(training.size());
  parallel_for(int(training.size()), options.threads, [&](int m, int) {
    OnlineOptions o = options;
    o.threads = 1;
    o.seed = RandomStream(options.seed, std::uint64_t(m)).next_u64();
    OnlinePredictor predictor(model, weights, scene, online, limits, o);
    const Recording& a = training[size_t(m)].active;
    const Recording& b = training[size_t(m)].partner;
    truth[size_t(m)] = nearest_goal(online.goals, final_palm(model, a));
    for (const OnlineUpdate& u :
         replay_recording(&predictor, a, b.num_frames() == a.num_frames() ? &b : nullptr)) {
      if (u.frames == 1) continue;  // the start: every delta is 0
      Vector d(Index(u.goals.size()));
      for (size_t g = 0; g < u.goals.size(); ++g) d[Index(g)] = u.goals[g].delta;
      deltas[size_t(m)].push_back(d);
    }
  });
  std::vector<Vector> all;
  std::vector<int> labels;
  for (size_t m = 0; m < training.size(); ++m) {
    for (const auto& d : deltas[m]) {
      all.push_back(d);
      labels.push_back(truth[m]);
    }
  }
  online.beta = fit_beta(all, labels);
  return online;
}

}  // namespace reachcast
