#include "reachcast/features/feature_set.hpp"

#include <atomic>
#include <cmath>
#include <cstdlib>
#include <set>

#include <gtest/gtest.h>

#include "reachcast/core/error.hpp"
#include "reachcast/core/random.hpp"

// Allocation counter: with glibc and no sanitizer, malloc is interposed for this test executable
// so that Eigen's and the standard library's heap use inside FeatureSet::evaluate* is seen.
#if defined(__GLIBC__) && !defined(__SANITIZE_ADDRESS__) && !defined(__SANITIZE_THREAD__)
#if defined(__has_feature)
#if !__has_feature(address_sanitizer) && !__has_feature(thread_sanitizer) && \
    !__has_feature(memory_sanitizer)
#define REACHCAST_COUNT_MALLOC 1
#endif
#else
#define REACHCAST_COUNT_MALLOC 1
#endif
#endif

namespace {
std::atomic<bool> g_count_allocations{false};
std::atomic<long> g_allocations{0};
}  // namespace
#if REACHCAST_COUNT_MALLOC
extern "C" void* __libc_malloc(size_t size);
extern "C" void* malloc(size_t size) noexcept {
  if (g_count_allocations.load(std::memory_order_relaxed)) ++g_allocations;
  return __libc_malloc(size);
}
#endif

