#pragma once
/// Goal-set projection (Algorithm 1 of the paper): moves a trajectory, in the metric R of
/// trajectory space, until its last waypoint puts the palm on the goal point.
///
/// With C = [0 … 0 J(q_N)] (palm position Jacobian on the last waypoint) the linearised projection
///   Δξ = −R⁻¹Cᵀ (C R⁻¹ Cᵀ + λI)⁻¹ (x(q_N) − x₀)
/// only needs the last column of R⁻¹ = Σ. The metric is the same for every DoF, so with
/// c = Σ·e_N and s = c_N:  C R⁻¹ Cᵀ = s J Jᵀ, and DoF d moves by Δξ_d = c · (−J_dᵀ y) with
/// y = (s J Jᵀ + λI)⁻¹ e. Held DoFs, and DoFs whose last waypoint is at a joint limit that the
/// step would push outward, get zero Jacobian columns. The paper takes steps η = 0.01 (up to 200 of
/// them, as the original); the default here is damped Gauss–Newton: η = 1 with backtracking on ‖e‖,
/// which lands in a few steps. The first waypoint never moves (c_0 = 0). Joint limits, if given,
/// are re-projected before every step, so the returned trajectory is within limits and on the goal
/// together.

#include <string>

#include "reachcast/core/options.hpp"
#include "reachcast/core/types.hpp"
#include "reachcast/model/joint_limits.hpp"
#include "reachcast/model/kinematics.hpp"
#include "reachcast/planning/dof_mask.hpp"
#include "reachcast/planning/joint_limit_projection.hpp"
#include "reachcast/planning/metric.hpp"

namespace reachcast {

/// Options of GoalSetProjection.
struct GoalSetOptions {
  /// Stop when the palm is this close to the goal (m). The original stopped at 0.01.
  double tolerance = 1e-3;
  /// Step size η: 1 = Gauss–Newton (default), 0.01 = the paper and the original.
  double step_size = 1.0;
  /// Halve a step (up to max_backtracks times) while it does not reduce ‖e‖.
  bool backtracking = true;
  int max_backtracks = 10;
  /// Cap on projection steps (the original: 200).
  int max_steps = 200;
  /// Stop as `stalled` when the smallest goal error so far fell by less than the fraction
  /// stall_progress over the last stall_window steps: the goal is out of reach within the
  /// limits, and more steps only creep (0 = off: run to max_steps, as the original).
  int stall_window = 10;
  double stall_progress = 0.01;
  /// Regulariser λ of (s J Jᵀ + λI), m² (the original: 1e−4).
  double damping = 1e-4;
  /// Largest change of any entry of ξ in one step (rad or m); larger steps are scaled down.
  double max_step = 0.5;
  /// DoFs the projection may move (default: torso, shoulder rotations, elbow, wrist).
  DofMask movable = arm_dofs();

  static const OptionTable<GoalSetOptions>& fields();
  /// @throws OptionError naming the field, its value and the constraint.
  void validate() const;
};

enum class GoalSetStatus {
  converged,      ///< palm within tolerance of the goal
  max_steps,      ///< step cap reached
  stalled,        ///< the goal error stopped falling (goal out of reach, limits, singular arm)
  limits_failed,  ///< the joint-limit projection failed
};
std::string to_string(GoalSetStatus status);

struct GoalSetResult {
  GoalSetStatus status = GoalSetStatus::converged;
  std::string message;      ///< empty unless something went wrong
  int steps = 0;            ///< steps taken
  double goal_error = 0.0;  ///< final ‖x(q_N) − x₀‖ (m)

  bool usable() const { return status == GoalSetStatus::converged; }
  std::string brief_report() const;
};

/// Goal-set projection for one metric. Immutable and shareable; one Workspace per thread.
class GoalSetProjection {
 public:
  /// @param metric must have a free end.
  /// @throws std::invalid_argument for a fixed-end metric or invalid options.
  GoalSetProjection(const HumanModel& model,
                    const TrajectoryMetric& metric,
                    GoalSetOptions options = {});

  struct Workspace {
    KinematicsData fk;
    Eigen::Matrix<double, 3, kNumDof> jacobian;
    JointLimitProjection::Workspace limits;
    /// Per DoF: the last waypoint at the lower / upper bound.
    std::array<bool, kNumDof> at_lower{}, at_upper{};
  };
  Workspace make_workspace() const;

  const GoalSetOptions& options() const { return options_; }
  int num_waypoints() const { return int(column_.size()); }

  /// Projects `positions` (kNumDof × N) onto the goal set in place.
  /// @param limits, limit_projection both null (no limits) or both set.
  GoalSetResult project(Eigen::Ref<Matrix> positions,
                        const Vector3& goal,
                        const JointLimits* limits,
                        const JointLimitProjection* limit_projection,
                        Workspace* workspace) const;

  /// One full linearised step of Algorithm 1 (η = 1, no backtracking, no limit re-projection):
  /// `delta` (kNumDof × N) receives Δξ. Returns the current goal error ‖x(q_N) − x₀‖.
  /// @param limits optional: zeroes the columns of DoFs at a limit the step would leave.
  double linearized_step(const Eigen::Ref<const Matrix>& positions,
                         const Vector3& goal,
                         const JointLimits* limits,
                         Workspace* workspace,
                         Eigen::Ref<Matrix> delta) const;

 private:
  // Fills v with the per-DoF coefficient of the step (Δξ_d = column_ · v_d) for the trajectory's
  // last waypoint; returns the goal error vector in e. A DoF whose last waypoint sits at a bound
  // the step would push it through gets a zero column. (Zeroing DoFs with *any* waypoint at such
  // a bound was tried: with strongly perturbed trajectories it blocks nearly every DoF.)
  void direction(const Eigen::Ref<const Matrix>& positions,
                 const Vector3& goal,
                 const JointLimits* limits,
                 Workspace* ws,
                 Vector3* e,
                 Configuration* v) const;

  const HumanModel* model_;
  Vector column_;  // Σ·e_N
  double column_max_ = 0.0;
  GoalSetOptions options_;
};

}  // namespace reachcast
