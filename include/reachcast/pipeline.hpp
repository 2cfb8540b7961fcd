#pragma once
/// The calls most users want, over the layered API: a reach taken from a recording, the cost of a
/// learned weights file or a preset, and one prediction (single plan or iterative re-planning).

#include <cstdint>
#include <memory>
#include <string>

#include "reachcast/baselines/presets.hpp"
#include "reachcast/core/motion.hpp"
#include "reachcast/features/feature_set.hpp"
#include "reachcast/features/weights.hpp"
#include "reachcast/io/recording.hpp"
#include "reachcast/planning/replanner.hpp"
#include "reachcast/scene/scene.hpp"

namespace reachcast {

/// What every predictor gets: the recorded start, the goal point, the duration, the partner's
/// recorded motion and the scene. The recorded motion itself is kept for scoring only.
struct RecordedReach {
  std::string name;
  Configuration start = Configuration::Zero();
  Matrix history;  ///< kNumDof × 0: a recording's first frame has no executed past
  Vector3 goal = Vector3::Zero();
  double duration = 0.0;
  bool has_partner = false;
  Motion partner;          ///< the partner's recorded motion (times from the reach's start)
  Motion recorded;         ///< the active person's recording on its stored frames
  int goal_obstacle = -1;  ///< scene obstacle nearest to the goal (contact rule), −1 if none
};

/// The reach of `active` (brought into the limits' 2π lift), with `partner` if given.
/// @throws InputError if the recording has fewer than 2 frames or the pair's lengths differ.
RecordedReach recorded_reach(const HumanModel& model,
                             const Recording& active,
                             const Recording* partner,
                             const Scene* scene,
                             const JointLimits& limits);

/// A cost function ready for the planner.
struct CostSpec {
  std::string method;  ///< "ioc", "aggressive", "conservative"
  std::shared_ptr<const FeatureSet> features;
  Vector weights;  ///< effective weights aligned with features->names()
  FeatureCostOptions options;
};

/// The cost of a weights file (all feature groups, effective weights, obstacle weight kept).
CostSpec cost_from_weights(const FeatureWeights& weights);
CostSpec cost_from_preset(Preset preset);

/// Reads the joint limits a weights file carries (its `joint_limits` member) into `limits`;
/// false if it has none. @throws InputError if the member is malformed.
bool limits_from_weights(const FeatureWeights& weights, JointLimits* limits);

/// The limits file shipped for the T-RO model (models/tro2016_limits.json).
std::string default_limits_path();

/// `limits` widened where needed so that q lies `margin` inside them.
JointLimits limits_including(const JointLimits& limits, const Configuration& q, double margin);

/// One prediction of a recorded reach: a single plan with the partner at its first configuration,
/// or iterative re-planning with the partner following its recording. The training limits are
/// widened to contain the start (limits_including, 1 cm / 0.01 rad): a recorded start is feasible
/// even when the training data never went there, and refusing it would leave nothing to score.
ReplanResult predict_reach(const GoalSetStomp& stomp,
                           const RecordedReach& reach,
                           const CostSpec& cost,
                           const JointLimits& limits,
                           const Scene* scene,
                           const ReplanOptions& options,
                           std::uint64_t seed);

}  // namespace reachcast
