#pragma once
/// Forward kinematics and the palm Jacobian of the human model, as free functions over the
/// immutable model and a per-thread workspace.

#include "reachcast/core/types.hpp"
#include "reachcast/model/human_model.hpp"

namespace reachcast {

/// Workspace and results of one forward-kinematics evaluation. Holds no heap memory.
struct KinematicsData {
  /// World position of each joint frame (after its fixed placement, before its motion).
  std::array<Vector3, kNumDof> joint_position;
  /// World rotation of each joint frame (after its fixed placement, before its motion).
  std::array<Matrix3, kNumDof> joint_rotation;
  /// Joint centres (see Point).
  std::array<Vector3, kNumPoints> points;
  /// Rotation of the torso frame (after TorsoY) and of the hand frame (after rWristY).
  Matrix3 torso_rotation, hand_rotation;

  const Vector3& point(Point p) const { return points[int(p)]; }
  /// Palm orientation as a unit quaternion with w ≥ 0.
  Quaternion palm_orientation() const;
};

/// Computes all joint frames, joint centres and the hand frame at configuration q.
void forward_kinematics(const HumanModel& model, const Configuration& q, KinematicsData* data);

/// The palm point at configuration q (forward_kinematics on a local workspace).
Vector3 palm_point(const HumanModel& model, const Configuration& q);

/// Position Jacobian (3 × 23) of the palm point, from data filled by forward_kinematics.
void palm_jacobian(const HumanModel& model,
                   const KinematicsData& data,
                   Eigen::Matrix<double, 3, kNumDof>* jacobian);

/// Joint centres of a whole trajectory: `points` becomes (3·kNumPoints) × N, rows 3k..3k+2 being
/// point k; `palm_orientations` (optional) becomes 4 × N as (w, x, y, z) with w ≥ 0.
void forward_kinematics_batch(const HumanModel& model,
                              const Eigen::Ref<const Matrix>& positions,
                              Matrix* points,
                              Matrix* palm_orientations = nullptr);

}  // namespace reachcast
