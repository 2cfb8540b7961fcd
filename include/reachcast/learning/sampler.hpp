#pragma once
/// The Goalset-PIIRL sampler: trajectories drawn around each demonstration, moved into the joint
/// limits and onto the goal set, whose features estimate the partition function of the IOC loss
/// (paper, "Goal Set Trajectory Sampling"; reference §4.2).
///
/// For demonstration d and sample s, attempt a = 0 … max_attempts − 1 draws from its own stream
/// RandomStream(seed, d, s, a), so the result is bit-identical for any number of threads:
///  1. ξ = ξ_d + ε, ε_j = σ_j · L z per moving DoF j (held DoFs follow the demonstration), L the
///     Cholesky factor of the free-end covariance Σ of the planning metric (TrajectoryMetric with
///     `order` and `free_offset`; the original's IOC sampler: jerk, N extra free variables), and
///     σ_j = sigma · range_j / 3, range_j from the joint limits (2π for an unbounded DoF);
///  2. waypoint 0 reset to the demonstration's start;
///  3. projection into the joint limits (JointLimitProjection, fixed-end metric of the same
///     order);
///  4. projection onto the goal set (GoalSetProjection, Algorithm 1 with damped Gauss–Newton
///     steps; it re-projects the limits before every step, so the result is on the goal and
///     within the limits together), moving only the `moving` DoFs;
///  5. features Φ with the demonstration's FeatureContext (feature_context(): history, partner,
///     goal obstacle, contact rule); FeatureWorkspace::in_collision rejects the attempt, relative
///     to the demonstration's own penetration when the demonstration collides (see
///     SamplerOptions::strict_collision; both penetrations per waypoint from
///     FeatureWorkspace::penetration).
/// A failed projection (limits infeasible, goal not reached within goal_set.tolerance) also
/// rejects the attempt. A sample slot whose max_attempts attempts are all rejected stays empty.
///
/// Spread of the samples with the defaults (σ = 1e−4, jerk, free_offset = N, arm DoFs), measured
/// on the 73 T-RO training motions of human_one × 300 samples, scene and partner of the training
/// data, limits derived from the same recordings; RMS deviation of the accepted samples from their
/// demonstration at the last waypoint (SamplerResult::spread):
///  - before the goal-set projection the end moves: final palm position 0.29 m (per axis x 0.19,
///    y 0.16, z 0.14 m); final configuration 0.23 rad over the 12 moving DoFs (TorsoZ 0.09,
///    rWristY 0.10, rElbowX 0.11, TorsoX 0.13 … rShoulderY1 0.31, rElbowY 0.32,
///    rShoulderY2 0.47 rad), i.e. ≈ 0.14 × range per DoF as the reference (§4.1) predicts;
///  - after it the palm is on the goal (RMS 0.3 mm, tolerance 1 mm) and the final posture keeps
///    most of its spread: 0.21 rad over the moving DoFs (rShoulderX 0.13, rShoulderY1 0.23,
///    rShoulderY2 0.44, rElbowY 0.32 rad): samples end in genuinely different postures at the
///    same goal;
///  - this noise is large: 16 % of the attempts are accepted, 84 % collide (the arm swings
///    through the table or the partner), no projection fails, and 9.5 % of the sample slots stay
///    empty after 20 attempts (19 819 of 21 900 filled).
///
/// Deviations from the original (reference §4.2): the goal set is reached by the paper's
/// projection (Algorithm 1), not by IK plus a linear ramp; colliding samples are discarded, not
/// kept after 20 failures, and the collision test is not relaxed to ignore the partner after 10.

#include <cstdint>
#include <functional>
#include <string>
#include <vector>

#include "reachcast/core/options.hpp"
#include "reachcast/core/trajectory.hpp"
#include "reachcast/core/types.hpp"
#include "reachcast/features/feature_set.hpp"
#include "reachcast/learning/demonstration.hpp"
#include "reachcast/learning/objective.hpp"
#include "reachcast/model/human_model.hpp"
#include "reachcast/model/joint_limits.hpp"
#include "reachcast/planning/dof_mask.hpp"
#include "reachcast/planning/goal_set_projection.hpp"
#include "reachcast/planning/metric.hpp"
#include "reachcast/scene/scene.hpp"

namespace reachcast {

/// Options of the Goalset-PIIRL sampler.
struct SamplerOptions {
  int samples = 300;    ///< samples per demonstration (the T-RO training: 300)
  double sigma = 1e-4;  ///< noise scale, × range_j / 3 per DoF (the original's ioc_sample_std_dev)
  /// Project onto the joint limits in the sampling metric Σ⁻¹ (the default) rather than the
  /// original's control-cost block. The original's nearest point overshoots: it moves the interior
  /// by 2.1 rad to pull an end 0.2 rad past a bound back (StompOptions::limits_in_sampling_metric).
  /// On the T-RO splits the default rejects 35 % fewer samples and its weights predict better in
  /// all three protocols (docs/results.md).
  bool limits_in_sampling_metric = true;
  SmoothnessOrder order = SmoothnessOrder::jerk;  ///< metric of the noise and of the projections
  /// Extra free variables after the last waypoint; −1 = N (the original's IOC sampler).
  int free_offset = -1;
  int max_attempts = 20;         ///< attempts per sample before the slot is given up
  bool project_goal_set = true;  ///< false: samples keep their noisy end (no goal set)
  DofMask moving = arm_dofs();   ///< DoFs that get noise and that the goal-set projection moves
  /// Goal-set projection (Gauss–Newton by default); `movable` is replaced by `moving`.
  GoalSetOptions goal_set;
  std::uint64_t seed = 1437922374;  ///< the original's training seed
  int threads = 0;                  ///< 0 = hardware; results do not depend on it
  /// Collision rule. Recorded motions often penetrate the sphere model themselves (hands resting
  /// on the table at the start, arms passing through the partner's static start posture: 44 of
  /// the 73 T-RO training motions), and every sample shares the start. So by default a colliding
  /// sample of a colliding demonstration is kept unless, at some waypoint, it penetrates deeper
  /// than the demonstration does at that waypoint by more than penetration_tolerance (m);
  /// samples of a collision-free demonstration are rejected on any collision. strict_collision
  /// rejects every colliding sample (such demonstrations then get no sample).
  bool strict_collision = false;
  double penetration_tolerance = 0.002;
  /// Keep the accepted sample trajectories in the result (tests, plots; memory N·23·8 B each).
  bool keep_trajectories = false;

