// Every registered predictor through the same checks: it starts at the request's start, is on the
// request's grid, reaches the goal or says it did not, stays within the limits, and gives the same
// prediction for the same seed. A deliberately broken predictor shows the checks can fail.
#include <atomic>
#include <filesystem>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "reachcast/pipeline.hpp"
#include "reachcast/prediction/registry.hpp"
#include "support/data.hpp"

namespace reachcast {
namespace {

constexpr double kGoalTolerance = 0.01;  // m: the usable-prediction tolerance of the planners
constexpr double kLimitSlack = 1e-6;     // rad or m: rounding of the projections

/// What a predictor does wrong on `request` (empty: it keeps the contract).
std::vector<std::string> contract_violations(const Predictor& predictor,
                                             const HumanModel& model,
                                             PredictionRequest request) {
  std::vector<std::string> out;
  auto fail = [&](const std::string& what) { out.push_back(predictor.name() + ": " + what); };
  request.seed = 11;
  const Prediction a = predictor.predict(request);
  const Prediction b = predictor.predict(request);
  const Trajectory& t = a.trajectory;
  if (t.positions.rows() != kNumDof || t.num_waypoints() != request.num_waypoints) {
    fail("not on the request's grid (" + std::to_string(t.num_waypoints()) + " waypoints)");
    return out;
  }
  if (std::abs(t.dt - request.dt()) > 1e-12) fail("time step is not duration / (N - 1)");
  if (!t.positions.allFinite()) fail("non-finite waypoint");
  if (t.positions.col(0) != request.start) fail("does not start at the request's start");
  const double error = final_goal_error(model, t, request.goal);
  if (std::abs(error - a.goal_error) > 1e-9) fail("goal_error is not the final palm's distance");
  if (!predictor.infers_goal() && a.usable() && error > kGoalTolerance) {
    fail("status ok but the goal is missed");
  }
  if (a.status.empty()) fail("empty status");
  for (Index i = 0; i < t.num_waypoints(); ++i) {
    if (!request.limits.contains(t.positions.col(i), kLimitSlack)) {
      fail("waypoint " + std::to_string(i) + " outside the limits");
      break;
    }
  }
  if (a.trajectory.positions != b.trajectory.positions || a.status != b.status) {
    fail("not deterministic for a seed");
  }
  if (!predictor.stochastic()) {
    request.seed = 12;
    if (predictor.predict(request).trajectory.positions != t.positions) {
      fail("deterministic predictor depends on the seed");
    }
  }
  return out;
}

struct ContractSetup {
  HumanModel model = HumanModel::load_default();
  Scene scene = Scene::load((testing::shared_data() / "tro2016" / "scene.json").string());
  TrainingData training;
  RecordedReach reach;
  PredictorContext context;

