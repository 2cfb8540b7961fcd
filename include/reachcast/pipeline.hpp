#pragma once
/// The three calls most users want, over the layered API: learn feature weights from recorded
/// reaches, predict one reach with any registered method, and evaluate a prediction against its
/// recording. The command-line tool and the Python module sit on these and on the registry.

#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include "reachcast/core/motion.hpp"
#include "reachcast/core/options.hpp"
#include "reachcast/evaluation/scores.hpp"
#include "reachcast/features/feature_set.hpp"
#include "reachcast/features/weights.hpp"
#include "reachcast/io/recording.hpp"
#include "reachcast/learning/learn.hpp"
#include "reachcast/model/human_model.hpp"
#include "reachcast/model/joint_limits.hpp"
#include "reachcast/planning/predictor.hpp"
#include "reachcast/planning/replanner.hpp"
#include "reachcast/planning/stomp.hpp"
#include "reachcast/scene/scene.hpp"

namespace reachcast {

/// A recorded reach as a prediction request (its start, its final palm position as the goal, its
/// duration, the partner's recording, the scene and the obstacle holding the goal), with the
/// recording it is scored against.
struct RecordedReach {
  PredictionRequest request;
  /// The active recording on its stored frames, in the same 2π lift as request.start.
  Motion recorded;
};

/// The reach of `active` (brought into the limits' 2π lift), with `partner` if given. The
/// request's limits are `limits` widened to contain the start (limits_including, 1 cm / 0.01
/// rad): a recorded start is feasible even where the training data never went. The request has
/// one waypoint per 0.01 s of the recording (the re-planner's grid).
/// @throws InputError if the recording has fewer than 2 frames or the pair's lengths differ.
RecordedReach recorded_reach(const HumanModel& model,
                             const Recording& active,
                             const Recording* partner,
                             const Scene* scene,
                             const JointLimits& limits);

/// Waypoints of the 0.01 s grid over `duration`: round(duration / 0.01) steps, at least 2.
int grid_waypoints(double duration);

/// Options of predict().
struct PredictOptions {
  std::string method = "ioc";  ///< a registered method (prediction/registry.hpp)
  bool replan = false;         ///< iterative re-planning, for the methods that re-plan
  std::uint64_t seed = 1;      ///< seed of a stochastic method
  StompOptions stomp;
  ReplanOptions replan_options;  ///< `replan` itself is the field above

  static PredictOptions original_2016();
  static const OptionTable<PredictOptions>& fields();
  /// @throws OptionError naming the field, its value and the constraint.
  void validate() const;
};

/// What a prediction may need besides its request.
struct PredictInputs {
  /// Learned weights of the learned methods (single plans; re-planning uses the same unless
  /// `replan_weights` is set).
  std::shared_ptr<const FeatureWeights> weights, replan_weights;
  const std::vector<LoadedPair>* training = nullptr;  ///< for the data-driven baselines
};

/// Predicts one reach with the registered method options.method.
/// @throws InputError for invalid input, an unknown method or a method that cannot run with the
/// given inputs (naming what is missing).
Prediction predict(const HumanModel& model,
                   const PredictionRequest& request,
                   const PredictOptions& options,
                   const PredictInputs& inputs = {});

/// Training pairs and the joint limits every prediction from them plans within.
struct TrainingData {
  std::vector<LoadedPair> pairs;
  JointLimits limits;
};

/// The pairs of two folders (paired by frame-range prefix, pair_folders), or with an empty
/// `partner_dir` the single-person recordings of `active_dir` (single_recordings), and their
/// limits: read from `limits_path` if given, else derived from the active recordings (training
/// data only, never the partner's or test data).
/// @throws InputError for unreadable folders or files.
TrainingData load_training(const std::string& active_dir,
                           const std::string& partner_dir,
                           const std::string& limits_path,
                           const HumanModel& model);

/// Learns feature weights from training pairs (Goalset-PIIRL, learn_from_loaded_pairs). The
/// weights file's metadata records the limits, the data and the options.
LearnResult learn(const HumanModel& model,
                  const TrainingData& training,
                  const Scene* scene,
                  const LearnOptions& options = {});

/// The raw features of a recorded reach: the active motion resampled to `waypoints` waypoints
/// over its duration, the partner held at its first configuration, no history (the recording's
/// start), the goal obstacle the scene obstacle nearest to the final palm.
/// @throws InputError for a recording with fewer than 2 frames or a partner of another length.
Vector recorded_features(const HumanModel& model,
                         const FeatureSet& set,
                         const Recording& active,
                         const Recording* partner,
                         const Scene* scene,
                         int waypoints);

/// Scores a prediction against its recording (score_prediction: DTW of both metrics, SAL).
MotionScores evaluate(const HumanModel& model, const Motion& recorded, const Trajectory& predicted);

/// The joint limits a prediction plans within: the file `limits_path` if given, else the limits
/// a weights file carries (its `joint_limits` member), else the shipped T-RO limits.
/// @throws InputError for an unreadable file or a malformed member.
JointLimits resolve_limits(const std::string& limits_path, const FeatureWeights* weights);

/// The limits a weights file carries, read into `limits`; false if it has none.
/// @throws InputError if the member is malformed.
bool limits_from_weights(const FeatureWeights& weights, JointLimits* limits);

}  // namespace reachcast
