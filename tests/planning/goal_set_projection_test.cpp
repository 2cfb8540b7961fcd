#include "reachcast/planning/goal_set_projection.hpp"

#include <cmath>
#include <iostream>

#include <gtest/gtest.h>
#include <Eigen/Dense>

#include "planning/planning_data.hpp"
#include "reachcast/core/error.hpp"
#include "reachcast/core/random.hpp"
#include "reachcast/planning/ik.hpp"
#include "support/tolerance.hpp"

namespace reachcast {
namespace {

using testing::load_reach;
using testing::palm;
using testing::training_limits;

// Per-DoF noise scale of STOMP (0.0015 · range / 6), times `factor`.
Vector noise_scale(const JointLimits& limits, double factor) {
  const Configuration span = limits.span();
  return factor * 0.0015 * span / 6.0;
}

class GoalSetProjectionTest : public ::testing::Test {
 protected:
  void SetUp() override {
    REACHCAST_REQUIRE_DATA();
    reach_ = load_reach(model_, testing::human_one_files().at(3));
    // A straight line to the recorded end, bent by correlated noise: its palm misses the goal.
    positions_ = straight_line(reach_.start, reach_.end, 100, reach_.duration).positions;
    RandomStream rng(5);
    Matrix noise(kNumDof, 100);
    metric_.sample(rng, noise_scale(limits_, 3.0), noise);
    positions_ += noise;
  }

