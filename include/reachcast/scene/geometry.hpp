#pragma once
/// Primitive shapes with exact signed distances (negative inside).

#include <string>

#include "reachcast/core/types.hpp"

namespace reachcast {

/// A sphere: the predicted arm is a chain of these.
struct Sphere {
  Vector3 centre = Vector3::Zero();
  double radius = 0.0;
};

/// A capsule: the segment a–b swept by a ball of `radius`.
struct Capsule {
  Vector3 a = Vector3::Zero(), b = Vector3::Zero();
  double radius = 0.0;
};

enum class ShapeType { box, cylinder, sphere, capsule };
/// "box", "cylinder", "sphere", "capsule".
const char* to_string(ShapeType type);

/// A static obstacle: a primitive placed in the world frame.
/// box: `size` are the full extents along the local axes; cylinder: `radius`, `length` along the
/// local z axis, centred; sphere: `radius`; capsule: `radius`, `length` of the inner segment
/// along local z, centred.
struct Obstacle {
  std::string name;
  ShapeType shape = ShapeType::box;
  Vector3 size = Vector3::Zero();
  double radius = 0.0;
  double length = 0.0;
  Vector3 position = Vector3::Zero();      ///< centre, world frame
  Matrix3 rotation = Matrix3::Identity();  ///< local → world

  /// Exact signed distance from a point to the surface (negative inside).
  double signed_distance(const Vector3& point) const;
  /// signed_distance(point), the same value, when it may be below `bound`; +infinity when it is
  /// certainly not (the squared distance shows it, and the square root is skipped).
  double signed_distance_within(const Vector3& point, double bound) const;
  /// Radius of the ball about `position` that contains the obstacle: ‖p − position‖ − radius is
  /// a lower bound of signed_distance(p), a cheap test that rules most obstacles out.
  double bounding_radius() const;
};

/// Exact signed distance between a point and a capsule's surface (a == b: a sphere).
double signed_distance(const Capsule& capsule, const Vector3& point);
/// The same when it may be below `bound`, +infinity when it is certainly not
/// (Obstacle::signed_distance_within).
double signed_distance_within(const Capsule& capsule, const Vector3& point, double bound);

/// Radius of the ball about the capsule's midpoint that contains it.
inline double bounding_radius(const Capsule& c) { return 0.5 * (c.b - c.a).norm() + c.radius; }

/// Exact signed distance between a point and a sphere's surface.
inline double signed_distance(const Sphere& sphere, const Vector3& point) {
  return (point - sphere.centre).norm() - sphere.radius;
}

/// Distance from a point to the segment a–b (a == b allowed).
double segment_distance(const Vector3& a, const Vector3& b, const Vector3& point);

/// Rotation of URDF roll-pitch-yaw angles: R = Rz(yaw)·Ry(pitch)·Rx(roll), local → parent.
Matrix3 rotation_from_rpy(double roll, double pitch, double yaw);

}  // namespace reachcast
