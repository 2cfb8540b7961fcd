#include "reachcast/scene/clearance.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

namespace reachcast {
namespace {

// Rounding margin (m) of the broad phase's bounding balls: keeps them conservative.
constexpr double kBoundMargin = 1e-9;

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
  if (spheres.size() < spheres_count) spheres.resize(spheres_count);
  if (clearance.size() < spheres_count) clearance.resize(spheres_count);
  near.reserve(std::size_t(colliders));
  active.reserve(std::size_t(colliders));
  active_distance.reserve(std::size_t(colliders));
}

double arm_clearance(const HumanModel& /*model*/,
                     const ArmSphereLayout& layout,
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
    arm_segment_spheres(layout, joint_centres, s, ws.spheres.data());
    ws.listed_segments |= 1 << s;
    const std::size_t num_active = ws.active.size();
    for (int j = begin; j < end; ++j) {
      const Sphere& sphere = ws.spheres[std::size_t(j)];
      const double offset = (sphere.centre - centre).norm() + sphere.radius;
      double clearance = std::numeric_limits<double>::infinity();
      for (std::size_t a = 0; a < num_active; ++a) {
        const double lower = ws.active_distance[a] - offset;
        if (lower >= threshold || lower >= clearance) break;  // so are the farther ones
        // A distance certainly not below min(threshold, clearance) changes nothing listed.
        const double bound = std::min(threshold, clearance) + sphere.radius;
        clearance = std::min(
            clearance,
            colliders[ws.active[a]].signed_distance_within(sphere.centre, bound) - sphere.radius);
      }
      ws.clearance[std::size_t(ws.num_listed)] = clearance;
      ++ws.num_listed;
      smallest = std::min(smallest, clearance);
    }
  }
  return smallest;
}

}  // namespace reachcast
