// The obstacle term: the CHOMP potential, the broad phase against a brute force, the contact
// rule, a moving partner and a partner made of other primitives than capsules.
#include "reachcast/features/obstacle.hpp"

#include <cmath>

#include <gtest/gtest.h>

#include "feature_test_support.hpp"
#include "reachcast/core/random.hpp"

namespace reachcast {
namespace {

using testing::base_context;
using testing::box_at;
using testing::constant;
using testing::feature;
using testing::model;
using testing::partner;

constexpr double kPi = 3.14159265358979323846;

// Brute force without broad phase: every sphere against Scene::signed_distance and the
// partner's primitives; `depth` (optional) receives the deepest penetration per waypoint.
double brute_force_obstacle(const Trajectory& t,
                            const FeatureContext& c,
                            double eps,
                            bool* hit,
                            std::vector<double>* depth = nullptr) {
  const ArmSphereLayout layout = arm_sphere_layout(model());
  std::vector<Sphere> spheres(std::size_t(layout.total()));
  KinematicsData fk;
  double sum = 0;
  *hit = false;
  const Index n = t.num_waypoints();
  if (depth) depth->assign(std::size_t(n), 0.0);
  for (Index i = 0; i < n; ++i) {
    forward_kinematics(model(), t.positions.col(i), &fk);
    arm_spheres(model(), layout, fk, spheres.data());
    const bool window = c.contact.enabled && double(n - 1 - i) * t.dt <= c.contact.window + 1e-9;
    for (int j = 0; j < layout.total(); ++j) {
      const Vector3& centre = spheres[std::size_t(j)].centre;
      const bool hand = j >= layout.first_hand();
      double d = c.scene ? c.scene->signed_distance(centre, hand && window ? c.goal_obstacle : -1)
                         : INFINITY;
      if (c.has_partner()) {
        const PartnerState& p = c.partner_at(i);
        for (const Capsule& capsule : p.capsules) d = std::min(d, signed_distance(capsule, centre));
        for (const Obstacle& shape : p.shapes) d = std::min(d, shape.signed_distance(centre));
      }
      d -= spheres[std::size_t(j)].radius;
      if (d < 0) *hit = true;
      if (depth && d < 0) (*depth)[std::size_t(i)] = std::max((*depth)[std::size_t(i)], -d);
      double cost = 0;
      if (d < 0) {
        cost = -d + eps / 2;
      } else if (d < eps) {
        cost = (d - eps) * (d - eps) / (2 * eps);
      }
      sum += cost * t.dt;
    }
  }
  return sum;
}

TEST(Obstacle, PotentialIsTheChompPotential) {
  const double eps = 0.04;
  EXPECT_EQ(obstacle_potential(0.05, eps), 0.0);
  EXPECT_EQ(obstacle_potential(eps, eps), 0.0);
  EXPECT_NEAR(obstacle_potential(0.01, eps), 0.03 * 0.03 / 0.08, 1e-15);
  EXPECT_NEAR(obstacle_potential(0.0, eps), 0.02, 1e-15);
  EXPECT_NEAR(obstacle_potential(-0.1, eps), 0.12, 1e-15);
}

TEST(Obstacle, ZeroFarAwayPositiveInsideABox) {
  const FeatureSet set;
  const Configuration q = model().resting_posture();
  KinematicsData fk;
  forward_kinematics(model(), q, &fk);
  const Trajectory t = constant(q, 10, 0.05);
  FeatureWorkspace ws = set.make_workspace(10);
  Vector phi(set.size());

  const Scene far({box_at(fk.point(Point::palm) + Vector3(3, 0, 0), Vector3(1, 1, 1))});
  FeatureContext c = base_context();
  c.scene = &far;
  set.evaluate(t, c, &ws, phi);
  EXPECT_EQ(feature(set, phi, "obstacle/penetration"), 0.0);
  EXPECT_FALSE(ws.in_collision);

  const Scene into({box_at(fk.point(Point::palm), Vector3(0.1, 0.1, 0.1))});
  c.scene = &into;
  set.evaluate(t, c, &ws, phi);
  EXPECT_GT(feature(set, phi, "obstacle/penetration"), 0.0);
  EXPECT_TRUE(ws.in_collision);
  bool hit = false;
  EXPECT_NEAR(feature(set, phi, "obstacle/penetration"), brute_force_obstacle(t, c, 0.04, &hit),
              1e-12);
}

// Random arm motions around boxes, a cylinder and the partner: the broad phase must not change
// the value or the collision flag.
TEST(Obstacle, BroadPhaseMatchesBruteForce) {
  const FeatureSet set;
  KinematicsData fk;
  forward_kinematics(model(), model().resting_posture(), &fk);
  const Vector3 palm = fk.point(Point::palm), elbow = fk.point(Point::elbow);
  Obstacle cylinder;
  cylinder.shape = ShapeType::cylinder;
  cylinder.radius = 0.05;
  cylinder.length = 0.3;
  cylinder.position = elbow + Vector3(0.15, 0.1, 0);
  // At rest the palm's sphere (radius 0.05) is 0.03 m above the first box: inside ε, no contact.
  const Scene scene({box_at(palm + Vector3(0.05, 0, -0.105), Vector3(0.2, 0.3, 0.05)),
                     box_at(palm + Vector3(0, 0.3, 0), Vector3(0.1, 0.1, 0.4)), cylinder,
                     box_at(palm + Vector3(2, 0, 0), Vector3(0.1, 0.1, 0.1))});
  FeatureContext c = base_context();
  c.scene = &scene;
  Configuration p = model().resting_posture();
  p[dof::kPelvisTransX] += 0.6;
  p[dof::kPelvisRotZ] = kPi;
  c.partner = partner(p);
  c.goal_obstacle = 0;
  RandomStream rng(5);
  FeatureWorkspace ws = set.make_workspace(20);
  Vector phi(set.size());
  int collisions = 0, positive = 0;
  for (int trial = 0; trial < 40; ++trial) {
    Trajectory t = constant(model().resting_posture(), 20, 0.02);
    Configuration a;
    for (int d = 0; d < kNumDof; ++d) a[d] = d >= 12 ? 0.5 * rng.normal() : 0.0;
    for (int i = 0; i < 20; ++i) t.positions.col(i) += a * (i / 19.0);
    c.contact.enabled = trial % 2 == 0;
    set.evaluate(t, c, &ws, phi);
    bool hit = false;
    std::vector<double> depth;
    const double expected = brute_force_obstacle(t, c, 0.04, &hit, &depth);
    EXPECT_NEAR(feature(set, phi, "obstacle/penetration"), expected, 1e-12) << trial;
    EXPECT_EQ(ws.in_collision, hit) << trial;
    EXPECT_EQ(ws.penetration, depth) << trial;
    collisions += hit;
    positive += expected > 0;
  }
  EXPECT_GT(collisions, 3);
  EXPECT_LT(collisions, 40);
  EXPECT_GT(positive, collisions);
}

TEST(Obstacle, ContactRuleRemovesHandCostAtGoalOnlyAtTheEnd) {
  const FeatureSet set;
  const Configuration q = model().resting_posture();
  KinematicsData fk;
  forward_kinematics(model(), q, &fk);
  // A small box at the palm: it reaches the hand's spheres only, not the forearm's.
  const Scene scene({box_at(fk.point(Point::palm), Vector3(0.02, 0.02, 0.02))});
  const int n = 10;
  const Trajectory t = constant(q, n, 0.05);  // last 0.2 s: waypoints 5..9
  FeatureContext c = base_context();
  c.scene = &scene;
  c.goal_obstacle = 0;
  Vector w = Vector::Zero(set.size());
  w[set.index("obstacle/penetration")] = 1.0;
  FeatureWorkspace ws = set.make_workspace(n);
  Vector per(n), phi(set.size());

  c.contact.enabled = false;
  set.evaluate_weighted(t, c, w, &ws, per, phi);
  const double full = per[0];
  ASSERT_GT(full, 0.0);
  for (int i = 0; i < n; ++i) EXPECT_NEAR(per[i], full, 1e-15);

  c.contact.enabled = true;
  const double total = set.evaluate_weighted(t, c, w, &ws, per, phi);
  for (int i = 0; i < n; ++i) EXPECT_NEAR(per[i], i < 5 ? full : 0.0, 1e-15) << i;
  EXPECT_NEAR(total, 5 * full, 1e-14);
  EXPECT_TRUE(ws.in_collision);  // the early waypoints still penetrate

  // Another obstacle index is not exempt.
  c.goal_obstacle = -1;
  set.evaluate_weighted(t, c, w, &ws, per, phi);
  EXPECT_NEAR(per[n - 1], full, 1e-15);
}

// A robot-like partner made of one box: the arm costs and collides as with the same box in the
// scene (no goal obstacle, so the contact rule does not apply).
TEST(Obstacle, PartnerShapesCountLikeSceneObstacles) {
  const FeatureSet set = testing::group_set("obstacle");
  KinematicsData fk;
  forward_kinematics(model(), model().resting_posture(), &fk);
  const Obstacle box = box_at(fk.point(Point::wrist) + Vector3(0.02, 0, 0), Vector3(0.1, 0.1, 0.1));
  Trajectory t = constant(model().resting_posture(), 12, 0.05);
  t.positions.row(dof::kElbowZ).setLinSpaced(0.0, 0.6);
  const Scene scene({box});
  FeatureContext in_scene = base_context(), robot = base_context();
  in_scene.scene = &scene;
  PartnerState state;
  state.shapes = {box};
  robot.partner = state;
  FeatureWorkspace a = set.make_workspace(12), b = set.make_workspace(12);
  Vector phi_a(set.size()), phi_b(set.size());
  set.evaluate(t, in_scene, &a, phi_a);
  set.evaluate(t, robot, &b, phi_b);
  EXPECT_GT(phi_a[0], 0.0);
  EXPECT_EQ(phi_a[0], phi_b[0]);
  EXPECT_TRUE(b.in_collision);
  EXPECT_EQ(a.penetration, b.penetration);
}

// A partner walking into the arm over the trajectory: the forecast's per-waypoint collisions
// against a brute force that faces each waypoint with its state.
TEST(Obstacle, ForecastMatchesBruteForcePerWaypoint) {
  const FeatureSet set = testing::group_set("obstacle");
  const int n = 20;
  Trajectory t = constant(model().resting_posture(), n, 0.03);
  t.positions.row(dof::kShoulderY1).setLinSpaced(-0.4, 0.2);
  std::vector<PartnerState> forecast;
  for (int i = 0; i < n; ++i) {
    Configuration p = model().resting_posture();
    p[dof::kPelvisTransX] += 0.9 - 0.04 * i;
    p[dof::kPelvisRotZ] = kPi;
    forecast.push_back(partner(p));
  }
  FeatureContext c = base_context();
  c.partner_forecast = forecast;
  FeatureWorkspace ws = set.make_workspace(n);
  Vector phi(set.size());
  set.evaluate(t, c, &ws, phi);
  bool hit = false;
  std::vector<double> depth;
  EXPECT_NEAR(phi[0], brute_force_obstacle(t, c, 0.04, &hit, &depth), 1e-12);
  EXPECT_TRUE(hit);
  EXPECT_EQ(ws.in_collision, hit);
  EXPECT_EQ(ws.penetration, depth);
  EXPECT_EQ(depth.front(), 0.0);  // the partner starts far away
}

}  // namespace
}  // namespace reachcast
