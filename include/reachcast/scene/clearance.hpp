#pragma once
/// The arm-against-world clearance query: the predicted arm's spheres (arm_spheres) against the
/// scene's obstacles and the partner's primitives, with a broad phase on bounding balls. The
/// obstacle feature and the IOC sampler's collision test both go through it.

#include <vector>

#include "reachcast/model/human_model.hpp"
#include "reachcast/scene/geometry.hpp"
#include "reachcast/scene/partner.hpp"
#include "reachcast/scene/scene.hpp"

namespace reachcast {

/// One primitive the arm is checked against, with a ball around it for the broad phase.
struct Collider {
  Vector3 centre = Vector3::Zero();
  double bound = 0.0;                ///< radius of a ball about centre containing the primitive
  const Obstacle* shape = nullptr;   ///< a scene obstacle or a partner shape, or else
  const Capsule* capsule = nullptr;  ///< a partner capsule
  int scene_index = -1;              ///< index in the scene's obstacles, −1 for the partner

  /// The primitive's signed distance at `point` when it may be below `limit`, else +infinity
  /// (Obstacle::signed_distance_within).
  double signed_distance_within(const Vector3& point, double limit) const {
    return shape ? shape->signed_distance_within(point, limit)
                 : reachcast::signed_distance_within(*capsule, point, limit);
  }
};

/// The colliders of one instant: the scene's obstacles first, then the partner's capsules and
/// shapes. Holds pointers to them: the scene and the partner state must outlive it. Reusing one
/// set (clear, truncate, add) allocates only when it grows.
class ColliderSet {
 public:
  void clear() { colliders_.clear(); }
  /// Keeps the first `count` colliders (e.g. the scene's, to replace the partner's).
  void truncate(int count) { colliders_.resize(std::size_t(count)); }
  void add(const Scene& scene);
  void add(const PartnerState& partner);
  void reserve(int count) { colliders_.reserve(std::size_t(count)); }

  int size() const { return int(colliders_.size()); }
  bool empty() const { return colliders_.empty(); }
  const Collider& operator[](int k) const { return colliders_[std::size_t(k)]; }

 private:
  std::vector<Collider> colliders_;
};

/// Scratch and result of arm_clearance. The spheres of a segment (0 upper arm, 1 forearm,
/// 2 hand: ArmSphereLayout) are listed together: bit s of `listed_segments` is set when segment
/// s is, and the first `num_listed` entries of `clearance` are the listed spheres' clearances
/// in sphere order. Sized once (by reserve or the first call), then allocation-free.
struct ClearanceWorkspace {
  std::vector<int> near, active;
  std::vector<double> active_distance;
  int listed_segments = 0;
  int num_listed = 0;
  std::vector<double> clearance;

  void reserve(const ArmSphereLayout& layout, int colliders);
};

/// Clearance of the arm at one configuration: for each sphere j, min over colliders of their
/// signed distance at the sphere's centre minus its radius (negative: penetration). The hand's
/// spheres skip the scene obstacle `hand_skip` (≥ 0; −1 skips none: the contact rule).
///
/// Only spheres that may come closer than `threshold` are listed (ClearanceWorkspace), with
/// their exact clearance whenever it is below `threshold` (a value ≥ threshold otherwise); the
/// others are farther than `threshold` from everything. threshold = +infinity gives the exact
/// clearance of every sphere. The broad phase is exact, not approximate: a ball around the arm,
/// then one per segment, then each collider's signed distance at the segment's centre bounds its
/// distance to the segment's spheres (signed distances are 1-Lipschitz).
/// @param joint_centres the configuration's joint centres, 3·kNumPoints values, Point k at
/// 3k..3k+2 (a column of forward_kinematics_batch's matrix; joint_centres(KinematicsData)).
/// @return the smallest clearance listed, +infinity if none.
double arm_clearance(const HumanModel& model,
                     const ArmSphereLayout& layout,
                     const double* joint_centres,
                     const ColliderSet& colliders,
                     int hand_skip,
                     double threshold,
                     ClearanceWorkspace* workspace);

}  // namespace reachcast
