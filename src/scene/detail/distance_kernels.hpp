#pragma once
// Signed distances of the scene's primitives at a point, written on scalars in one fixed order of
// operations and without branches on the point, so that the scalar queries (geometry.cpp) and the
// lane loops of the clearance query (clearance.cpp) compute the same values bit for bit, and the
// lane loops vectorise. The order of each sum is that of the Eigen expressions they replace
// (fixed-size reductions add left to right).

#include <algorithm>
#include <cmath>

#include "reachcast/scene/geometry.hpp"

namespace reachcast::detail {

/// A signed distance as sqrt(outside2) + inside: outside2 the squared distance to the
/// primitive's core (a point, a segment, a box), inside ≤ 0 what is subtracted (a radius, or the
/// depth inside a box).
struct DistanceParts {
  double outside2, inside;
};

inline double distance_of(const DistanceParts& p) { return std::sqrt(p.outside2) + p.inside; }

// The parts of an axis-aligned box from q = |local| − h on its N axes (3; 2 for the
// (radial, axial) form of a capped cylinder); zero extents degrade to point/segment distances.
template <int N>
inline DistanceParts box_parts(const double (&q)[N]) {
  double outside2 = 0.0, top = q[0];
  for (int i = 0; i < N; ++i) {
    const double o = std::max(q[i], 0.0);
    outside2 += o * o;
    if (i > 0) top = std::max(top, q[i]);
  }
  return {outside2, std::min(top, 0.0)};
}

// Rᵀ (p − position), each coordinate summed as Eigen's fixed-size product does.
inline void to_local(const Obstacle& o, double x, double y, double z, double (&local)[3]) {
  const double d0 = x - o.position.x(), d1 = y - o.position.y(), d2 = z - o.position.z();
  const Matrix3& r = o.rotation;
  for (int i = 0; i < 3; ++i) local[i] = (r(0, i) * d0 + r(1, i) * d1) + r(2, i) * d2;
}

inline DistanceParts box_parts(const Obstacle& o, double x, double y, double z) {
  double local[3];
  to_local(o, x, y, z, local);
  double q[3];
  for (int i = 0; i < 3; ++i) q[i] = std::abs(local[i]) - 0.5 * o.size[i];
  return box_parts(q);
}

inline DistanceParts cylinder_parts(const Obstacle& o, double x, double y, double z) {
  double local[3];
  to_local(o, x, y, z, local);
  const double q[2] = {std::sqrt(local[0] * local[0] + local[1] * local[1]) - o.radius,
                       std::abs(local[2]) - 0.5 * o.length};
  return box_parts(q);
}

inline DistanceParts ball_parts(const Vector3& c, double radius, double x, double y, double z) {
  const double d0 = x - c.x(), d1 = y - c.y(), d2 = z - c.z();
  return {(d0 * d0 + d1 * d1) + d2 * d2, -radius};
}

/// A segment a–b with its squared length, precomputed once per primitive.
struct SegmentData {
  Vector3 a, ab;
  double len2;
};

inline SegmentData segment_data(const Vector3& a, const Vector3& b) {
  const Vector3 ab = b - a;
  return {a, ab, (ab.x() * ab.x() + ab.y() * ab.y()) + ab.z() * ab.z()};
}

/// The segment's capsule of `radius`; a segment of zero length (len2 = 0) is its end point a.
inline DistanceParts segment_parts(
    const SegmentData& s, double radius, double x, double y, double z) {
  const double p0 = x - s.a.x(), p1 = y - s.a.y(), p2 = z - s.a.z();
  const double dot = (p0 * s.ab.x() + p1 * s.ab.y()) + p2 * s.ab.z();
  const double t = s.len2 > 0.0 ? std::clamp(dot / s.len2, 0.0, 1.0) : 0.0;
  const double d0 = x - (s.a.x() + t * s.ab.x()), d1 = y - (s.a.y() + t * s.ab.y()),
               d2 = z - (s.a.z() + t * s.ab.z());
  return {(d0 * d0 + d1 * d1) + d2 * d2, -radius};
}

/// The axis segment of a capsule obstacle (its centre ± length/2 along the local z axis).
inline SegmentData capsule_axis(const Obstacle& o) {
  const Vector3 half = (0.5 * o.length) * o.rotation.col(2);
  return segment_data(o.position - half, o.position + half);
}

}  // namespace reachcast::detail
