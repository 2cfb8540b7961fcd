// Iterative re-planning on real T-RO reaches: the executed motion starts at the recorded start,
// lasts the recorded duration, follows each plan between re-plans, ends at the goal, stays within
// the limits and is bit-identical for any thread count.
#include "reachcast/planning/replanner.hpp"

#include <gtest/gtest.h>

#include "planning_data.hpp"
#include "reachcast/baselines/presets.hpp"
#include "reachcast/pipeline.hpp"
#include "support/pairs.hpp"

namespace reachcast {
namespace {

struct ReachSetup {
  HumanModel model = HumanModel::load_default();
  Scene scene = Scene::load((testing::shared_data() / "tro2016" / "scene.json").string());
  LoadedPair pair = testing::tro_training_pair(3, model);
  const JointLimits& limits = testing::training_limits(model);
  RecordedReach reach = recorded_reach(model, pair.active, &pair.partner, &scene, limits);
};

const ReachSetup& setup() {
  static const ReachSetup s;
  return s;
}

ReplanResult run(bool replan, int threads, std::uint64_t seed = 5) {
  const ReachSetup& s = setup();
  StompOptions options;
  options.max_iterations = 30;
  options.num_threads = threads;
  const GoalSetStomp stomp(s.model, options);
  ReplanOptions replan_options;
  replan_options.replan = replan;
  replan_options.replan_iterations = 10;
  PredictionRequest request = s.reach.request;
  request.seed = seed;
  return predict_motion(stomp, request, *preset_costs(Preset::conservative), replan_options);
}

TEST(Replanner, ExecutedMotionHasTheRecordedStartDurationAndEndsAtTheGoal) {
  REACHCAST_REQUIRE_DATA();
  const ReachSetup& s = setup();
  for (bool replan : {false, true}) {
    const ReplanResult r = run(replan, 1);
    ASSERT_EQ(r.status, ReplanStatus::ok) << r.brief_report();
    const Trajectory& e = r.executed;
    EXPECT_EQ((e.positions.col(0) - s.reach.request.start).norm(), 0.0);
    EXPECT_NEAR(e.duration(), s.reach.request.duration, 1e-9);
    EXPECT_NEAR(e.dt, 0.01, 0.0005);
    KinematicsData fk;
    forward_kinematics(s.model, e.positions.col(e.num_waypoints() - 1), &fk);
    EXPECT_LT((fk.point(Point::palm) - s.reach.request.goal).norm(), 0.01);
    const JointLimits& limits = s.reach.request.limits;
    for (Index i = 0; i < e.num_waypoints(); ++i) {
      EXPECT_TRUE(limits.contains(e.positions.col(i), 1e-6)) << "waypoint " << i;
    }
    // One plan every 0.1 s while at least half a step remains after it.
    const int expected_plans =
        replan ? int(std::floor(s.reach.request.duration / 0.1 - 0.5)) + 1 : 1;
    EXPECT_NEAR(r.plans, expected_plans, 1) << s.reach.request.duration;
  }
}

TEST(Replanner, BitIdenticalForAnyThreadCountAndSeedMatters) {
  REACHCAST_REQUIRE_DATA();
  const ReplanResult a = run(true, 1), b = run(true, 2), c = run(true, 1, 6);
  EXPECT_EQ(a.executed.positions, b.executed.positions);
  EXPECT_NE(a.executed.positions, c.executed.positions);
}

TEST(Replanner, SamplingHelpersInterpolateLinearly) {
  Trajectory t;
  t.dt = 0.5;
  t.positions = Matrix::Zero(kNumDof, 3);
  t.positions.row(0) << 0.0, 1.0, 3.0;
  EXPECT_DOUBLE_EQ(sample_trajectory(t, 0.25)[0], 0.5);
  EXPECT_DOUBLE_EQ(sample_trajectory(t, 0.75)[0], 2.0);
  EXPECT_DOUBLE_EQ(sample_trajectory(t, 5.0)[0], 3.0);
  Motion m;
  m.times.resize(3);
  m.times << 0.0, 0.1, 0.4;
  m.positions = t.positions;
  EXPECT_DOUBLE_EQ(sample_motion_at(m, 0.25)[0], 2.0);
  EXPECT_DOUBLE_EQ(sample_motion_at(m, -1.0)[0], 0.0);
}

}  // namespace
}  // namespace reachcast
