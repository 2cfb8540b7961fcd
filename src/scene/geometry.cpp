#include "reachcast/scene/geometry.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

namespace reachcast {
namespace {

// Exact signed distance to an axis-aligned box of half extents h centred at the origin; also the
// 2-D (radial, axial) form of a capped cylinder. Zero extents degrade to point/segment distances.
template <int N>
double box_distance(const Eigen::Matrix<double, N, 1>& local,
                    const Eigen::Matrix<double, N, 1>& h) {
  const Eigen::Matrix<double, N, 1> q = local.cwiseAbs() - h;
  return q.cwiseMax(0.0).norm() + std::min(q.maxCoeff(), 0.0);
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
  const Vector3 ab = b - a;
  const double len2 = ab.squaredNorm();
  // a == b (or nearly): the projection parameter is meaningless, use the end point.
  const double t = len2 > 0.0 ? std::clamp((point - a).dot(ab) / len2, 0.0, 1.0) : 0.0;
  return (point - (a + t * ab)).norm();
}

double signed_distance(const Capsule& capsule, const Vector3& point) {
  return segment_distance(capsule.a, capsule.b, point) - capsule.radius;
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
  switch (shape) {
    case ShapeType::sphere:
      return (point - position).norm() - radius;
    case ShapeType::capsule: {
      const Vector3 half = (0.5 * length) * rotation.col(2);
      return segment_distance(position - half, position + half, point) - radius;
    }
    case ShapeType::box:
      return box_distance<3>(rotation.transpose() * (point - position), 0.5 * size);
    case ShapeType::cylinder: {
      const Vector3 local = rotation.transpose() * (point - position);
      return box_distance<2>(Eigen::Vector2d(local.head<2>().norm(), local.z()),
                             Eigen::Vector2d(radius, 0.5 * length));
    }
  }
  return std::numeric_limits<double>::infinity();
}

}  // namespace reachcast
