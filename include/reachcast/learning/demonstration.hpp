#pragma once
/// Demonstrations for inverse optimal control: a recorded reach (or a sub-motion of it) on N
/// uniform waypoints, with everything its features need: the configurations executed before it,
/// the goal point, the partner's configuration and the obstacle holding the goal.
///
/// Cutting (paper, "Iterative re-planning"): the re-planner plans from the middle of a motion
/// every Δt, so the learner also sees sub-motions that start at k·Δt and end with the motion.
/// The whole motion is the first demonstration; sub-motion k ≥ 1 starts at k·cut_step and is kept
/// while at least min_remaining seconds remain (remaining ≥ min_remaining − 1e-9, the boundary
/// counts). The original kept a cut while ≥ 80 frames (of 10 ms) remained, cut every 10 frames.
/// On the 73 T-RO training motions this rule gives 390 demonstrations (73 without cutting), the
/// original's frame rule 401; the paper's 461 is what "more than 70 frames remain" gives (460
/// with min_remaining = 0.7 s), so the paper's count probably used a 0.7 s minimum.

#include <string>
#include <vector>

#include "reachcast/core/motion.hpp"
#include "reachcast/core/options.hpp"
#include "reachcast/core/trajectory.hpp"
#include "reachcast/core/types.hpp"
#include "reachcast/features/feature_set.hpp"
#include "reachcast/io/recording.hpp"
#include "reachcast/model/human_model.hpp"
#include "reachcast/scene/scene.hpp"

namespace reachcast {

/// How recordings become demonstrations.
struct DemonstrationOptions {
  Index num_waypoints = 100;   ///< N waypoints over each (sub-)motion (the paper's 100)
  bool cut = false;            ///< also make the sub-motions starting every cut_step
  double cut_step = 0.1;       ///< Δt between the starts of consecutive sub-motions (s)
  double min_remaining = 0.8;  ///< a sub-motion is kept while at least this much remains (s)
  int history = 7;             ///< configurations before the start (the original's buffer of 7)
  /// A recording whose palm moves less than this along its path (m) has no motion.
  double min_palm_path = 0.01;

  static const OptionTable<DemonstrationOptions>& fields();
  /// @throws OptionError naming the field, its value and the constraint.
  void validate() const;
};

/// One demonstration ξ_d with its context.
struct Demonstration {
  std::string name;  ///< "<recording>@<start>", e.g. "[0235-0413]@0.30"
  int group = 0;     ///< index of the recording it comes from (sub-motions share it)
  /// N waypoints from start_time to the end of the motion, dt = duration / (N − 1).
  Trajectory trajectory;
  /// kNumDof × history configurations before the first waypoint, oldest first: column j is the
  /// recording at start_time − (history − j)·trajectory.dt, clamped at the recording's first
  /// frame (so the whole motion gets copies of its first frame, i.e. it starts at rest). The
  /// original used the last 7 configurations executed at 10 ms; sampling at the trajectory's own
  /// dt keeps the finite-difference stencils of the smoothness features consistent with the
  /// waypoints.
  Matrix history;
  Vector3 goal = Vector3::Zero();  ///< palm position at the last frame of the whole motion
  /// The partner's recorded configuration at start_time (static during feature evaluation).
  Configuration partner = Configuration::Zero();
  bool has_partner = false;
  int goal_obstacle = -1;   ///< scene obstacle nearest to the goal, −1 without scene
  double start_time = 0.0;  ///< s from the recording's first frame
  double duration = 0.0;    ///< s from start_time to the end of the motion
};

/// Start times of the (sub-)motions of a motion of `duration` seconds: 0 and, if options.cut,
/// k·cut_step for k ≥ 1 while duration − k·cut_step ≥ min_remaining − 1e-9.
/// @throws std::invalid_argument if the options are invalid.
std::vector<double> demonstration_start_times(double duration, const DemonstrationOptions& options);

/// Demonstrations of one recorded motion; `partner` (optional) is recorded over the same window
/// (configurations are interpolated linearly in time, the partner may have other frames).
/// Circular DoFs must be unwrapped (the recording reader does it).
/// @param scene optional, for goal_obstacle.
/// @param group stored in every demonstration.
/// @throws InputError naming the file if the motion has fewer than 2 frames or its palm path is
/// shorter than options.min_palm_path.
/// @throws std::invalid_argument if the options are invalid.
std::vector<Demonstration> make_demonstrations(const Motion& active,
                                               const Motion* partner,
                                               const HumanModel& model,
                                               const Scene* scene,
                                               const DemonstrationOptions& options,
                                               int group = 0);

/// Demonstrations of a recording pair (active = human_one, predicted; partner = human_two).
std::vector<Demonstration> make_demonstrations(const LoadedPair& pair,
                                               const HumanModel& model,
                                               const Scene* scene,
                                               const DemonstrationOptions& options,
                                               int group = 0);

/// Demonstrations of all pairs, the group of each being the index of its pair.
std::vector<Demonstration> make_demonstrations(const std::vector<LoadedPair>& pairs,
                                               const HumanModel& model,
                                               const Scene* scene,
                                               const DemonstrationOptions& options);

/// The feature context of a demonstration (and of its samples): history, partner, goal obstacle.
/// The contact rule is the default one.
FeatureContext feature_context(const Demonstration& demonstration,
                               const HumanModel& model,
                               const Scene* scene);

}  // namespace reachcast
