// The online predictor: the posterior is a distribution, is the prior before anything moved and
// picks the goal a finished reach ends at; updates come every period, are deterministic for a
// seed whatever the thread count, and the stream reports a malformed line and goes on.
#include "reachcast/prediction/online.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <fstream>
#include <limits>
#include <sstream>
#include <string>
#include <vector>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "reachcast/core/random.hpp"
#include "reachcast/features/feature_set.hpp"
#include "reachcast/model/kinematics.hpp"
#include "reachcast/pipeline.hpp"
#include "reachcast/prediction/stream.hpp"
#include "support/data.hpp"

namespace reachcast {
namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();

struct OnlineSetup {
  HumanModel model = HumanModel::load_default();
  Scene scene = Scene::load((testing::shared_data() / "tro2016" / "scene.json").string());
  TrainingData training;
  LoadedPair test;
  FeatureWeights weights;
  OnlineModel online;

  OnlineSetup() {
    const auto dir = testing::tro_training();
    TrainingData all =
        load_training((dir / "human_one").string(), (dir / "human_two").string(), "", model);
    training.pairs.assign(all.pairs.begin(), all.pairs.begin() + 20);
    training.limits = all.limits;
    test = all.pairs[20];
    // A cost of path length and smoothness: enough for goal inference to have a known answer.
    const FeatureSet set;
    Vector w = Vector::Zero(set.size());
    w[set.index("smoothness/task_length")] = 1.0;
    w[set.index("smoothness/config_velocity")] = 1e-2;
    weights = FeatureWeights::from_vector(set, w);
    std::vector<Recording> actives;
    for (const auto& p : training.pairs) actives.push_back(p.active);
    online.goals = candidate_goals(model, actives, &scene);
    online.duration = fit_duration_model(model, actives);
    online.beta = 50.0;
  }

