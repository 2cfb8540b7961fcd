// The feature set as the ordered sum of its terms: names and order from the registry, options,
// the weighted per-waypoint decomposition, and allocation-free evaluation.
#include "reachcast/features/feature_set.hpp"

#include <cmath>
#include <set>

#include <gtest/gtest.h>

#include "feature_test_support.hpp"
#include "reachcast/core/error.hpp"
#include "reachcast/core/random.hpp"
#include "reachcast/features/obstacle.hpp"
#include "reachcast/features/posture.hpp"
#include "support/allocation_counter.hpp"

namespace reachcast {
namespace {

using testing::base_context;
using testing::box_at;
using testing::constant;
using testing::evaluate;
using testing::model;
using testing::partner;

// ---------------------------------------------------------------------------------------------
// Names

TEST(FeatureSet, IsTheRegisteredTermsInRegistryOrder) {
  const FeatureSet set;
  ASSERT_EQ(set.terms().size(), registered_terms().size());
  std::vector<std::string> names;
  for (std::size_t t = 0; t < set.terms().size(); ++t) {
    const auto term = registered_terms()[t](FeatureSetOptions{});
    EXPECT_EQ(set.terms()[t]->group(), term->group());
    EXPECT_EQ(set.offset(int(t)), int(names.size()));
    for (const auto& name : term->names()) {
      EXPECT_EQ(name.rfind(term->group() + "/", 0), 0u) << name;
      EXPECT_EQ(set.term_of(int(names.size())), int(t));
      names.push_back(name);
    }
  }
  EXPECT_EQ(set.names(), names);
  EXPECT_EQ(set.names(), all_feature_names());
  const std::set<std::string> unique(names.begin(), names.end());
  EXPECT_EQ(unique.size(), names.size());
  for (int k = 0; k < set.size(); ++k) EXPECT_EQ(set.index(set.names()[std::size_t(k)]), k);
  // The groups of the T-RO stack, in the order weights files and tables use.
  EXPECT_EQ(set.groups(),
            (std::vector<std::string>{"smoothness", "distance", "posture", "obstacle"}));
  // Names that weights files refer to.
  for (const char* name : {"smoothness/config_length", "smoothness/task_jerk",
                           "distance/wrist-elbow", "posture/rElbowZ", "obstacle/penetration"}) {
    EXPECT_GE(set.find(name), 0) << name;
  }
}

TEST(FeatureSet, UnknownAndAbsentNamesAreInputErrors) {
  const FeatureSet set;
  try {
    set.index("smoothness/snap");
    FAIL();
  } catch (const InputError& e) {
    const std::string m = e.what();
    EXPECT_NE(m.find("smoothness/snap"), std::string::npos) << m;
    EXPECT_NE(m.find("smoothness/config_length"), std::string::npos) << m;
  }
  FeatureSetOptions o;
  o.groups = {"posture", "obstacle"};
  const FeatureSet posture_only(o);
  const PostureTerm posture;
  EXPECT_EQ(posture_only.size(), posture.size() + 1);
  EXPECT_EQ(posture_only.index(posture.names().front()), 0);
  EXPECT_EQ(posture_only.index("obstacle/penetration"), posture.size());
  EXPECT_EQ(posture_only.find("distance/wrist-wrist"), -1);
  EXPECT_THROW(posture_only.index("distance/wrist-wrist"), InputError);
}

TEST(FeatureSet, OptionsAreValidated) {
  FeatureSetOptions o;
  o.obstacle_clearance = 0.0;
  EXPECT_THROW(FeatureSet{o}, InputError);
  o.obstacle_clearance = std::nan("");
  EXPECT_THROW(o.validate(), InputError);
  FeatureSetOptions unknown;
  unknown.groups = {"smoothness", "snap"};
  try {
    unknown.validate();
    FAIL();
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("snap"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("posture"), std::string::npos) << e.what();
  }
  FeatureSetOptions twice;
  twice.groups = {"posture", "posture"};
  EXPECT_THROW(twice.validate(), InputError);
  EXPECT_THROW(FeatureSet(std::vector<std::shared_ptr<const FeatureTerm>>{}), InputError);
  const auto posture = std::make_shared<const PostureTerm>();
  EXPECT_THROW(FeatureSet({posture, posture}), InputError);
}

// The obstacle clearance reaches the obstacle term.
TEST(FeatureSet, ObstacleClearanceReachesTheTerm) {
  FeatureSetOptions o;
  o.obstacle_clearance = 0.07;
  const FeatureSet set(o);
  const auto& term =
      dynamic_cast<const ObstacleTerm&>(*set.terms()[std::size_t(set.find_group("obstacle"))]);
  EXPECT_EQ(term.clearance(), 0.07);
}

// ---------------------------------------------------------------------------------------------
// Weighted evaluation

TEST(FeatureSet, PerWaypointCostsSumToWeightedFeatures) {
  const FeatureSet set;
  KinematicsData fk;
  forward_kinematics(model(), model().resting_posture(), &fk);
  const Scene scene({box_at(fk.point(Point::palm) + Vector3(0.02, 0, 0), Vector3(0.1, 0.1, 0.1))});
  FeatureContext c = base_context();
  c.scene = &scene;
  Configuration p = model().resting_posture();
  p[dof::kPelvisTransX] += 0.5;
  c.partner = partner(p);
  c.history = model().resting_posture().replicate(1, 2);
  RandomStream rng(9);
  const int n = 30;
  Trajectory t = constant(model().resting_posture(), n, 0.03);
  Configuration a;
  for (int d = 0; d < kNumDof; ++d) a[d] = 0.3 * rng.normal();
  for (int i = 0; i < n; ++i) t.positions.col(i) += a * std::sin(i / 10.0);
  Vector w(set.size());
  for (int k = 0; k < set.size(); ++k) w[k] = rng.uniform();
  FeatureWorkspace ws = set.make_workspace(n);
  Vector per(n), phi(set.size()), phi2(set.size());
  const double total = set.evaluate_weighted(t, c, w, &ws, per, phi);
  set.evaluate(t, c, &ws, phi2);
  EXPECT_EQ(phi, phi2);
  EXPECT_NEAR(total, w.dot(phi), 1e-9 * std::abs(total));
  EXPECT_NEAR(per.sum(), total, 1e-9 * std::abs(total));
  EXPECT_GT(phi[set.index("obstacle/penetration")], 0.0);
  // The smoothness share is the same on every waypoint.
  const int smoothness = set.find_group("smoothness");
  const int count = set.terms()[std::size_t(smoothness)]->size();
  Vector ws_only = Vector::Zero(set.size());
  ws_only.segment(set.offset(smoothness), count) = w.segment(set.offset(smoothness), count);
  set.evaluate_weighted(t, c, ws_only, &ws, per, phi);
  for (int i = 0; i < n; ++i) EXPECT_NEAR(per[i], ws_only.dot(phi) / n, 1e-9 * per[0]);
}

TEST(FeatureSet, DisabledGroupsKeepTheOtherValues) {
  const FeatureSet full;
  FeatureSetOptions o;
  o.groups = {"posture", "distance"};  // any order: Φ keeps the registry's
  const FeatureSet part(o);
  FeatureContext c = base_context();
  Configuration p = model().resting_posture();
  p[dof::kPelvisTransY] += 0.4;
  c.partner = partner(p);
  Trajectory t = constant(model().resting_posture(), 8, 0.1);
  t.positions.row(dof::kElbowZ).setLinSpaced(0.0, 1.0);
  const Vector a = evaluate(full, t, c), b = evaluate(part, t, c);
  EXPECT_EQ(part.groups(), (std::vector<std::string>{"distance", "posture"}));
  ASSERT_EQ(b.size(), part.size());
  for (int k = 0; k < part.size(); ++k) {
    EXPECT_EQ(b[k], a[full.index(part.names()[std::size_t(k)])]) << part.names()[std::size_t(k)];
  }
  EXPECT_GT(b.head(full.terms()[std::size_t(full.find_group("distance"))]->size()).sum(), 0.0);
}

// The gated evaluation: a rejected trajectory keeps only the collision terms' values (and the
// collision result the test saw); an accepted one equals evaluate() exactly.
// evaluate_within rejects exactly when some waypoint penetrates deeper than allowed (by the full
// evaluation's depths), and otherwise equals evaluate(), phi and collision outputs alike.
TEST(FeatureSet, EvaluateWithinRejectsOnlyDeeperPenetration) {
  const FeatureSet set;
  KinematicsData fk;
  forward_kinematics(model(), model().resting_posture(), &fk);
  const Scene scene({box_at(fk.point(Point::palm), Vector3(0.1, 0.1, 0.1))});  // the palm is in it
  FeatureContext c = base_context();
  c.scene = &scene;
  Configuration p = model().resting_posture();
  p[dof::kPelvisTransX] += 0.5;
  c.partner = partner(p);
  const int n = 20;
  Trajectory t = constant(model().resting_posture(), n, 0.05);
  t.positions.row(dof::kElbowZ).setLinSpaced(0.0, 0.6);
  FeatureWorkspace ws = set.make_workspace(n);
  Vector full(set.size()), gated(set.size());
  set.evaluate(t, c, &ws, full);
  ASSERT_TRUE(ws.in_collision);
  const std::vector<double> depth = ws.penetration;
  int deepest = 0;
  for (int i = 1; i < n; ++i) deepest = depth[size_t(i)] > depth[size_t(deepest)] ? i : deepest;
  ASSERT_GT(depth[size_t(deepest)], 0.0);

  // Allowed exactly the depths: accepted, and the same as evaluate().
  gated.setConstant(7.0);
  ws.penetration.assign(size_t(n), 9.0);
  EXPECT_TRUE(set.evaluate_within(t, c, &ws, gated, depth));
  EXPECT_EQ(gated, full);
  EXPECT_EQ(ws.penetration, depth);
  EXPECT_TRUE(ws.in_collision);

  // Slightly less at any one penetrating waypoint: rejected.
  for (int i = 0; i < n; ++i) {
    if (depth[size_t(i)] == 0.0) continue;
    std::vector<double> allowed = depth;
    allowed[size_t(i)] = std::nextafter(depth[size_t(i)], 0.0);
    EXPECT_FALSE(set.evaluate_within(t, c, &ws, gated, allowed)) << "waypoint " << i;
  }
  // Nothing allowed: rejected; more than the depths: accepted.
  EXPECT_FALSE(set.evaluate_within(t, c, &ws, gated, std::vector<double>(size_t(n), 0.0)));
  EXPECT_TRUE(set.evaluate_within(t, c, &ws, gated, std::vector<double>(size_t(n), 1.0)));
  EXPECT_EQ(gated, full);
  EXPECT_THROW(set.evaluate_within(t, c, &ws, gated, std::vector<double>(size_t(n - 1), 1.0)),
               std::invalid_argument);
}

// The check lists clearances below 0 instead of ε: on random arms that graze the box, it rejects
// exactly the trajectories whose full evaluation penetrates deeper than allowed.
TEST(FeatureSet, PenetrationCheckAgreesWithTheFullEvaluation) {
  const FeatureSet set;
  KinematicsData fk;
  forward_kinematics(model(), model().resting_posture(), &fk);
  const Scene scene(
      {box_at(fk.point(Point::palm) + Vector3(0.05, 0.0, 0.0), Vector3(0.1, 0.1, 0.1))});
  FeatureContext c = base_context();
  c.scene = &scene;
  const int n = 30;
  FeatureWorkspace ws = set.make_workspace(n);
  Vector phi(set.size());
  RandomStream rng(3);
  const std::vector<double> allowed(size_t(n), 0.01);
  int colliding = 0, rejected = 0;
  for (int trial = 0; trial < 200; ++trial) {
    Trajectory t = constant(model().resting_posture(), n, 0.05);
    for (const int d : {dof::kShoulderX, dof::kShoulderY2, dof::kElbowZ, dof::kTorsoZ}) {
      const double a = 0.4 * rng.normal(), b = 0.4 * rng.normal();
      t.positions.row(d).array() += Eigen::ArrayXd::LinSpaced(n, a, b);
    }
    set.evaluate(t, c, &ws, phi);
    bool deeper = false;
    for (int i = 0; i < n; ++i) deeper = deeper || ws.penetration[size_t(i)] > allowed[size_t(i)];
    colliding += ws.in_collision;
    rejected += deeper;
    ASSERT_EQ(set.evaluate_within(t, c, &ws, phi, allowed), !deeper) << "trial " << trial;
  }
  EXPECT_GT(rejected, 10);  // both outcomes, and collisions shallower than allowed
  EXPECT_LT(rejected, 190);
  EXPECT_GT(colliding, rejected);
}

TEST(FeatureSet, EvaluationDoesNotAllocate) {
#if !REACHCAST_COUNT_MALLOC
  GTEST_SKIP() << "malloc cannot be interposed in this build (sanitizer or not glibc)";
#endif
  const FeatureSet set;
  KinematicsData fk;
  forward_kinematics(model(), model().resting_posture(), &fk);
  const Scene scene({box_at(fk.point(Point::palm), Vector3(0.1, 0.1, 0.1))});
  FeatureContext c = base_context();
  c.scene = &scene;
  Configuration p = model().resting_posture();
  p[dof::kPelvisTransX] += 0.5;
  c.partner = partner(p);
  c.goal_obstacle = 0;
  c.history = model().resting_posture().replicate(1, 7);
  const int n = 100;
  Trajectory t = constant(model().resting_posture(), n, 0.01);
  t.positions.row(dof::kShoulderY1).setLinSpaced(-0.6, 0.4);
  const Vector w = Vector::Ones(set.size());
  FeatureWorkspace ws = set.make_workspace(n);
  Vector per(n), phi(set.size());
  set.evaluate_weighted(t, c, w, &ws, per, phi);  // first call may size buffers
  EXPECT_EQ(testing::allocations_of([&] {
              for (int r = 0; r < 5; ++r) {
                set.evaluate_weighted(t, c, w, &ws, per, phi);
                set.evaluate(t, c, &ws, phi);
              }
            }),
            0);
  // The counter works.
  static void* volatile sink = nullptr;
  EXPECT_EQ(testing::allocations_of([] { sink = std::malloc(32); }), 1);
  std::free(sink);
}

}  // namespace
}  // namespace reachcast
