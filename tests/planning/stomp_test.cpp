#include "reachcast/planning/stomp.hpp"

#include <algorithm>
#include <cmath>

#include <gtest/gtest.h>

#include "planning/planning_data.hpp"
#include "reachcast/baselines/min_jerk.hpp"
#include "reachcast/core/error.hpp"
#include "reachcast/core/parallel.hpp"
#include "reachcast/planning/feature_cost.hpp"
#include "reachcast/scene/scene.hpp"
#include "support/tolerance.hpp"

namespace reachcast {
namespace {

using testing::load_reach;
using testing::palm;
using testing::training_limits;

JointLimits box_limits(double half_width) {
  JointLimits limits;
  limits.lower.setConstant(-half_width);
  limits.upper.setConstant(half_width);
  limits.bounded.fill(true);
  return limits;
}

// A cost that says every configuration collides.
class AlwaysColliding : public QuadraticCost {
 public:
  AlwaysColliding() : QuadraticCost(Matrix(), 0.0, 1.0) {}
  bool in_collision(const Configuration&, CostWorkspace*) const override { return true; }
};

class StompRealReach : public ::testing::Test {
 protected:
  void SetUp() override {
    REACHCAST_REQUIRE_DATA();
    // A reach whose goal IK attains with the pelvis held (see ik_test).
    reach_ = load_reach(model_, testing::human_one_files().at(4));
    problem_.start = reach_.start;
    problem_.goal = reach_.goal;
    problem_.duration = reach_.duration;
    problem_.limits = &limits_;
    options_.max_iterations = 15;
    problem_.seed = 42;
    // Cheap cost: stay near the recorded motion (resampled to the waypoints), plus accelerations.
    Matrix target(kNumDof, 100);
    const Index frames = reach_.motion.cols();
    for (int i = 0; i < 100; ++i) {
      const double f = double(i) * double(frames - 1) / 99.0;
      const Index f0 = std::min<Index>(Index(f), frames - 2);
      const double s = f - double(f0);
      target.col(i) = (1 - s) * reach_.motion.col(f0) + s * reach_.motion.col(f0 + 1);
    }
    cost_ = std::make_unique<QuadraticCost>(target, 1.0, 1.0);
  }

