#pragma once
/// Smoothness terms (group "smoothness"), configuration space over all 23 DoFs and task space on
/// the wrist centre: length, velocity², acceleration², jerk² of the padded trajectory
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
///  - `task_velocity`, `task_acceleration`, `task_jerk`: the same stencils on the wrist path.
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