  OnlineOptions options(int threads = 1) const {
    OnlineOptions o;
    o.num_waypoints = 30;
    o.first_iterations = 10;
    o.iterations = 4;
    o.threads = threads;
    o.seed = 5;
    return o;
  }
};

const OnlineSetup& setup() {
  static const OnlineSetup s;
  return s;
}

/// Replays a recording (and its partner) at the update period; the updates in order.
TEST(GoalPosterior, SumsToOneAndIsNeverNaN) {
  RandomStream rng(3);
  for (int trial = 0; trial < 200; ++trial) {
    const Index n = 1 + Index(rng.uniform() * 6);
    Vector prior(n), delta(n);
    for (Index i = 0; i < n; ++i) {
      prior[i] = 0.01 + rng.uniform();
      delta[i] = trial % 3 == 0 && i == 0 ? kInf : 1e3 * rng.normal();
    }
    prior /= prior.sum();
    const double beta = std::pow(10.0, 6 * rng.uniform() - 3);
    const Vector p = goal_posterior(prior, delta, beta);
    ASSERT_TRUE(p.allFinite());
    EXPECT_NEAR(p.sum(), 1.0, 1e-12);
    EXPECT_GE(p.minCoeff(), 0.0);
    if (std::isinf(delta[0]) && n > 1) {
      EXPECT_EQ(p[0], 0.0);
    }
  }
  const Vector prior = Vector::Constant(3, 1.0 / 3);
  EXPECT_EQ(goal_posterior(prior, Vector::Constant(3, kInf), 1.0), prior);
  const Vector nan = Vector::Constant(3, std::numeric_limits<double>::quiet_NaN());
  EXPECT_EQ(goal_posterior(prior, nan, 1.0), prior);
}

TEST(GoalPosterior, LowerCostDifferenceIsMoreLikely) {
  const Vector prior = Vector::Constant(3, 1.0 / 3);
  const Vector p = goal_posterior(prior, Vector3(0.5, -1.0, 2.0), 1.0);
  EXPECT_GT(p[1], p[0]);
  EXPECT_GT(p[0], p[2]);
  EXPECT_NEAR(p[1] / p[0], std::exp(1.5), 1e-9);
}

TEST(FitBeta, RecoversTheTemperatureThatGeneratedTheLabels) {
  RandomStream rng(9);
  const double beta = 2.0;
  std::vector<Vector> deltas;
  std::vector<int> truth;
  for (int s = 0; s < 4000; ++s) {
    Vector d(4);
    for (Index i = 0; i < 4; ++i) d[i] = rng.normal();
    const Vector p = goal_posterior(Vector::Constant(4, 0.25), d, beta);
    double u = rng.uniform(), acc = 0;
    int label = 3;
    for (int i = 0; i < 4; ++i) {
      acc += p[i];
      if (u < acc) {
        label = i;
        break;
      }
    }
    deltas.push_back(d);
    truth.push_back(label);
  }
  EXPECT_NEAR(fit_beta(deltas, truth), beta, 0.2);
  // Labels that ignore the deltas: no temperature beats the uniform guess by much.
  for (auto& t : truth) t = 0;
  std::vector<Vector> same(deltas.size(), Vector::Zero(4));
  EXPECT_EQ(fit_beta(same, truth), 0.0);
}

TEST(Quintic, StartsAtTheStateAndEndsAtRestOnTheGoal) {
  const Vector from = Vector3(0.1, -0.2, 0.3), v = Vector3(0.5, 0.0, -0.4),
               a = Vector3(1.0, 2.0, 0.0), to = Vector3(0.4, 0.1, 0.2);
  const double T = 0.8;
  const int n = 2001;
  const Matrix x = quintic_to_rest(from, v, a, to, T, n);
  const double h = T / (n - 1);
  EXPECT_LT((x.col(0) - from).norm(), 1e-12);
  EXPECT_LT((x.col(n - 1) - to).norm(), 1e-12);
  EXPECT_LT(((x.col(1) - x.col(0)) / h - v).norm(), 1e-2);
  EXPECT_LT(((x.col(2) - 2 * x.col(1) + x.col(0)) / (h * h) - a).norm(), 0.05);
  EXPECT_LT(((x.col(n - 1) - x.col(n - 2)) / h).norm(), 1e-4);
  EXPECT_LT(((x.col(n - 1) - 2 * x.col(n - 2) + x.col(n - 3)) / (h * h)).norm(), 0.05);
}

TEST(CandidateGoals, OnePerBoxAtTheMeanFinalPalmOfItsReaches) {
  REACHCAST_REQUIRE_DATA();
  const OnlineSetup& s = setup();
  int matched = 0;
  for (const NamedGoal& g : s.online.goals) {
    Vector3 sum = Vector3::Zero();
    int count = 0;
    for (const auto& p : s.training.pairs) {
      const Vector3 palm = final_palm(s.model, p.active);
      if (s.scene.obstacles()[size_t(s.scene.nearest_obstacle(palm))].name == g.name) {
        sum += palm;
        count++;
      }
    }
    ASSERT_GT(count, 0) << g.name;
    EXPECT_LT((sum / count - g.position).norm(), 1e-12) << g.name;
    matched += count;
  }
  EXPECT_EQ(matched, int(s.training.pairs.size()));
  // Without a scene: clusters; one huge radius gives one goal at the mean of every final palm.
  std::vector<Recording> actives;
  Vector3 mean = Vector3::Zero();
  for (const auto& p : s.training.pairs) {
    actives.push_back(p.active);
    mean += final_palm(s.model, p.active) / double(s.training.pairs.size());
  }
  const auto one = candidate_goals(s.model, actives, nullptr, 100.0);
  ASSERT_EQ(one.size(), 1u);
  EXPECT_LT((one[0].position - mean).norm(), 1e-12);
  EXPECT_GT(candidate_goals(s.model, actives, nullptr, 0.05).size(), 1u);
}

TEST(OnlineModel, JsonRoundTripAndWeightsMember) {
  REACHCAST_REQUIRE_DATA();
  const OnlineSetup& s = setup();
  OnlineModel m = s.online;
  m.prior = Vector::LinSpaced(Index(m.goals.size()), 1.0, 2.0);
  m.prior /= m.prior.sum();
  FeatureWeights w = s.weights;
  store_online_model(m, &w);
  OnlineModel back;
  ASSERT_TRUE(online_model_from_weights(w, &back));
  ASSERT_EQ(back.goals.size(), m.goals.size());
  for (size_t g = 0; g < m.goals.size(); ++g) {
    EXPECT_EQ(back.goals[g].name, m.goals[g].name);
    EXPECT_EQ(back.goals[g].position, m.goals[g].position);
  }
  EXPECT_LT((back.prior - m.prior).norm(), 1e-15);
  EXPECT_EQ(back.beta, m.beta);
  EXPECT_EQ(back.duration.coefficients, m.duration.coefficients);
  EXPECT_THROW(OnlineModel::from_json("{\"goals\": []}", "x"), InputError);
  EXPECT_THROW(parse_goals("{\"goals\": [{\"name\": \"a\", \"position\": [1, 2]}]}", "g.json"),
               InputError);
}

TEST(DurationModel, FitsTheRemainingTimeAtLeastAsWellAsItsMean) {
  REACHCAST_REQUIRE_DATA();
  // A least-squares fit with an intercept is never worse than the constant mean on its own
  // samples: the training reaches every 0.1 s, the palm speed over the last 0.05 s.
  const OnlineSetup& s = setup();
  std::vector<std::array<double, 4>> samples;  // distance, speed, elapsed, remaining
  for (const auto& p : s.training.pairs) {
    const Recording& r = p.active;
    auto palm = [&](double t) {
      size_t k = 1;
      while (k + 1 < r.time.size() && r.time[k] < t) ++k;
      const double a = std::clamp((t - r.time[k - 1]) / (r.time[k] - r.time[k - 1]), 0.0, 1.0);
      return palm_point(s.model, Configuration((1 - a) * r.positions.col(Index(k - 1)) +
                                               a * r.positions.col(Index(k))));
    };
    const Vector3 goal = final_palm(s.model, r);
    for (double t = 0; t < r.duration() - 1e-9; t += 0.1) {
      const double t0 = std::max(0.0, t - 0.05);
      const double speed = t > t0 ? (palm(t) - palm(t0)).norm() / (t - t0) : 0.0;
      samples.push_back({(goal - palm(t)).norm(), speed, t, r.duration() - t});
    }
  }
  double mean = 0;
  for (const auto& x : samples) mean += x[3] / double(samples.size());
  double model_error = 0, mean_error = 0;
  const auto& c = s.online.duration.coefficients;
  for (const auto& x : samples) {
    model_error += std::pow(c[0] + c[1] * x[0] + c[2] * x[1] + c[3] * x[2] - x[3], 2);
    mean_error += std::pow(mean - x[3], 2);
  }
  EXPECT_LE(model_error, mean_error * (1 + 1e-9));
  EXPECT_LT(model_error, 0.9 * mean_error);  // distance, speed and time explain some of it
}

TEST(OnlinePredictor, EmptyPrefixGivesThePriorExactly) {
  REACHCAST_REQUIRE_DATA();
  const OnlineSetup& s = setup();
  OnlineModel m = s.online;
  m.prior = Vector::LinSpaced(Index(m.goals.size()), 1.0, 3.0);
  m.prior /= m.prior.sum();
  OnlinePredictor p(s.model, s.weights, &s.scene, m, s.training.limits, s.options());
  const OnlineUpdate none = p.update();
  EXPECT_EQ(none.status, "no_frames");
  p.observe(0.0, s.test.active.positions.col(0), nullptr);
  ASSERT_TRUE(p.update_due());
  const OnlineUpdate u = p.update();
  EXPECT_EQ(u.status, "ok");
  for (size_t g = 0; g < u.goals.size(); ++g) {
    EXPECT_EQ(u.goals[g].probability, m.prior[Index(g)]) << g;
  }
  EXPECT_FALSE(p.update_due());
}

TEST(OnlinePredictor, FinishedReachMakesItsGoalTheMostLikely) {
  REACHCAST_REQUIRE_DATA();
  const OnlineSetup& s = setup();
  OnlinePredictor p(s.model, s.weights, &s.scene, s.online, s.training.limits, s.options());
  const std::vector<OnlineUpdate> updates = replay_recording(&p, s.test.active, &s.test.partner);
  const int truth = nearest_goal(s.online.goals, final_palm(s.model, s.test.active));
  ASSERT_FALSE(updates.empty());
  const OnlineUpdate& last = updates.back();
  EXPECT_EQ(last.most_likely, truth) << last.brief_report();
  EXPECT_GT(last.goals[size_t(truth)].probability, 0.5);
  double previous_time = -1;
  for (const auto& u : updates) {
    double sum = 0;
    for (const auto& g : u.goals) {
      ASSERT_TRUE(std::isfinite(g.probability));
      sum += g.probability;
    }
    EXPECT_NEAR(sum, 1.0, 1e-12);
    EXPECT_GE(u.time - previous_time, s.options().update_period - 0.02);
    previous_time = u.time;
    EXPECT_GT(u.latency_seconds, 0.0);
    const GoalForecast& best = u.goals[size_t(u.most_likely)];
    ASSERT_TRUE(best.reported);
    EXPECT_EQ(best.remainder.num_waypoints(), s.options().num_waypoints);
    EXPECT_EQ(best.palm.cols(), best.remainder.num_waypoints());
    // The remainder starts at the last observed frame.
    EXPECT_GT(best.arrival_time, u.time);
  }
}

TEST(OnlinePredictor, DeterministicForASeedWhateverTheThreadCount) {
  REACHCAST_REQUIRE_DATA();
  const OnlineSetup& s = setup();
  Recording shorter = s.test.active;
  const Index frames = std::min<Index>(shorter.num_frames(), 45);
  shorter.positions = shorter.positions.leftCols(frames).eval();  // no aliasing
  shorter.time.resize(size_t(frames));
  for (const int start_iterations : {0, 3}) {
    OnlineOptions o1 = s.options(1), o2 = s.options(2);
    o1.start_iterations = o2.start_iterations = start_iterations;
    OnlinePredictor one(s.model, s.weights, &s.scene, s.online, s.training.limits, o1);
    OnlinePredictor two(s.model, s.weights, &s.scene, s.online, s.training.limits, o2);
    const auto a = replay_recording(&one, shorter, nullptr);
    const auto b = replay_recording(&two, shorter, nullptr);
    ASSERT_EQ(a.size(), b.size());
    for (size_t k = 0; k < a.size(); ++k) {
      for (size_t g = 0; g < a[k].goals.size(); ++g) {
        EXPECT_EQ(a[k].goals[g].probability, b[k].goals[g].probability) << start_iterations;
        EXPECT_EQ(a[k].goals[g].remainder.positions, b[k].goals[g].remainder.positions);
      }
    }
  }
}

// Spread start plans: the first update runs start_iterations of them, exactly as a first plan of
// that many iterations; later updates go on refining them, so their posteriors differ.
TEST(OnlinePredictor, SpreadStartPlansBeginAsAShorterFirstPlan) {
  REACHCAST_REQUIRE_DATA();
  const OnlineSetup& s = setup();
  OnlineOptions spread = s.options(), shorter = s.options(), whole = s.options();
  spread.start_iterations = 3;
  shorter.first_iterations = 3;
  OnlinePredictor a(s.model, s.weights, &s.scene, s.online, s.training.limits, spread);
  OnlinePredictor b(s.model, s.weights, &s.scene, s.online, s.training.limits, shorter);
  OnlinePredictor c(s.model, s.weights, &s.scene, s.online, s.training.limits, whole);
  const auto ua = replay_recording(&a, s.test.active, &s.test.partner);
  const auto ub = replay_recording(&b, s.test.active, &s.test.partner);
  const auto uc = replay_recording(&c, s.test.active, &s.test.partner);
  ASSERT_GT(ua.size(), 4u);
  for (size_t g = 0; g < ua[0].goals.size(); ++g) {
    EXPECT_EQ(ua[0].goals[g].remainder.positions, ub[0].goals[g].remainder.positions) << g;
    EXPECT_EQ(ua[0].goals[g].probability, ub[0].goals[g].probability);
  }
  bool differs_from_shorter = false, differs_from_whole = false;
  for (size_t k = 1; k < ua.size(); ++k) {
    double sum = 0;
    for (size_t g = 0; g < ua[k].goals.size(); ++g) {
      sum += ua[k].goals[g].probability;
      differs_from_shorter |= ua[k].goals[g].delta != ub[k].goals[g].delta;
      differs_from_whole |= ua[k].goals[g].delta != uc[k].goals[g].delta;
    }
    EXPECT_NEAR(sum, 1.0, 1e-12);
  }
  EXPECT_TRUE(differs_from_shorter);  // the start plans went on after the first update
  EXPECT_TRUE(differs_from_whole);
}

TEST(Stream, MalformedLineGivesAnErrorObjectAndLaterLinesStillUpdate) {
  REACHCAST_REQUIRE_DATA();
  const OnlineSetup& s = setup();
  std::ifstream in(s.test.active.path);
  std::vector<std::string> lines;
  std::string line;
  while (std::getline(in, line)) lines.push_back(line);
  ASSERT_GT(lines.size(), 60u);
  const size_t bad = lines.size() / 2;  // 0-based; the stream's line bad + 1
  {
    // Field 8 (1-based) becomes text.
    std::vector<std::string> cells;
    std::stringstream ss(lines[bad]);
    std::string c;
    while (std::getline(ss, c, ',')) cells.push_back(c);
    cells[7] = "oops";
    std::string joined;
    for (size_t i = 0; i < cells.size(); ++i) joined += (i ? "," : "") + cells[i];
    lines[bad] = joined;
  }
  lines.insert(lines.begin() + long(bad) + 10, "1,2,3");  // a line of the wrong width
  std::string text;
  for (const auto& l : lines) text += l + "\n";
  std::istringstream input(text);
  std::ostringstream output;
  OnlinePredictor p(s.model, s.weights, &s.scene, s.online, s.training.limits, s.options());
  const StreamSummary summary = run_stream(input, output, &p);
  EXPECT_EQ(summary.errors, 2);
  std::istringstream out(output.str());
  int errors = 0, updates_after = 0, updates = 0;
  while (std::getline(out, line)) {
    const nlohmann::json j = nlohmann::json::parse(line);
    if (j.contains("error")) {
      if (errors == 0) {
        EXPECT_EQ(j["line"], int(bad) + 1);
        EXPECT_EQ(j["field"], 8);
      } else {
        EXPECT_EQ(j["line"], int(bad) + 11);
        EXPECT_EQ(j["field"], 0);
      }
      errors++;
      continue;
    }
    updates++;
    updates_after += errors > 0;
    for (const char* key :
         {"time", "frames", "goals", "most_likely", "remainder", "status", "latency_ms"}) {
      EXPECT_TRUE(j.contains(key)) << key;
    }
    ASSERT_EQ(j["goals"].size(), s.online.goals.size());
    for (const auto& g : j["goals"]) {
      for (const char* key : {"name", "position", "probability", "arrival_time"}) {
        EXPECT_TRUE(g.contains(key)) << key;
      }
    }
    const auto& r = j["remainder"];
    ASSERT_TRUE(r.is_object());
    EXPECT_EQ(r["goal"], j["most_likely"]);
    EXPECT_EQ(r["times"].size(), r["palm"].size());
    EXPECT_EQ(r["configurations"].size(), r["palm"].size());
    EXPECT_EQ(r["configurations"][0].size(), size_t(kNumDof));
    EXPECT_GE(j["latency_ms"].get<double>(), 0.0);
  }
  EXPECT_EQ(errors, 2);
  EXPECT_EQ(updates, summary.updates);
  // One update per 0.1 s of recording time, and they go on after the malformed lines.
  EXPECT_NEAR(updates, std::floor(s.test.active.duration() / 0.1) + 1, 1.0);
  EXPECT_GT(updates_after, 3);
}

}  // namespace
}  // namespace reachcast
