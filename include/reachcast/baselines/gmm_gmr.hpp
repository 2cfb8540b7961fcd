#pragma once
/// GMM-GMR prediction with early classification: the baseline of the T-RO 2016 comparison
/// ("Comparison to GMM-GMR prediction"; original: jmainpri/gmm-gmr TRO_learning.m and
/// TRO_classification.m).
///
/// Every training motion becomes 100 points (t, x_t), t the time index 0..99 of the motion
/// resampled uniformly over its duration and x_t the 16 DoFs of the original's compound files
/// (gmm_gmr_dofs(); pelvis translation relative to the motion's first frame). Per goal class a
/// mixture over (t, x) with many components classifies a prefix by its log-likelihood; a mixture
/// with few components gives, by GMR on t, the class's mean motion. The "joint" variant appends
/// the partner's 16 values at the same time index to the classification vector.

#include <array>
#include <memory>
#include <string>
#include <vector>

#include "reachcast/baselines/gmm.hpp"
#include "reachcast/core/trajectory.hpp"
#include "reachcast/io/recording.hpp"
#include "reachcast/model/human_model.hpp"
#include "reachcast/planning/predictor.hpp"
#include "reachcast/planning/predictor_registry.hpp"
#include "reachcast/scene/scene.hpp"

namespace reachcast {

/// Number of DoF columns per person (time index excluded).
inline constexpr int kGmmGmrDofs = 16;

/// The DoFs of the compound files in their column order: PelvisTransX/Y/Z, PelvisRotZ, TorsoX,
/// TorsoZ, TorsoY, rShoulderY1, rShoulderX, rShoulderY2, rElbowZ, rElbowX, rElbowY, rWristZ,
/// rWristX, rWristY.
const std::array<int, kGmmGmrDofs>& gmm_gmr_dofs();

/// (1 + 16) × num_points: row 0 the time index 0..num_points−1, then gmm_gmr_dofs() of the
/// recording linearly resampled at num_points uniform times over its duration (to_trajectory);
/// the pelvis translation minus the first frame's. Angles as stored (recordings are unwrapped).
/// @throws InputError for fewer than 2 frames; std::invalid_argument for num_points < 2.
Matrix gmm_gmr_points(const Recording& recording, int num_points);

/// The time-index points of an observed prefix of a reach lasting `duration`: the points
/// t = 0, 1, … whose times t·duration/(num_points − 1) the observation covers (to 1e-9 of the
/// duration), interpolated linearly from its frames, as gmm_gmr_points computes them on a whole
/// recording. At least the first point.
/// @throws InputError for an observation without frames or a duration that is not positive.
Matrix gmm_gmr_prefix_points(const Motion& observed, double duration, int num_points);

/// Goal class of a motion: index of the scene obstacle nearest to the palm at its last frame
/// (Scene::nearest_obstacle), −1 for an empty scene.
int goal_class(const HumanModel& model, const Scene& scene, const Recording& recording);

struct GmmGmrOptions {
  /// Components of each class's classification mixture (the original's 150).
  int classification_components = 150;
  /// Components of each class's classification mixture when partners are given (the paper's 450).
  int joint_classification_components = 450;
  /// Components of each class's regression mixture (the original's 25).
  int regression_components = 25;
  /// Points per motion (time indices 0..num_points−1).
  int num_points = 100;
  /// A class's mixtures get at most floor(points of the class / min_points_per_component)
  /// components, so that each component has data to sit on (the original's 150 on a class of 5
  /// motions, 500 points, would be allowed; 450 would be cut to 250). Covariances of components
  /// with fewer than D + 1 points are carried by the ridge, as in the original.
  double min_points_per_component = 2.0;
  /// EM settings shared by all mixtures (num_components is ignored; the seed of each mixture is
  /// derived from em.seed, the class and the kind). The absolute ridge 1e-5 is the constant the
  /// original's toolbox adds to every covariance.
  GmmFitOptions em = [] {
    GmmFitOptions o;
    o.absolute_ridge = 1e-5;
    return o;
  }();
  /// Threads for fitting the mixtures (0 = hardware); results do not depend on it.
  int threads = 0;

  /// @throws OptionError naming the field, its value and the constraint.
  void validate() const;
};

/// Start-aligned blending ramp s(τ) = 10τ³ − 15τ⁴ + 6τ⁵ on τ ∈ [0, 1] (0 → 1 with zero velocity
/// and acceleration at both ends): the predictor adds (q_start − q_gmr(0))·(1 − s(τ)).
double gmm_gmr_blend(double tau);

/// Fit report of one class.
struct GmmGmrClassReport {
  int label = 0;
  int motions = 0;
  GmmFitResult::Status classification_status = GmmFitResult::Status::failed;
  GmmFitResult::Status regression_status = GmmFitResult::Status::failed;
  int classification_components = 0, regression_components = 0;
  int classification_iterations = 0, regression_iterations = 0;
  std::string message;
};

/// The fitted per-class mixtures (GmmGmrPredictor predicts with them).
class GmmGmrModel {
 public:
  /// Fits the per-class mixtures. `labels[i]` is the class of `actives[i]` (any integers, e.g.
  /// goal_class()); `partners` (optional, same size) selects the joint variant.
  /// @throws InputError for empty or mismatched inputs, or a recording with fewer than 2 frames;
  /// std::invalid_argument for invalid options. EM failures are in reports() / usable().
  static GmmGmrModel fit(const std::vector<Recording>& actives,
                         const std::vector<Recording>* partners,
                         const std::vector<int>& labels,
                         const GmmGmrOptions& options = {});