  HumanModel model_ = HumanModel::load_default();
  const JointLimits& limits_ = testing::training_limits_if_present(model_);
  TrajectoryMetric metric_ = TrajectoryMetric::stomp(100);
  testing::Reach reach_;
  Matrix positions_;
};

TEST_F(GoalSetProjectionTest, LandsOnGoalAndMovesOnlyArmDofsAfterTheStart) {
  const GoalSetProjection projection(model_, metric_);
  auto ws = projection.make_workspace();
  const Matrix before = positions_;
  const double initial_error = (palm(model_, before.col(99)) - reach_.goal).norm();
  ASSERT_GT(initial_error, 0.01);  // the test starts off the goal
  const GoalSetResult r = projection.project(positions_, reach_.goal, nullptr, nullptr, &ws);
  ASSERT_EQ(r.status, GoalSetStatus::converged) << r.brief_report();
  EXPECT_LE(r.goal_error, projection.options().tolerance);
  EXPECT_LE((palm(model_, positions_.col(99)) - reach_.goal).norm(),
            projection.options().tolerance);
  EXPECT_LE(r.steps, 10);  // Gauss–Newton: a handful of steps
  EXPECT_EQ(positions_.col(0), before.col(0));
  const DofMask movable = arm_dofs();
  for (int d = 0; d < kNumDof; ++d) {
    if (!movable[d]) {
      EXPECT_EQ(positions_.row(d), before.row(d)) << dof_names()[d];
    }
  }
  // Idempotent: projecting again changes nothing.
  const Matrix once = positions_;
  const GoalSetResult again = projection.project(positions_, reach_.goal, nullptr, nullptr, &ws);
  EXPECT_EQ(again.status, GoalSetStatus::converged);
  EXPECT_EQ(again.steps, 0);
  EXPECT_EQ(positions_, once);
}

// A limit the recorded end lies beyond (on the arm DoF that travels most): the projection reaches
// the goal with the other DoFs and every waypoint ends within limits.
TEST_F(GoalSetProjectionTest, WithLimitsEveryWaypointEndsWithinLimits) {
  const GoalSetProjection projection(model_, metric_);
  const JointLimitProjection limit_projection(metric_.fixed_end_precision());
  auto ws = projection.make_workspace();
  JointLimits limits = limits_;
  int dof = -1;
  double travel = 0;
  const DofMask movable = arm_dofs();
  for (int d = 0; d < kNumDof; ++d) {
    if (movable[d] && std::abs(reach_.end[d] - reach_.start[d]) > travel) {
      travel = std::abs(reach_.end[d] - reach_.start[d]);
      dof = d;
    }
  }
  const double bound = reach_.start[dof] + 0.7 * (reach_.end[dof] - reach_.start[dof]);
  limits.bounded[dof] = true;
  if (reach_.end[dof] > reach_.start[dof]) {
    limits.upper[dof] = bound;
  } else {
    limits.lower[dof] = bound;
  }
  ASSERT_FALSE(limit_projection.within_limits(positions_, limits));
  const GoalSetResult r =
      projection.project(positions_, reach_.goal, &limits, &limit_projection, &ws);
  ASSERT_EQ(r.status, GoalSetStatus::converged) << r.brief_report();
  for (int i = 1; i < 100; ++i) {
    EXPECT_TRUE(limits.contains(positions_.col(i))) << "waypoint " << i;
  }
  EXPECT_LE((palm(model_, positions_.col(99)) - reach_.goal).norm(),
            projection.options().tolerance);
  const Matrix once = positions_;
  const GoalSetResult again =
      projection.project(positions_, reach_.goal, &limits, &limit_projection, &ws);
  EXPECT_EQ(again.steps, 0) << again.brief_report();
  EXPECT_EQ(positions_, once);
}

// The paper's η = 0.01 from a rollout near the goal set (a projected trajectory plus STOMP-sized
// noise): the error shrinks by (1 − η) per step and reaches the original's 1 cm.
TEST_F(GoalSetProjectionTest, PaperStepSizeReachesTheOriginalTolerance) {
  const GoalSetProjection gauss_newton(model_, metric_);
  auto ws = gauss_newton.make_workspace();
  ASSERT_TRUE(gauss_newton.project(positions_, reach_.goal, nullptr, nullptr, &ws).usable());
  RandomStream rng(21);
  Matrix noise(kNumDof, 100);
  metric_.sample(rng, noise_scale(limits_, 1.0), noise);
  positions_ += noise;
  GoalSetOptions options;
  options.step_size = 0.01;
  options.backtracking = false;
  options.tolerance = 0.01;  // the original's 1 cm
  const GoalSetProjection projection(model_, metric_, options);
  const double initial = (palm(model_, positions_.col(99)) - reach_.goal).norm();
  const GoalSetResult r = projection.project(positions_, reach_.goal, nullptr, nullptr, &ws);
  EXPECT_EQ(r.status, GoalSetStatus::converged) << r.brief_report() << ", initial " << initial;
  if (initial > 0.012) {
    EXPECT_GT(r.steps, 10);  // small steps need many of them
  }
}

// Columns of DoFs at a bound the step would leave are zeroed: that DoF does not move, the others
// still cancel the linearised error.
TEST_F(GoalSetProjectionTest, LimitColumnsAreZeroedWhenTheStepWouldLeaveTheBound) {
  GoalSetOptions options;
  options.damping = 0.0;
  const GoalSetProjection projection(model_, metric_, options);
  auto ws = projection.make_workspace();
  Matrix free_step(kNumDof, 100), limited_step(kNumDof, 100);
  projection.linearized_step(positions_, reach_.goal, nullptr, &ws, free_step);
  // The DoF that moves most sits at the bound in its direction of motion.
  int dof = 0;
  free_step.col(99).cwiseAbs().maxCoeff(&dof);
  JointLimits limits = limits_;
  limits.bounded[dof] = true;
  const double q = positions_(dof, 99);
  if (free_step(dof, 99) > 0) {
    limits.upper[dof] = q;
    limits.lower[dof] = std::min(limits.lower[dof], q - 1);
  } else {
    limits.lower[dof] = q;
    limits.upper[dof] = std::max(limits.upper[dof], q + 1);
  }
  const double e = projection.linearized_step(positions_, reach_.goal, &limits, &ws, limited_step);
  EXPECT_EQ(limited_step.row(dof).cwiseAbs().maxCoeff(), 0.0) << dof_names()[dof];
  KinematicsData fk;
  forward_kinematics(model_, positions_.col(99), &fk);
  Eigen::Matrix<double, 3, kNumDof> j;
  palm_jacobian(model_, fk, &j);
  const Vector3 error = fk.point(Point::palm) - reach_.goal;
  EXPECT_NEAR(e, error.norm(), testing::kRoundoff);
  EXPECT_LT((j * limited_step.col(99) + error).norm(), 1e-9);
}

// The single linearised step equals the solution of the equality-constrained QP
//   min ½ Δᵀ R Δ  s.t.  J Δ_N = −e
// with R = blockdiag over the movable DoFs of the metric Σ⁻¹, solved densely through its KKT
// system.
TEST(GoalSetProjection, LinearizedStepSolvesTheEqualityConstrainedQp) {
  const HumanModel model = HumanModel::load_default();
  const TrajectoryMetric metric = TrajectoryMetric::stomp(30);
  GoalSetOptions options;
  options.damping = 0.0;
  const GoalSetProjection projection(model, metric, options);
  auto ws = projection.make_workspace();
  RandomStream rng(17);
  const DofMask movable = arm_dofs();
  std::vector<int> dofs;
  for (int d = 0; d < kNumDof; ++d) {
    if (movable[d]) dofs.push_back(d);
  }
  const int n1 = metric.num_free(), m = int(dofs.size()), nv = m * n1;
  const Matrix p = metric.precision().dense();
  for (int trial = 0; trial < 5; ++trial) {
    Matrix positions(kNumDof, 30);
    Configuration q = model.resting_posture();
    for (int d = 0; d < kNumDof; ++d) q[d] += 0.5 * (rng.uniform() - 0.5);
    q[dof::kArmTrans] = 0.3;
    q[dof::kForeArmTrans] = 0.25;
    for (int i = 0; i < 30; ++i) positions.col(i) = q;
    const Vector3 goal =
        palm(model, q) + Vector3(0.1 * rng.normal(), 0.1 * rng.normal(), 0.1 * rng.normal());
    Matrix delta(kNumDof, 30);
    projection.linearized_step(positions, goal, nullptr, &ws, delta);

    KinematicsData fk;
    forward_kinematics(model, q, &fk);
    Eigen::Matrix<double, 3, kNumDof> j;
    palm_jacobian(model, fk, &j);
    const Vector3 e = fk.point(Point::palm) - goal;
    Matrix kkt = Matrix::Zero(nv + 3, nv + 3);
    Vector rhs = Vector::Zero(nv + 3);
    for (int a = 0; a < m; ++a) {
      kkt.block(a * n1, a * n1, n1, n1) = p;
      // Waypoint N−1 is free variable n1 − 1 of each DoF.
      kkt.block(nv, a * n1 + n1 - 1, 3, 1) = j.col(dofs[a]);
      kkt.block(a * n1 + n1 - 1, nv, 1, 3) = j.col(dofs[a]).transpose();
    }
    rhs.tail(3) = -e;
    const Vector solution = kkt.partialPivLu().solve(rhs);
    double worst = 0, scale = 0;
    for (int a = 0; a < m; ++a) {
      for (int i = 0; i < n1; ++i) {
        worst = std::max(worst, std::abs(solution[a * n1 + i] - delta(dofs[a], i + 1)));
        scale = std::max(scale, std::abs(solution[a * n1 + i]));
      }
    }
    EXPECT_LT(worst, 1e-8 * scale) << "trial " << trial;
    for (int d = 0; d < kNumDof; ++d) {
      EXPECT_EQ(delta(d, 0), 0.0);
      if (!movable[d]) {
        EXPECT_EQ(delta.row(d).cwiseAbs().maxCoeff(), 0.0);
      }
    }
  }
}

// A goal out of reach within the limits (the shoulder held near its start): the error creeps
// toward its constrained minimum, and the stall test stops well before the step cap with almost
// the error the cap would reach.
TEST_F(GoalSetProjectionTest, StallTestStopsAnUnreachableGoalEarlyAtNearlyTheCapsError) {
  JointLimits limits = limits_;
  const DofMask movable = arm_dofs();
  int held = 0;
  for (int d = 0; d < kNumDof && held < 3; ++d) {  // the first three movable DoFs
    if (!movable[d]) continue;
    limits.bounded[d] = true;
    limits.lower[d] = reach_.start[d] - 0.02;
    limits.upper[d] = reach_.start[d] + 0.02;
    ++held;
  }
  const JointLimitProjection limit_projection(metric_.fixed_end_precision());
  GoalSetOptions no_stall;
  no_stall.stall_window = 0;
  const GoalSetProjection capped(model_, metric_, no_stall);
  const GoalSetProjection stalling(model_, metric_);
  auto ws = capped.make_workspace();
  Matrix to_cap = positions_;
  const GoalSetResult cap = capped.project(to_cap, reach_.goal, &limits, &limit_projection, &ws);
  ASSERT_EQ(cap.status, GoalSetStatus::max_steps) << cap.brief_report();
  ASSERT_GT(cap.goal_error, 0.01) << "the goal is not out of reach";
  Matrix to_stall = positions_;
  const GoalSetResult stall =
      stalling.project(to_stall, reach_.goal, &limits, &limit_projection, &ws);
  EXPECT_EQ(stall.status, GoalSetStatus::stalled) << stall.brief_report();
  EXPECT_FALSE(stall.usable());
  EXPECT_LE(stall.steps, no_stall.max_steps / 4) << stall.brief_report();
  EXPECT_LE(stall.goal_error, 1.05 * cap.goal_error)
      << stall.brief_report() << " against " << cap.brief_report();
  EXPECT_NE(stall.brief_report().find("out of reach"), std::string::npos);
  for (int i = 1; i < 100; ++i) {
    EXPECT_TRUE(limits.contains(to_stall.col(i), 1e-9)) << "waypoint " << i;
  }
}

TEST(GoalSetProjection, UnreachableGoalIsAStatusNotAnException) {
  const HumanModel model = HumanModel::load_default();
  const TrajectoryMetric metric = TrajectoryMetric::stomp(20);
  GoalSetOptions options;
  options.max_steps = 30;
  const GoalSetProjection projection(model, metric, options);
  auto ws = projection.make_workspace();
  Matrix positions(kNumDof, 20);
  for (int i = 0; i < 20; ++i) positions.col(i) = model.resting_posture();
  const GoalSetResult r = projection.project(
      positions, palm(model, model.resting_posture()) + Vector3(3, 0, 0), nullptr, nullptr, &ws);
  EXPECT_FALSE(r.usable());
  EXPECT_NE(r.status, GoalSetStatus::converged);
  EXPECT_GT(r.goal_error, 1.0);
  EXPECT_FALSE(r.brief_report().empty());
}

TEST(GoalSetProjection, ValidatesOptionsAndMetric) {
  const HumanModel model = HumanModel::load_default();
  GoalSetOptions bad;
  bad.step_size = 0;
  EXPECT_THROW(bad.validate(), OptionError);
  EXPECT_THROW(GoalSetProjection(
                   model, TrajectoryMetric(10, SmoothnessOrder::acceleration, EndCondition::fixed)),
               std::invalid_argument);
}

}  // namespace
}  // namespace reachcast
