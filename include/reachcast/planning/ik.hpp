#pragma once
/// Position-only inverse kinematics of the palm and the straight-line seed of Goal Set STOMP
/// (paper §"Goal Set STOMP", reference §4.4): damped least-squares steps from the start
/// configuration, so the solution stays close to it in configuration space.

#include <string>

#include "reachcast/core/options.hpp"
#include "reachcast/core/trajectory.hpp"
#include "reachcast/core/types.hpp"
#include "reachcast/model/joint_limits.hpp"
#include "reachcast/model/kinematics.hpp"
#include "reachcast/planning/dof_mask.hpp"

namespace reachcast {

/// Options of solve_ik.
struct IkOptions {
  /// λ of the damped pseudo-inverse Jᵀ(JJᵀ + λI)⁻¹, m² (the original: 1e−3).
  double damping = 1e-3;
  /// Largest change of any DoF per iteration (rad or m); larger steps are scaled down.
  double max_step = 0.1;
  int max_iterations = 200;
  /// Stop when the palm is this close to the goal (m).
  double tolerance = 1e-3;
  /// DoFs IK may move (default: torso, shoulder rotations, elbow, wrist).
  DofMask movable = arm_dofs();

  static const OptionTable<IkOptions>& fields();
  /// @throws OptionError naming the field, its value and the constraint.
  void validate() const;
};

enum class IkStatus {
  converged,        ///< palm within tolerance
  iteration_limit,  ///< iteration cap reached
  stalled,          ///< no step reduces the error (limits, singularity, or out of reach)
};
std::string to_string(IkStatus status);

struct IkResult {
  IkStatus status = IkStatus::converged;
  std::string message;
  Configuration configuration = Configuration::Zero();  ///< best configuration found
  double goal_error = 0.0;                              ///< its palm error (m)
  int iterations = 0;

  bool usable() const { return status == IkStatus::converged; }
  std::string brief_report() const;
};

/// Longest palm reach from the shoulder at configuration q: upper arm + forearm + hand (m).
double arm_reach(const HumanModel& model, const Configuration& q);

/// Longest palm reach from the torso centre (TorsoX joint) with the pelvis, the shoulder offsets
/// and the segment lengths of q held: torso-to-shoulder + arm_reach (m). Torso rotations swing the
/// shoulder on a sphere of that radius, so no posture with those DoFs held reaches farther.
double held_pelvis_reach(const HumanModel& model, const Configuration& q);

/// Slack added to held_pelvis_reach by check_goal_reachable (m): the pelvis travels up to 0.18 m
/// during the 73 training reaches (STOMP moves it; IK and the goal-set projection do not).
inline constexpr double kPelvisTravelSlack = 0.25;

/// Throws InputError unless the goal is within held_pelvis_reach + slack of the torso centre at
/// the start configuration: a goal farther away is invalid by itself (e.g. a wrong frame or unit).
/// (The arm alone is not the right bound: 65 of the 73 recorded goals lie beyond arm_reach from
/// the start shoulder, because people lean in.)
void check_goal_reachable(const HumanModel& model,
                          const Configuration& start,
                          const Vector3& goal,
                          double slack = kPelvisTravelSlack);

/// Damped least-squares IK from `start` to put the palm on `goal`; every iterate is clamped into
/// `limits` (DoFs at a bound that a step would push outward get zero Jacobian columns).
/// @throws InputError if start or goal is not finite or the goal is out of reach
///         (check_goal_reachable).
IkResult solve_ik(const HumanModel& model,
                  const Configuration& start,
                  const Vector3& goal,
                  const JointLimits& limits,
                  const IkOptions& options = {});

/// Minimum-jerk timing s(τ) = 10τ³ − 15τ⁴ + 6τ⁵ (τ clamped to [0, 1]; Flash & Hogan 1985).
double min_jerk_timing(double tau);

/// Straight line in configuration space from `start` to `end` over `num_waypoints` waypoints
/// spanning `duration` seconds: waypoint i at start + s(τ)·(end − start), τ = i / (N − 1), with
/// s(τ) = τ (uniform, the default) or min_jerk_timing(τ) (zero velocity and acceleration at both
/// ends: the minimum of the integrated squared jerk between the two ends).
/// @throws InputError for num_waypoints < 2, a non-positive or non-finite duration.
Trajectory straight_line(const Configuration& start,
                         const Configuration& end,
                         int num_waypoints,
                         double duration,
                         bool minimum_jerk_timing = false);

}  // namespace reachcast