  HumanModel model_ = HumanModel::load_default();
  const JointLimits& limits_ = testing::training_limits_if_present(model_);
  testing::Reach reach_;
  StompProblem problem_;
  StompOptions options_;
  std::unique_ptr<QuadraticCost> cost_;
};

// Classic STOMP (both ends held) on Σ‖ξ_i − ξ*_i‖² with ξ* the straight line between the ends:
// the optimum is recovered, from a bent warm start, to within STOMP's stochastic noise floor.
// (On a pure squared-acceleration cost the original's metric cannot change the bent start's end
// velocities; see PlanarMinimumAccelerationPathIsRecoveredFromABentStart.)
TEST(Stomp, FixedEndQuadraticCostRecoversTheKnownOptimum) {
  const HumanModel model = HumanModel::load_default();
  const JointLimits limits = box_limits(2.0);
  StompOptions options;
  options.end = EndCondition::fixed;
  options.num_waypoints = 40;
  options.max_iterations = 100;
  options.convergence_tolerance = 0;
  const GoalSetStomp stomp(model, options);

  const Configuration a = Configuration::Constant(-0.3), b = Configuration::Constant(0.4);
  const Trajectory line = straight_line(a, b, 40, 1.0);
  Trajectory bent = line;
  constexpr double kBend = 0.1;
  for (int i = 1; i < 39; ++i) bent.positions.col(i).array() += kBend * std::sin(M_PI * i / 39.0);
  StompProblem problem;
  problem.start = a;
  problem.goal = palm(model, b);
  problem.duration = 1.0;
  problem.limits = &limits;
  problem.initial = &bent;
  problem.seed = 3;
  const QuadraticCost cost(line.positions, 1.0, 0.0);
  const StompResult r = stomp.plan(problem, cost);
  ASSERT_TRUE(r.usable()) << r.brief_report();
  constexpr double kTol = 0.5 * kBend;
  EXPECT_LT((r.trajectory.positions - line.positions).cwiseAbs().maxCoeff(), kTol)
      << r.brief_report();
  EXPECT_LT(r.cost, 0.25 * r.cost_history.front());
  EXPECT_EQ(r.trajectory.positions.col(0), bent.positions.col(0));
  EXPECT_EQ(r.trajectory.positions.col(39), bent.positions.col(39));  // the end is held
}

// With no obstacle and no partner, the minimum-acceleration path between held ends is the
// straight line (cost 0), and STOMP recovers it from a sine-bent start on a planar 2-DoF problem.
// It needs HeldEnd::free_velocity: the original's metric keeps the seed's end velocities, and
// stalls at the parabola with the sine's end slopes (~80 % of the bend, ~80 % of the cost).
TEST(Stomp, PlanarMinimumAccelerationPathIsRecoveredFromABentStart) {
  const HumanModel model = HumanModel::load_default();
  const JointLimits limits = box_limits(2.0);
  constexpr int kN = 100;
  StompOptions options;
  options.end = EndCondition::fixed;
  options.num_waypoints = kN;
  options.convergence_tolerance = 0;
  options.planned = DofMask{};
  options.planned[dof::kShoulderX] = true;
  options.planned[dof::kElbowZ] = true;
  options.held_end = HeldEnd::free_velocity;
  // STOMP's result wanders within a noise floor that scales with σ: each rollout adds its own
  // acceleration energy σ² tr(AΣ), at the default noise ~35 times the seed's cost, so the default
  // σ ends near 1 % of the cost and 10 % of the bend. A 30 times smaller σ still crosses the bend
  // in the 200 iterations and puts the floor well inside the tolerances below.
  options.noise_stddev = 5e-5;
  const GoalSetStomp stomp(model, options);

  Configuration a = Configuration::Zero(), b = Configuration::Zero();
  a[dof::kShoulderX] = -0.3, a[dof::kElbowZ] = 0.2;
  b[dof::kShoulderX] = 0.4, b[dof::kElbowZ] = 0.9;
  const Trajectory line = straight_line(a, b, kN, 1.0);
  Trajectory bent = line;
  constexpr double kBend = 0.2;
  for (int i = 1; i + 1 < kN; ++i) {
    const double s = kBend * std::sin(M_PI * i / double(kN - 1));
    bent.positions(dof::kShoulderX, i) += s;
    bent.positions(dof::kElbowZ, i) -= s;
  }
  StompProblem problem;
  problem.start = a;
  problem.goal = palm(model, b);
  problem.duration = 1.0;
  problem.limits = &limits;
  problem.initial = &bent;
  problem.seed = 3;
  const QuadraticCost cost(Matrix(), 0.0, 1.0);  // Σ‖ξ_{i+1} − 2ξ_i + ξ_{i−1}‖²
  const StompResult r = stomp.plan(problem, cost);
  ASSERT_TRUE(r.usable()) << r.brief_report();
  // Recovered: within 5 % of the bend of the line everywhere, and below 1 % of the seed's cost
  // (the stalled original keeps ~80 % of both). The parabola the original stalls at, and the kink
  // next to the ends a five-point stencil reaching past a held end leaves, both fail these.
  EXPECT_LT((r.trajectory.positions - line.positions).cwiseAbs().maxCoeff(), 0.05 * kBend)
      << r.brief_report();
  EXPECT_LT(r.cost, 0.01 * r.cost_history.front()) << r.brief_report();
  EXPECT_EQ(r.trajectory.positions.col(0), line.positions.col(0));
  EXPECT_EQ(r.trajectory.positions.col(kN - 1), line.positions.col(kN - 1));  // ends held
  for (int d = 0; d < kNumDof; ++d) {  // only the planned DoFs move
    if (!options.planned[d]) {
      EXPECT_EQ(r.trajectory.positions.row(d), line.positions.row(d)) << "DoF " << d;
    }
  }
}

TEST_F(StompRealReach, ReachesTheGoalWithinLimitsAndReturnsItsBestIterate) {
  const GoalSetStomp stomp(model_, options_);
  const StompResult r = stomp.plan(problem_, *cost_);
  ASSERT_TRUE(r.usable()) << r.brief_report();
  EXPECT_EQ(r.seed, 42u);
  EXPECT_LE(r.goal_error, 0.01);
  EXPECT_LE((palm(model_, r.trajectory.positions.col(99)) - reach_.goal).norm(), 0.01);
  EXPECT_EQ(r.trajectory.positions.col(0), reach_.start);
  EXPECT_NEAR(r.trajectory.duration(), reach_.duration, testing::kRoundoff);
  for (int i = 0; i < r.trajectory.num_waypoints(); ++i) {
    EXPECT_TRUE(limits_.contains(r.trajectory.positions.col(i))) << "waypoint " << i;
  }
  // The returned plan is the best iterate: its cost is the last best cost and one of the iterates'
  // costs, and the best never increases.
  ASSERT_EQ(int(r.best_cost_history.size()), r.iterations + 1);
  ASSERT_EQ(r.cost_history.size(), r.best_cost_history.size());
  EXPECT_EQ(r.best_cost_history.back(), r.cost);
  EXPECT_NE(std::find(r.cost_history.begin(), r.cost_history.end(), r.cost), r.cost_history.end());
  for (size_t i = 1; i < r.best_cost_history.size(); ++i) {
    EXPECT_LE(r.best_cost_history[i], r.best_cost_history[i - 1]);
  }
  auto ws = cost_->make_workspace(100);
  Vector per(100);
  EXPECT_DOUBLE_EQ(cost_->evaluate(r.trajectory, ws.get(), per), r.cost);
  EXPECT_LT(r.cost, r.cost_history.front());  // improves on the seed
}

// With a free end at rest the noise, the updates and the goal-set projection all reach the free end
// with zero slope, and the seed ends at rest: the plan arrives at the goal and stops there (its
// last step is a small fraction of its largest), while the original's free end keeps a slope.
TEST_F(StompRealReach, FreeEndAtRestStopsAtTheGoal) {
  auto last_step_ratio = [](const Trajectory& t) {
    const Matrix steps = t.positions.rightCols(99) - t.positions.leftCols(99);
    return steps.col(98).norm() / steps.colwise().norm().maxCoeff();
  };
  options_.end = EndCondition::free_at_rest;
  const StompResult rest = GoalSetStomp(model_, options_).plan(problem_, *cost_);
  ASSERT_TRUE(rest.usable()) << rest.brief_report();
  EXPECT_LE(rest.goal_error, 0.01);
  for (int i = 0; i < 100; ++i)
    EXPECT_TRUE(limits_.contains(rest.trajectory.positions.col(i))) << i;
  EXPECT_LT(last_step_ratio(rest.trajectory), 0.05) << rest.brief_report();
  options_.end = EndCondition::free;
  const StompResult original = GoalSetStomp(model_, options_).plan(problem_, *cost_);
  ASSERT_TRUE(original.usable()) << original.brief_report();
  EXPECT_GT(last_step_ratio(original.trajectory), last_step_ratio(rest.trajectory));
}

TEST_F(StompRealReach, BitIdenticalForAnyThreadCount) {
  options_.max_iterations = 8;
  options_.num_threads = 1;
  const StompResult one = GoalSetStomp(model_, options_).plan(problem_, *cost_);
  options_.num_threads = 2;
  const StompResult two = GoalSetStomp(model_, options_).plan(problem_, *cost_);
  options_.num_threads = 3;
  const StompResult three = GoalSetStomp(model_, options_).plan(problem_, *cost_);
  EXPECT_TRUE(one.trajectory.positions == two.trajectory.positions);
  EXPECT_TRUE(one.trajectory.positions == three.trajectory.positions);
  EXPECT_EQ(one.cost_history, two.cost_history);
  EXPECT_EQ(one.cost_history, three.cost_history);
  // A different seed explores differently.
  problem_.seed = 43;
  const StompResult other = GoalSetStomp(model_, options_).plan(problem_, *cost_);
  EXPECT_NE(one.cost_history, other.cost_history);
}

TEST_F(StompRealReach, WarmStartKeepsTheStartAndReplansFromTheGivenTrajectory) {
  const GoalSetStomp stomp(model_, options_);
  const StompResult first = stomp.plan(problem_, *cost_);
  ASSERT_TRUE(first.usable());
  Trajectory warm = first.trajectory;
  problem_.initial = &warm;
  problem_.history = Matrix::Zero(kNumDof, 7);
  options_.max_iterations = 3;
  const StompResult again = GoalSetStomp(model_, options_).plan(problem_, *cost_);
  ASSERT_TRUE(again.usable()) << again.brief_report();
  // Seeded with the previous plan, the seed cost is that plan's cost.
  EXPECT_DOUBLE_EQ(again.cost_history.front(), first.cost);
  EXPECT_LE(again.cost, first.cost);
}

TEST_F(StompRealReach, ShortRunWithRealFeatures) {
  REACHCAST_REQUIRE_DATA();
  const Scene scene = Scene::load((testing::shared_data() / "tro2016" / "scene.json").string());
  const auto partner_files = testing::csv_files(testing::tro_training() / "human_two");
  const Matrix partner = testing::load_reach(model_, partner_files.at(4)).motion;
  FeatureContext context;
  context.model = &model_;
  context.scene = &scene;
  context.partner = human_partner_state(model_, partner.col(0));
  context.goal_obstacle = scene.nearest_obstacle(reach_.goal);
  const FeatureSet features;
  const FeatureCost cost(features, context, Vector::Ones(features.size()));
  options_.max_iterations = 10;
  const StompResult r = GoalSetStomp(model_, options_).plan(problem_, cost);
  ASSERT_TRUE(r.usable()) << r.brief_report();
  EXPECT_LE(r.goal_error, 0.01);
  for (int i = 0; i < r.trajectory.num_waypoints(); ++i) {
    EXPECT_TRUE(limits_.contains(r.trajectory.positions.col(i))) << "waypoint " << i;
  }
  for (size_t i = 1; i < r.best_cost_history.size(); ++i) {
    EXPECT_LE(r.best_cost_history[i], r.best_cost_history[i - 1]);
  }
}

TEST_F(StompRealReach, StatusesForInvalidStartAndCollidingStart) {
  const GoalSetStomp stomp(model_, options_);
  StompProblem outside = problem_;
  int dof = dof::kElbowX;
  outside.start[dof] = limits_.upper[dof] + 0.1;
  const StompResult r = stomp.plan(outside, *cost_);
  EXPECT_EQ(r.status, StompStatus::invalid_start);
  EXPECT_FALSE(r.usable());
  EXPECT_EQ(r.trajectory.num_waypoints(), 100);

  options_.check_start_collision = true;
  const StompResult c = GoalSetStomp(model_, options_).plan(problem_, AlwaysColliding());
  EXPECT_EQ(c.status, StompStatus::start_in_collision);
  EXPECT_NE(c.brief_report().find("start_in_collision"), std::string::npos);
}

TEST_F(StompRealReach, InvalidInputThrows) {
  const GoalSetStomp stomp(model_, options_);
  StompProblem p = problem_;
  p.duration = 0;
  EXPECT_THROW(stomp.plan(p, *cost_), InputError);
  p = problem_;
  p.start[4] = std::nan("");
  EXPECT_THROW(stomp.plan(p, *cost_), InputError);
  p = problem_;
  p.goal += Vector3(3, 0, 0);  // far out of reach
  EXPECT_THROW(stomp.plan(p, *cost_), InputError);
  p = problem_;
  p.limits = nullptr;
  EXPECT_THROW(stomp.plan(p, *cost_), InputError);
  p = problem_;
  Trajectory short_warm = straight_line(problem_.start, problem_.start, 50, 1.0);
  p.initial = &short_warm;
  EXPECT_THROW(stomp.plan(p, *cost_), InputError);
}

// Palm jerk of a palm path (3 × N) at time step dt, at rest before and after it: the compact third
// differences of the feature `smoothness/palm_jerk`, written out independently.
double palm_path_jerk(const Matrix& path, double dt) {
  const Index n = path.cols();
  auto at = [&](Index i) -> Vector3 { return path.col(std::clamp<Index>(i, 0, n - 1)); };
  double sum = 0;
  for (Index i = -1; i < n; ++i) {
    sum += (at(i + 2) - 3 * at(i + 1) + 3 * at(i) - at(i - 1)).squaredNorm();
  }
  return sum / std::pow(dt, 5);
}

// Minimiser of palm_path_jerk over the paths from `from` to `to`: the cost is a sum over the three
// coordinates of one quadratic in the interior values, so the minimiser is the straight path with
// the timing s (s₀ = 0, s_{N−1} = 1) that minimises the compact third differences of s: a linear
// least squares problem, solved here densely. (The sampled quintic is the continuous minimiser; on
// 100 waypoints the discrete one is lower.)
Matrix minimum_palm_jerk_path(const Vector3& from, const Vector3& to, Index n) {
  const Index rows = n + 1, vars = n - 2;
  Matrix a = Matrix::Zero(rows, vars);
  Vector rhs = Vector::Zero(rows);
  const double taps[4] = {-1, 3, -3, 1};  // s(i−1), s(i), s(i+1), s(i+2)
  for (Index r = 0; r < rows; ++r) {
    for (int t = 0; t < 4; ++t) {
      const Index j = std::clamp<Index>(r - 2 + t, 0, n - 1);
      if (j == 0) continue;  // s₀ = 0
      if (j == n - 1)
        rhs[r] -= taps[t];  // s_{N−1} = 1
      else
        a(r, j - 1) += taps[t];
    }
  }
  const Vector interior = a.colPivHouseholderQr().solve(rhs);
  Matrix path(3, n);
  for (Index i = 0; i < n; ++i) {
    const double s = i == 0 ? 0.0 : i == n - 1 ? 1.0 : interior[i - 1];
    path.col(i) = from + s * (to - from);
  }
  return path;
}

// The optimiser check of the accuracy work: with a pure palm-jerk cost and matched conditions
// (the recorded start, goal and duration; start and end at rest), the cost's minimiser is a
// straight palm path with minimum-jerk timing, near the quintic the min-jerk baseline tracks.
// Certified here:
//  - the plan costs no less than that minimiser for its own end points (a lower bound), and the
//    seed costs more than it (there is something to descend);
//  - STOMP, from a configuration-space line whose palm path bows, moves the palm toward the
//    minimiser: nearer to it than the recorded palm is (time-aligned mean distance).
// How near it gets is the measurement of docs/results.md ("The optimiser check"): not near zero.
// Noise of the jerk metric at a tenth of the default σ; with STOMP's acceleration-metric noise the
// three plans keep their seeds.
TEST_F(StompRealReach, PurePalmJerkCostMovesThePalmTowardTheMinimumJerkPath) {
  FeatureSetOptions smoothness;
  smoothness.groups = {"smoothness"};
  const FeatureSet features(smoothness);
  Vector weights = Vector::Zero(features.size());
  weights[features.index("smoothness/palm_jerk")] = 1.0;
  FeatureContext context;
  context.model = &model_;
  const FeatureCost cost(features, context, weights);
  options_ = StompOptions{};
  options_.end = EndCondition::free_at_rest;
  options_.noise_order = SmoothnessOrder::jerk;
  options_.noise_stddev = 1.5e-4;
  options_.convergence_tolerance = 0;
  const GoalSetStomp stomp(model_, options_);
  const auto files = testing::human_one_files();
  for (const int f : {4, 11, 27}) {
    const testing::Reach reach = load_reach(model_, files.at(std::size_t(f)));
    problem_.start = reach.start;
    problem_.goal = reach.goal;
    problem_.duration = reach.duration;
    const StompResult r = stomp.plan(problem_, cost);
    ASSERT_TRUE(r.usable()) << r.brief_report();
    const Index n = r.trajectory.num_waypoints();
    Matrix planned(3, n), recorded(3, n);
    const Index frames = reach.motion.cols();
    for (Index i = 0; i < n; ++i) {
      planned.col(i) = palm(model_, r.trajectory.positions.col(i));
      const Index frame = std::lround(double(i) * double(frames - 1) / double(n - 1));
      recorded.col(i) = palm(model_, reach.motion.col(frame));
    }
    const double dt = r.trajectory.dt;
    const Matrix bound = minimum_palm_jerk_path(planned.col(0), planned.col(n - 1), n);
    const Matrix optimum = minimum_palm_jerk_path(planned.col(0), reach.goal, n);
    const Matrix quintic = min_jerk_palm_path(planned.col(0), reach.goal, int(n));
    EXPECT_LT(palm_path_jerk(optimum, dt), palm_path_jerk(quintic, dt)) << f;
    EXPECT_NEAR(palm_path_jerk(planned, dt), r.cost, 1e-9 * r.cost) << f;
    EXPECT_LE(palm_path_jerk(bound, dt), r.cost) << "reach " << f << ": " << r.brief_report();
    EXPECT_LT(palm_path_jerk(optimum, dt), r.cost_history.front()) << "reach " << f;
    const double planned_distance = (planned - optimum).colwise().norm().mean();
    const double recorded_distance = (recorded - optimum).colwise().norm().mean();
    EXPECT_LT(planned_distance, recorded_distance) << "reach " << f << ": " << r.brief_report();
  }
}

TEST(StompOptions, ValidateNamesFieldAndConstraint) {
  StompOptions options;
  options.num_rollouts = 0;
  try {
    options.validate();
    FAIL() << "expected OptionError";
  } catch (const OptionError& e) {
    EXPECT_STREQ(e.what(), "stomp.num_rollouts = 0: expected num_rollouts > 0");
  }
  options = StompOptions{};
  options.num_reused_rollouts = 20;
  EXPECT_THROW(options.validate(), OptionError);
  options = StompOptions{};
  options.num_threads = -5;
  EXPECT_THROW(options.validate(), OptionError);
  options.num_threads = kMaxThreads + 1;
  EXPECT_THROW(options.validate(), OptionError);
  options.num_threads = kMaxThreads;
  EXPECT_NO_THROW(options.validate());
  options.noise_order = SmoothnessOrder::jerk;
  EXPECT_NO_THROW(options.validate());
  options.held_end = HeldEnd::free_velocity;  // defined for the acceleration metric only
  EXPECT_THROW(options.validate(), OptionError);
}

}  // namespace
}  // namespace reachcast