  /// True if every mixture was fitted (converged or at the iteration limit).
  bool usable() const { return usable_; }
  /// One line per failure, or "ok".
  const std::string& message() const { return message_; }
  const std::vector<GmmGmrClassReport>& reports() const { return reports_; }
  /// The class labels, ascending.
  const std::vector<int>& labels() const { return labels_; }
  bool joint() const { return joint_; }
  int num_points() const { return num_points_; }

  /// Number of points of the prefix for `fraction`: the time indices t < fraction·num_points,
  /// at least 1 (a 1e-9 tolerance keeps 0.3·100 at 30).
  int prefix_points(double fraction) const;
  /// Per class (order of labels()): Σ_{t < fraction·num_points} log p_c(t, x_t) of the observed
  /// motion (resampled over its whole duration, as the original's test files) under the class's
  /// classification mixture. `partner` is required for the joint variant and ignored otherwise.
  /// @throws InputError for a fraction outside (0, 1], a missing partner, fewer than 2 frames.
  Vector class_log_likelihoods(const Recording& observed,
                               const Recording* partner,
                               double fraction) const;
  /// The same on prefix points ((1 + 16) × count each, gmm_gmr_prefix_points); `partner`
  /// (required for the joint variant) as many columns.
  Vector class_log_likelihoods(const Matrix& active, const Matrix* partner) const;
  /// The label with the highest class_log_likelihoods().
  int classify(const Recording& observed, const Recording* partner, double fraction) const;
  /// GMR mean E[x | t] of a class at t = 0..num_points−1 (16 × num_points, pelvis relative).
  const Matrix& class_mean(int label) const;
  /// Prediction of the observed motion: GMR mean of the recognised class, resampled to
  /// `num_waypoints` (≥ 2) uniform over its time index range, as a 23-DoF trajectory: pelvis
  /// translation added to the observed first frame's, the other modelled DoFs as regressed,
  /// PelvisRotX/Y, shoulder offsets and segment lengths held at the first frame; the offset
  /// between the first frame and the regressed first point is blended out with gmm_gmr_blend,
  /// so the prediction starts at the observed start. dt = observed duration / (N − 1).
  Trajectory predict(const Recording& observed,
                     const Recording* partner,
                     double fraction,
                     int num_waypoints = 100,
                     int* recognised_class = nullptr) const;
  /// The class mean of `label` from `start` over `duration` (see predict).
  Trajectory mean_motion(int label,
                         const Configuration& start,
                         double duration,
                         int num_waypoints) const;

 private:
  int class_index(int label) const;

  struct ClassModel {
    GaussianMixture classification, regression;
    Matrix mean;  // 16 × num_points
  };
  std::vector<int> labels_;
  std::vector<ClassModel> models_;
  std::vector<GmmGmrClassReport> reports_;
  bool joint_ = false;
  bool usable_ = false;
  int num_points_ = 100;
  std::string message_;
};

/// GMM-GMR with early classification as a Predictor ("gmm-gmr-P", "gmm-gmr-joint-P"):
/// classifies the reach from request.observed (and request.observed_partner for the joint
/// variant), then predicts the recognised class's mean motion from request.start over
/// request.duration. Deterministic, no re-planning; granted the first `fraction` of a recorded
/// reach by the whole-motion protocols (observed_fraction).
class GmmGmrPredictor : public Predictor {
 public:
  /// Prediction::recognised is the recognised class label (goal_class: the obstacle holding the
  /// goal, as request.goal_obstacle names it).
  GmmGmrPredictor(std::string name,
                  const HumanModel& human,
                  std::shared_ptr<const GmmGmrModel> model,
                  double fraction);
  const std::string& name() const override { return name_; }
  bool stochastic() const override { return false; }
  bool replans() const override { return false; }
  double observed_fraction() const override { return fraction_; }
  bool needs_partner() const override { return model_->joint(); }
  bool infers_goal() const override { return true; }
  /// @throws InputError for a request without observed frames, or without the partner's for the
  /// joint variant.
  Prediction predict(const PredictionRequest& request) const override;
  const GmmGmrModel& model() const { return *model_; }

 private:
  std::string name_;
  const HumanModel* human_;
  std::shared_ptr<const GmmGmrModel> model_;
  double fraction_;
};

/// The registry entry of the family "gmm-gmr-P" (joint: "gmm-gmr-joint-P"), P an integer
/// percentage in [1, 100] observed. Needs PredictorContext::training and a scene (the goal
/// classes are its obstacles); the mixtures are fitted once per context and family.
PredictorEntry gmm_gmr_entry(bool joint);

}  // namespace reachcast
