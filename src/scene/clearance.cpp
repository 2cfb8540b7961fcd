#include "reachcast/scene/clearance.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

#include "detail/clearance_with.hpp"
#include "detail/distance_kernels.hpp"
#include "reachcast/core/error.hpp"

namespace reachcast {
namespace {

// Rounding margin (m) of the broad phase's bounding balls: keeps them conservative.
constexpr double kBoundMargin = 1e-9;
constexpr double kInfinity = std::numeric_limits<double>::infinity();

// The spheres of a segment are processed kLanes at a time, structure of arrays.
constexpr int kLanes = 8;

struct LanePoints {
  double x[kLanes], y[kLanes], z[kLanes];
};

// Signed distances of one collider at the lanes' points: the values of its scalar query
// (distance_kernels.hpp), all lanes computed, no early exit.
[[gnu::always_inline]] inline void lane_distances(const Collider& col,
                                                  const LanePoints& p,
                                                  double* out) {
  using namespace detail;
  if (col.capsule) {
    const SegmentData segment = segment_data(col.capsule->a, col.capsule->b);
    for (int b = 0; b < kLanes; ++b) {
      out[b] = distance_of(segment_parts(segment, col.capsule->radius, p.x[b], p.y[b], p.z[b]));
    }
    return;
  }
  const Obstacle& o = *col.shape;
  switch (o.shape) {
    case ShapeType::box:
      for (int b = 0; b < kLanes; ++b) out[b] = distance_of(box_parts(o, p.x[b], p.y[b], p.z[b]));
      return;
    case ShapeType::cylinder:
      for (int b = 0; b < kLanes; ++b) {
        out[b] = distance_of(cylinder_parts(o, p.x[b], p.y[b], p.z[b]));
      }
      return;
    case ShapeType::sphere:
      for (int b = 0; b < kLanes; ++b) {
        out[b] = distance_of(ball_parts(o.position, o.radius, p.x[b], p.y[b], p.z[b]));
      }
      return;
    case ShapeType::capsule: {
      const SegmentData axis = capsule_axis(o);
      for (int b = 0; b < kLanes; ++b) {
        out[b] = distance_of(segment_parts(axis, o.radius, p.x[b], p.y[b], p.z[b]));
      }
      return;
    }
  }
}

Eigen::Map<const Vector3> centre_of(const double* joint_centres, Point p) {
  return Eigen::Map<const Vector3>(joint_centres + 3 * int(p));
}

}  // namespace

void ColliderSet::add(const Scene& scene) {
  const auto& obstacles = scene.obstacles();
  for (int o = 0; o < int(obstacles.size()); ++o) {
    const Obstacle& obstacle = obstacles[std::size_t(o)];
    colliders_.push_back({obstacle.position, obstacle.bounding_radius(), &obstacle, nullptr, o});
  }
}

void ColliderSet::add(const PartnerState& partner) {
  for (const Capsule& capsule : partner.capsules) {
    colliders_.push_back(
        {0.5 * (capsule.a + capsule.b), bounding_radius(capsule), nullptr, &capsule, -1});
  }
  for (const Obstacle& shape : partner.shapes) {
    colliders_.push_back({shape.position, shape.bounding_radius(), &shape, nullptr, -1});
  }
}

void ClearanceWorkspace::reserve(const ArmSphereLayout& layout, int colliders) {
  const auto spheres_count = std::size_t(layout.total());
  if (clearance.size() < spheres_count) clearance.resize(spheres_count);
  near.reserve(std::size_t(colliders));
  active.reserve(std::size_t(colliders));
  active_distance.reserve(std::size_t(colliders));
}

namespace {

[[gnu::always_inline]] inline double clearance_of(const ArmSphereLayout& layout,
                                                  const double* joint_centres,
                                                  const ColliderSet& colliders,
                                                  int hand_skip,
                                                  double threshold,
                                                  ClearanceWorkspace* workspace) {
  ClearanceWorkspace& ws = *workspace;
  ws.num_listed = 0;
  ws.listed_segments = 0;
  double smallest = std::numeric_limits<double>::infinity();
  if (colliders.empty()) return smallest;
  if (ws.clearance.size() < std::size_t(layout.total())) ws.reserve(layout, colliders.size());

  // Segment s of the arm runs from joint centre s to joint centre s + 1 of `joints` (shoulder,
  // elbow, wrist, palm: arm_spheres), with spheres [first[s], first[s + 1]).
  const Eigen::Map<const Vector3> joints[4] = {
      centre_of(joint_centres, Point::shoulder), centre_of(joint_centres, Point::elbow),
      centre_of(joint_centres, Point::wrist), centre_of(joint_centres, Point::palm)};
  const int first[4] = {0, layout.upper_arm, layout.first_hand(), layout.total()};

  // Arm-level broad phase: a ball around the four joint centres of the arm contains the
  // segments, so the ball grown by the largest sphere radius contains every arm sphere;
  // colliders whose bounding ball is farther than the threshold from it are skipped for all
  // segments.
  Vector3 low = joints[0], high = joints[0];
  for (int k = 1; k < 4; ++k) {
    low = low.cwiseMin(joints[k]);
    high = high.cwiseMax(joints[k]);
  }
  const Vector3 arm_centre = 0.5 * (low + high);
  double arm_far2 = 0.0;
  for (const auto& x : joints) arm_far2 = std::max(arm_far2, (x - arm_centre).squaredNorm());
  const double arm_radius = std::sqrt(arm_far2) + layout.largest_radius + kBoundMargin;
  ws.near.clear();
  for (int c = 0; c < colliders.size(); ++c) {
    const Collider& col = colliders[c];
    const double reach = arm_radius + col.bound + threshold;
    if ((arm_centre - col.centre).squaredNorm() < reach * reach) ws.near.push_back(c);
  }

  for (int s = 0; s < 3 && !ws.near.empty(); ++s) {
    const int begin = first[s], end = first[s + 1];
    if (begin >= end) continue;
    // Bounding ball of the segment's spheres, from the segment's end points: the spheres lie on
    // the segment with the segment's radius, so the midpoint's ball of half the length plus that
    // radius (plus a rounding margin) contains them all.
    const Vector3 centre = 0.5 * (joints[s] + joints[s + 1]);
    const double radius =
        0.5 * (joints[s + 1] - joints[s]).norm() + layout.radius[s] + kBoundMargin;
    // Bounding balls, then the exact signed distance s_c at the segment's centre: a sphere at
    // distance o from the centre has clearance ≥ s_c − o − r, so segments and spheres that
    // cannot come within the threshold skip. A skipped collider's distance is ≥ the threshold or
    // not below the clearance found, so the listed clearance is the minimum either way.
    ws.active.clear();
    ws.active_distance.clear();
    const int skip = s == 2 ? hand_skip : -1;
    for (const int c : ws.near) {
      const Collider& col = colliders[c];
      if (skip >= 0 && col.scene_index == skip) continue;
      const double reach = radius + col.bound + threshold;
      if ((centre - col.centre).squaredNorm() >= reach * reach) continue;
      const double sd = col.signed_distance_within(centre, threshold + radius);
      if (sd - radius >= threshold) continue;
      ws.active.push_back(c);
      ws.active_distance.push_back(sd);
    }
    if (ws.active.empty()) continue;
    // Nearest colliders first: each sphere finds its minimum early, and once a collider's lower
    // bound reaches the threshold or the clearance found, so do all after it. The minimum does
    // not depend on the order.
    for (std::size_t a = 1; a < ws.active.size(); ++a) {
      const double d = ws.active_distance[a];
      const int c = ws.active[a];
      std::size_t b = a;
      for (; b > 0 && ws.active_distance[b - 1] > d; --b) {
        ws.active_distance[b] = ws.active_distance[b - 1];
        ws.active[b] = ws.active[b - 1];
      }
      ws.active_distance[b] = d;
      ws.active[b] = c;
    }
    ws.listed_segments |= 1 << s;
    // The segment's spheres, evenly spaced from joint s to joint s + 1 (arm_segment_spheres),
    // kLanes at a time; missing lanes repeat the last sphere. A sphere at distance o from the
    // centre has clearance ≥ s_c − o − r for each collider: the colliders are taken nearest first
    // until none can bring a lane's clearance below min(threshold, clearance found).
    const int count = end - begin;
    const double r = layout.radius[s];
    const Vector3 from = joints[s], step = joints[s + 1] - joints[s];
    for (int chunk = 0; chunk < count; chunk += kLanes) {
      LanePoints p;
      double reach[kLanes], clearance[kLanes], distance[kLanes];
      for (int b = 0; b < kLanes; ++b) {
        const int k = std::min(chunk + b, count - 1);
        const double t = count > 1 ? double(k) / double(count - 1) : 0.0;
        p.x[b] = from.x() + t * step.x();
        p.y[b] = from.y() + t * step.y();
        p.z[b] = from.z() + t * step.z();
        const double dx = p.x[b] - centre.x(), dy = p.y[b] - centre.y(), dz = p.z[b] - centre.z();
        reach[b] = std::sqrt((dx * dx + dy * dy) + dz * dz) + r;
        clearance[b] = kInfinity;
      }
      for (std::size_t a = 0; a < ws.active.size(); ++a) {
        // Lane b needs collider a while s_a − reach_b < min(threshold, clearance_b).
        double needed = -kInfinity;
        for (int b = 0; b < kLanes; ++b) {
          needed = std::max(needed, std::min(threshold, clearance[b]) + reach[b]);
        }
        if (!(ws.active_distance[a] < needed)) break;  // nor the farther ones
        lane_distances(colliders[ws.active[a]], p, distance);
        for (int b = 0; b < kLanes; ++b) clearance[b] = std::min(clearance[b], distance[b] - r);
      }
      const int lanes = std::min(kLanes, count - chunk);
      for (int b = 0; b < lanes; ++b) {
        ws.clearance[std::size_t(ws.num_listed)] = clearance[b];
        ++ws.num_listed;
        smallest = std::min(smallest, clearance[b]);
      }
    }
  }
  return smallest;
}

using ClearanceFunction = double (*)(
    const ArmSphereLayout&, const double*, const ColliderSet&, int, double, ClearanceWorkspace*);

// The query compiled for baseline x86-64, AVX and AVX-512: the lane loops 2, 4 or 8 doubles wide
// (simd.hpp).
double clearance_baseline(const ArmSphereLayout& layout,
                          const double* joint_centres,
                          const ColliderSet& colliders,
                          int hand_skip,
                          double threshold,
                          ClearanceWorkspace* workspace) {
  return clearance_of(layout, joint_centres, colliders, hand_skip, threshold, workspace);
}

#ifdef REACHCAST_SIMD_CLONES
__attribute__((target("avx"))) double clearance_avx(const ArmSphereLayout& layout,
                                                    const double* joint_centres,
                                                    const ColliderSet& colliders,
                                                    int hand_skip,
                                                    double threshold,
                                                    ClearanceWorkspace* workspace) {
  return clearance_of(layout, joint_centres, colliders, hand_skip, threshold, workspace);
}

__attribute__((target("avx512f"))) double clearance_avx512(const ArmSphereLayout& layout,
                                                           const double* joint_centres,
                                                           const ColliderSet& colliders,
                                                           int hand_skip,
                                                           double threshold,
                                                           ClearanceWorkspace* workspace) {
  return clearance_of(layout, joint_centres, colliders, hand_skip, threshold, workspace);
}
#else
constexpr auto clearance_avx = clearance_baseline;
constexpr auto clearance_avx512 = clearance_baseline;
#endif

using ClearanceFunction = double (*)(
    const ArmSphereLayout&, const double*, const ColliderSet&, int, double, ClearanceWorkspace*);

ClearanceFunction clearance_function(detail::SimdKernel kernel) {
  return detail::simd_variant<ClearanceFunction>(kernel, clearance_baseline, clearance_avx,
                                                 clearance_avx512);
}

}  // namespace

double detail::arm_clearance_with(SimdKernel kernel,
                                  const ArmSphereLayout& layout,
                                  const double* joint_centres,
                                  const ColliderSet& colliders,
                                  int hand_skip,
                                  double threshold,
                                  ClearanceWorkspace* workspace) {
  const ClearanceFunction clearance = clearance_function(kernel);
  check_argument(clearance != nullptr, "arm_clearance(): kernel not supported on this CPU");
  return clearance(layout, joint_centres, colliders, hand_skip, threshold, workspace);
}

double arm_clearance(const HumanModel& /*model*/,
                     const ArmSphereLayout& layout,
                     const double* joint_centres,
                     const ColliderSet& colliders,
                     int hand_skip,
                     double threshold,
                     ClearanceWorkspace* workspace) {
  static const ClearanceFunction clearance = clearance_function(detail::SimdKernel::best);
  return clearance(layout, joint_centres, colliders, hand_skip, threshold, workspace);
}

}  // namespace reachcast
