#pragma once
/// Goal Set STOMP (paper §"Goal Set STOMP"; Kalakrishnan et al. 2011 with the goal-set sampling
/// of §"Goal Set Trajectory Sampling").
///
/// Each iteration draws rollouts θ_k = ξ + ε_k with ε_k ~ N(0, σ_d² Σ) (free-end acceleration
/// covariance, TrajectoryMetric::stomp), projects each into the joint limits and onto the goal set
/// (first waypoint fixed), evaluates their per-waypoint costs, weights them per time step by
/// p_ik ∝ exp(−h (S_ik − min_k S_ik)/(max_k S_ik − min_k S_ik)) with S the cost-to-go, updates
/// ξ ← ξ + M Σ_k p_ik (θ_ik − ξ_i) with the smoothing matrix M = Σ·D (columns scaled so their
/// largest entry is 1/N, as STOMP does), projects ξ again and keeps the best trajectory so far.
/// The best `num_reused_rollouts` rollouts of an iteration are carried into the next one (their
/// noise re-expressed relative to the new ξ). Rollouts are evaluated in parallel; each draws its
/// noise from RandomStream(seed, iteration, rollout) and all reductions run in a fixed order, so
/// a seed gives bit-identical results for any number of threads.
///
/// STOMP adds no control cost: the TrajectoryCost should contain the smoothness terms (the learned
/// smoothness features, or a squared-acceleration term of weight 0.01 as the original's baselines).

#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "reachcast/core/enum_names.hpp"
#include "reachcast/core/options.hpp"
#include "reachcast/core/trajectory.hpp"
#include "reachcast/core/types.hpp"
#include "reachcast/model/human_model.hpp"
#include "reachcast/model/joint_limits.hpp"
#include "reachcast/planning/cost.hpp"
#include "reachcast/planning/dof_mask.hpp"
#include "reachcast/planning/goal_set_projection.hpp"
#include "reachcast/planning/ik.hpp"
#include "reachcast/planning/joint_limit_projection.hpp"
#include "reachcast/planning/metric.hpp"

namespace reachcast {

/// How the seed's waypoints are spaced along its configuration-space line.
enum class SeedTiming { minimum_jerk, uniform };
template <>
struct EnumNames<SeedTiming> {
  static constexpr std::array<std::pair<SeedTiming, std::string_view>, 2> values{
      {{SeedTiming::minimum_jerk, "minimum-jerk"}, {SeedTiming::uniform, "uniform"}}};
};

/// Options of GoalSetStomp. The defaults follow the paper (reference §2) except where
/// docs/decisions.md says why they differ; original_2016() restores the 2016 code's behaviour.
struct StompOptions {
  int num_waypoints = 100;      ///< N
  int max_iterations = 200;     ///< iteration cap
  int num_rollouts = 20;        ///< rollouts per iteration, reused ones included
  int num_reused_rollouts = 5;  ///< best rollouts carried to the next iteration
  double sensitivity = 10.0;    ///< h of the per-time-step weighting
  /// Noise σ_d = noise_stddev · range_d / 6 (range from the joint limits; 2π if unbounded).
  double noise_stddev = 0.0015;
  /// Free variables after the end with EndCondition::free: round(N / free_end_ratio).
  double free_end_ratio = 2.7;
  /// The last waypoint: free and projected onto the goal point (Goal Set STOMP), free and resting
  /// (the motion stops on the goal set), or held at the seed's end (classic STOMP).
  EndCondition end = EndCondition::free;
  /// How the sampling metric (noise, smoothing M, joint-limit projection) meets the held start
  /// (and a fixed end). `at_rest`: the noise vanishes with its velocity there, so the seed's end
  /// velocities are kept (the default seed starts and ends at rest, as people do).
  /// `free_velocity` holds only the position: use it when the cost should decide the velocities.
  HeldEnd held_end = HeldEnd::at_rest;
  /// Derivative of the sampling metric: acceleration (STOMP's) or jerk (smoother noise, whose own
  /// jerk does not swamp a jerk cost's improvements; needs held_end at_rest).
  SmoothnessOrder noise_order = SmoothnessOrder::acceleration;
  /// Metric of the joint-limit projection: the sampling metric Σ⁻¹ (true), in which the free end
  /// moves freely, or the fixed-end control-cost block (false), whose nearest feasible point
  /// bulges the interior to pull an end back.
  bool limits_in_sampling_metric = true;
  /// Weight rollouts by cost-to-go Σ_{j≥i} c_j (STOMP/PI²) rather than by the waypoint's cost.
  bool use_cost_to_go = true;
  /// Converged when the best cost improved by less than convergence_tolerance (relative) over the
  /// last convergence_window iterations; tolerance 0 runs all iterations.
  int convergence_window = 10;
  double convergence_tolerance = 1e-4;
  /// Final palm error above which the plan is reported as goal_not_reached (m).
  double goal_tolerance = 0.01;
  /// DoFs that get noise (all 23 as in the paper; arm_dofs() holds pelvis, offsets and lengths).
  DofMask planned = all_dofs();
  /// Refuse a start the cost reports colliding (TrajectoryCost::in_collision). Off by default:
  /// recorded starts often touch the table, and STOMP still plans from them.
  bool check_start_collision = false;
  GoalSetOptions goal_set_options;
  JointLimitProjectionOptions limit_options;
  /// IK of the seed. If it does not reach the goal with its DoFs (the pelvis held, as DESIGN.md
  /// says), it is retried with the pelvis translations free as well when ik_pelvis_fallback is
  /// set: people lean toward far targets.
  IkOptions ik;
  bool ik_pelvis_fallback = true;
  /// Timing of the seed's straight line in configuration space: minimum-jerk spacing
  /// s(τ) = 10τ³ − 15τ⁴ + 6τ⁵ (starts and ends at rest, bell-shaped speed, as people reach) or
  /// uniform (constant speed, which jumps at both ends).
  SeedTiming seed_timing = SeedTiming::minimum_jerk;
  int num_threads = 0;  ///< 0 = all hardware threads; results do not depend on it

