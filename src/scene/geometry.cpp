#include "reachcast/scene/geometry.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

namespace reachcast {
namespace {

constexpr double kInfinity = std::numeric_limits<double>::infinity();

// True if the distance whose square is `squared` is certainly above `bound`: the relative margin
// covers the roundings of the square, of the bound and of the root, so the root (a long latency)
// is skipped only when the distance computed with it would not be below `bound` either.
bool certainly_above(double squared, double bound) {
  if (!(bound > 0.0)) return squared > 0.0;
  return squared > bound * bound * (1.0 + 1e-12);
}

// Signed distance to an axis-aligned box from q = |local| − h on each of its n axes (3; 2 for the
// (radial, axial) form of a capped cylinder); zero extents degrade to point/segment distances.
// +infinity when it is certainly above `bound` (outside, and the outside distance shows it).
double box_distance(const double* q, int n, double bound) {
  double outside2 = 0.0, top = -kInfinity;
  for (int i = 0; i < n; ++i) {
    const double o = std::max(q[i], 0.0);
    outside2 += o * o;
    top = std::max(top, q[i]);
  }
  if (certainly_above(outside2, bound)) return kInfinity;
  return std::sqrt(outside2) + std::min(top, 0.0);
}

// Distance from `point` to the segment a–b minus `radius`, +infinity when certainly above `bound`.
double segment_distance_within(
    const Vector3& a, const Vector3& b, const Vector3& point, double radius, double bound) {
  const Vector3 ab = b - a;
  const double len2 = ab.squaredNorm();
  // a == b (or nearly): the projection parameter is meaningless, use the end point.
  const double t = len2 > 0.0 ? std::clamp((point - a).dot(ab) / len2, 0.0, 1.0) : 0.0;
  const double d2 = (point - (a + t * ab)).squaredNorm();
  if (certainly_above(d2, bound + radius)) return kInfinity;
  return std::sqrt(d2) - radius;
}

}  // namespace

const char* to_string(ShapeType type) {
  switch (type) {
    case ShapeType::box:
      return "box";
    case ShapeType::cylinder:
      return "cylinder";
    case ShapeType::sphere:
      return "sphere";
    case ShapeType::capsule:
      return "capsule";
  }
  return "unknown";
}

double segment_distance(const Vector3& a, const Vector3& b, const Vector3& point) {
  return segment_distance_within(a, b, point, 0.0, kInfinity);
}

double signed_distance(const Capsule& capsule, const Vector3& point) {
  return signed_distance_within(capsule, point, kInfinity);
}

double signed_distance_within(const Capsule& capsule, const Vector3& point, double bound) {
  return segment_distance_within(capsule.a, capsule.b, point, capsule.radius, bound);
}

Matrix3 rotation_from_rpy(double roll, double pitch, double yaw) {
  return (Eigen::AngleAxisd(yaw, Vector3::UnitZ()) * Eigen::AngleAxisd(pitch, Vector3::UnitY()) *
          Eigen::AngleAxisd(roll, Vector3::UnitX()))
      .toRotationMatrix();
}

double Obstacle::bounding_radius() const {
  switch (shape) {
    case ShapeType::box:
      return 0.5 * size.norm();
    case ShapeType::cylinder:
      return std::hypot(radius, 0.5 * length);
    case ShapeType::sphere:
      return radius;
    case ShapeType::capsule:
      return radius + 0.5 * length;
  }
  return std::numeric_limits<double>::infinity();
}

double Obstacle::signed_distance(const Vector3& point) const {
  return signed_distance_within(point, kInfinity);
}

double Obstacle::signed_distance_within(const Vector3& point, double bound) const {
  switch (shape) {
    case ShapeType::sphere: {
      const double d2 = (point - position).squaredNorm();
      if (certainly_above(d2, bound + radius)) return kInfinity;
      return std::sqrt(d2) - radius;
    }
    case ShapeType::capsule: {
      const Vector3 half = (0.5 * length) * rotation.col(2);
      return segment_distance_within(position - half, position + half, point, radius, bound);
    }
    case ShapeType::box: {
      // Rᵀ (point − position) on scalars, summed in the order of the Eigen expression: its vector
      // temporaries stalled on store-to-load forwarding in this hot path.
      const double d0 = point.x() - position.x(), d1 = point.y() - position.y(),
                   d2 = point.z() - position.z();
      double q[3];
      for (int i = 0; i < 3; ++i) {
        const double local = (rotation(0, i) * d0 + rotation(1, i) * d1) + rotation(2, i) * d2;
        q[i] = std::abs(local) - 0.5 * size[i];
      }
      return box_distance(q, 3, bound);
    }
    case ShapeType::cylinder: {
      const Vector3 local = rotation.transpose() * (point - position);
      const double q[2] = {std::abs(local.head<2>().norm()) - radius,
                           std::abs(local.z()) - 0.5 * length};
      return box_distance(q, 2, bound);
    }
  }
  return kInfinity;
}

}  // namespace reachcast
