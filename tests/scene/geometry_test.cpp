#include "reachcast/scene/geometry.hpp"

#include <cmath>
#include <functional>
#include <numbers>
#include <vector>

#include <gtest/gtest.h>

#include "reachcast/core/random.hpp"
#include "support/tolerance.hpp"

namespace reachcast {
namespace {

constexpr double kPi = std::numbers::pi;

// Points on a circle of `radius` in the plane z = `z`, at most `step` apart (one point if the
// circle is degenerate).
void circle(double radius, double z, double step, std::vector<Vector3>* out) {
  const int n = std::max(1, int(std::ceil(2 * kPi * radius / step)));
  for (int i = 0; i < n; ++i) {
    const double a = 2 * kPi * i / n;
    out->emplace_back(radius * std::cos(a), radius * std::sin(a), z);
  }
}

// Evenly spaced values from lo to hi, at most `step` apart, ends included.
std::vector<double> grid(double lo, double hi, double step) {
  const int n = std::max(1, int(std::ceil((hi - lo) / step)));
  std::vector<double> v;
  for (int i = 0; i <= n; ++i) v.push_back(lo + (hi - lo) * i / n);
  return v;
}

// Lat-long samples of a hemisphere (upper if sign > 0) of `radius` centred at (0, 0, z0).
void hemisphere(double radius, double z0, double sign, double step, std::vector<Vector3>* out) {
  for (double polar : grid(0, 0.5 * kPi, step / radius)) {
    const size_t first = out->size();
    circle(radius * std::sin(polar), 0, step, out);
    for (size_t i = first; i < out->size(); ++i)
      (*out)[i].z() = z0 + sign * radius * std::cos(polar);
  }
}

// A surface sampled in the obstacle's local frame, with an inside test written independently
// of the library's distance code. Any surface point lies within `step` of some sample.
struct Sampled {
  std::vector<Vector3> surface;
  std::function<bool(const Vector3&)> inside;
};

Sampled sample(const Obstacle& o, double step) {
  Sampled s;
  const double r = o.radius, hl = 0.5 * o.length;
  switch (o.shape) {
    case ShapeType::box: {
      const Vector3 h = 0.5 * o.size;
      for (int k = 0; k < 3; ++k) {
        const int a = (k + 1) % 3, b = (k + 2) % 3;
        for (double u : grid(-h[a], h[a], step)) {
          for (double v : grid(-h[b], h[b], step)) {
            for (double side : {-1.0, 1.0}) {
              Vector3 p;
              p[k] = side * h[k];
              p[a] = u;
              p[b] = v;
              s.surface.push_back(p);
            }
          }
        }
      }
      s.inside = [h](const Vector3& p) { return (p.cwiseAbs() - h).maxCoeff() < 0; };
      break;
    }
    case ShapeType::cylinder:
      for (double z : grid(-hl, hl, step)) circle(r, z, step, &s.surface);
      for (double rho : grid(0, r, step)) {
        circle(rho, -hl, step, &s.surface);
        circle(rho, hl, step, &s.surface);
      }
      s.inside = [r, hl](const Vector3& p) {
        return std::hypot(p.x(), p.y()) < r && std::abs(p.z()) < hl;
      };
      break;
    case ShapeType::sphere:
      hemisphere(r, 0, 1, step, &s.surface);
      hemisphere(r, 0, -1, step, &s.surface);
      s.inside = [r](const Vector3& p) { return p.norm() < r; };
      break;
    case ShapeType::capsule:
      for (double z : grid(-hl, hl, step)) circle(r, z, step, &s.surface);
      hemisphere(r, hl, 1, step, &s.surface);
      hemisphere(r, -hl, -1, step, &s.surface);
      s.inside = [r, hl](const Vector3& p) {
        return (std::abs(p.z()) <= hl && std::hypot(p.x(), p.y()) < r) ||
               (p - Vector3(0, 0, hl)).norm() < r || (p - Vector3(0, 0, -hl)).norm() < r;
      };
      break;
  }
  return s;
}

Vector3 random_vector(RandomStream& rng, double half_width) {
  return Vector3(rng.uniform() - 0.5, rng.uniform() - 0.5, rng.uniform() - 0.5) * 2 * half_width;
}

Matrix3 random_rotation(RandomStream& rng) {
  return rotation_from_rpy(2 * kPi * rng.uniform(), 2 * kPi * rng.uniform(),
                           2 * kPi * rng.uniform());
}

std::vector<Obstacle> test_obstacles(RandomStream& rng) {
  std::vector<Obstacle> list(4);
  list[0].shape = ShapeType::box;
  list[0].size = Vector3(0.3, 0.2, 0.1);
  list[1].shape = ShapeType::cylinder;
  list[1].radius = 0.08;
  list[1].length = 0.25;
  list[2].shape = ShapeType::sphere;
  list[2].radius = 0.12;
  list[3].shape = ShapeType::capsule;
  list[3].radius = 0.06;
  list[3].length = 0.2;
  for (auto& o : list) {
    o.name = to_string(o.shape);
    o.position = random_vector(rng, 1.0);
    o.rotation = random_rotation(rng);
  }
  return list;
}

// Brute force: the exact distance is at most the distance to the nearest surface sample and at
// least that minus the sampling step; its sign agrees with the independent inside test.
TEST(Geometry, PrimitivesMatchBruteForceSurfaceSampling) {
  RandomStream rng(11);
  constexpr double kStep = 0.003;
  for (const Obstacle& o : test_obstacles(rng)) {
    const Sampled s = sample(o, kStep);
    int inside = 0;
    for (int trial = 0; trial < 600; ++trial) {
      // Half the points near the shape, so that many fall inside.
      const Vector3 local = random_vector(rng, trial % 2 ? 0.3 : 0.12);
      const Vector3 p = o.position + o.rotation * local;
      double brute = std::numeric_limits<double>::infinity();
      for (const Vector3& q : s.surface) brute = std::min(brute, (local - q).norm());
      const double d = o.signed_distance(p);
      EXPECT_LE(std::abs(d), brute + 1e-12) << o.name << " at " << local.transpose();
      EXPECT_GE(std::abs(d), brute - kStep) << o.name << " at " << local.transpose();
      if (std::abs(d) > 1e-9) {
        EXPECT_EQ(d < 0, s.inside(local)) << o.name;
      }
      inside += d < 0;
    }
    EXPECT_GE(inside, 50) << o.name << ": too few inside points to test the inside branch";
  }
}

// signed_distance_within(p, bound): the exact distance, to the bit, whenever that is below the
// bound; +infinity only when the distance is not below it; and it does skip, also for bounds
// within rounding of the distance.
TEST(Geometry, DistanceWithinABoundIsExactBelowItAndInfiniteOnlyAboveIt) {
  RandomStream rng(13);
  for (const Obstacle& o : test_obstacles(rng)) {
    const Capsule capsule{o.position, o.position + o.rotation.col(2) * o.length, o.radius};
    int skipped = 0, exact = 0;
    for (int trial = 0; trial < 4000; ++trial) {
      const Vector3 p = o.position + o.rotation * random_vector(rng, 0.5);
      const double d = o.signed_distance(p), dc = signed_distance(capsule, p);
      const double u = rng.uniform();
      // Bounds far from the distance, and within a few roundings of it, of either sign.
      const double bound = trial % 4 == 0   ? d * (1.0 + (u - 0.5) * 1e-15)
                           : trial % 4 == 1 ? d + (u - 0.5) * 1e-3
                                            : 0.6 * (u - 0.3);
      const double within = o.signed_distance_within(p, bound);
      const double within_c = signed_distance_within(capsule, p, bound);
      if (within == std::numeric_limits<double>::infinity()) {
        EXPECT_GE(d, bound) << o.name << " at bound " << bound;
        ++skipped;
      } else {
        EXPECT_EQ(within, d) << o.name;
        exact += d < bound;
      }
      if (within_c == std::numeric_limits<double>::infinity()) {
        EXPECT_GE(dc, bound) << "capsule at bound " << bound;
      } else {
        EXPECT_EQ(within_c, dc);
      }
    }
    EXPECT_GT(skipped, 1000) << o.name;
    EXPECT_GT(exact, 500) << o.name;
  }
}

TEST(Geometry, DistanceIsOneLipschitzAndZeroOnTheSurface) {
  RandomStream rng(12);
  for (const Obstacle& o : test_obstacles(rng)) {
    for (int trial = 0; trial < 2000; ++trial) {
      const Vector3 p = o.position + random_vector(rng, 0.3);
      const Vector3 q = p + random_vector(rng, 0.05);
      EXPECT_LE(std::abs(o.signed_distance(p) - o.signed_distance(q)), (p - q).norm() + 1e-12)
          << o.name;
    }
    const Sampled s = sample(o, 0.02);
    for (const Vector3& local : s.surface) {
      EXPECT_NEAR(o.signed_distance(o.position + o.rotation * local), 0.0, testing::kRoundoff)
          << o.name;
    }
  }
}

// The bounding ball contains the shape (‖p − position‖ − R never exceeds the distance) and is the
// smallest ball about `position` that does (some surface point lies on it).
TEST(Geometry, BoundingRadiusBoundsTheDistanceTightly) {
  RandomStream rng(14);
  for (const Obstacle& o : test_obstacles(rng)) {
    const double r = o.bounding_radius();
    for (int trial = 0; trial < 2000; ++trial) {
      const Vector3 p = o.position + random_vector(rng, 0.6);
      EXPECT_LE((p - o.position).norm() - r, o.signed_distance(p) + 1e-12) << o.name;
    }
    double farthest = 0;
    for (const Vector3& local : sample(o, 0.003).surface)
      farthest = std::max(farthest, local.norm());
    EXPECT_NEAR(farthest, r, 0.003) << o.name;
  }
  Capsule c{Vector3(0.1, 0.2, 0.3), Vector3(0.4, -0.1, 0.5), 0.05};
  for (int trial = 0; trial < 500; ++trial) {
    const Vector3 p = random_vector(rng, 0.8);
    EXPECT_LE((p - 0.5 * (c.a + c.b)).norm() - bounding_radius(c), signed_distance(c, p) + 1e-12);
  }
}

TEST(Geometry, RigidMotionOfPointAndObstacleKeepsTheDistance) {
  RandomStream rng(13);
  for (Obstacle o : test_obstacles(rng)) {
    for (int trial = 0; trial < 200; ++trial) {
      const Vector3 p = o.position + random_vector(rng, 0.3);
      const Matrix3 r = random_rotation(rng);
      const Vector3 t = random_vector(rng, 2.0);
      Obstacle moved = o;
      moved.position = r * o.position + t;
      moved.rotation = r * o.rotation;
      EXPECT_NEAR(moved.signed_distance(r * p + t), o.signed_distance(p), testing::kRoundoff)
          << o.name;
    }
  }
}

TEST(Geometry, CapsuleStructAgreesWithCapsuleObstacle) {
  RandomStream rng(14);
  const Obstacle o = test_obstacles(rng)[3];
  const Vector3 half = 0.5 * o.length * o.rotation.col(2);
  const Capsule c{o.position - half, o.position + half, o.radius};
  for (int trial = 0; trial < 500; ++trial) {
    const Vector3 p = o.position + random_vector(rng, 0.3);
    EXPECT_NEAR(signed_distance(c, p), o.signed_distance(p), testing::kRoundoff);
  }
}

TEST(Geometry, DegenerateShapesGiveFiniteDistances) {
  RandomStream rng(15);
  const Vector3 centre(0.3, -0.2, 0.5);
  const Capsule ball{centre, centre, 0.1};
  const Sphere sphere{centre, 0.1};
  Obstacle point_box;  // zero extents: distance to a point
  point_box.position = centre;
  Obstacle point_cylinder = point_box, point_capsule = point_box;
  point_cylinder.shape = ShapeType::cylinder;
  point_capsule.shape = ShapeType::capsule;
  for (int trial = 0; trial < 200; ++trial) {
    const Vector3 p = centre + random_vector(rng, 0.3);
    EXPECT_NEAR(signed_distance(ball, p), signed_distance(sphere, p), testing::kUlps);
    for (const Obstacle* o : {&point_box, &point_cylinder, &point_capsule}) {
      EXPECT_NEAR(o->signed_distance(p), (p - centre).norm(), testing::kUlps);
    }
  }
  // Exactly at the degenerate centre: no 0/0.
  EXPECT_EQ(signed_distance(ball, centre), -0.1);
  EXPECT_EQ(segment_distance(centre, centre, centre), 0.0);
  for (const Obstacle* o : {&point_box, &point_cylinder, &point_capsule}) {
    EXPECT_EQ(o->signed_distance(centre), 0.0);
  }
  // A flat box (zero thickness) is a rectangle: distance to it from its own plane's inside is 0.
  Obstacle plate = point_box;
  plate.size = Vector3(0.2, 0.2, 0.0);
  EXPECT_EQ(plate.signed_distance(centre + Vector3(0.05, 0, 0)), 0.0);
  EXPECT_NEAR(plate.signed_distance(centre + Vector3(0.05, 0, 0.3)), 0.3, testing::kUlps);
}

// URDF convention: R = Rz(yaw)·Ry(pitch)·Rx(roll), checked against written-out elementary matrices.
TEST(Geometry, RollPitchYawFollowsUrdf) {
  const double roll = 0.3, pitch = -0.7, yaw = 2.1;
  auto rx = [](double a) {
    Matrix3 m;
    m << 1, 0, 0, 0, std::cos(a), -std::sin(a), 0, std::sin(a), std::cos(a);
    return m;
  };
  auto ry = [](double a) {
    Matrix3 m;
    m << std::cos(a), 0, std::sin(a), 0, 1, 0, -std::sin(a), 0, std::cos(a);
    return m;
  };
  auto rz = [](double a) {
    Matrix3 m;
    m << std::cos(a), -std::sin(a), 0, std::sin(a), std::cos(a), 0, 0, 0, 1;
    return m;
  };
  EXPECT_LT((rotation_from_rpy(roll, pitch, yaw) - rz(yaw) * ry(pitch) * rx(roll)).norm(), 1e-15);
  // A long box turned by yaw = 90°: its long axis lies along world y.
  Obstacle bar;
  bar.size = Vector3(1.0, 0.1, 0.1);
  bar.rotation = rotation_from_rpy(0, 0, 0.5 * kPi);
  EXPECT_NEAR(bar.signed_distance(Vector3(0, 0.7, 0)), 0.2, testing::kRoundoff);
  EXPECT_NEAR(bar.signed_distance(Vector3(0.7, 0, 0)), 0.65, testing::kRoundoff);
}

}  // namespace
}  // namespace reachcast
