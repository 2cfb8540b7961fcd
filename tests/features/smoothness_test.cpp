// Smoothness terms: hand-computed stencils on lines, and an independent implementation of the
// task-space terms.
#include "reachcast/features/smoothness.hpp"

#include <gtest/gtest.h>

#include "feature_test_support.hpp"
#include "reachcast/core/random.hpp"
#include "support/tolerance.hpp"

namespace reachcast {
namespace {

using testing::base_context;
using testing::constant;
using testing::evaluate;
using testing::feature;
using testing::group_set;
using testing::model;

TEST(Smoothness, FixedScalesAreTheReferenceConstants) {
  const SmoothnessTerm term;
  ASSERT_EQ(term.size(), 11);
  // The reference's eight, then the palm terms with the wrist's scales.
  const double expected[11] = {0.1519,   0.0033,   8.17e-07, 8.65e-11, 32.9508 / 100, 0.3675,
                               8.43e-04, 9.62e-08, 0.3675,   8.43e-04, 9.62e-08};
  for (int k = 0; k < term.size(); ++k) {
    EXPECT_EQ(term.fixed_scale(k, Configuration::Constant(2.0)), expected[k]) << term.names()[k];
  }
  EXPECT_EQ(term.split(), FeatureTerm::Split::uniform);
}

TEST(Smoothness, TrajectoryAtRestHasZeroTerms) {
  const FeatureSet set = group_set("smoothness");
  FeatureContext c = base_context();
  Configuration q = model().resting_posture();
  q[dof::kPelvisTransX] = 1.2;
  q[dof::kElbowZ] += 0.4;
  const Trajectory t = constant(q, 30, 0.02);
  for (int with_history = 0; with_history < 2; ++with_history) {
    c.history = with_history ? Matrix(q.replicate(1, 7)) : Matrix();
    const Vector phi = evaluate(set, t, c);
    for (int k = 0; k < set.size(); ++k) EXPECT_EQ(phi[k], 0.0) << set.names()[k];
  }
}

// q_i = q0 + v·i·dt. Waypoints away from the ends have exact zero acceleration and jerk; the end
// is padded with copies of the last waypoint (a stop), which the stencils see:
//   velocity at the last waypoint = v/2; acceleration −s/(3dt²) at the last 2 waypoints;
//   jerk −s/(6dt³) at waypoints N−3 and N−2 (0 at N−1: −q[N−4] + q[N−3] + q[N−2] − 3q[N−1]
//   = −s·(−3 + 2 + 1)), with s = v·dt. The start, with history continuing the line, contributes
//   nothing; without history (copies of q0) it mirrors the end: velocity v/2 at i = 0,
//   acceleration +s at i = 0, 1, jerk −s at i = 1, 2.
TEST(Smoothness, ConstantVelocityLineMatchesHandComputedStencils) {
  const FeatureSet set;
  const int n = 20;
  const double dt = 0.05;
  Configuration v;
  for (int d = 0; d < kNumDof; ++d) v[d] = 0.1 * (d % 5) - 0.15;
  const double v2 = v.squaredNorm();
  const double s2 = v2 * dt * dt;
  const Configuration q0 = model().resting_posture();
  Trajectory t;
  t.dt = dt;
  t.positions.resize(kNumDof, n);
  for (int i = 0; i < n; ++i) t.positions.col(i) = q0 + v * (i * dt);

  FeatureContext c = base_context();
  c.history.resize(kNumDof, 5);
  for (int k = 0; k < 5; ++k) c.history.col(k) = q0 + v * ((k - 5) * dt);
  Vector phi = evaluate(set, t, c);
  EXPECT_NEAR(feature(set, phi, "smoothness/config_length"), (n - 1) * s2, testing::kRoundoff);
  EXPECT_NEAR(feature(set, phi, "smoothness/config_velocity"), dt * v2 * ((n - 1) + 0.25), 1e-10);
  EXPECT_NEAR(feature(set, phi, "smoothness/config_acceleration"), 2.0 * v2 / (9.0 * dt), 1e-8);
  EXPECT_NEAR(feature(set, phi, "smoothness/config_jerk"), v2 / (18.0 * dt * dt * dt), 1e-5);

  c.history.resize(kNumDof, 0);
  phi = evaluate(set, t, c);
  EXPECT_NEAR(feature(set, phi, "smoothness/config_velocity"), dt * v2 * ((n - 2) + 0.5), 1e-10);
  EXPECT_NEAR(feature(set, phi, "smoothness/config_acceleration"), 4.0 * v2 / (9.0 * dt), 1e-8);
  EXPECT_NEAR(feature(set, phi, "smoothness/config_jerk"), 4.0 * v2 / (36.0 * dt * dt * dt), 1e-5);
}

// Moving only the root pelvis translation translates every joint centre rigidly, so the wrist
// and palm paths are straight lines at the same speed: the task terms follow the same hand
// computation.
TEST(Smoothness, PelvisTranslationGivesStraightWristLine) {
  ASSERT_EQ(model().joint(dof::kPelvisTransX).type, JointType::prismatic);
  const FeatureSet set;
  const int n = 25;
  const double dt = 0.04, speed = 0.3;
  const Configuration q0 = model().resting_posture();
  Trajectory t;
  t.dt = dt;
  t.positions.resize(kNumDof, n);
  FeatureContext c = base_context();
  c.history.resize(kNumDof, 3);
  for (int i = -3; i < n; ++i) {
    Configuration q = q0;
    q[dof::kPelvisTransX] += speed * i * dt;
    if (i < 0) {
      c.history.col(i + 3) = q;
    } else {
      t.positions.col(i) = q;
    }
  }
  const Vector phi = evaluate(set, t, c);
  const double v2 = speed * speed;
  EXPECT_NEAR(feature(set, phi, "smoothness/task_length"), (n - 1) * speed * dt,
              testing::kRoundoff);
  EXPECT_NEAR(feature(set, phi, "smoothness/task_velocity"), dt * v2 * ((n - 1) + 0.25), 1e-10);
  EXPECT_NEAR(feature(set, phi, "smoothness/task_acceleration"), 2.0 * v2 / (9.0 * dt), 1e-8);
  EXPECT_NEAR(feature(set, phi, "smoothness/task_jerk"), v2 / (18.0 * dt * dt * dt), 1e-6);
  // The palm's compact differences (s = speed·dt): n velocities s (the first from the history),
  // then the stop after the last waypoint gives one acceleration −s and the jerks −s, +s at the
  // last two waypoints.
  EXPECT_NEAR(feature(set, phi, "smoothness/palm_velocity"), dt * v2 * n, 1e-10);
  EXPECT_NEAR(feature(set, phi, "smoothness/palm_acceleration"), v2 / dt, 1e-8);
  EXPECT_NEAR(feature(set, phi, "smoothness/palm_jerk"), 2.0 * v2 / (dt * dt * dt), 1e-5);
}

// Short histories repeat their oldest configuration; an empty one repeats the first waypoint.
TEST(Smoothness, ShortHistoryRepeatsItsOldestColumn) {
  const FeatureSet set;
  RandomStream rng(21);
  Trajectory t = constant(model().resting_posture(), 12, 0.05);
  for (int i = 0; i < 12; ++i) t.positions.col(i).array() += 0.01 * i * i;
  Configuration a = t.positions.col(0), b = t.positions.col(0);
  for (int d = 0; d < kNumDof; ++d) {
    a[d] += 0.05 * rng.normal();
    b[d] += 0.05 * rng.normal();
  }
  FeatureContext c = base_context();
  const Vector none = evaluate(set, t, c);
  c.history = t.positions.col(0);
  EXPECT_EQ(evaluate(set, t, c), none);
  c.history.resize(kNumDof, 2);
  c.history << a, b;
  const Vector two = evaluate(set, t, c);
  c.history.resize(kNumDof, 3);
  c.history << a, a, b;
  EXPECT_EQ(evaluate(set, t, c), two);
  EXPECT_NE(two, none);
}

TEST(Smoothness, ConfigLengthOfKnownSequenceIsSumOfSquaredIncrements) {
  const FeatureSet set = group_set("smoothness");
  Trajectory t;
  t.dt = 0.1;
  t.positions = Matrix::Zero(kNumDof, 3);
  t.positions(5, 1) = 0.1;
  t.positions(7, 1) = 0.2;
  t.positions.col(2) = t.positions.col(1);
  t.positions(0, 2) = 0.3;
  const Vector phi = evaluate(set, t, base_context());
  EXPECT_NEAR(feature(set, phi, "smoothness/config_length"), 0.01 + 0.04 + 0.09, testing::kUlps);
}

// Independent re-implementation of the task-space terms on a random smooth trajectory with
// history: forward kinematics of every padded configuration, then the stencils written out (the
// wrist's central ones, the palm's compact ones).
TEST(Smoothness, TaskTermsMatchDirectImplementation) {
  const FeatureSet set;
  const int n = 15, h = 4;
  const double dt = 0.03;
  RandomStream rng(11);
  Configuration a, b;
  for (int d = 0; d < kNumDof; ++d) {
    a[d] = 0.3 * rng.normal();
    b[d] = 0.3 * rng.normal();
  }
  Matrix all(kNumDof, h + n);
  for (int i = 0; i < h + n; ++i) {
    const double x = double(i) / (h + n);
    all.col(i) = model().resting_posture() + a * x + b * x * x;
  }
  FeatureContext c = base_context();
  c.history = all.leftCols(h);
  Trajectory t;
  t.dt = dt;
  t.positions = all.rightCols(n);
  const Vector phi = evaluate(set, t, c);

  // Padded paths of the wrist and the palm.
  std::vector<Vector3> x, palm;
  KinematicsData fk;
  for (int i = h - 3; i < h + n; ++i) {
    forward_kinematics(model(), all.col(i), &fk);
    x.push_back(fk.point(Point::wrist));
    palm.push_back(fk.point(Point::palm));
  }
  for (int k = 0; k < 3; ++k) {
    x.push_back(x.back());
    palm.push_back(palm.back());
  }
  double length = 0, vel = 0, acc = 0, jerk = 0, palm_vel = 0, palm_acc = 0, palm_jerk = 0;
  for (int i = 2; i < n + 3; ++i) {  // waypoints −1 … n − 1: the palm's placements
    const auto& p = palm;            // compact one-sided differences
    palm_vel += ((p[i + 1] - p[i]) / dt).squaredNorm() * dt;
    palm_acc += ((p[i + 1] - 2 * p[i] + p[i - 1]) / (dt * dt)).squaredNorm() * dt;
    palm_jerk +=
        ((p[i + 2] - 3 * p[i + 1] + 3 * p[i] - p[i - 1]) / (dt * dt * dt)).squaredNorm() * dt;
    if (i < 3) continue;  // the wrist's central stencils at waypoints 0 … n − 1
    if (i < n + 2) length += (x[i + 1] - x[i]).norm();
    vel += ((x[i + 1] - x[i - 1]) / (2 * dt)).squaredNorm() * dt;
    acc += ((x[i - 2] - x[i - 1] - x[i + 1] + x[i + 2]) / (3 * dt * dt)).squaredNorm() * dt;
    jerk +=
        ((-x[i - 3] + x[i - 2] + x[i - 1] - x[i + 1] - x[i + 2] + x[i + 3]) / (6 * dt * dt * dt))
            .squaredNorm() *
        dt;
  }
  EXPECT_NEAR(feature(set, phi, "smoothness/task_length"), length, testing::kRoundoff);
  EXPECT_NEAR(feature(set, phi, "smoothness/task_velocity"), vel, 1e-9 * vel);
  EXPECT_NEAR(feature(set, phi, "smoothness/task_acceleration"), acc, 1e-9 * acc);
  EXPECT_NEAR(feature(set, phi, "smoothness/task_jerk"), jerk, 1e-8 * jerk);
  EXPECT_NEAR(feature(set, phi, "smoothness/palm_velocity"), palm_vel, 1e-9 * palm_vel);
  EXPECT_NEAR(feature(set, phi, "smoothness/palm_acceleration"), palm_acc, 1e-9 * palm_acc);
  EXPECT_NEAR(feature(set, phi, "smoothness/palm_jerk"), palm_jerk, 1e-8 * palm_jerk);
  double cfg_vel = 0;
  for (int i = 0; i < n; ++i) {
    const int j = i + h;  // column of waypoint i in `all`
    const Vector next = j + 1 < h + n ? Vector(all.col(j + 1)) : Vector(all.col(h + n - 1));
    cfg_vel += ((next - all.col(j - 1)) / (2 * dt)).squaredNorm() * dt;
  }
  EXPECT_NEAR(feature(set, phi, "smoothness/config_velocity"), cfg_vel, 1e-9 * cfg_vel);
}

}  // namespace
}  // namespace reachcast
