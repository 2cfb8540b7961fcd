#pragma once
/// Minimum-jerk reach (Flash & Hogan 1985) followed by inverse kinematics: the baseline with no
/// learning at all that a learned cost must beat (DESIGN.md, "Baselines worth beating").
///
/// The palm moves on the straight segment from its start position to the goal with the
/// minimum-jerk timing s(τ) = 10τ³ − 15τ⁴ + 6τ⁵, τ = t / duration, so its speed is a symmetric
/// bell, zero at both ends. The arm follows waypoint by waypoint with damped least-squares
/// position IK, warm-started from the previous waypoint: torso (X, Z, Y), shoulder rotations
/// (Y1, X, Y2) and elbow (Z, X, Y) move; the wrist keeps its start angles (the palm's orientation
/// is not specified, and a hand that does not twist is the plainest guess); pelvis, shoulder
/// offsets and segment lengths are held. Every iterate is clamped into the limits, and DoFs at a
/// limit that a step would push outward get zero Jacobian columns. The last waypoint gets more
/// iterations so that the palm ends on the goal.
///
/// Null-space term (option, on by default): with 9 DoFs for 3 palm coordinates, plain damped least
/// squares lets the redundant posture wander along the reach, one minimal-norm step at a time. A
/// small pull (I − J⁺J)·k·(q_start − q) keeps the arm near its start posture in the directions
/// that do not move the palm, which is closer to how people reach and keeps the elbow away from
/// the limits.

#include "reachcast/model/human_model.hpp"
#include "reachcast/planning/dof_mask.hpp"
#include "reachcast/planning/ik.hpp"  // min_jerk_timing
#include "reachcast/planning/predictor.hpp"
#include "reachcast/planning/predictor_registry.hpp"

namespace reachcast {

/// The DoFs the minimum-jerk IK moves: torso, shoulder rotations and elbow (no wrist).
DofMask min_jerk_dofs();

/// Options of predict_min_jerk.
struct MinJerkOptions {
  /// λ of the damped pseudo-inverse Jᵀ(JJᵀ + λI)⁻¹ (m²). Consecutive path points are a few mm
  /// apart, so steps are small and 1e−3 (as solve_ik) barely slows convergence while it keeps the
  /// steps bounded near the straight-arm singularity.
  double damping = 1e-3;
  /// Gauss–Newton iterations per intermediate waypoint (warm-started, so 1–3 usually suffice).
  int iterations_per_waypoint = 5;
  /// An intermediate waypoint stops iterating when its palm is this close to the path (m).
  double path_tolerance = 1e-4;
  /// Iteration cap on the last waypoint.
  int final_iterations = 200;
  /// The last waypoint stops iterating when its palm is this close to the goal (m).
  double final_tolerance = 1e-3;
  /// Palm error at the last waypoint above which the status is goal_not_reached (m).
  double goal_tolerance = 1e-2;
  /// Largest change of any DoF per iteration (rad); larger steps are scaled down.
  double max_step = 0.1;
  /// Pull toward the start posture in the null space of the palm Jacobian.
  bool null_space = true;
  /// Fraction of the remaining posture difference q_start − q taken per iteration (0…1).
  double null_space_gain = 0.05;
  /// DoFs the IK moves (default min_jerk_dofs()).
  DofMask movable = min_jerk_dofs();

  /// @throws OptionError naming the field, its value and the constraint.
  void validate() const;
};

/// The minimum-jerk palm path: 3 × N points from `from` to `to` at τ = i / (N − 1).
/// @throws InputError for N < 2.
Matrix min_jerk_palm_path(const Vector3& from, const Vector3& to, int num_waypoints);

/// Predicts the reach of `request` as a minimum-jerk palm path followed by IK (see above). The
/// first waypoint is request.start exactly; held DoFs (wrist included) keep their start values at
/// every waypoint. The scene, partner and history are not used.
/// @throws InputError for an invalid request (validate_request); std::invalid_argument for invalid
///         options.
Prediction predict_min_jerk(const HumanModel& model,
                            const PredictionRequest& request,
                            const MinJerkOptions& options = {});

/// predict_min_jerk as a Predictor ("min-jerk": deterministic, no re-planning).
class MinJerkPredictor : public Predictor {
 public:
  explicit MinJerkPredictor(const HumanModel& model, MinJerkOptions options = {});
  const std::string& name() const override { return name_; }
  bool stochastic() const override { return false; }
  bool replans() const override { return false; }
  Prediction predict(const PredictionRequest& request) const override;

 private:
  const HumanModel* model_;
  MinJerkOptions options_;
  std::string name_ = "min-jerk";
};

/// The registry entry of "min-jerk".
PredictorEntry min_jerk_entry();

}  // namespace reachcast
