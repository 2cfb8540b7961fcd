#pragma once
/// The learning pipeline of Goalset-PIIRL: recordings → demonstrations → samples → regulariser
/// (cross-validation) → weights, with everything needed to reproduce them recorded in the
/// weights file.
///
/// Steps:
///  1. each pair is read; the active recording (human_one, the predicted person) is brought into
///     the joint limits' 2π lift (wrap_into_limits) and cut into demonstrations (the pair's
///     index is the demonstration group, so cross-validation holds out whole recordings);
///  2. sample_demonstrations; demonstrations without any accepted sample are left out with a
///     warning;
///  3. the regulariser: a number, or "auto" = cross_validate over the original's sweep
///     {0, 0.01, 0.05, 0.1, 0.5, 1, 5, 10, 50, 100} (CrossValidationOptions::regularizers);
///     with fewer than 2 recordings with samples "auto" falls back to IocOptions::regularizer;
///  4. learn_weights on all the data with that regulariser.
///
/// The weights file's metadata (FeatureWeights::info) holds: `joint_limits` (JointLimits JSON,
/// its `source` tells where they come from), `objective`, `regularizer` {value, selection,
/// cross_validation {folds, curve [{regularizer, mean_loss, unusable_folds}]}}, `data`
/// {recordings, partners, pairs}, `seed`, `samples` {per_demonstration, accepted, attempts,
/// rejected_collision, rejected_projection, empty_slots}, `demonstrations` {recorded, used,
/// skipped}, `learning` {status, objective, loss, iterations, solver}, `timings` (s).

#include <functional>
#include <string>
#include <vector>

#include "reachcast/features/feature_set.hpp"
#include "reachcast/features/weights.hpp"
#include "reachcast/io/recording.hpp"
#include "reachcast/learning/cross_validation.hpp"
#include "reachcast/learning/demonstration.hpp"
#include "reachcast/learning/ioc.hpp"
#include "reachcast/learning/sampler.hpp"
#include "reachcast/model/human_model.hpp"
#include "reachcast/model/joint_limits.hpp"
#include "reachcast/scene/scene.hpp"

namespace reachcast {

/// Options of the learning pipeline.
struct LearnOptions {
  DemonstrationOptions demos;
  SamplerOptions sampler;
  /// Weight learning; ioc.regularizer is the fallback of "auto" and is replaced by the chosen θ.
  IocOptions ioc;
  /// "auto" (cross-validation) or a number θ ≥ 0.
  std::string regularizer = "auto";
  /// Sweep and folds of "auto"; its ioc member is replaced by `ioc`.
  CrossValidationOptions cross_validation;
  FeatureSetOptions features;
  /// Threads of the sampler and the cross-validation (0 = hardware); overrides theirs.
  int threads = 0;
  /// Progress lines (stage and counts), e.g. printed on stderr; empty = silent.
  std::function<void(const std::string&)> progress;

  /// The 2016 code's sampler (SamplerOptions::original_2016()).
  static LearnOptions original_2016();
  static const OptionTable<LearnOptions>& fields();
  /// @throws OptionError for invalid member options or a `regularizer` that is neither "auto"
  /// nor a number ≥ 0.
  void validate() const;
};

/// θ of LearnOptions::regularizer, or −1 for "auto".
/// @throws InputError naming the field, the text and the expected forms.
double parse_regularizer(const std::string& text);

/// Wall times of the stages (s).
struct LearnTimings {
  double load = 0.0, sampling = 0.0, cross_validation = 0.0, learning = 0.0, total = 0.0;
};

/// Result of the pipeline.
struct LearnResult {
  enum class Status {
    ok,             ///< weights learned and usable
    not_converged,  ///< weights finite but the solver did not converge (IocResult::usable false)
    no_samples      ///< no demonstration has an accepted sample: nothing learned (weights 0)
  };
  Status status = Status::no_samples;
  std::string message;
  std::vector<std::string> warnings;  ///< skipped demonstrations, regulariser fallback

  /// Weights by feature name, normalisation and the metadata documented above.
  FeatureWeights weights;
  IocResult ioc;
  CrossValidationResult cross_validation;  ///< status too_few_groups when not run
  Objective objective = Objective::paper;  ///< the objective minimised
  bool regularizer_auto = false;
  double regularizer = 0.0;  ///< θ used for the final weights

  int num_pairs = 0;
  int num_demonstrations = 0;       ///< made from the recordings
  int num_used_demonstrations = 0;  ///< with at least one accepted sample
  SamplingCounts samples;
  SampleSpread spread;
  std::vector<DemonstrationSampling> sampling;  ///< one per demonstration
  double sampling_rate = 0.0;                   ///< attempts per second
  LearnTimings seconds;

  bool usable() const { return status == Status::ok; }
  /// One line: status, demonstrations, samples accepted/rejected, regulariser, objective, time.
  std::string brief_report() const;
};
const char* to_string(LearnResult::Status status);

/// The pipeline on recording pairs (read with `model`).
/// @param scene optional static obstacles (collision rejection, obstacle feature, goal obstacle).
/// @param limits the limits the samples are projected into, stored in the weights.
/// @throws InputError for unreadable recordings, a recording without motion, an invalid
/// regulariser, no pair; std::invalid_argument for invalid options.
LearnResult learn_from_pairs(const std::vector<RecordingPair>& pairs,
                             const Scene* scene,
                             const JointLimits& limits,
                             const HumanModel& model,
                             const LearnOptions& options = {});

/// The same on pairs already read (e.g. when the limits were derived from them).
LearnResult learn_from_loaded_pairs(const std::vector<LoadedPair>& pairs,
                                    const Scene* scene,
                                    const JointLimits& limits,
                                    const HumanModel& model,
                                    const LearnOptions& options = {});

}  // namespace reachcast