  /// The 2016 code's behaviour: uniform seed timing, joint limits in the fixed-end metric.
  static StompOptions original_2016();
  static const OptionTable<StompOptions>& fields();
  /// @throws OptionError naming the field, its value and the constraint.
  void validate() const;
};

/// One planning request.
struct StompProblem {
  Configuration start = Configuration::Zero();  ///< first waypoint (held)
  Vector3 goal = Vector3::Zero();               ///< palm target (world frame)
  double duration = 0.0;                        ///< s, first to last waypoint
  const JointLimits* limits = nullptr;          ///< required
  /// Warm start (re-planning): kNumDof × N; its first waypoint is replaced by `start`. If null,
  /// the seed is the straight line from start to the IK solution for the goal.
  const Trajectory* initial = nullptr;
  /// kNumDof × H configurations executed before the start (re-planning buffer of 7), carried for
  /// the caller's cost (FeatureContext::history); STOMP itself does not read it.
  Matrix history;
  /// Seed of the plan's random streams (echoed in the result).
  std::uint64_t seed = 0;
  /// Override of StompOptions::max_iterations (warm-started re-plans may run fewer).
  std::optional<int> max_iterations;
};

enum class StompStatus {
  converged,           ///< cost stopped improving
  iteration_limit,     ///< max_iterations ran
  goal_not_reached,    ///< the best trajectory's palm misses the goal by more than goal_tolerance
  start_in_collision,  ///< the cost reports the start colliding (check_start_collision); nothing
                       ///< planned
  invalid_start,       ///< the start is outside the joint limits; nothing planned
};
std::string to_string(StompStatus status);

struct StompResult {
  StompStatus status = StompStatus::iteration_limit;
  std::string message;
  Trajectory trajectory;  ///< best trajectory found (the seed if nothing was planned)
  /// Cost of ξ after each update; entry 0 is the projected seed.
  std::vector<double> cost_history;
  /// Best cost so far after each update (never increases) among trajectories that satisfy the
  /// projections; +∞ until there is one. Entry 0 is the seed.
  std::vector<double> best_cost_history;
  double cost = 0.0;        ///< cost of `trajectory`
  double goal_error = 0.0;  ///< palm error of `trajectory` (m)
  int iterations = 0;
  std::uint64_t seed = 0;
  double elapsed_seconds = 0.0;

  bool usable() const {
    return status == StompStatus::converged || status == StompStatus::iteration_limit;
  }
  std::string brief_report() const;
};

/// Goal Set STOMP for one model and option set: the metric, its factors and the projections are
/// built once and reused by every plan. plan() is const and may run concurrently.
class GoalSetStomp {
 public:
  /// @throws std::invalid_argument if the options are invalid.
  GoalSetStomp(const HumanModel& model, StompOptions options = {});

  const StompOptions& options() const { return options_; }
  const HumanModel& model() const { return *model_; }
  const TrajectoryMetric& metric() const { return metric_; }

  /// Plans one reach.
  /// @throws InputError for invalid input: non-finite start or goal, a non-positive duration,
  ///         missing limits, a warm start of the wrong size, a goal out of reach.
  StompResult plan(const StompProblem& problem, const TrajectoryCost& cost) const;

 private:
  const HumanModel* model_;
  StompOptions options_;
  TrajectoryMetric metric_;
  JointLimitProjection limit_projection_;
  std::optional<GoalSetProjection> goal_projection_;  // goal_set only
};

}  // namespace reachcast
