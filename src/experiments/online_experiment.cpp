// The online protocol: replay every test motion, and at each observed fraction score each
// method's goal and remainder (experiments/online.hpp).
#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <limits>
#include <map>
#include <mutex>
#include <tuple>

#include "detail/text.hpp"
#include "reachcast/baselines/gmm_gmr.hpp"
#include "reachcast/baselines/min_jerk.hpp"
#include "reachcast/core/atomic_file.hpp"
#include "reachcast/core/error.hpp"
#include "reachcast/core/parallel.hpp"
#include "reachcast/core/random.hpp"
#include "reachcast/evaluation/dtw.hpp"
#include "reachcast/evaluation/motion_samples.hpp"
#include "reachcast/experiments/experiment.hpp"
#include "reachcast/experiments/figure.hpp"
#include "reachcast/experiments/online.hpp"
#include "reachcast/experiments/report.hpp"
#include "reachcast/experiments/svg.hpp"
#include "reachcast/model/kinematics.hpp"
#include "reachcast/planning/ik.hpp"

namespace reachcast {
namespace {

namespace fs = std::filesystem;
using Clock = std::chrono::steady_clock;
using detail::fixed;
constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
constexpr double kWindow = 0.05;  // s, backward differences of the observed palm

double since(Clock::time_point t0) {
  return std::chrono::duration<double>(Clock::now() - t0).count();
}

/// The recorded rest of a motion from frame f, its times from that frame.
Motion rest_from(const Recording& r, Index f) {
  Motion m;
  m.name = r.path;
  const Index n = r.num_frames() - f;
  m.times.resize(n);
  for (Index i = 0; i < n; ++i) m.times[i] = r.time[size_t(f + i)] - r.time[size_t(f)];
  m.positions = r.positions.rightCols(n);
  return m;
}

/// A plan on the 0.01 s grid over its own duration (the whole-motion convention).
Trajectory on_grid(const Trajectory& plan) {
  const double duration = plan.duration();
  const Index steps = std::max<Index>(1, Index(std::llround(duration / 0.01)));
  Trajectory out;
  out.dt = duration / double(steps);
  out.positions.resize(kNumDof, steps + 1);
  for (Index i = 0; i <= steps; ++i) {
    out.positions.col(i) = sample_trajectory(plan, i == steps ? duration : out.dt * double(i));
  }
  return out;
}

void score_remainder(const HumanModel& model,
                     const Recording& recorded,
                     Index frame,
                     const Trajectory& predicted,
                     OnlineRow* row) {
  const Motion rest = rest_from(recorded, frame);
  row->frames_remainder = int(rest.num_frames());
  if (predicted.num_waypoints() < 2 || !predicted.positions.allFinite() || rest.num_frames() < 1) {
    row->dtw_task_remainder = row->dtw_joints_remainder = kNaN;
    return;
  }
  const MotionSamples a = sample_motion(model, rest);
  const MotionSamples b = sample_motion(model, on_grid(predicted));
  row->dtw_task_remainder = dtw_task_space(a, b);
  row->dtw_joints_remainder = dtw_joint_centres(a, b);
}

/// Palm at time t of a recording (linear between frames).
Vector3 palm_at(const HumanModel& model, const Recording& r, double t) {
  const auto& times = r.time;
  if (t <= times.front()) return palm_point(model, r.positions.col(0));
  const size_t k = std::min(size_t(std::upper_bound(times.begin(), times.end(), t) - times.begin()),
                            times.size() - 1);
  const double a = std::clamp((t - times[k - 1]) / (times[k] - times[k - 1]), 0.0, 1.0);
  return palm_point(model, Configuration((1 - a) * r.positions.col(Index(k - 1)) +
                                         a * r.positions.col(Index(k))));
}

/// The first frame at or after fraction·duration.
Index fraction_frame(const Recording& r, double fraction) {
  const double t = fraction * r.duration() - 1e-9;
  const auto it = std::lower_bound(r.time.begin(), r.time.end(), t);
  return std::min<Index>(Index(it - r.time.begin()), r.num_frames() - 1);
}

/// Straight-line cost differences of the goals: |g − p| − |g − p_start|.
Vector straight_deltas(const std::vector<NamedGoal>& goals,
                       const Vector3& p,
                       const Vector3& start) {
  Vector d(Index(goals.size()));
  for (size_t g = 0; g < goals.size(); ++g) {
    d[Index(g)] = (goals[g].position - p).norm() - (goals[g].position - start).norm();
  }
  return d;
}

double brier(const Vector& p, int truth) {
  double b = 0;
  for (Index i = 0; i < p.size(); ++i) b += std::pow(p[i] - (i == truth ? 1.0 : 0.0), 2);
  return b;
}

/// The palm path followed by IK from q0 (min-jerk's tracking: torso, shoulder and elbow move).
Trajectory track_palm(const HumanModel& model,
                      const Configuration& q0,
                      const Matrix& path,
                      double dt,
                      const JointLimits& limits) {
  IkOptions ik;
  ik.movable = min_jerk_dofs();
  ik.tolerance = 1e-4;
  Trajectory t;
  t.dt = dt;
  t.positions.resize(kNumDof, path.cols());
  t.positions.col(0) = q0;
  Configuration q = q0;
  for (Index i = 1; i < path.cols(); ++i) {
    ik.max_iterations = i + 1 == path.cols() ? 200 : 5;
    q = solve_ik(model, q, path.col(i), limits, ik).configuration;
    t.positions.col(i) = q;
  }
  return t;
}

/// The palm's position, velocity and acceleration at frame f by backward differences.
void palm_state(
    const HumanModel& model, const Recording& r, Index f, Vector3* p, Vector3* v, Vector3* a) {
  const double t = r.time[size_t(f)];
  const double h = std::min(kWindow, t / 2);
  *p = palm_point(model, r.positions.col(f));
  if (h <= 0) {
    v->setZero();
    a->setZero();
    return;
  }
  const Vector3 p1 = palm_at(model, r, t - h), p2 = palm_at(model, r, t - 2 * h);
  *v = (*p - p1) / h;
  *a = (*p - 2 * p1 + p2) / (h * h);
}

/// A training reach for the online nearest neighbour: its palm at every frame, and its goal.
struct NeighbourReach {
  Motion motion;
  Matrix palm;    ///< 3 × frames
  int goal = -1;  ///< nearest candidate goal of its final palm
};

struct Context {
  const HumanModel* model = nullptr;
  std::vector<NeighbourReach> neighbours;
  const Scene* scene = nullptr;
  JointLimits limits;
  FeatureWeights weights;
  OnlineModel online;
  double straight_beta = 0.0;
  std::shared_ptr<const GmmGmrModel> gmm;
  const OnlineExperimentOptions* options = nullptr;
};

struct TestCase {
  TestMotion motion;
  Vector3 goal;
  int truth = -1;
  int goal_class = -1;
  JointLimits limits;
};

OnlineRow base_row(
    const std::string& method, bool oracle, const TestCase& test, int run, double fraction) {
  OnlineRow row;
  row.method = method;
  row.goal_source = oracle ? "oracle" : "inferred";
  row.motion = test.motion.name;
  row.run = run;
  row.observed = fraction;
  return row;
}

std::vector<OnlineRow> ioc_rows(const Context& c, const TestCase& test, int m, int run) {
  const OnlineExperimentOptions& options = *c.options;
  OnlineOptions o = options.online;
  o.threads = 1;
  o.seed = RandomStream(options.seed, std::uint64_t(m), std::uint64_t(run)).next_u64();
  OnlinePredictor inferred(*c.model, c.weights, c.scene, c.online, test.limits, o);
  OnlineModel given = c.online;
  given.goals = {{"recorded", test.goal}};
  given.prior.resize(0);
  OnlinePredictor oracle(*c.model, c.weights, c.scene, given, test.limits, o);
  const Recording& a = test.motion.active;
  const Recording* b = test.motion.has_partner ? &test.motion.partner : nullptr;
  const double duration = a.duration();
  std::vector<OnlineRow> rows;
  size_t next = 0;
  for (Index f = 0; f < a.num_frames() && next < options.fractions.size(); ++f) {
    const double t = a.time[size_t(f)];
    const Configuration pq = b ? Configuration(b->positions.col(f)) : Configuration::Zero();
    inferred.observe(t, a.positions.col(f), b ? &pq : nullptr);
    oracle.observe(t, a.positions.col(f), b ? &pq : nullptr);
    const bool at_fraction = t >= options.fractions[next] * duration - 1e-9;
    OnlineUpdate ui, uo;
    if (at_fraction || inferred.update_due()) ui = inferred.update();
    if (at_fraction || oracle.update_due()) uo = oracle.update(duration - t);
    for (; next < options.fractions.size() && t >= options.fractions[next] * duration - 1e-9;
         ++next) {
      OnlineRow r = base_row("ioc", false, test, run, options.fractions[next]);
      const int ml = ui.most_likely;
      Vector p(Index(ui.goals.size()));
      for (size_t g = 0; g < ui.goals.size(); ++g) p[Index(g)] = ui.goals[g].probability;
      r.goal_correct = ml == test.truth;
      r.goal_probability = test.truth >= 0 ? p[test.truth] : 0.0;
      r.brier = brier(p, test.truth);
      r.latency_ms = ui.latency_seconds * 1e3;
      if (ml >= 0) {
        r.arrival_error_s = ui.goals[size_t(ml)].arrival_time - duration;
        score_remainder(*c.model, a, f, ui.goals[size_t(ml)].remainder, &r);
      }
      rows.push_back(r);
      OnlineRow q = base_row("ioc", true, test, run, options.fractions[next]);
      q.goal_correct = 1;
      q.goal_probability = 1.0;
      q.latency_ms = uo.latency_seconds * 1e3;
      q.arrival_error_s = uo.goals[0].arrival_time - duration;
      score_remainder(*c.model, a, f, uo.goals[0].remainder, &q);
      rows.push_back(q);
    }
  }
  return rows;
}

// A baseline's rows: at every observed fraction, once with the inferred goal and once with the
// oracle's (goal fields preset). `predict(f, t, oracle, &row)` fills an inferred row's goal and
// arrival fields and returns the predicted remainder from frame f (time t); empty if none.
template <class Predict>
std::vector<OnlineRow> baseline_rows(const Context& c,
                                     const TestCase& test,
                                     const char* method,
                                     Predict predict) {
  const Recording& a = test.motion.active;
  std::vector<OnlineRow> rows;
  for (const double fraction : c.options->fractions) {
    const Index f = fraction_frame(a, fraction);
    const double t = a.time[size_t(f)];
    for (const bool oracle : {false, true}) {
      const auto t0 = Clock::now();
      OnlineRow r = base_row(method, oracle, test, 0, fraction);
      if (oracle) {
        r.goal_correct = 1;
        r.goal_probability = 1.0;
      }
      const Trajectory predicted = predict(f, t, oracle, &r);
      r.latency_ms = since(t0) * 1e3;
      score_remainder(*c.model, a, f, predicted, &r);
      rows.push_back(r);
    }
  }
  return rows;
}

std::vector<OnlineRow> min_jerk_rows(const Context& c, const TestCase& test) {
  const Recording& a = test.motion.active;
  const double duration = a.duration();
  const Vector3 start = palm_point(*c.model, a.positions.col(0));
  const Vector prior = c.online.prior_or_uniform();
  return baseline_rows(c, test, "min-jerk", [&](Index f, double t, bool oracle, OnlineRow* r) {
    Vector3 p, v, acc;
    palm_state(*c.model, a, f, &p, &v, &acc);
    Vector3 goal = test.goal;
    double remaining = duration - t;
    if (!oracle) {
      const Vector post =
          goal_posterior(prior, straight_deltas(c.online.goals, p, start), c.straight_beta);
      Index best = 0;
      post.maxCoeff(&best);
      goal = c.online.goals[size_t(best)].position;
      remaining = c.online.duration.remaining((goal - p).norm(), v.norm(), t);
      r->goal_correct = int(best) == test.truth;
      r->goal_probability = test.truth >= 0 ? post[test.truth] : 0.0;
      r->brier = brier(post, test.truth);
    }
    r->arrival_error_s = t + remaining - duration;
    remaining = std::max(remaining, 0.02);
    const int n = int(std::max<long long>(2, std::llround(remaining / 0.01))) + 1;
    try {
      const Matrix path = quintic_to_rest(p, v, acc, goal, remaining, n);
      return track_palm(*c.model, a.positions.col(f), path, remaining / double(n - 1),
                        limits_including(test.limits, a.positions.col(f), 0.01));
    } catch (const InputError&) {
      return Trajectory{};
    }
  });
}

std::vector<OnlineRow> gmm_rows(const Context& c, const TestCase& test) {
  const GmmGmrModel& gmm = *c.gmm;
  const Recording& a = test.motion.active;
  const double duration = a.duration();
  const Vector prior = c.online.prior_or_uniform();
  // Goal index of each class (the obstacle's name), −1 if no candidate goal has it.
  std::vector<int> class_goal;
  for (const int label : gmm.labels()) {
    int goal = -1;
    for (size_t g = 0; g < c.online.goals.size(); ++g) {
      if (c.online.goals[g].name == c.scene->obstacles()[size_t(label)].name) goal = int(g);
    }
    class_goal.push_back(goal);
  }
  return baseline_rows(c, test, "gmm-gmr", [&](Index f, double t, bool oracle, OnlineRow* r) {
    Vector3 p, v, acc;
    palm_state(*c.model, a, f, &p, &v, &acc);
    double total = duration;
    int label = test.goal_class;
    if (!oracle) {
      double remaining = 0;
      for (size_t g = 0; g < c.online.goals.size(); ++g) {
        remaining += prior[Index(g)] * c.online.duration.remaining(
                                           (c.online.goals[g].position - p).norm(), v.norm(), t);
      }
      total = t + remaining;
      Motion prefix;
      prefix.times.resize(f + 1);
      for (Index i = 0; i <= f; ++i) prefix.times[i] = a.time[size_t(i)];
      prefix.positions = a.positions.leftCols(f + 1);
      const Vector ll = gmm.class_log_likelihoods(
          gmm_gmr_prefix_points(prefix, total, gmm.num_points()), nullptr);
      Vector post = (ll.array() - ll.maxCoeff()).exp();
      post /= post.sum();
      Index best = 0;
      post.maxCoeff(&best);
      label = gmm.labels()[size_t(best)];
      Vector goal_p = Vector::Zero(Index(c.online.goals.size()));
      for (size_t k = 0; k < class_goal.size(); ++k) {
        if (class_goal[k] >= 0) goal_p[class_goal[k]] += post[Index(k)];
      }
      r->goal_correct = class_goal[size_t(best)] == test.truth;
      r->goal_probability = test.truth >= 0 ? goal_p[test.truth] : 0.0;
      r->brier = brier(goal_p, test.truth);
    }
    r->arrival_error_s = total - duration;
    Trajectory predicted;
    const bool fitted =
        std::find(gmm.labels().begin(), gmm.labels().end(), label) != gmm.labels().end();
    if (fitted && total > t + 1e-3) {
      const int n_total = int(std::max<long long>(2, std::llround(total / 0.01))) + 1;
      const Trajectory mean = gmm.mean_motion(label, a.positions.col(0), total, n_total);
      const double remaining = total - t;
      const int n = int(std::max<long long>(2, std::llround(remaining / 0.01))) + 1;
      predicted.dt = remaining / double(n - 1);
      predicted.positions.resize(kNumDof, n);
      const Configuration offset = a.positions.col(f) - sample_trajectory(mean, t);
      for (int i = 0; i < n; ++i) {
        const double s = double(i) / double(n - 1);
        predicted.positions.col(i) =
            sample_trajectory(mean, t + remaining * s) + (1.0 - min_jerk_timing(s)) * offset;
      }
    }
    return predicted;
  });
}

// Online nearest neighbour: the training reach whose beginning best matches the observed prefix.
constexpr int kPrefixPoints = 10;      // samples of the prefix compared
constexpr double kMatchStep = 0.01;    // s, grid of the matched time in the neighbour
constexpr double kMaxTimeScale = 2.0;  // the neighbour runs at most 2x slower or faster

/// Palm of a neighbour at time t (linear between its frames).
Vector3 neighbour_palm(const NeighbourReach& r, double t) {
  const Vector& times = r.motion.times;
  const Index last = times.size() - 1;
  if (t <= times[0]) return r.palm.col(0);
  if (t >= times[last]) return r.palm.col(last);
  const Index k = Index(std::upper_bound(times.data(), times.data() + last + 1, t) - times.data());
  const double a = (t - times[k - 1]) / (times[k] - times[k - 1]);
  return (1 - a) * r.palm.col(k - 1) + a * r.palm.col(k);
}

struct NeighbourChoice {
  int reach = -1;
  double matched = 0.0;  ///< s, the neighbour's time that corresponds to now
  double score = std::numeric_limits<double>::infinity();
};

/// Best (reach, matched time) for a prefix sampled at kPrefixPoints times over [0, t]: mean
/// squared palm distance after moving the neighbour's start onto the prefix's start, with the
/// neighbour's prefix [0, τ] stretched onto [0, t], τ/t within [1/kMaxTimeScale, kMaxTimeScale].
/// `goal` ≥ 0 restricts the search to reaches of that goal.
NeighbourChoice match_prefix(const Context& c, const Matrix& prefix, double t, int goal) {
  NeighbourChoice best;
  for (int r = 0; r < int(c.neighbours.size()); ++r) {
    const NeighbourReach& n = c.neighbours[size_t(r)];
    if (goal >= 0 && n.goal != goal) continue;
    const double end = n.motion.duration();
    const Vector3 shift = prefix.col(0) - n.palm.col(0);
    // τ on a grid through t itself (a reach matches its own prefix exactly).
    const double low = t / kMaxTimeScale, high = std::min(end, t * kMaxTimeScale);
    const int first = int(std::ceil((low - t) / kMatchStep - 1e-9));
    const int last = int(std::floor((high - t) / kMatchStep + 1e-9));
    for (int j = first; j <= last; ++j) {
      const double tau = t + kMatchStep * double(j);
      double score = 0;
      for (int k = 1; k < kPrefixPoints; ++k) {
        const double u = double(k) / double(kPrefixPoints - 1);
        score += (prefix.col(k) - neighbour_palm(n, tau * u) - shift).squaredNorm();
      }
      score /= double(kPrefixPoints - 1);
      if (score < best.score) best = {r, tau, score};
    }
  }
  return best;
}

std::vector<OnlineRow> nearest_rows(const Context& c, const TestCase& test) {
  const Recording& a = test.motion.active;
  const double duration = a.duration();
  const int num_goals = int(c.online.goals.size());
  return baseline_rows(
      c, test, "nearest-neighbour", [&](Index f, double t, bool oracle, OnlineRow* r) {
        Matrix prefix(3, kPrefixPoints);
        for (int k = 0; k < kPrefixPoints; ++k) {
          prefix.col(k) = palm_at(*c.model, a, t * double(k) / double(kPrefixPoints - 1));
        }
        NeighbourChoice choice = match_prefix(c, prefix, t, oracle ? test.truth : -1);
        if (choice.reach < 0) choice = match_prefix(c, prefix, t, -1);  // no reach of that goal
        if (choice.reach < 0) return Trajectory{};
        const NeighbourReach& n = c.neighbours[size_t(choice.reach)];
        // The neighbour's rest from the matched time, re-timed to the remaining duration (the
        // duration model toward its goal, as for the other methods; oracle: the true one). Its
        // start offset onto the observed configuration fades out; oracle rows also fade in the
        // offset that puts the end on the recorded goal (IK from the neighbour's last
        // configuration).
        Vector3 p, v, acc;
        palm_state(*c.model, a, f, &p, &v, &acc);
        double remaining = duration - t;
        if (!oracle) {
          const Vector3 goal = n.goal >= 0 ? c.online.goals[size_t(n.goal)].position
                                           : Vector3(n.palm.col(n.palm.cols() - 1));
          remaining = c.online.duration.remaining((goal - p).norm(), v.norm(), t);
          Vector post = Vector::Zero(num_goals);
          if (n.goal >= 0) post[n.goal] = 1.0;
          r->goal_correct = n.goal == test.truth;
          r->goal_probability = test.truth >= 0 ? post[test.truth] : 0.0;
          r->brier = brier(post, test.truth);
        }
        r->arrival_error_s = t + remaining - duration;
        remaining = std::max(remaining, 0.02);
        const double rest = n.motion.duration() - choice.matched;
        const Configuration last = n.motion.positions.col(n.motion.num_frames() - 1);
        Configuration end_offset = Configuration::Zero();
        if (oracle) {
          try {
            end_offset =
                solve_ik(*c.model, last, test.goal, limits_including(test.limits, last, 0.01))
                    .configuration -
                last;
          } catch (const InputError&) {
            end_offset.setZero();  // out of reach from there: keep the neighbour's end
          }
        }
        const int steps = int(std::max<long long>(2, std::llround(remaining / 0.01)));
        Trajectory predicted;
        predicted.dt = remaining / double(steps);
        predicted.positions.resize(kNumDof, steps + 1);
        const Configuration offset =
            a.positions.col(f) - sample_motion_at(n.motion, choice.matched);
        for (int i = 0; i <= steps; ++i) {
          const double s = double(i) / double(steps), w = min_jerk_timing(s);
          predicted.positions.col(i) = sample_motion_at(n.motion, choice.matched + rest * s) +
                                       (1.0 - w) * offset + w * end_offset;
        }
        return predicted;
      });
}

std::string number(double x) {
  char buffer[40];
  std::snprintf(buffer, sizeof buffer, "%.10g", x);
  return buffer;
}

double median(std::vector<double> v) {
  if (v.empty()) return kNaN;
  std::sort(v.begin(), v.end());
  return v.size() % 2 ? v[v.size() / 2] : 0.5 * (v[v.size() / 2 - 1] + v[v.size() / 2]);
}

double quantile(std::vector<double> v, double q) {
  if (v.empty()) return kNaN;
  std::sort(v.begin(), v.end());
  return v[std::min(v.size() - 1, size_t(std::ceil(q * double(v.size())) - 1))];
}

/// The report's figures of one method, goal source and observed fraction.
struct FractionSummary {
  double rows = 0, accuracy = kNaN, probability = kNaN, logloss = kNaN, brier = kNaN;
  double task = kNaN, joints = kNaN, arrival = kNaN, arrival_abs = kNaN;
  double latency_median = kNaN, latency_p95 = kNaN;
};

FractionSummary summarize(const std::vector<OnlineRow>& rows,
                          const std::string& method,
                          const std::string& source,
                          double fraction) {
  double n = 0, correct = 0, prob = 0, logloss = 0, brier_sum = 0, task = 0, joints = 0,
         arrival = 0, arrival_abs = 0, scored = 0;
  std::vector<double> latency;
  for (const auto& r : rows) {
    if (r.method != method || r.goal_source != source || std::abs(r.observed - fraction) > 1e-9) {
      continue;
    }
    n++;
    correct += r.goal_correct;
    prob += r.goal_probability;
    logloss -= std::log(std::max(r.goal_probability, 1e-12));
    brier_sum += r.brier;
    if (std::isfinite(r.dtw_task_remainder) && r.frames_remainder > 0) {
      task += r.dtw_task_remainder / r.frames_remainder;
      joints += r.dtw_joints_remainder / r.frames_remainder;
      scored++;
    }
    arrival += r.arrival_error_s;
    arrival_abs += std::abs(r.arrival_error_s);
    latency.push_back(r.latency_ms);
  }
  FractionSummary f;
  f.rows = n;
  if (n == 0) return f;
  f.accuracy = 100 * correct / n;
  f.probability = prob / n;
  f.logloss = logloss / n;
  f.brier = brier_sum / n;
  f.task = scored > 0 ? task / scored : kNaN;
  f.joints = scored > 0 ? joints / scored : kNaN;
  f.arrival = arrival / n;
  f.arrival_abs = arrival_abs / n;
  f.latency_median = median(latency);
  f.latency_p95 = quantile(latency, 0.95);
  return f;
}

/// summary[method][source] has one entry per observed fraction.
using Summaries = std::map<std::string, std::map<std::string, std::vector<FractionSummary>>>;

Summaries summarize_all(const OnlineExperimentResult& result,
                        const OnlineExperimentOptions& options) {
  Summaries out;
  for (const auto& method : options.methods) {
    for (const std::string source : {"inferred", "oracle"}) {
      for (const double fraction : options.fractions) {
        out[method][source].push_back(summarize(result.rows, method, source, fraction));
      }
    }
  }
  return out;
}

/// A figure of one panel per (title, y title, source, field) against the observed fraction, one
/// line per method that has rows.
Figure fraction_figure(
    const std::string& name,
    const std::string& title,
    const Summaries& summaries,
    const OnlineExperimentOptions& options,
    const std::vector<std::tuple<std::string, std::string, std::string, double FractionSummary::*>>&
        panels) {
  Figure figure;
  figure.name = name;
  figure.title = title;
  figure.columns = int(std::min<size_t>(panels.size(), 2));
  for (const auto& [panel_title, y_title, source, field] : panels) {
    FigurePanel panel;
    panel.title = panel_title;
    panel.x_title = "observed fraction";
    panel.y_title = y_title;
    for (size_t m = 0; m < options.methods.size(); ++m) {
      const auto& method = options.methods[m];
      FigureSeries series;
      series.name = method;
      series.colour = std::string(palette_colour(int(m)));
      const auto& values = summaries.at(method).at(source);
      for (size_t i = 0; i < options.fractions.size(); ++i) {
        const double y = values[i].*field;
        if (values[i].rows == 0 || !std::isfinite(y)) continue;
        series.x.push_back(options.fractions[i]);
        series.y.push_back(y);
      }
      if (series.x.empty()) continue;
      FigureSeries dots = series;
      dots.name.clear();
      dots.style = "dots";
      dots.width = 2.5;
      panel.series.push_back(std::move(series));
      panel.series.push_back(std::move(dots));
    }
    if (!panel.series.empty()) figure.panels.push_back(std::move(panel));
  }
  return figure;
}

std::vector<Figure> online_figures(const Summaries& summaries,
                                   const OnlineExperimentOptions& options) {
  using F = FractionSummary;
  return {
      fraction_figure(
          "online-goal", "Goal inference against the observed fraction", summaries, options,
          {{"goal accuracy", "accuracy (%)", "inferred", &F::accuracy},
           {"calibration: mean P(true goal)", "P(true goal)", "inferred", &F::probability},
           {"log-loss", "-ln P(true goal)", "inferred", &F::logloss},
           {"Brier score", "Brier", "inferred", &F::brier}}),
      fraction_figure("online-remainder-dtw", "Remainder DTW per recorded frame", summaries,
                      options,
                      {{"task space, inferred goal", "DTW / frame (m)", "inferred", &F::task},
                       {"task space, oracle goal", "DTW / frame (m)", "oracle", &F::task},
                       {"joint centres, inferred goal", "DTW / frame (m)", "inferred", &F::joints},
                       {"joint centres, oracle goal", "DTW / frame (m)", "oracle", &F::joints}}),
      fraction_figure("online-arrival", "Arrival-time error (predicted − recorded end)", summaries,
                      options,
                      {{"mean error", "s", "inferred", &F::arrival},
                       {"mean absolute error", "s", "inferred", &F::arrival_abs}}),
      fraction_figure("online-latency", "Latency of an update (inferred goal)", summaries, options,
                      {{"median", "ms", "inferred", &F::latency_median},
                       {"95th percentile", "ms", "inferred", &F::latency_p95}}),
  };
}

std::string report(const OnlineExperimentOptions& options,
                   const OnlineExperimentResult& result,
                   const Summaries& summaries,
                   const std::vector<std::string>& data,
                   const std::vector<std::string>& plots) {
  std::string md = "# Online prediction\n\n";
  for (const auto& line : data) md += "- " + line + "\n";
  for (const auto& line : result.notes) md += "- " + line + "\n";
  for (const auto& w : result.warnings) md += "- warning: " + w + "\n";
  md +=
      "\nDTW per frame: the remainder's DTW total divided by its recorded frames. Log-loss: "
      "mean −ln P(true goal); Brier: mean Σ_g (P(g) − [g true])². Latency: the update at the "
      "observed fraction (ms).\n";
  if (!plots.empty()) {
    md += "\n## Plots\n\n";
    for (const auto& plot : plots) md += "![" + plot + "](" + plot + ")\n\n";
    md +=
        "The data of every figure is in plots/NAME.csv next to its SVG; `python3 "
        "plots/redraw.py` redraws them with matplotlib.\n";
  }
  for (const auto& method : options.methods) {
    for (const std::string source : {"inferred", "oracle"}) {
      std::string table;
      const auto& values = summaries.at(method).at(source);
      for (size_t i = 0; i < options.fractions.size(); ++i) {
        const FractionSummary& f = values[i];
        if (f.rows == 0) continue;
        table += "| " + fixed(options.fractions[i], 1) + " | " + std::to_string(int(f.rows)) +
                 " | " + fixed(f.accuracy, 1) + " | " + fixed(f.probability, 3) + " | " +
                 fixed(f.logloss, 3) + " | " + fixed(f.brier, 3) + " | " + fixed(f.task, 4) +
                 " | " + fixed(f.joints, 4) + " | " + fixed(f.arrival, 3) + " | " +
                 fixed(f.arrival_abs, 3) + " | " + fixed(f.latency_median, 1) + " | " +
                 fixed(f.latency_p95, 1) + " |\n";
      }
      if (table.empty()) continue;
      md += "\n## " + method + ", " + source + " goal\n\n";
      md +=
          "| observed | rows | goal accuracy % | P(true) | log-loss | Brier | DTW task / frame | "
          "DTW joints / frame | arrival error (s) | abs arrival error (s) | latency median "
          "(ms) | latency p95 (ms) "
          "|\n|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|\n";
      md += table;
    }
  }
  return md;
}

}  // namespace

OnlineExperimentOptions OnlineExperimentOptions::original_2016() {
  OnlineExperimentOptions o;
  o.online = OnlineOptions::original_2016();
  o.learn.sampler = SamplerOptions::original_2016();
  return o;
}

const OptionTable<OnlineExperimentOptions>& OnlineExperimentOptions::fields() {
  static const OptionTable<OnlineExperimentOptions> table = [] {
    using S = OnlineExperimentOptions;
    OptionTable<S> t;
    t.field("runs", &S::runs, "runs of ioc per test motion")
        .field("seed", &S::seed, "seed")
        .field("threads", &S::threads, "worker threads (0 = all cores)")
        .field("force", &S::force, "overwrite an existing output folder")
        .field("weights", &S::weights,
               "weights file to use instead of learning (its online model if it has one)")
        .field("fractions", &S::fractions, "observed fractions scored")
        .field("methods", &S::methods, "methods: ioc, min-jerk, gmm-gmr, nearest-neighbour")
        .nested("learn", &S::learn)
        .nested("online", &S::online, {"seed", "threads"})
        .flag("runs", {"--runs"})
        .flag("seed", {"--seed"})
        .flag("threads", {"--threads"})
        .flag("weights", {"--weights"})
        .flag("methods", {"--methods"})
        .flag("online.iterations", {"--iterations"})
        .flag("force", {"--force", OptionFlag::Style::sets_true});
    return t;
  }();
  return table;
}

void OnlineExperimentOptions::validate() const {
  check_option(runs >= 1, "runs = ", runs, ". Violated constraint: runs >= 1");
  check_option(threads >= 0 && threads <= kMaxThreads, "threads = ", threads,
               ". Violated constraint: 0 <= threads <= 1024");
  check_option(!fractions.empty(), "fractions: empty, expected at least one");
  for (const double f : fractions) {
    check_option(std::isfinite(f) && f > 0 && f < 1, "fractions: ", f,
                 ", expected fractions in (0, 1)");
  }
  for (const auto& m : methods) {
    check_option(m == "ioc" || m == "min-jerk" || m == "gmm-gmr" || m == "nearest-neighbour",
                 "methods: '", excerpt(m),
                 "', expected ioc, min-jerk, gmm-gmr or nearest-neighbour");
  }
  online.validate();
}

const std::string& online_csv_header() {
  static const std::string header =
      "method,goal_source,motion,run,observed,goal_correct,goal_probability,arrival_error_s,"
      "frames_remainder,dtw_task_remainder,dtw_joints_remainder,latency_ms";
  return header;
}

std::string online_csv(const std::vector<OnlineRow>& rows) {
  std::string out = online_csv_header() + "\n";
  for (const auto& r : rows) {
    out += r.method + "," + r.goal_source + "," + r.motion + "," + std::to_string(r.run) + "," +
           fixed(r.observed, 1) + "," + std::to_string(r.goal_correct) + "," +
           number(r.goal_probability) + "," + number(r.arrival_error_s) + "," +
           std::to_string(r.frames_remainder) + "," + number(r.dtw_task_remainder) + "," +
           number(r.dtw_joints_remainder) + "," + number(r.latency_ms) + "\n";
  }
  return out;
}

OnlineExperimentResult run_online_experiment(const std::string& train_dir,
                                             const std::string& test_dir,
                                             const std::string& scene_path,
                                             const HumanModel& model,
                                             const OnlineExperimentOptions& options,
                                             const std::string& out_dir) {
  options.validate();
  check_experiment_output(out_dir, options.force);
  const auto started = Clock::now();
  auto say = [&](const std::string& line) {
    if (options.progress) options.progress(line);
  };
  OnlineExperimentResult result;
  const std::vector<LoadedPair> train = load_training_pairs(train_dir, model);
  std::vector<TestMotion> tests = load_test_motions(test_dir, model, &result.warnings);
  check_input(!train.empty(), "online: no training pair in ", train_dir);
  check_input(!tests.empty(), "online: no test motion in ", test_dir);
  Scene scene;
  if (!scene_path.empty()) scene = Scene::load(scene_path);
  const Scene* scene_ptr = scene.empty() ? nullptr : &scene;
  prepare_experiment_output(out_dir, options.force);
  const fs::path out(out_dir);

  Context c;
  c.model = &model;
  c.scene = scene_ptr;
  c.options = &options;
  std::vector<Recording> actives;
  for (const auto& p : train) actives.push_back(p.active);
  c.limits = derive_joint_limits(actives, model);
  c.limits.source = "derived from the active recordings of " + train_dir;

  if (!options.weights.empty()) {
    c.weights = load_weights(options.weights);
    say("weights read from " + options.weights);
  } else {
    LearnOptions lo = options.learn;
    lo.threads = options.threads;
    lo.progress = [&](const std::string& line) { say("learn: " + line); };
    const LearnResult learned = learn_from_loaded_pairs(train, scene_ptr, c.limits, model, lo);
    c.weights = learned.weights;
    result.notes.push_back("weights: " + learned.brief_report());
    say(result.notes.back());
  }
  if (!online_model_from_weights(c.weights, &c.online)) {
    OnlineOptions fit = options.online;
    fit.threads = options.threads;
    say("fitting the online model (goals, duration model, temperature) on the training reaches");
    c.online = fit_online_model(model, train, scene_ptr, c.weights, c.limits, fit);
    store_online_model(c.online, &c.weights);
  }
  save_weights(c.weights, (out / "weights.json").string());
  result.online = c.online;
  result.notes.push_back("ioc temperature β = " + number(c.online.beta) + " over " +
                         std::to_string(c.online.goals.size()) + " candidate goals");
  const auto& k = c.online.duration.coefficients;
  result.notes.push_back("duration model: remaining = " + number(k[0]) + " + " + number(k[1]) +
                         "·distance + " + number(k[2]) + "·speed + " + number(k[3]) +
                         "·elapsed (s), clamped to [" + number(c.online.duration.minimum) + ", " +
                         number(c.online.duration.maximum) + "]");

  // The straight-line classifier's temperature, on the training reaches every 0.1 s.
  {
    std::vector<Vector> deltas;
    std::vector<int> truth;
    for (const auto& r : actives) {
      const int t = nearest_goal(c.online.goals, final_palm(model, r));
      const Vector3 start = palm_point(model, r.positions.col(0));
      for (double s = 0.1; s < r.duration(); s += 0.1) {
        deltas.push_back(straight_deltas(c.online.goals, palm_at(model, r, s), start));
        truth.push_back(t);
      }
    }
    c.straight_beta = fit_beta(deltas, truth);
    result.notes.push_back("min-jerk (straight-line cost) temperature β = " +
                           number(c.straight_beta));
  }
  const bool want_gmm =
      std::find(options.methods.begin(), options.methods.end(), "gmm-gmr") != options.methods.end();
  if (want_gmm && scene_ptr) {
    say("fitting GMM-GMR");
    std::vector<int> labels;
    for (const auto& r : actives) labels.push_back(goal_class(model, scene, r));
    GmmGmrOptions go;
    go.threads = options.threads;
    auto fitted = std::make_shared<GmmGmrModel>(GmmGmrModel::fit(actives, nullptr, labels, go));
    if (fitted->usable()) {
      c.gmm = fitted;
    } else {
      result.warnings.push_back("gmm-gmr skipped: " + fitted->message());
    }
  } else if (want_gmm) {
    result.warnings.push_back("gmm-gmr skipped: no scene (its goal classes are the scene's boxes)");
  }

  for (const auto& r : actives) {
    NeighbourReach n;
    n.motion = to_motion(r);
    n.palm.resize(3, r.num_frames());
    for (Index i = 0; i < r.num_frames(); ++i)
      n.palm.col(i) = palm_point(model, r.positions.col(i));
    n.goal = nearest_goal(c.online.goals, n.palm.col(r.num_frames() - 1));
    c.neighbours.push_back(std::move(n));
  }

  std::vector<TestCase> cases(tests.size());
  for (size_t m = 0; m < tests.size(); ++m) {
    cases[m].motion = std::move(tests[m]);
    cases[m].goal = final_palm(model, cases[m].motion.active);
    cases[m].truth = nearest_goal(c.online.goals, cases[m].goal);
    cases[m].goal_class = scene_ptr ? goal_class(model, scene, cases[m].motion.active) : -1;
    cases[m].limits = limits_including(c.limits, cases[m].motion.active.positions.col(0), 0.01);
  }

  // Tasks: (method, motion, run); the deterministic methods once.
  struct Task {
    int method, motion, run;
  };
  std::vector<Task> tasks;
  for (int mi = 0; mi < int(options.methods.size()); ++mi) {
    const std::string& method = options.methods[size_t(mi)];
    if (method == "gmm-gmr" && !c.gmm) continue;
    const int runs = method == "ioc" ? options.runs : 1;
    for (int m = 0; m < int(cases.size()); ++m) {
      for (int r = 0; r < runs; ++r) tasks.push_back({mi, m, r});
    }
  }
  std::vector<std::vector<OnlineRow>> outputs(tasks.size());
  std::mutex mutex;
  int done = 0;
  say("replaying " + std::to_string(cases.size()) + " test motions, " +
      std::to_string(tasks.size()) + " tasks");
  parallel_for(int(tasks.size()), options.threads, [&](int i, int) {
    const Task& task = tasks[size_t(i)];
    const std::string& method = options.methods[size_t(task.method)];
    const TestCase& test = cases[size_t(task.motion)];
    if (method == "ioc") {
      outputs[size_t(i)] = ioc_rows(c, test, task.motion, task.run);
    } else if (method == "min-jerk") {
      outputs[size_t(i)] = min_jerk_rows(c, test);
    } else if (method == "nearest-neighbour") {
      outputs[size_t(i)] = nearest_rows(c, test);
    } else {
      outputs[size_t(i)] = gmm_rows(c, test);
    }
    std::lock_guard<std::mutex> lock(mutex);
    say("[" + std::to_string(++done) + "/" + std::to_string(tasks.size()) + "] " + method + " " +
        test.motion.name + " run " + std::to_string(task.run));
  });
  // Canonical order: method, goal source, motion, run, observed.
  for (int mi = 0; mi < int(options.methods.size()); ++mi) {
    for (const std::string source : {"inferred", "oracle"}) {
      for (size_t i = 0; i < tasks.size(); ++i) {
        if (tasks[i].method != mi) continue;
        for (const auto& r : outputs[i]) {
          if (r.goal_source == source) result.rows.push_back(r);
        }
      }
    }
  }
  result.seconds = since(started);
  write_file_atomically((out / "online.csv").string(), online_csv(result.rows));
  const std::vector<OptionLine> option_lines =
      OnlineExperimentOptions::fields().lines(options, OnlineExperimentOptions{});
  write_file_atomically((out / "options.json").string(), options_json(option_lines) + "\n");
  std::string changed;
  for (const auto& line : option_lines) {
    if (!line.is_default) changed += (changed.empty() ? "" : ", ") + line.key + " = " + line.value;
  }
  std::vector<std::string> data = {
      "training: " + train_dir + " (" + std::to_string(train.size()) + " pairs)",
      "test: " + test_dir + " (" + std::to_string(cases.size()) + " motions)",
      "scene: " + (scene_path.empty() ? std::string("none") : scene_path),
      "runs: " + std::to_string(options.runs) + " (ioc), seed " + std::to_string(options.seed),
      "wall time: " + detail::clock_text(result.seconds),
      "all options: options.json" + (changed.empty() ? "" : "; not the defaults: " + changed),
  };
  const Summaries summaries = summarize_all(result, options);
  std::vector<std::string> plots;
  for (const Figure& figure : online_figures(summaries, options)) {
    if (figure.panels.empty()) continue;
    const std::string file = "plots/" + figure.name;
    write_file_atomically((out / (file + ".svg")).string(), figure_svg(figure));
    write_file_atomically((out / (file + ".csv")).string(), figure_csv(figure));
    plots.push_back(file + ".svg");
  }
  if (!plots.empty()) {
    write_file_atomically((out / "plots" / "redraw.py").string(), redraw_script());
  }
  write_file_atomically(
      (out / "report.md").string(),
      relative_paths(report(options, result, summaries, data, plots), out.string()));
  say("wrote " + out_dir + " (" + std::to_string(result.rows.size()) + " rows)");
  return result;
}

}  // namespace reachcast