  ContractSetup() {
    const auto dir = testing::tro_training();
    TrainingData all =
        load_training((dir / "human_one").string(), (dir / "human_two").string(), "", model);
    // Twelve training pairs, and a thirteenth as the reach to predict.
    training.pairs.assign(all.pairs.begin(), all.pairs.begin() + 12);
    training.limits = all.limits;
    const LoadedPair& test = all.pairs[12];
    reach = recorded_reach(model, test.active, &test.partner, &scene, training.limits);
    // The first half of the motion observed, for the methods that classify from a prefix.
    reach.request.observed = to_motion(test.active);
    reach.request.observed_partner = to_motion(test.partner);
    context.model = &model;
    context.training = &training.pairs;
    context.scene = &scene;
    context.stomp.max_iterations = 10;
    context.replan.replan_iterations = 3;
    // Any finite weights make a valid learned cost; the contract does not judge their quality.
    const FeatureSet set;
    Vector w = Vector::Constant(set.size(), 1e-3);
    context.weights_single =
        std::make_shared<const FeatureWeights>(FeatureWeights::from_vector(set, w));
    context.weights_replan = context.weights_single;
  }
};

const ContractSetup& setup() {
  static const ContractSetup s;
  return s;
}

/// A concrete method name of an entry ("gmm-gmr-P" -> "gmm-gmr-30").
std::string concrete(const PredictorEntry& e) {
  if (e.name.size() > 2 && e.name.substr(e.name.size() - 2) == "-P") {
    return e.name.substr(0, e.name.size() - 1) + "30";
  }
  return e.name;
}

TEST(PredictorContract, EveryRegisteredPredictorKeepsIt) {
  REACHCAST_REQUIRE_DATA();
  const ContractSetup& s = setup();
  int checked = 0;
  for (const PredictorEntry& entry : predictors().entries()) {
    const std::string method = concrete(entry);
    ASSERT_EQ(&predictors().find(method), &entry) << method;
    for (bool replan : {false, true}) {
      if (replan && !entry.can_replan) continue;
      std::string why;
      const auto predictor = entry.make(method, replan, s.context, &why);
      ASSERT_NE(predictor, nullptr) << method << ": " << why;
      EXPECT_EQ(predictor->name(), method);
      EXPECT_EQ(predictor->replans(), replan) << method;
      PredictionRequest request = s.reach.request;
      if (predictor->observed_fraction() > 0) {
        // The whole-motion protocols grant the first observed_fraction of the recording.
        // eval(): a matrix assigned its own block must not be resized before it is read.
        const Index kept = std::max<Index>(2, Index(request.observed.num_frames() * 0.3));
        request.observed.positions = request.observed.positions.leftCols(kept).eval();
        request.observed.times = request.observed.times.head(kept).eval();
        request.observed_partner.positions =
            request.observed_partner.positions.leftCols(kept).eval();
        request.observed_partner.times = request.observed.times;
      }
      for (const auto& v : contract_violations(*predictor, s.model, request)) ADD_FAILURE() << v;
      ++checked;
    }
  }
  EXPECT_GE(checked, int(predictors().entries().size()));
}

/// A predictor that breaks the contract: it ignores the start and draws its own randomness.
class BrokenPredictor : public Predictor {
 public:
  const std::string& name() const override { return name_; }
  bool stochastic() const override { return false; }
  bool replans() const override { return false; }
  Prediction predict(const PredictionRequest& request) const override {
    Prediction p;
    p.trajectory.dt = request.dt();
    p.trajectory.positions = Matrix::Zero(kNumDof, request.num_waypoints);
    p.trajectory.positions.array() += double(calls_++);
    p.goal_error = final_goal_error(model_, p.trajectory, request.goal);
    return p;  // status "ok"
  }

 private:
  HumanModel model_ = HumanModel::load_default();
  std::string name_ = "broken";
  mutable std::atomic<int> calls_{0};
};

TEST(PredictorContract, ABrokenPredictorIsCaught) {
  REACHCAST_REQUIRE_DATA();
  const ContractSetup& s = setup();
  const std::vector<std::string> v =
      contract_violations(BrokenPredictor(), s.model, s.reach.request);
  auto has = [&](const std::string& what) {
    for (const auto& x : v) {
      if (x.find(what) != std::string::npos) return true;
    }
    return false;
  };
  EXPECT_TRUE(has("does not start at the request's start"));
  EXPECT_TRUE(has("status ok but the goal is missed"));
  EXPECT_TRUE(has("not deterministic for a seed"));
}

TEST(PredictorRegistry, NamesResolveAndBadNamesAreRefused) {
  for (const auto& m : default_methods()) EXPECT_NO_THROW(predictors().find(m)) << m;
  EXPECT_EQ(predictors().find("gmm-gmr-joint-10").name, "gmm-gmr-joint-P");
  EXPECT_EQ(predictors().find("gmm-gmr-10").name, "gmm-gmr-P");
  for (const char* bad : {"gmm-gmr-0", "gmm-gmr-101", "gmm-gmr-x", "ioc2", "gmm-gmr-joint-", ""}) {
    EXPECT_THROW(predictors().find(bad), OptionError) << bad;
  }
  PredictorRegistry r;
  r.add(ioc_entry());
  EXPECT_THROW(r.add(ioc_entry()), std::invalid_argument);
}

}  // namespace
}  // namespace reachcast
