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
#include <string>
#include <vector>

#include "reachcast/baselines/gmm.hpp"
#include "reachcast/core/trajectory.hpp"
#include "reachcast/io/recording.hpp"
#include "reachcast/model/human_model.hpp"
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

class GmmGmrPredictor {
 public:
  /// Fits the per-class mixtures. `labels[i]` is the class of `actives[i]` (any integers, e.g.
  /// goal_class()); `partners` (optional, same size) selects the joint variant.
  /// @throws InputError for empty or mismatched inputs, or a recording with fewer than 2 frames;
  /// std::invalid_argument for invalid options. EM failures are in reports() / usable().
  static GmmGmrPredictor fit(const std::vector<Recording>& actives,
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

}  // namespace reachcast
