#pragma once
/// Iterative re-planning (paper §"Iterative re-planning"): every `step` seconds the first `step` of
/// the current plan is executed, the partner moves to its state at that time (Partner::state_at),
/// and the rest of the motion is re-planned with Goal Set STOMP, warm-started from the previous
/// plan and with the last executed configurations as the smoothness history.

#include <cstdint>
#include <functional>
#include <string>
#include <vector>

#include "reachcast/core/motion.hpp"
#include "reachcast/planning/cost.hpp"
#include "reachcast/planning/predictor.hpp"
#include "reachcast/planning/stomp.hpp"
#include "reachcast/scene/partner.hpp"

namespace reachcast {

struct ReplanOptions {
  bool replan = true;  ///< false: one plan with the partner at its state at time 0
  double step = 0.1;   ///< s executed between re-plans (the original's 0.1 s)
  int history = 7;     ///< configurations of the executed motion handed to each re-plan
  /// s, time step of the executed motion: the grid is duration / round(duration / output_dt), so
  /// the last sample is exactly at the duration and the step is within half a percent of 0.01 s.
  double output_dt = 0.01;
  /// Iterations of the re-plans after the first; 0 = the STOMP option (200, the 2016 code). A
  /// re-plan starts from the rest of the previous plan and must fit its 0.1 s period: 10
  /// iterations take about 16 ms on one core (docs/decisions.md).
  int replan_iterations = 10;
  /// A partner whose future is not known (a recorded human) is moved at its current velocity,
  /// estimated over the last step, for up to this long and then held (s); 0 holds it at its
  /// current state over each re-plan's horizon, as the 2016 code (docs/decisions.md).
  double partner_velocity_horizon = 1.0;

  /// The 2016 code: every re-plan runs the plan's iteration cap and holds the partner.
  static ReplanOptions original_2016();

  static const OptionTable<ReplanOptions>& fields();
  /// @throws OptionError naming the field, its value and the constraint.
  void validate() const;
};

enum class ReplanStatus {
  ok,                ///< every plan was usable
  goal_not_reached,  ///< the executed motion ends farther than the STOMP goal tolerance from the
                     ///< goal
  plan_failed,       ///< a plan was not usable; the motion was continued with the previous plan
};
std::string to_string(ReplanStatus status);

struct ReplanResult {
  ReplanStatus status = ReplanStatus::ok;
  std::string message;
  Trajectory executed;  ///< the executed motion (see ReplanOptions::output_dt)
  int plans = 0;
  std::vector<StompStatus> plan_status;
  std::vector<double> plan_seconds;  ///< wall time of each plan
  std::vector<int> plan_iterations;  ///< STOMP iterations of each plan
  double goal_error = 0.0;           ///< palm error of the executed motion's end (m)
  std::uint64_t seed = 0;
  double elapsed_seconds = 0.0;

  bool usable() const { return status != ReplanStatus::plan_failed || plans > 0; }
  std::string brief_report() const;
};

/// Predicts the motion from request.start over request.duration with the costs of `costs`: one
/// plan with the partner where it is at the start (options.replan false), or a plan every
/// options.step against the partner's motion. The executed motion is on the grid of
/// options.output_dt (request.num_waypoints is not used).
/// @throws InputError for invalid input (as GoalSetStomp::plan).
ReplanResult predict_motion(const GoalSetStomp& stomp,
                            const PredictionRequest& request,
                            const CostFactory& costs,
                            const ReplanOptions& options = {});

}  // namespace reachcast
