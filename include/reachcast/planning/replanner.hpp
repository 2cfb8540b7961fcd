#pragma once
/// Iterative re-planning (paper §"Iterative re-planning"): every `step` seconds the first `step` of
/// the current plan is executed, the partner moves to its recorded configuration at that time, and
/// the rest of the motion is re-planned with Goal Set STOMP, warm-started from the previous plan
/// and with the last executed configurations as the smoothness history.

#include <cstdint>
#include <functional>
#include <string>
#include <vector>

#include "reachcast/core/motion.hpp"
#include "reachcast/features/feature_set.hpp"
#include "reachcast/planning/feature_cost.hpp"
#include "reachcast/planning/stomp.hpp"

namespace reachcast {

struct ReplanOptions {
  bool replan = true;  ///< false: one plan with the partner at its first configuration
  double step = 0.1;   ///< s executed between re-plans (the original's 0.1 s)
  int history = 7;     ///< configurations of the executed motion handed to each re-plan
  /// s, time step of the executed motion: the grid is duration / round(duration / output_dt), so
  /// the last sample is exactly at the duration and the step is within half a percent of 0.01 s.
  double output_dt = 0.01;
  /// Iterations of the re-plans after the first (warm-started plans converge sooner); 0 = the
  /// STOMP option (200).
  int replan_iterations = 0;

  /// @throws OptionError naming the field, its value and the constraint.
  void validate() const;
};

/// The person's motion to predict, and the partner.
struct ReplanProblem {
  Configuration start = Configuration::Zero();
  Matrix history;  ///< kNumDof × H before the start (H = 0: the start repeated)
  Vector3 goal = Vector3::Zero();
  double duration = 0.0;  ///< s
  const JointLimits* limits = nullptr;
  /// The partner's recorded motion (its times from 0 at the start of the prediction); nullptr: no
  /// partner. It is held at its configuration at each plan's start time.
  const Motion* partner = nullptr;
  std::uint64_t seed = 0;
};

/// The cost of one plan: the feature terms with the partner and history of that moment.
struct ReplanCost {
  const FeatureSet* features = nullptr;
  FeatureContext context;  ///< model, scene, goal obstacle, contact rule (partner and history are
                           ///< set per plan)
  Vector weights;          ///< effective weights
  FeatureCostOptions options;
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

/// Linear interpolation of a uniformly timed trajectory at time t (clamped to its span).
Configuration sample_trajectory(const Trajectory& trajectory, double t);
/// Linear interpolation of a motion on its own times at t (clamped to its span).
Configuration sample_motion_at(const Motion& motion, double t);

/// Predicts the motion from problem.start over problem.duration.
/// @throws InputError for invalid input (as GoalSetStomp::plan).
ReplanResult predict_motion(const GoalSetStomp& stomp,
                            const ReplanProblem& problem,
                            const ReplanCost& cost,
                            const ReplanOptions& options = {});

}  // namespace reachcast