namespace reachcast {
namespace {

constexpr double kPi = 3.14159265358979323846;

const HumanModel& model() {
  static const HumanModel m = HumanModel::load_default();
  return m;
}

FeatureContext base_context() {
  FeatureContext c;
  c.model = &model();
  return c;
}

Trajectory constant(const Configuration& q, Index n, double dt) {
  Trajectory t;
  t.positions = q.replicate(1, n);
  t.dt = dt;
  return t;
}

Vector evaluate(const FeatureSet& set, const Trajectory& t, const FeatureContext& c) {
  FeatureWorkspace ws = set.make_workspace(t.num_waypoints());
  Vector phi(set.size());
  set.evaluate(t, c, &ws, phi);
  return phi;
}

double feature(const FeatureSet& set, const Vector& phi, const char* name) {
  return phi[set.index(name)];
}

// The reference's distance map, written independently of the library.
double reference_distance_map(double d) { return d < 0.8 ? 5.0 * std::pow(6.0, -d / 0.16) : 0.0; }

// ---------------------------------------------------------------------------------------------
// Names

TEST(FeatureSet, NamesAreUniqueAndStable) {
  const FeatureSet set;
  ASSERT_EQ(set.size(), 37);
  const std::set<std::string> unique(set.names().begin(), set.names().end());
  EXPECT_EQ(unique.size(), 37u);
  EXPECT_EQ(set.index("smoothness/config_length"), 0);
  EXPECT_EQ(set.index("smoothness/config_jerk"), 3);
  EXPECT_EQ(set.index("smoothness/task_length"), 4);
  EXPECT_EQ(set.index("smoothness/task_jerk"), 7);
  EXPECT_EQ(set.index("distance/pelvis-pelvis"), 8);
  EXPECT_EQ(set.index("distance/pelvis-wrist"), 9);
  EXPECT_EQ(set.index("distance/wrist-elbow"), 8 + 4 + 2);
  EXPECT_EQ(set.index("distance/shoulder-shoulder"), 23);
  EXPECT_EQ(set.index("posture/TorsoX"), 24);
  EXPECT_EQ(set.index("posture/rShoulderY1"), 27);
  EXPECT_EQ(set.index("posture/rElbowZ"), 30);
  EXPECT_EQ(set.index("posture/rWristY"), 35);
  EXPECT_EQ(set.index("obstacle/penetration"), 36);
  EXPECT_EQ(set.names(), all_feature_names());
}

TEST(FeatureSet, UnknownAndDisabledNamesAreInputErrors) {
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
  o.smoothness = false;
  o.distance = false;
  const FeatureSet posture_only(o);
  EXPECT_EQ(posture_only.size(), 13);
  EXPECT_EQ(posture_only.index("posture/TorsoX"), 0);
  EXPECT_EQ(posture_only.index("obstacle/penetration"), 12);
  EXPECT_THROW(posture_only.index("distance/wrist-wrist"), InputError);
}

TEST(FeatureSet, OptionsAreValidated) {
  FeatureSetOptions o;
  o.obstacle_clearance = 0.0;
  EXPECT_THROW(FeatureSet{o}, InputError);
  o.obstacle_clearance = std::nan("");
  EXPECT_THROW(o.validate(), InputError);
  FeatureSetOptions none;
  none.smoothness = none.distance = none.posture = none.obstacle = false;
  EXPECT_THROW(none.validate(), InputError);
}

// ---------------------------------------------------------------------------------------------
// Smoothness

TEST(Smoothness, TrajectoryAtRestHasZeroTerms) {
  const FeatureSet set;
  FeatureContext c = base_context();
  Configuration q = model().resting_posture();
  q[dof::kPelvisTransX] = 1.2;
  q[dof::kElbowZ] += 0.4;
  const Trajectory t = constant(q, 30, 0.02);
  for (int with_history = 0; with_history < 2; ++with_history) {
    c.history = with_history ? Matrix(q.replicate(1, 7)) : Matrix();
    const Vector phi = evaluate(set, t, c);
    for (int k = 0; k < kNumSmoothnessFeatures; ++k) EXPECT_EQ(phi[k], 0.0) << set.names()[k];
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
  EXPECT_NEAR(feature(set, phi, "smoothness/config_length"), (n - 1) * s2, 1e-12);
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
// path is a straight line at the same speed: the task terms follow the same hand computation.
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
  EXPECT_NEAR(feature(set, phi, "smoothness/task_length"), (n - 1) * speed * dt, 1e-12);
  EXPECT_NEAR(feature(set, phi, "smoothness/task_velocity"), dt * v2 * ((n - 1) + 0.25), 1e-10);
  EXPECT_NEAR(feature(set, phi, "smoothness/task_acceleration"), 2.0 * v2 / (9.0 * dt), 1e-8);
  EXPECT_NEAR(feature(set, phi, "smoothness/task_jerk"), v2 / (18.0 * dt * dt * dt), 1e-6);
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
  FeatureSetOptions o;
  o.distance = o.posture = o.obstacle = false;
  const FeatureSet set(o);
  Trajectory t;
  t.dt = 0.1;
  t.positions = Matrix::Zero(kNumDof, 3);
  t.positions(5, 1) = 0.1;
  t.positions(7, 1) = 0.2;
  t.positions.col(2) = t.positions.col(1);
  t.positions(0, 2) = 0.3;
  const Vector phi = evaluate(set, t, base_context());
  EXPECT_NEAR(phi[0], 0.01 + 0.04 + 0.09, 1e-15);
}

// Independent re-implementation of the task-space terms on a random smooth trajectory with
// history: forward kinematics of every padded configuration, then the stencils written out.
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

  std::vector<Vector3> x;  // padded wrist path
  KinematicsData fk;
  for (int i = h - 3; i < h + n; ++i) {
    forward_kinematics(model(), all.col(i), &fk);
    x.push_back(fk.point(Point::wrist));
  }
  for (int k = 0; k < 3; ++k) x.push_back(x.back());
  double length = 0, vel = 0, acc = 0, jerk = 0, cfg_vel = 0;
  for (int i = 3; i < n + 3; ++i) {
    if (i < n + 2) length += (x[i + 1] - x[i]).norm();
    vel += ((x[i + 1] - x[i - 1]) / (2 * dt)).squaredNorm() * dt;
    acc += ((x[i - 2] - x[i - 1] - x[i + 1] + x[i + 2]) / (3 * dt * dt)).squaredNorm() * dt;
    jerk +=
        ((-x[i - 3] + x[i - 2] + x[i - 1] - x[i + 1] - x[i + 2] + x[i + 3]) / (6 * dt * dt * dt))
            .squaredNorm() *
        dt;
    const int j = i - 3 + h;  // column of waypoint i − 3 in `all`
    const Vector next = j + 1 < h + n ? Vector(all.col(j + 1)) : Vector(all.col(h + n - 1));
    cfg_vel += ((next - all.col(j - 1)) / (2 * dt)).squaredNorm() * dt;
  }
  EXPECT_NEAR(feature(set, phi, "smoothness/task_length"), length, 1e-12);
  EXPECT_NEAR(feature(set, phi, "smoothness/task_velocity"), vel, 1e-9 * vel);
  EXPECT_NEAR(feature(set, phi, "smoothness/task_acceleration"), acc, 1e-9 * acc);
  EXPECT_NEAR(feature(set, phi, "smoothness/task_jerk"), jerk, 1e-8 * jerk);
  EXPECT_NEAR(feature(set, phi, "smoothness/config_velocity"), cfg_vel, 1e-9 * cfg_vel);
}

// ---------------------------------------------------------------------------------------------
// Distances and posture

TEST(Distance, PartnerShiftedByHalfAMetreGivesKnownPelvisTerm) {
  const FeatureSet set;
  const int n = 12;
  const double dt = 0.05;
  const Configuration q = model().resting_posture();
  FeatureContext c = base_context();
  EXPECT_TRUE(evaluate(set, constant(q, n, dt), c).segment(8, 16).isZero(0.0));
  c.has_partner = true;
  c.partner = q;
  c.partner[dof::kPelvisTransX] += 0.5;
  const Vector phi = evaluate(set, constant(q, n, dt), c);
  EXPECT_NEAR(feature(set, phi, "distance/pelvis-pelvis"),
              n * dt * 5.0 * std::pow(6.0, -0.5 / 0.16), 1e-12);
  // Beyond 0.8 m nothing counts.
  c.partner[dof::kPelvisTransX] += 5.0;
  EXPECT_TRUE(evaluate(set, constant(q, n, dt), c).segment(8, 16).isZero(0.0));
}

TEST(Distance, AllSixteenTermsMatchDirectForwardKinematics) {
  const FeatureSet set;
  RandomStream rng(3);
  const int n = 9;
  const double dt = 0.02;
  FeatureContext c = base_context();
  c.has_partner = true;
  c.partner = model().resting_posture();
  c.partner[dof::kPelvisTransX] += 0.45;
  c.partner[dof::kPelvisTransY] += 0.2;
  c.partner[dof::kShoulderY1] += 0.8;
  Trajectory t = constant(model().resting_posture(), n, dt);
  for (int i = 0; i < n; ++i) {
    for (int d = 6; d < kNumDof; ++d) t.positions(d, i) += 0.2 * rng.normal();
  }
  const Vector phi = evaluate(set, t, c);
  KinematicsData a, b;
  forward_kinematics(model(), c.partner, &b);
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

TEST(Posture, OffsetOnOneDofGivesNdtDelta) {
  const FeatureSet set;
  const int n = 17;
  const double dt = 0.03, delta = -0.37;
  for (int m = 0; m < kNumPostureFeatures; ++m) {
    const int d = posture_dofs()[m];
    Configuration q = model().resting_posture();
    q[d] += delta;
    Vector phi = evaluate(set, constant(q, n, dt), base_context());
    for (int k = 0; k < kNumPostureFeatures; ++k) {
      EXPECT_NEAR(phi[24 + k], k == m ? n * dt * std::abs(delta) : 0.0, 1e-12);
    }
    // Circular DoFs: a full turn changes nothing.
    ASSERT_TRUE(model().is_circular(d));
    q[d] += 2 * kPi;
    phi = evaluate(set, constant(q, n, dt), base_context());
    EXPECT_NEAR(phi[24 + m], n * dt * std::abs(delta), 1e-12);
    q[d] -= 6 * kPi;
    phi = evaluate(set, constant(q, n, dt), base_context());
    EXPECT_NEAR(phi[24 + m], n * dt * std::abs(delta), 1e-12);
  }
}

// ---------------------------------------------------------------------------------------------
// Obstacles

Obstacle box_at(const Vector3& centre, const Vector3& size, const std::string& name = "box") {
  Obstacle o;
  o.name = name;
  o.shape = ShapeType::box;
  o.size = size;
  o.position = centre;
  return o;
}

// Brute force without broad phase: every sphere against Scene::signed_distance and the
// partner's body.
double brute_force_obstacle(const Trajectory& t, const FeatureContext& c, double eps, bool* hit) {
  const ArmSphereLayout layout = arm_sphere_layout(model());
  std::vector<Sphere> spheres(layout.total());
  KinematicsData fk, pfk;
  PartnerBody body;
  if (c.has_partner) {
    forward_kinematics(model(), c.partner, &pfk);
    body = partner_body(model(), pfk);
  }
  double sum = 0;
  *hit = false;
  const Index n = t.num_waypoints();
  for (Index i = 0; i < n; ++i) {
    forward_kinematics(model(), t.positions.col(i), &fk);
    arm_spheres(model(), layout, fk, spheres.data());
    const bool window = c.contact.enabled && (n - 1 - i) * t.dt <= c.contact.window + 1e-9;
    for (int j = 0; j < layout.total(); ++j) {
      const bool hand = j >= layout.first_hand();
      double d = c.scene ? c.scene->signed_distance(spheres[j].centre,
                                                    hand && window ? c.goal_obstacle : -1)
                         : INFINITY;
      if (c.has_partner) d = std::min(d, signed_distance(body, spheres[j].centre));
      d -= spheres[j].radius;
      if (d < 0) *hit = true;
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
  c.has_partner = true;
  c.partner = model().resting_posture();
  c.partner[dof::kPelvisTransX] += 0.6;
  c.partner[dof::kPelvisRotZ] = kPi;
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
    const double expected = brute_force_obstacle(t, c, 0.04, &hit);
    EXPECT_NEAR(feature(set, phi, "obstacle/penetration"), expected, 1e-12) << trial;
    EXPECT_EQ(ws.in_collision, hit) << trial;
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

// ---------------------------------------------------------------------------------------------
// Weighted evaluation

TEST(FeatureSet, PerWaypointCostsSumToWeightedFeatures) {
  const FeatureSet set;
  KinematicsData fk;
  forward_kinematics(model(), model().resting_posture(), &fk);
  const Scene scene({box_at(fk.point(Point::palm) + Vector3(0.02, 0, 0), Vector3(0.1, 0.1, 0.1))});
  FeatureContext c = base_context();
  c.scene = &scene;
  c.has_partner = true;
  c.partner = model().resting_posture();
  c.partner[dof::kPelvisTransX] += 0.5;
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
  Vector ws_only = Vector::Zero(set.size());
  ws_only.head(kNumSmoothnessFeatures) = w.head(kNumSmoothnessFeatures);
  set.evaluate_weighted(t, c, ws_only, &ws, per, phi);
  for (int i = 0; i < n; ++i) EXPECT_NEAR(per[i], ws_only.dot(phi) / n, 1e-9 * per[0]);
}

TEST(FeatureSet, DisabledGroupsKeepTheOtherValues) {
  const FeatureSet full;
  FeatureSetOptions o;
  o.smoothness = false;
  o.obstacle = false;
  const FeatureSet part(o);
  FeatureContext c = base_context();
  c.has_partner = true;
  c.partner = model().resting_posture();
  c.partner[dof::kPelvisTransY] += 0.4;
  Trajectory t = constant(model().resting_posture(), 8, 0.1);
  t.positions.row(dof::kElbowZ).setLinSpaced(0.0, 1.0);
  const Vector a = evaluate(full, t, c), b = evaluate(part, t, c);
  ASSERT_EQ(b.size(), 28);
  EXPECT_EQ(b, a.segment(8, 28));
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
  c.has_partner = true;
  c.partner = model().resting_posture();
  c.partner[dof::kPelvisTransX] += 0.5;
  c.goal_obstacle = 0;
  c.history = model().resting_posture().replicate(1, 7);
  const int n = 100;
  Trajectory t = constant(model().resting_posture(), n, 0.01);
  t.positions.row(dof::kShoulderY1).setLinSpaced(-0.6, 0.4);
  const Vector w = Vector::Ones(set.size());
  FeatureWorkspace ws = set.make_workspace(n);
  Vector per(n), phi(set.size());
  set.evaluate_weighted(t, c, w, &ws, per, phi);  // first call may size buffers
  g_allocations = 0;
  g_count_allocations = true;
  for (int r = 0; r < 5; ++r) {
    set.evaluate_weighted(t, c, w, &ws, per, phi);
    set.evaluate(t, c, &ws, phi);
  }
  g_count_allocations = false;
  EXPECT_EQ(g_allocations.load(), 0);
  // The counter works.
  g_count_allocations = true;
  static void* volatile sink = nullptr;
  sink = std::malloc(32);
  g_count_allocations = false;
  std::free(sink);
  EXPECT_EQ(g_allocations.load(), 1);
}

}  // namespace
}  // namespace reachcast