  /// The 2016 code's behaviour: joint limits projected in the fixed-end metric.
  static SamplerOptions original_2016();
  static const OptionTable<SamplerOptions>& fields();
  /// @throws OptionError naming the field, its value and the constraint (including a
  /// goal-set tolerance above 5 mm).
  void validate() const;
};

/// How the sampling of one demonstration went.
enum class DemonstrationSamplingStatus {
  complete,    ///< every sample slot has an accepted sample
  incomplete,  ///< some slots stayed empty after max_attempts (still usable)
  no_samples   ///< no attempt was accepted: the demonstration cannot be used for learning
};
const char* to_string(DemonstrationSamplingStatus status);

/// Counts of one demonstration (or of all of them). attempts = accepted + rejected_collision +
/// rejected_projection.
struct SamplingCounts {
  Index attempts = 0;
  Index accepted = 0;
  Index rejected_collision = 0;   ///< in collision with an obstacle or the partner
  Index rejected_projection = 0;  ///< joint-limit or goal-set projection failed
  Index empty_slots = 0;          ///< sample slots without an accepted sample

  SamplingCounts& operator+=(const SamplingCounts& other);
};

/// Sampling report of one demonstration.
struct DemonstrationSampling {
  std::string name;  ///< Demonstration::name
  DemonstrationSamplingStatus status = DemonstrationSamplingStatus::no_samples;
  SamplingCounts counts;
  int data_index = -1;  ///< its index in SamplerResult::data, −1 if it was left out
  /// The demonstration itself collides (FeatureWorkspace::in_collision on its Φ).
  bool demonstration_in_collision = false;
  /// Its deepest penetration (m; computed for the relative rule, 0 otherwise).
  double demonstration_penetration = 0.0;
};

/// RMS deviation of the accepted samples from their demonstration at the last waypoint.
struct SampleSpread {
  Index samples = 0;                      ///< accepted samples measured
  Vector3 palm_before = Vector3::Zero();  ///< per axis, before the goal-set projection (m)
  double palm_before_norm = 0.0;  ///< ‖palm − goal‖ before the goal-set projection (m)
  double palm_after_norm = 0.0;   ///< the same after it (m)
  Configuration configuration_before = Configuration::Zero();  ///< per DoF (rad or m)
  Configuration configuration_after = Configuration::Zero();
  double moving_before = 0.0;  ///< RMS over the moving DoFs, before (rad or m)
  double moving_after = 0.0;   ///< the same after

  /// One line of the figures above.
  std::string brief_report() const;
};

/// Result of sample_demonstrations.
struct SamplerResult {
  enum class Status {
    ok,                      ///< every demonstration has at least one sample
    demonstrations_skipped,  ///< some demonstrations have none and are left out of `data`
    no_samples               ///< no demonstration has a sample: `data` is empty
  };
  Status status = Status::no_samples;
  std::string message;  ///< names the skipped demonstrations (at most a few)

  /// Φ of every demonstration with at least one accepted sample, followed by its samples' Φ,
  /// groups from Demonstration::group; names from the feature set.
  FeatureData data;
  std::vector<DemonstrationSampling> demonstrations;  ///< one per input demonstration
  SamplingCounts total;
  SampleSpread spread;
  /// The accepted samples per input demonstration (only with keep_trajectories).
  std::vector<std::vector<Trajectory>> trajectories;
  double seconds = 0.0;  ///< wall time
  int threads = 1;       ///< worker threads used

  bool usable() const { return status != Status::no_samples; }
  /// One line: status, demonstrations, accepted/attempts, rejections, samples per second.
  std::string brief_report() const;
};
const char* to_string(SamplerResult::Status status);

/// Called after each batch of demonstrations with the number done and the total.
using SamplerProgress = std::function<void(int done, int total)>;

/// Samples around every demonstration. Demonstrations must share their number of waypoints and
/// lie in the limits' 2π lift (wrap_into_limits on the recordings).
/// @throws std::invalid_argument for invalid options, demonstrations of different lengths or
/// fewer than 3 waypoints.
SamplerResult sample_demonstrations(const std::vector<Demonstration>& demonstrations,
                                    const HumanModel& model,
                                    const Scene* scene,
                                    const JointLimits& limits,
                                    const FeatureSet& features,
                                    const SamplerOptions& options = {},
                                    const SamplerProgress& progress = {});

}  // namespace reachcast
