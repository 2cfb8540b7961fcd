#pragma once
/// Ground-truth recovery study of Goalset-PIIRL (the paper's "Prerequisites": plan with a manually
/// defined weight vector, learn from the planned motions, and check that the cost comes back).
///
/// Protocol of recover():
///  1. Scale of the true weights. The true weights act on normalised features, as learned
///     weights do. The scale is the one learning on the real recordings would use: the range of
///     each feature over the recorded demonstrations (the first `motions` recordings, whole
///     motions) and their IOC samples (sample_demonstrations with `scale_samples` samples each;
///     with scale_samples = 0 the range over the recorded demonstrations alone). A true feature
///     whose range is zero there gets effective weight 0 (a warning says so).
///  2. Synthetic demonstrations. For each of the first `motions` recorded reaches
///     (recorded_reach: recorded start, goal = recorded final palm, duration, partner held at its
///     first frame), one Goal Set STOMP plan (predict_reach without re-planning) under the true
///     cost: effective weights w_true ⊙ scale plus obstacle/penetration at obstacle_weight. The
///     plan is a motion that is (locally, up to STOMP's noise) optimal for the true cost. Its
///     executed motion (0.01 s grid) is the demonstration; its own final palm is its goal.
///  3. Learning. make_demonstrations on the synthetic motions (whole motions, partner recording
///     of the pair), sample_demonstrations (`samples` per demonstration), learn_weights (`ioc`,
///     by default the paper objective, w ≥ 0, θ = 0.01, obstacle weight fixed at 1000). The
///     joint limits of steps 1–3 are the given ones widened to contain every recorded start
///     (limits_including, 1 cm / 0.01 rad), as predict_reach does for each plan.
///  4. Weight comparison, in the normalised space of the learned features (IocResult::learned,
///     the features with nonzero range over the synthetic data; the fixed obstacle term is not
///     compared): the true weights there are t_k = w_true,k · scale_true,k / scale_learned,k
///     (the same effective weight), compared with the learned weights by cosine similarity,
///     overall and per feature group (smoothness, distance, posture). The control is the uniform
///     vector u_k = mean_k t_k over the learned features (same total weight Σu = Σt, no
///     information about which feature matters); its cosine is Σt / (√L ‖t‖).
///  5. Prediction comparison. Each synthetic reach is predicted again (one plan each, new seeds)
///     with the learned weights, the true weights and the uniform weights, and scored against
///     its synthetic demonstration by DTW (task-space and joint-centre metrics, evaluation
///     module). The true-weight score is the floor set by STOMP's own randomness; learning works
///     when the learned-weight score is close to it and the uniform one is worse.
/// Seeds: every plan draws from RandomStream(seed, stage, motion); results do not depend on the
/// number of threads.

#include <cstdint>
#include <functional>
#include <map>
#include <string>
#include <vector>

#include "reachcast/core/types.hpp"
#include "reachcast/evaluation/statistics.hpp"
#include "reachcast/features/normalization.hpp"
#include "reachcast/io/recording.hpp"
#include "reachcast/learning/ioc.hpp"
#include "reachcast/learning/sampler.hpp"
#include "reachcast/model/human_model.hpp"
#include "reachcast/model/joint_limits.hpp"
#include "reachcast/planning/replanner.hpp"
#include "reachcast/planning/stomp.hpp"
#include "reachcast/scene/scene.hpp"

namespace reachcast {

/// The default true weights (on normalised features): one or two terms of every learned group,
/// so that each group has something to recover and the other 31 features should come back 0:
/// configuration-space acceleration and task-space (wrist) jerk, two resting-posture terms
/// (torso flexion TorsoX, elbow rElbowZ) and one partner distance (active wrist to partner
/// wrist): 100, 100, 50, 50, 50.
///
/// Magnitude: a normalised weight w means a cost difference of w between the smoothest and the
/// roughest IOC sample in that feature, while obstacle/penetration keeps its raw weight 1000
/// (1 cm of penetration over 10 waypoints costs 100). Weights of order 1 leave the plan to the
/// obstacle term and STOMP's noise, and weights of order 100 are comparable to the obstacle term
/// and to what learning gives on real data (IocOptions::upper_bound 300). Measured on the first 5
/// T-RO reaches (40 samples, 60 STOMP iterations), cosine of the learned weights (uniform
/// vector's in brackets): all weights × 1/100 0.01 (0.34), × 1/10 0.14 (0.29), × 1 0.55 (0.36),
/// × 3 0.47 (0.35, not converged), × 10 0.02 (0.25).
std::map<std::string, double> default_recovery_weights();

/// Options of the recovery study.
struct RecoveryOptions {
  int motions = 20;   ///< the first `motions` pairs (all if fewer)
  int samples = 100;  ///< IOC samples per synthetic demonstration
  /// Samples per recorded demonstration for the scale of the true weights (0: the recorded
  /// demonstrations' own range only).
  int scale_samples = 30;
  std::uint64_t seed = 1437922374;
  int threads = 0;  ///< 0 = hardware; results do not depend on it
  /// True weights by feature name, on normalised features (≥ 0, at least one > 0; not
  /// obstacle/penetration, which is fixed).
  std::map<std::string, double> true_weights = default_recovery_weights();
  /// Effective weight of obstacle/penetration in every plan (the original's 1000); learning keeps
  /// it fixed (ioc.fixed_weights is set to it).
  double obstacle_weight = 1000.0;
  /// Planner of the demonstrations and predictions (iterations, rollouts); num_threads and seed
  /// are replaced by `threads` and the per-plan seeds.
  StompOptions stomp;
  /// Sampler; samples, seed and threads are replaced by the members above.
  SamplerOptions sampler;
  /// Weight learning (default: paper objective, w ≥ 0, θ = 0.01).
  IocOptions ioc;
  /// Progress lines (stage and counts); empty = silent.
  std::function<void(const std::string&)> progress;

