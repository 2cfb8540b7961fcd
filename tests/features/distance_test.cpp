// Partner distance terms: a hand-computed pelvis term, all 16 against direct forward kinematics,
// and a partner forecast against a partner state per waypoint.
#include "reachcast/features/distance.hpp"

#include <cmath>

#include <gtest/gtest.h>

#include "feature_test_support.hpp"
#include "reachcast/core/random.hpp"

namespace reachcast {
namespace {

using testing::base_context;
using testing::constant;
using testing::evaluate;
using testing::feature;
using testing::group_set;
using testing::model;
using testing::partner;

// The reference's distance map, written independently of the library.
double reference_distance_map(double d) { return d < 0.8 ? 5.0 * std::pow(6.0, -d / 0.16) : 0.0; }

TEST(Distance, NamesAreActiveMajorOverTheFourPoints) {
  const DistanceTerm term;
  const char* names[4] = {"pelvis", "wrist", "elbow", "shoulder"};
  ASSERT_EQ(term.size(), 16);
  for (int a = 0; a < 4; ++a) {
    for (int b = 0; b < 4; ++b) {
      EXPECT_EQ(term.names()[std::size_t(4 * a + b)],
                std::string("distance/") + names[a] + "-" + names[b]);
    }
  }
}

TEST(Distance, MapIsTheReferenceMap) {
  for (double d : {0.0, 0.1, 0.5, 0.79, 0.8, 1.5}) {
    EXPECT_NEAR(distance_potential(d), reference_distance_map(d), 1e-13) << d;
  }
}

TEST(Distance, PartnerShiftedByHalfAMetreGivesKnownPelvisTerm) {
  const FeatureSet set = group_set("distance");
  const int n = 12;
  const double dt = 0.05;
  const Configuration q = model().resting_posture();
  FeatureContext c = base_context();
  EXPECT_TRUE(evaluate(set, constant(q, n, dt), c).isZero(0.0));
  Configuration p = q;
  p[dof::kPelvisTransX] += 0.5;
  c.partner = partner(p);
  const Vector phi = evaluate(set, constant(q, n, dt), c);
  EXPECT_NEAR(feature(set, phi, "distance/pelvis-pelvis"),
              n * dt * 5.0 * std::pow(6.0, -0.5 / 0.16), 1e-12);
  // Beyond 0.8 m nothing counts.
  p[dof::kPelvisTransX] += 5.0;
  c.partner = partner(p);
  EXPECT_TRUE(evaluate(set, constant(q, n, dt), c).isZero(0.0));
}

TEST(Distance, AllSixteenTermsMatchDirectForwardKinematics) {
  const FeatureSet set = group_set("distance");
  RandomStream rng(3);
  const int n = 9;
  const double dt = 0.02;
  Configuration p = model().resting_posture();
  p[dof::kPelvisTransX] += 0.45;
  p[dof::kPelvisTransY] += 0.2;
  p[dof::kShoulderY1] += 0.8;
  FeatureContext c = base_context();
  c.partner = partner(p);
  Trajectory t = constant(model().resting_posture(), n, dt);
  for (int i = 0; i < n; ++i) {
    for (int d = 6; d < kNumDof; ++d) t.positions(d, i) += 0.2 * rng.normal();
  }
  const Vector phi = evaluate(set, t, c);
  KinematicsData a, b;
  forward_kinematics(model(), p, &b);
  const Point points[4] = {Point::pelvis, Point::wrist, Point::elbow, Point::shoulder};
  const char* names[4] = {"pelvis", "wrist", "elbow", "shoulder"};
  int nonzero = 0;
  for (int pa = 0; pa < 4; ++pa) {
    for (int pb = 0; pb < 4; ++pb) {
      double expected = 0;
      for (int i = 0; i < n; ++i) {
        forward_kinematics(model(), t.positions.col(i), &a);
        expected += reference_distance_map((a.point(points[pa]) - b.point(points[pb])).norm()) * dt;
      }
      const std::string name = std::string("distance/") + names[pa] + "-" + names[pb];
      EXPECT_NEAR(phi[set.index(name)], expected, 1e-12) << name;
      nonzero += expected > 0;
    }
  }
  EXPECT_GT(nonzero, 8);
}

// A forecast moving the partner along x: each waypoint sees its own state, so the sum equals the
// sum of one-waypoint evaluations against those states; a forecast repeating the static state is
// the static case bit for bit.
TEST(Distance, ForecastGivesEachWaypointItsPartnerState) {
  const FeatureSet set = group_set("distance");
  const int n = 15;
  const double dt = 0.04;
  Trajectory t = constant(model().resting_posture(), n, dt);
  t.positions.row(dof::kShoulderY1).setLinSpaced(-0.5, 0.3);
  std::vector<PartnerState> forecast;
  for (int i = 0; i < n; ++i) {
    Configuration p = model().resting_posture();
    p[dof::kPelvisTransX] += 0.3 + 0.03 * i;
    forecast.push_back(partner(p));
  }
  FeatureContext c = base_context();
  c.partner_forecast = forecast;
  const Vector phi = evaluate(set, t, c);
  Vector expected = Vector::Zero(set.size());
  for (int i = 0; i < n; ++i) {
    FeatureContext one = base_context();
    one.partner = forecast[std::size_t(i)];
    Trajectory waypoint;
    waypoint.dt = dt;
    waypoint.positions = t.positions.col(i);
    expected += evaluate(set, waypoint, one);
  }
  EXPECT_LT((phi - expected).lpNorm<Eigen::Infinity>(), 1e-12);
  EXPECT_GT(phi.sum(), 0.0);

  const std::vector<PartnerState> repeated(std::size_t(n), forecast[4]);
  FeatureContext static_context = base_context();
  static_context.partner = forecast[4];
  c.partner_forecast = repeated;
  EXPECT_TRUE((evaluate(set, t, c).array() == evaluate(set, t, static_context).array()).all());
}

}  // namespace
}  // namespace reachcast
