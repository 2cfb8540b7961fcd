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

/// "minimum-jerk" or "uniform" (the command-line spelling).
std::string to_string(SeedTiming timing);
/// @throws InputError naming the value and the accepted ones.
SeedTiming parse_seed_timing(const std::string& text);

/// Options of GoalSetStomp. Defaults are the original's (reference §2), except seed_timing and
/// limits_in_sampling_metric, which fix defects of the original (their comments say how much).
struct StompOptions {
  int num_waypoints = 100;      ///< N
  int max_iterations = 200;     ///< the original ran exactly 200
  int num_rollouts = 20;        ///< rollouts per iteration, reused ones included
  int num_reused_rollouts = 5;  ///< best rollouts carried to the next iteration
  double sensitivity = 10.0;    ///< h of the per-time-step weighting
  /// Noise σ_d = noise_stddev · range_d / 6 (range from the joint limits; 2π if unbounded).
  double noise_stddev = 0.0015;
  /// Free variables after the end: round(N / free_end_ratio) (37 for N = 100).
  double free_end_ratio = 2.7;
  /// true: the last waypoint is free and projected onto the goal point (Goal Set STOMP).
  /// false: classic STOMP, the last waypoint is held at the seed's end.
  bool goal_set = true;
  /// How the sampling metric (noise, smoothing M, joint-limit projection) meets the held start
  /// (and the held end with goal_set = false). `at_rest` is the original's: the noise vanishes
  /// with its velocity at a held end, so STOMP cannot change the seed's start (end) velocity and
  /// on a cost that leaves it free it stalls at the best path with the seed's end velocities
  /// (from a sine-bent seed, a parabola keeping ~80 % of the bend). `free_velocity` holds only
  /// the position and lets the rollouts change the end velocity: use it when the cost, not the
  /// seed, should decide the end velocities. The default stays the original's: the default
  /// (minimum-jerk) seed already starts and ends at rest, as people do, and a re-planned start
  /// keeps the velocity of the motion so far.
  HeldEnd held_end = HeldEnd::at_rest;
  /// Goal set only: the free end rests (EndCondition::free_at_rest) instead of continuing into
  /// free_end_ratio's extra variables. With the original's free end, rollouts and updates move the
  /// end with a slope, and the goal-set projection pulls it back: the predicted palm then arrives
  /// at the goal still moving (median 0.23 m/s over the last 0.05 s on the 58/15 T-RO split,
  /// against 0.08 m/s for the recordings).
  bool end_at_rest = false;
  /// Metric of the joint-limit projection. true (the default): the sampling metric Σ⁻¹ itself,
  /// in which the free end moves freely. false: the original's control-cost block without the
  /// free variables (reference §4.1), which treats the end as resting beyond it. Its nearest
  /// feasible point overshoots: to pull an end 0.2 rad past a bound back, it bulges the interior by
  /// 1.86 rad (joint_limit_projection_test). With reused rollouts the plan then drifts away from
  /// every good rollout (docs/benchmarks.md). On the 58/15 T-RO split (3 runs) the original's
  /// metric costs ioc 1.7 task and 3.4 joint DTW points.
  bool limits_in_sampling_metric = true;
  /// Weight rollouts by cost-to-go Σ_{j≥i} c_j (STOMP/PI²) rather than by the waypoint's cost.
  bool use_cost_to_go = true;
  /// Converged when the best cost improved by less than convergence_tolerance (relative) over the
  /// last convergence_window iterations; tolerance 0 runs all iterations.
  int convergence_window = 10;
  double convergence_tolerance = 1e-4;
  /// Final palm error above which the plan is reported as goal_not_reached (m; original 0.01).
  double goal_tolerance = 0.01;
  /// DoFs that get noise (all 23 as in the paper; arm_dofs() holds pelvis, offsets and lengths).
  DofMask planned = all_dofs();
  /// Refuse a start the cost reports colliding (TrajectoryCost::in_collision). Off by default:
  /// recorded starts often touch the table (4 of the first 8 training starts penetrate it by
  /// 1–28 mm with the arm spheres), and STOMP still plans from them.
  bool check_start_collision = false;
  GoalSetOptions goal_set_options;
  JointLimitProjectionOptions limit_options;
  /// IK of the seed. If it does not reach the goal with its DoFs (the pelvis held, as DESIGN.md
  /// says), it is retried with the pelvis translations free as well: people lean toward far
  /// targets (5 of the 73 T-RO training goals need it).
  IkOptions ik;
  bool ik_pelvis_fallback = true;
  /// Timing of the seed's straight line in configuration space. `minimum_jerk` (the default)
  /// spaces the waypoints by s(τ) = 10τ³ − 15τ⁴ + 6τ⁵, so the seed starts and ends at rest with a
  /// bell-shaped speed, as people reach; `uniform` is the original's constant-speed line, whose
  /// speed jumps at both ends. STOMP keeps most of its seed's timing (on the 58/15 T-RO split the
  /// uniform seed leaves the predictions 27 % less smooth than the recordings by spectral arc
  /// length, the minimum-jerk one within 3 %; docs/results.md).
  SeedTiming seed_timing = SeedTiming::minimum_jerk;
  int num_threads = 0;     ///< 0 = all hardware threads
  std::uint64_t seed = 0;  ///< echoed in the result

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
  /// Per-plan overrides of StompOptions::seed and max_iterations (re-planning derives one seed
  /// per plan and may run fewer iterations on warm-started plans).
  std::optional<std::uint64_t> seed;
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
