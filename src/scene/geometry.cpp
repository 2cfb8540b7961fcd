#include "reachcast/scene/geometry.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

#include "detail/distance_kernels.hpp"

namespace reachcast {
namespace {

constexpr double kInfinity = std::numeric_limits<double>::infinity();

// The distance of `parts` when it may be below `bound`, else +infinity: the relative margin
// covers the roundings of the square, of the bound and of the root, so the root (a long latency)
// is skipped only when the distance computed with it would not be below `bound` either.
double within(const detail::DistanceParts& parts, double bound) {
  const double rest = bound - parts.inside;  // the bound on sqrt(outside2)
  const bool above =
      rest > 0.0 ? parts.outside2 > rest * rest * (1.0 + 1e-12) : parts.outside2 > 0.0;
  return above ? kInfinity : detail::distance_of(parts);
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
  return detail::distance_of(
      detail::segment_parts(detail::segment_data(a, b), 0.0, point.x(), point.y(), point.z()));
}

double signed_distance(const Capsule& capsule, const Vector3& point) {
  return signed_distance_within(capsule, point, kInfinity);
}

double signed_distance_within(const Capsule& capsule, const Vector3& point, double bound) {
  return within(detail::segment_parts(detail::segment_data(capsule.a, capsule.b), capsule.radius,
                                      point.x(), point.y(), point.z()),
                bound);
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
  const double x = point.x(), y = point.y(), z = point.z();
  switch (shape) {
    case ShapeType::sphere:
      return within(detail::ball_parts(position, radius, x, y, z), bound);
    case ShapeType::capsule:
      return within(detail::segment_parts(detail::capsule_axis(*this), radius, x, y, z), bound);
    case ShapeType::box:
      return within(detail::box_parts(*this, x, y, z), bound);
    case ShapeType::cylinder:
      return within(detail::cylinder_parts(*this, x, y, z), bound);
  }
  return kInfinity;
}

}  // namespace reachcast
