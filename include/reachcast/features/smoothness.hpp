#pragma once
/// Smoothness terms (group "smoothness"), configuration space over all 23 DoFs and task space on
/// the wrist centre and the palm: length, velocity², acceleration², jerk² of the padded trajectory
/// (TrajectoryKinematics: 3 history configurations before, 3 copies of the last waypoint after).
///
/// With the stencils at waypoint i (p = the padded sequence, column 3 + i = waypoint i):
///   v_i = (p[i+1] − p[i−1]) / (2dt)
///   a_i = (p[i−2] − p[i−1] − p[i+1] + p[i+2]) / (3dt²)
///   j_i = (−p[i−3] + p[i−2] + p[i−1] − p[i+1] − p[i+2] + p[i+3]) / (6dt³)
///  - `config_length` = Σ_{i<N−1} ‖q_{i+1} − q_i‖² (squared increments, no dt, as the original);
///  - `config_velocity`, `config_acceleration`, `config_jerk` = Σ_i ‖v_i‖² dt, Σ_i ‖a_i‖² dt,
///    Σ_i ‖j_i‖² dt;
///  - `task_length` = Σ_{i<N−1} ‖x_{i+1} − x_i‖ (the wrist's polyline length);
///  - `task_velocity`, `task_acceleration`, `task_jerk`: the same stencils on the wrist path;
///  - `palm_velocity`, `palm_acceleration`, `palm_jerk`: the palm path (the point the goal
///    constrains) with compact one-sided differences at i = −1 … N − 1 (every placement that
///    reaches a waypoint after the held start),
///    Σ‖(p[i+1] − p[i])/dt‖² dt, Σ‖(p[i+1] − 2p[i] + p[i−1])/dt²‖² dt,
///    Σ‖(p[i+2] − 3p[i+1] + 3p[i] − p[i−1])/dt³‖² dt. The central stencils above vanish on an
///    alternating sequence (their velocity and jerk cannot see a zigzag); these do not, so a pure
///    `palm_jerk` cost is a discrete minimum-jerk criterion whose minimiser approaches the
///    quintic of Flash and Hogan, starting and ending at rest through the padding.
/// A trajectory-level term: its weighted cost is spread uniformly over the waypoints.

#include "reachcast/features/feature_set.hpp"

namespace reachcast {

class SmoothnessTerm : public FeatureTerm {
 public:
  explicit SmoothnessTerm(const FeatureSetOptions& options = {});

  KinematicsNeeds needs() const override { return {true, true}; }
  /// The reference's constants (smoothness.cpp of the original, reference §2.1).
  double fixed_scale(int k, const Configuration& dof_range) const override;
  void evaluate(const FeatureContext& context,
                const TrajectoryKinematics& kinematics,
                const double* weights,
                TermWorkspace* workspace,
                const TermOutput& out) const override;
};

}  // namespace reachcast
