#include "reachcast/baselines/min_jerk.hpp"

#include <cmath>
#include <stdexcept>
#include <vector>

#include <gtest/gtest.h>

#include "planning/planning_data.hpp"
#include "reachcast/core/error.hpp"
#include "reachcast/model/kinematics.hpp"
#include "support/tolerance.hpp"

namespace reachcast {
namespace {

using testing::load_reach;
using testing::palm;
using testing::training_limits;

class MinJerkTest : public ::testing::Test {
 protected:
  void SetUp() override { REACHCAST_REQUIRE_DATA(); }

  PredictionRequest request_for(const testing::Reach& reach) const {
    PredictionRequest r;
    r.start = reach.start;
    r.goal = reach.goal;
    r.duration = reach.duration;
    r.limits = limits_;
    r.num_waypoints = 100;
    return r;
  }

  std::vector<testing::Reach> reaches() const {
    std::vector<testing::Reach> out;
    const auto files = testing::human_one_files();
    for (size_t k : {5u, 7u, 19u, 33u, 52u, 70u}) out.push_back(load_reach(model_, files.at(k)));
    return out;
  }

  HumanModel model_ = HumanModel::load_default();
  const JointLimits& limits_ = testing::training_limits_if_present(model_);
};

TEST(MinJerkTiming, IsTheQuinticFromZeroToOneWithFlatEnds) {
  EXPECT_EQ(min_jerk_timing(0.0), 0.0);
  EXPECT_DOUBLE_EQ(min_jerk_timing(1.0), 1.0);
  EXPECT_DOUBLE_EQ(min_jerk_timing(0.5), 0.5);
  EXPECT_EQ(min_jerk_timing(-1.0), 0.0);
  EXPECT_DOUBLE_EQ(min_jerk_timing(2.0), 1.0);
  const double h = 1e-4;  // s'(τ) = 30τ²(1 − τ)², so the one-sided differences are ~10h²
  EXPECT_NEAR((min_jerk_timing(h) - min_jerk_timing(0.0)) / h, 0.0, 1e-6);
  EXPECT_NEAR((min_jerk_timing(1.0) - min_jerk_timing(1.0 - h)) / h, 0.0, 1e-6);
  // Symmetric about the middle and increasing.
  for (double t = 0.0; t < 1.0; t += 0.01) {
    EXPECT_NEAR(min_jerk_timing(t) + min_jerk_timing(1.0 - t), 1.0, testing::kRoundoff);
    EXPECT_LT(min_jerk_timing(t), min_jerk_timing(t + 0.01));
  }
}

TEST_F(MinJerkTest, FollowsTheStraightPalmPathWithABellShapedSpeed) {
  REACHCAST_REQUIRE_DATA();
  for (const testing::Reach& reach : reaches()) {
    const PredictionRequest request = request_for(reach);
    const Prediction r = predict_min_jerk(model_, request);
    ASSERT_EQ(r.status, "ok") << r.brief_report();
    const Trajectory& t = r.trajectory;
    ASSERT_EQ(t.num_waypoints(), 100);
    EXPECT_NEAR(t.dt, reach.duration / 99.0, testing::kUlps);

    const Vector3 from = palm(model_, reach.start);
    const Matrix path = min_jerk_palm_path(from, reach.goal, 100);
    const Vector3 axis = (reach.goal - from).normalized();
    std::vector<Vector3> palms;
    for (int i = 0; i < 100; ++i) {
      palms.push_back(palm(model_, t.positions.col(i)));
      const Vector3 off = palms.back() - from;
      // Close to the straight line, and to the timed point on it.
      EXPECT_LT((off - off.dot(axis) * axis).norm(), 0.01) << "waypoint " << i;
      EXPECT_LT((palms.back() - path.col(i)).norm(), 0.01) << "waypoint " << i;
    }
    // Final palm on the goal.
    EXPECT_LE((palms.back() - reach.goal).norm(), 0.01);
    EXPECT_NEAR(r.goal_error, (palms.back() - reach.goal).norm(), testing::kRoundoff);

    // Speed bell: small at both ends, largest near the middle.
    std::vector<double> speed;
    for (int i = 1; i < 100; ++i) speed.push_back((palms[i] - palms[i - 1]).norm() / t.dt);
    const auto peak = std::max_element(speed.begin(), speed.end());
    const int peak_index = int(peak - speed.begin());
    EXPECT_NEAR(peak_index, 49, 4);
    EXPECT_LT(speed.front(), 0.05 * *peak);
    EXPECT_LT(speed.back(), 0.05 * *peak);
    // Rises before the peak and falls after it (tolerating IK jitter of 2% of the peak).
    for (int i = 1; i < peak_index; ++i) EXPECT_GT(speed[i], speed[i - 1] - 0.02 * *peak);
    for (int i = peak_index + 1; i < 99; ++i) EXPECT_LT(speed[i], speed[i - 1] + 0.02 * *peak);
  }
}

TEST_F(MinJerkTest, StartsExactlyAtTheStartHoldsWristAndStaysWithinLimits) {
  REACHCAST_REQUIRE_DATA();
  const DofMask movable = min_jerk_dofs();
  for (const testing::Reach& reach : reaches()) {
    const Prediction r = predict_min_jerk(model_, request_for(reach));
    const Matrix& xi = r.trajectory.positions;
    EXPECT_EQ(Configuration(xi.col(0)), reach.start);
    for (int d = 0; d < kNumDof; ++d) {
      if (movable[d]) continue;  // wrist, pelvis, shoulder offsets, segment lengths
      for (int i = 0; i < 100; ++i) ASSERT_EQ(xi(d, i), reach.start[d]) << dof_names()[d];
    }
    for (int i = 0; i < 100; ++i) {
      EXPECT_TRUE(limits_.contains(xi.col(i), 1e-12)) << "waypoint " << i;
    }
  }
}

TEST_F(MinJerkTest, LimitsThatBindAreRespected) {
  REACHCAST_REQUIRE_DATA();
  // Narrow the elbow limits around the start so that IK must work against them.
  const testing::Reach reach = reaches().at(1);
  PredictionRequest request = request_for(reach);
  for (int d : {dof::kElbowZ, dof::kElbowX, dof::kElbowY}) {
    request.limits.lower[d] = reach.start[d] - 0.05;
    request.limits.upper[d] = reach.start[d] + 0.05;
    request.limits.bounded[d] = true;
  }
  const Prediction r = predict_min_jerk(model_, request);
  for (int i = 0; i < r.trajectory.num_waypoints(); ++i) {
    EXPECT_TRUE(request.limits.contains(r.trajectory.positions.col(i), 1e-12)) << i;
  }
  // Either it still lands, or it says it did not.
  const double error = (palm(model_, r.trajectory.positions.col(99)) - reach.goal).norm();
  EXPECT_EQ(r.usable(), error <= 0.01) << r.brief_report();
}

TEST_F(MinJerkTest, NullSpacePullKeepsThePostureCloserToTheStart) {
  REACHCAST_REQUIRE_DATA();
  const DofMask movable = min_jerk_dofs();
  double with = 0.0, without = 0.0;
  MinJerkOptions off;
  off.null_space = false;
  for (const testing::Reach& reach : reaches()) {
    const PredictionRequest request = request_for(reach);
    const Matrix a = predict_min_jerk(model_, request).trajectory.positions;
    const Matrix b = predict_min_jerk(model_, request, off).trajectory.positions;
    for (int d = 0; d < kNumDof; ++d) {
      if (!movable[d]) continue;
      with += (a.row(d).array() - reach.start[d]).square().sum();
      without += (b.row(d).array() - reach.start[d]).square().sum();
    }
  }
  EXPECT_LT(with, without);
}

TEST_F(MinJerkTest, UnreachableGoalIsAnInputErrorOrAStatus) {
  REACHCAST_REQUIRE_DATA();
  const testing::Reach reach = reaches().at(0);
  PredictionRequest request = request_for(reach);
  // Far beyond any reach: invalid input by itself.
  request.goal = reach.goal + Vector3(5.0, 0.0, 0.0);
  EXPECT_THROW(predict_min_jerk(model_, request), InputError);
  // With a single movable DoF the goal is out of the arm's reach: a status, not an exception.
  request.goal = reach.goal;
  MinJerkOptions options;
  options.movable.fill(false);
  options.movable[dof::kElbowX] = true;
  const Prediction r = predict_min_jerk(model_, request, options);
  EXPECT_EQ(r.status, "goal_not_reached") << r.brief_report();
  EXPECT_GT(r.goal_error, options.goal_tolerance);
  EXPECT_NEAR(r.goal_error, (palm(model_, r.trajectory.positions.col(99)) - reach.goal).norm(),
              1e-12);
}

TEST_F(MinJerkTest, GoalBeyondThePelvisHeldArmIsAStatusAndPelvisTranslationReachesIt) {
  REACHCAST_REQUIRE_DATA();
  // The first human_one reach ends where the arm cannot reach within the training limits without
  // the pelvis travel people make (DESIGN.md: 5 of the 73 goals).
  const testing::Reach reach = load_reach(model_, testing::human_one_files().at(0));
  const PredictionRequest request = request_for(reach);
  const Prediction held = predict_min_jerk(model_, request);
  EXPECT_EQ(held.status, "goal_not_reached") << held.brief_report();
  EXPECT_NEAR(held.goal_error,
              (palm(model_, held.trajectory.positions.col(99)) - reach.goal).norm(),
              testing::kRoundoff);
  EXPECT_TRUE(limits_.contains(held.trajectory.positions.col(99), 1e-12));
  MinJerkOptions options;
  options.movable = min_jerk_dofs();
  for (int d : {dof::kPelvisTransX, dof::kPelvisTransY, dof::kPelvisTransZ})
    options.movable[d] = true;
  const Prediction moved = predict_min_jerk(model_, request, options);
  EXPECT_EQ(moved.status, "ok") << moved.brief_report();
  EXPECT_LE(moved.goal_error, options.goal_tolerance);
}

TEST_F(MinJerkTest, RejectsInvalidRequestsAndOptions) {
  REACHCAST_REQUIRE_DATA();
  const testing::Reach reach = reaches().at(0);
  PredictionRequest request = request_for(reach);
  PredictionRequest bad = request;
  bad.goal.x() = std::nan("");
  EXPECT_THROW(predict_min_jerk(model_, bad), InputError);
  bad = request;
  bad.duration = 0.0;
  EXPECT_THROW(predict_min_jerk(model_, bad), InputError);
  bad = request;
  bad.num_waypoints = 2;
  EXPECT_THROW(predict_min_jerk(model_, bad), InputError);
  bad = request;
  bad.history = Matrix::Zero(5, 7);
  EXPECT_THROW(predict_min_jerk(model_, bad), InputError);
  MinJerkOptions options;
  options.damping = -1.0;
  EXPECT_THROW(predict_min_jerk(model_, request, options), OptionError);
  options = {};
  options.goal_tolerance = 0.5 * options.final_tolerance;
  EXPECT_THROW(options.validate(), OptionError);
}

}  // namespace
}  // namespace reachcast