  /// @throws OptionError for invalid counts or member options;
  /// @throws InputError naming the weight for an unknown feature name, a negative or non-finite
  /// weight, obstacle/penetration among the true weights, or no positive weight.
  void validate() const;
};

/// DTW of one prediction against its synthetic demonstration.
struct RecoveryScore {
  double dtw_task = 0.0;
  double dtw_joints = 0.0;
  ReplanStatus status = ReplanStatus::ok;  ///< of the prediction
};

/// One synthetic demonstration and its three predictions.
struct RecoveryMotion {
  std::string name;                               ///< the recording's name
  ReplanStatus demonstration = ReplanStatus::ok;  ///< status of the true-cost plan
  double goal_error = 0.0;                        ///< its palm error to the recorded goal (m)
  RecoveryScore learned, truth, uniform;
};

/// Mean and spread of the DTW scores of one weight vector over the motions.
struct RecoverySummary {
  Summary task, joints;
};

/// Cosine similarities of one feature group (or of all learned features).
struct GroupCosine {
  std::string group;        ///< "all", "smoothness", "distance", "posture"
  int features = 0;         ///< learned features in the group
  int true_nonzero = 0;     ///< of which with a true weight > 0
  int learned_nonzero = 0;  ///< of which with a learned weight > 0
  double learned = 0.0;     ///< cos(learned, true); NaN if both are 0 in the group, 0 if one is
  double uniform = 0.0;     ///< cos(uniform, true), same conventions
};

/// Result of recover().
struct RecoveryResult {
  enum class Status {
    ok,                 ///< learned and evaluated
    not_converged,      ///< learned weights are the solver's best iterate; evaluated anyway
    no_demonstrations,  ///< no synthetic plan was usable: nothing learned
    no_samples,         ///< no synthetic demonstration got an IOC sample: nothing learned
    no_features         ///< no learnable feature (IocResult::no_learnable_features)
  };
  Status status = Status::no_demonstrations;
  std::string message;
  std::vector<std::string> warnings;

  /// Learned features (IocResult::learned) and, aligned with them, the weights in their
  /// normalised space (see the header): true, learned, uniform.
  std::vector<std::string> names;
  Vector true_weights, learned_weights, uniform_weights;
  /// Scale of the true weights (step 1), all features.
  FeatureNormalization true_normalization;
  /// "all" first, then the groups that have learned features.
  std::vector<GroupCosine> cosines;

  std::vector<RecoveryMotion> motions;  ///< synthetic demonstrations used (usable plans)
  RecoverySummary learned, truth, uniform;
  /// Mean learned (uniform) DTW over mean true DTW, per metric.
  double ratio_task = 0.0, ratio_joints = 0.0;
  double uniform_ratio_task = 0.0, uniform_ratio_joints = 0.0;

  IocResult ioc;
  SamplingCounts samples;      ///< of the learning pass
  int num_demonstrations = 0;  ///< synthetic demonstrations with samples (learned from)
  std::uint64_t seed = 0;
  /// Wall times (s): scale pass, demonstrations, sampling, learning, predictions, total.
  double seconds_scale = 0.0, seconds_demonstrations = 0.0, seconds_sampling = 0.0,
         seconds_learning = 0.0, seconds_predictions = 0.0, seconds_total = 0.0;

  bool usable() const { return status == Status::ok; }
  /// The cosine row "all" (NaN if there is none).
  double cosine() const;
  double uniform_cosine() const;
  /// One line: status, motions, cosine learned/uniform, DTW ratios, time.
  std::string brief_report() const;
  /// The study's tables (cosines per group; DTW mean ± std for learned, true and uniform
  /// weights; the weights), as Markdown.
  std::string markdown() const;
};
const char* to_string(RecoveryResult::Status status);

/// Runs the study on recording pairs (active = human_one, predicted; partner = human_two).
/// @param scene optional static obstacles.
/// @param limits training joint limits (e.g. derived from the recordings).
/// @throws InputError for no pair, invalid true weights or a recording without motion;
/// std::invalid_argument for invalid options.
RecoveryResult recover(const std::vector<LoadedPair>& pairs,
                       const Scene* scene,
                       const JointLimits& limits,
                       const HumanModel& model,
                       const RecoveryOptions& options = {});

}  // namespace reachcast
