#include "reachcast/planning/ik.hpp"

#include <cmath>
#include <limits>

#include <gtest/gtest.h>

#include "planning/planning_data.hpp"
#include "reachcast/core/error.hpp"
#include "support/tolerance.hpp"

namespace reachcast {
namespace {

using testing::load_reach;
using testing::palm;
using testing::training_limits;

// Every recorded goal is reached from its recorded start when the pelvis translations may move;
// with the default mask (pelvis held) IK either reaches the goal or stops because movable DoFs sit
// at their limits. Either way the result is within limits and the held DoFs keep their values.
TEST(Ik, ReachesRecordedGoalsFromRecordedStarts) {
  REACHCAST_REQUIRE_DATA();
  const HumanModel model = HumanModel::load_default();
  const JointLimits& limits = training_limits(model);
  IkOptions with_pelvis;
  with_pelvis.movable = arm_and_pelvis_translation_dofs();
  int total = 0, held_converged = 0;
  for (const auto& file : testing::human_one_files()) {
    const testing::Reach reach = load_reach(model, file);
    ++total;
    ASSERT_NO_THROW(check_goal_reachable(model, reach.start, reach.goal)) << file;
    for (const IkOptions& options : {IkOptions{}, with_pelvis}) {
      const IkResult r = solve_ik(model, reach.start, reach.goal, limits, options);
      EXPECT_TRUE(limits.contains(r.configuration)) << file;
      for (int d = 0; d < kNumDof; ++d) {
        if (!options.movable[d]) {
          EXPECT_EQ(r.configuration[d], reach.start[d]) << file;
        }
      }
      if (r.usable()) {
        EXPECT_LE((palm(model, r.configuration) - reach.goal).norm(), options.tolerance) << file;
      }
      if (&options == &with_pelvis) {
        EXPECT_TRUE(r.usable()) << file << ": " << r.brief_report();
        continue;
      }
      held_converged += r.usable();
      if (!r.usable()) {
        int at_limit = 0;
        for (int d = 0; d < kNumDof; ++d) {
          at_limit += options.movable[d] && limits.bounded(d) &&
                      (r.configuration[d] >= limits.upper[d] - 1e-9 ||
                       r.configuration[d] <= limits.lower[d] + 1e-9);
        }
        EXPECT_GT(at_limit, 0) << file << ": " << r.brief_report();
      }
    }
  }
  EXPECT_EQ(total, 73);
  EXPECT_GT(held_converged, total / 2);
}

// Damped least squares from the start finds the nearby solution: for a small palm displacement the
// configuration change matches the minimal-norm linear solution J⁺δ, and a goal already reached
// returns the start unchanged.
TEST(Ik, SmallDisplacementGivesTheMinimalNormChange) {
  REACHCAST_REQUIRE_DATA();
  const HumanModel model = HumanModel::load_default();
  JointLimits no_limits = training_limits(model);
  no_limits.bounded.fill(false);
  const DofMask movable = arm_dofs();
  for (int k = 0; k < 8; ++k) {
    const testing::Reach reach = load_reach(model, testing::human_one_files().at(k * 9));
    const IkResult same = solve_ik(model, reach.start, palm(model, reach.start), no_limits);
    EXPECT_EQ(same.iterations, 0);
    EXPECT_EQ(same.configuration, reach.start);

    const Vector3 delta(0.004, -0.003, 0.005);
    const IkResult r = solve_ik(model, reach.start, palm(model, reach.start) + delta, no_limits);
    ASSERT_TRUE(r.usable()) << r.brief_report();
    KinematicsData fk;
    forward_kinematics(model, reach.start, &fk);
    Eigen::Matrix<double, 3, kNumDof> j;
    palm_jacobian(model, fk, &j);
    for (int d = 0; d < kNumDof; ++d) {
      if (!movable[d]) j.col(d).setZero();
    }
    const Configuration minimal = j.transpose() * (j * j.transpose()).ldlt().solve(delta);
    const Configuration change = r.configuration - reach.start;
    EXPECT_LT((change - minimal).norm(), 0.2 * minimal.norm()) << "motion " << k;
  }
}

TEST(Ik, RefusesGoalsOutOfReachAndNonFiniteInput) {
  REACHCAST_REQUIRE_DATA();
  const HumanModel model = HumanModel::load_default();
  const JointLimits& limits = training_limits(model);
  const testing::Reach reach = load_reach(model, testing::human_one_files().at(0));
  KinematicsData fk;
  forward_kinematics(model, reach.start, &fk);
  const Vector3 torso = fk.point(Point::torso);
  const double reach_length = held_pelvis_reach(model, reach.start) + kPelvisTravelSlack;
  const Vector3 far = torso + Vector3(reach_length + 0.05, 0, 0);
  EXPECT_THROW(check_goal_reachable(model, reach.start, far), InputError);
  EXPECT_THROW(solve_ik(model, reach.start, far, limits), InputError);
  try {
    solve_ik(model, reach.start, far, limits);
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("from the torso"), std::string::npos) << e.what();
  }
  Vector3 nan_goal = reach.goal;
  nan_goal.x() = std::numeric_limits<double>::quiet_NaN();
  EXPECT_THROW(solve_ik(model, reach.start, nan_goal, limits), InputError);
  // Just inside the reach is valid input (IK may still fail to put the palm there).
  EXPECT_NO_THROW(
      check_goal_reachable(model, reach.start, torso + Vector3(0, 0, -(reach_length - 0.01))));
}

// The minimum-jerk timing stays on the same segment, is symmetric, starts and ends at rest, and has
// less squared jerk than the uniform line once the motion is padded with rest before and after
// (as the smoothness features pad it).
TEST(Ik, StraightLineSeedWithMinimumJerkTiming) {
  const Configuration a = Configuration::Zero(), b = Configuration::LinSpaced(-1, 1);
  const int n = 100;
  const Trajectory mj = straight_line(a, b, n, 1.0, true);
  const Trajectory uniform = straight_line(a, b, n, 1.0);
  EXPECT_EQ(mj.positions.col(0), a);
  EXPECT_EQ(mj.positions.col(n - 1), b);
  const Configuration dir = (b - a).normalized();
  for (int i = 0; i < n; ++i) {
    const Configuration d = mj.positions.col(i) - a;
    EXPECT_LT((d - d.dot(dir) * dir).norm(), 1e-12) << "waypoint " << i << " leaves the segment";
    if (i > 0) {
      EXPECT_GE(d.dot(dir), (mj.positions.col(i - 1) - a).dot(dir)) << i;
    }
    const Configuration mirrored = mj.positions.col(n - 1 - i) - a;
    EXPECT_NEAR(d.dot(dir) + mirrored.dot(dir), (b - a).norm(), testing::kRoundoff) << i;
  }
  // At rest at both ends: the first and last steps are far below the uniform line's.
  const double step = (uniform.positions.col(1) - a).norm();
  EXPECT_LT((mj.positions.col(1) - a).norm(), 1e-2 * step);
  EXPECT_LT((b - mj.positions.col(n - 2)).norm(), 1e-2 * step);
  auto padded_jerk = [&](const Matrix& q) {
    Matrix p(kNumDof, n + 6);
    p << a.replicate(1, 3), q, b.replicate(1, 3);
    const Index m = p.cols() - 3;
    const Matrix third =
        p.rightCols(m) - 3 * p.middleCols(2, m) + 3 * p.middleCols(1, m) - p.leftCols(m);
    return third.squaredNorm();
  };
  EXPECT_LT(padded_jerk(mj.positions), 0.1 * padded_jerk(uniform.positions));
}

TEST(Ik, StraightLineSeed) {
  Configuration a = Configuration::Zero(), b = Configuration::LinSpaced(-1, 1);
  const Trajectory t = straight_line(a, b, 100, 1.98);
  ASSERT_EQ(t.num_waypoints(), 100);
  EXPECT_DOUBLE_EQ(t.dt, 0.02);
  EXPECT_EQ(t.positions.col(0), a);
  EXPECT_EQ(t.positions.col(99), b);
  // Constant increments: second differences vanish.
  const Matrix second =
      t.positions.rightCols(98) - 2 * t.positions.middleCols(1, 98) + t.positions.leftCols(98);
  EXPECT_LT(second.cwiseAbs().maxCoeff(), 1e-14);
  EXPECT_THROW(straight_line(a, b, 100, 0.0), InputError);
  EXPECT_THROW(straight_line(a, b, 1, 1.0), InputError);
  b[3] = std::numeric_limits<double>::quiet_NaN();
  EXPECT_THROW(straight_line(a, b, 10, 1.0), InputError);
}

TEST(Ik, ValidatesOptions) {
  IkOptions options;
  options.tolerance = 0;
  EXPECT_THROW(options.validate(), OptionError);
}

}  // namespace
}  // namespace reachcast
