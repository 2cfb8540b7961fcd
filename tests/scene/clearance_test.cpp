// The arm-against-world clearance query against a brute force over every sphere and collider.

#include "reachcast/scene/clearance.hpp"

#include <cmath>
#include <limits>

#include <gtest/gtest.h>

#include "reachcast/core/random.hpp"
#include "scene/detail/clearance_with.hpp"

namespace reachcast {
namespace {

constexpr double kInfinity = std::numeric_limits<double>::infinity();

const HumanModel& model() {
  static const HumanModel m = HumanModel::load_default();
  return m;
}

// Indices of the spheres arm_clearance listed, in order.
std::vector<int> listed_spheres(const ArmSphereLayout& layout, const ClearanceWorkspace& ws) {
  const int first[4] = {0, layout.upper_arm, layout.first_hand(), layout.total()};
  std::vector<int> spheres;
  for (int s = 0; s < 3; ++s) {
    if (ws.listed_segments & (1 << s)) {
      for (int j = first[s]; j < first[s + 1]; ++j) spheres.push_back(j);
    }
  }
  return spheres;
}

Obstacle box_at(const Vector3& centre, const Vector3& size) {
  Obstacle o;
  o.name = "box";
  o.shape = ShapeType::box;
  o.size = size;
  o.position = centre;
  return o;
}

struct World {
  Scene scene;
  PartnerState partner;
};

// Boxes and a cylinder around the resting arm, a partner with its capsules and a robot-like box.
const World& world() {
  static const World w = [] {
    KinematicsData fk;
    forward_kinematics(model(), model().resting_posture(), &fk);
    const Vector3 palm = fk.point(Point::palm), elbow = fk.point(Point::elbow);
    Obstacle cylinder;
    cylinder.name = "cylinder";
    cylinder.shape = ShapeType::cylinder;
    cylinder.radius = 0.05;
    cylinder.length = 0.3;
    cylinder.position = elbow + Vector3(0.15, 0.1, 0);
    World out;
    out.scene = Scene({box_at(palm + Vector3(0.05, 0, -0.105), Vector3(0.2, 0.3, 0.05)),
                       box_at(palm + Vector3(0, 0.3, 0), Vector3(0.1, 0.1, 0.4)), cylinder,
                       box_at(palm + Vector3(2, 0, 0), Vector3(0.1, 0.1, 0.1))});
    Configuration q = model().resting_posture();
    q[dof::kPelvisTransX] += 0.6;
    q[dof::kPelvisRotZ] = 3.14159265358979323846;
    out.partner = human_partner_state(model(), q);
    out.partner.shapes.push_back(box_at(palm + Vector3(0.2, -0.2, 0.1), Vector3(0.1, 0.1, 0.1)));
    // A ball and a tilted capsule: the remaining primitive kinds.
    Obstacle ball;
    ball.shape = ShapeType::sphere;
    ball.radius = 0.06;
    ball.position = elbow + Vector3(-0.1, -0.08, 0.05);
    Obstacle capsule;
    capsule.shape = ShapeType::capsule;
    capsule.radius = 0.04;
    capsule.length = 0.25;
    capsule.position = palm + Vector3(-0.1, 0.12, 0.05);
    capsule.rotation = rotation_from_rpy(0.7, -0.4, 0.3);
    out.partner.shapes.push_back(ball);
    out.partner.shapes.push_back(capsule);
    return out;
  }();
  return w;
}

// Clearance of every arm sphere by brute force: every obstacle, capsule and shape.
std::vector<double> brute_force(const ArmSphereLayout& layout,
                                const KinematicsData& fk,
                                int hand_skip) {
  std::vector<Sphere> spheres(std::size_t(layout.total()));
  arm_spheres(model(), layout, fk, spheres.data());
  std::vector<double> out;
  for (int j = 0; j < layout.total(); ++j) {
    const Sphere& s = spheres[std::size_t(j)];
    const bool hand = j >= layout.first_hand();
    double d = kInfinity;
    const auto& obstacles = world().scene.obstacles();
    for (int o = 0; o < int(obstacles.size()); ++o) {
      if (hand && o == hand_skip) continue;
      d = std::min(d, obstacles[std::size_t(o)].signed_distance(s.centre) - s.radius);
    }
    for (const Capsule& c : world().partner.capsules) {
      d = std::min(d, signed_distance(c, s.centre) - s.radius);
    }
    for (const Obstacle& o : world().partner.shapes) {
      d = std::min(d, o.signed_distance(s.centre) - s.radius);
    }
    out.push_back(d);
  }
  return out;
}

ColliderSet colliders() {
  ColliderSet set;
  set.add(world().scene);
  set.add(world().partner);
  return set;
}

TEST(ColliderSet, SceneFirstThenPartnerCapsulesThenShapes) {
  const ColliderSet set = colliders();
  const int num_scene = int(world().scene.obstacles().size());
  ASSERT_EQ(set.size(), num_scene + kNumPartnerCapsules + 3);
  for (int c = 0; c < set.size(); ++c) {
    EXPECT_EQ(set[c].scene_index, c < num_scene ? c : -1);
    EXPECT_EQ(set[c].capsule != nullptr, c >= num_scene && c < num_scene + kNumPartnerCapsules);
  }
}

// Random arm configurations: with an infinite threshold every sphere is listed with its exact
// clearance; with a finite one the listed spheres are exact below the threshold and the others
// are at least the threshold away. Exact means equal to the bit, for every kernel variant this
// CPU runs and with the model's layout and a finer one (segments of more spheres than one
// lane block).
void expect_brute_force_clearance(detail::SimdKernel kernel, const ArmSphereLayout& layout) {
  SCOPED_TRACE(testing::Message() << "kernel " << int(kernel) << ", " << layout.total()
                                  << " spheres");
  const ColliderSet set = colliders();
  ClearanceWorkspace ws;
  ws.reserve(layout, set.size());
  RandomStream rng(5);
  KinematicsData fk;
  int penetrating = 0, within = 0;
  for (int trial = 0; trial < 200; ++trial) {
    Configuration q = model().resting_posture();
    for (int d = dof::kShoulderY1; d < kNumDof; ++d) q[d] += 0.6 * rng.normal();
    forward_kinematics(model(), q, &fk);
    const int skip = trial % 3 == 0 ? 0 : -1;
    const std::vector<double> expected = brute_force(layout, fk, skip);
    const double exact =
        detail::arm_clearance_with(kernel, layout, fk.points[0].data(), set, skip, kInfinity, &ws);
    ASSERT_EQ(std::size_t(ws.num_listed), expected.size());
    ASSERT_EQ(listed_spheres(layout, ws).size(), expected.size());
    double smallest = kInfinity;
    for (std::size_t k = 0; k < expected.size(); ++k) {
      EXPECT_EQ(ws.clearance[k], expected[k]) << trial << " sphere " << k;
      smallest = std::min(smallest, expected[k]);
    }
    EXPECT_EQ(exact, smallest);
    penetrating += smallest < 0;

    const double threshold = 0.04;
    const double near =
        detail::arm_clearance_with(kernel, layout, fk.points[0].data(), set, skip, threshold, &ws);
    std::vector<bool> listed(expected.size(), false);
    const std::vector<int> spheres = listed_spheres(layout, ws);
    ASSERT_EQ(spheres.size(), std::size_t(ws.num_listed));
    for (std::size_t k = 0; k < spheres.size(); ++k) {
      const int j = spheres[k];
      listed[std::size_t(j)] = true;
      if (expected[std::size_t(j)] < threshold) {
        EXPECT_EQ(ws.clearance[k], expected[std::size_t(j)]) << trial << " sphere " << j;
      } else {
        EXPECT_GE(ws.clearance[k], threshold);
      }
    }
    for (std::size_t j = 0; j < expected.size(); ++j) {
      if (!listed[j]) {
        EXPECT_GE(expected[j], threshold) << trial << " sphere " << j;
      }
      within += expected[j] < threshold;
    }
    EXPECT_EQ(near < threshold ? near : threshold, std::min(smallest, threshold));
  }
  // The trials exercise both outcomes.
  EXPECT_GT(penetrating, 10);
  EXPECT_LT(penetrating, 190);
  EXPECT_GT(within, 100);
}

TEST(ArmClearance, MatchesBruteForce) {
  using detail::SimdKernel;
  const ArmSphereLayout layout = arm_sphere_layout(model());
  ArmSphereLayout fine = layout;
  fine.upper_arm = 2 * layout.upper_arm + 3;
  fine.forearm = 2 * layout.forearm + 1;
  fine.hand = 9;
  int kernels_run = 0;
  for (const SimdKernel kernel :
       {SimdKernel::best, SimdKernel::baseline, SimdKernel::avx, SimdKernel::avx512}) {
    if (!detail::simd_supported(kernel)) continue;
    ++kernels_run;
    expect_brute_force_clearance(kernel, layout);
    expect_brute_force_clearance(kernel, fine);
  }
  EXPECT_GE(kernels_run, 2);
}

TEST(ArmClearance, HandSkipsOnlyTheGivenSceneObstacle) {
  const ArmSphereLayout layout = arm_sphere_layout(model());
  KinematicsData fk;
  forward_kinematics(model(), model().resting_posture(), &fk);
  ColliderSet set;
  const Scene scene({box_at(fk.point(Point::palm), Vector3(0.05, 0.05, 0.05))});
  set.add(scene);
  ClearanceWorkspace ws;
  EXPECT_LT(arm_clearance(model(), layout, fk.points[0].data(), set, -1, 0.04, &ws), 0.0);
  EXPECT_FALSE(arm_clearance(model(), layout, fk.points[0].data(), set, 0, 0.04, &ws) < 0.04);
  // A partner shape at the same place is not the goal obstacle: never skipped.
  PartnerState partner;
  partner.shapes = scene.obstacles();
  ColliderSet with_partner;
  with_partner.add(partner);
  EXPECT_LT(arm_clearance(model(), layout, fk.points[0].data(), with_partner, 0, 0.04, &ws), 0.0);
}

TEST(ArmClearance, NothingToCollideWithListsNothing) {
  const ArmSphereLayout layout = arm_sphere_layout(model());
  KinematicsData fk;
  forward_kinematics(model(), model().resting_posture(), &fk);
  ClearanceWorkspace ws;
  EXPECT_EQ(arm_clearance(model(), layout, fk.points[0].data(), ColliderSet{}, -1, kInfinity, &ws),
            kInfinity);
  EXPECT_EQ(ws.num_listed, 0);
}

}  // namespace
}  // namespace reachcast
