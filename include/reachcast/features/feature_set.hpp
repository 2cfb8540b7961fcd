#pragma once
/// The named, unweighted feature terms Φ(ξ) of a trajectory ξ and their weighted sum w·Φ.
///
/// Φ has up to 37 scalars, in this stable order (groups can be switched off, the order of the
/// remaining ones is kept):
///  - 8 smoothness terms (configuration space, then task space on the wrist centre):
///    `smoothness/config_length`, `smoothness/config_velocity`, `smoothness/config_acceleration`,
///    `smoothness/config_jerk`, `smoothness/task_length`, `smoothness/task_velocity`,
///    `smoothness/task_acceleration`, `smoothness/task_jerk`;
///  - 16 partner distances `distance/<a>-<b>`, a (active) major, a and b in
///    (pelvis, wrist, elbow, shoulder);
///  - 12 resting-posture terms `posture/<DoF>` for TorsoX, TorsoZ, TorsoY, rShoulderY1,
///    rShoulderX, rShoulderY2, rElbowZ, rElbowX, rElbowY, rWristZ, rWristX, rWristY;
///  - `obstacle/penetration`.
/// The first 36 are the T-RO 2016 stack (reference §3); the definitions are documented in
/// src/features/feature_set.cpp next to their implementation.
///
/// Evaluation returns raw Φ. Normalisation lives in the weights: the planner and the learner use
/// effective weights w_k·scale_k (FeatureWeights::effective_weights), so w·Φ_normalised equals
/// effective_w·Φ and evaluation does not depend on any normalisation.

#include <array>
#include <string>
#include <string_view>
#include <vector>

#include "reachcast/core/trajectory.hpp"
#include "reachcast/core/types.hpp"
#include "reachcast/model/kinematics.hpp"
#include "reachcast/scene/scene.hpp"

namespace reachcast {

/// Which feature groups a FeatureSet evaluates, and the obstacle clearance.
struct FeatureSetOptions {
  bool smoothness = true;  ///< the 8 smoothness terms
  bool distance = true;    ///< the 16 partner link distances
  bool posture = true;     ///< the 12 resting-posture terms
  bool obstacle = true;    ///< obstacle/penetration
  /// Clearance ε (m) of the CHOMP obstacle potential: spheres closer than ε to an obstacle cost.
  double obstacle_clearance = 0.04;

  /// @throws InputError if ε is not finite and positive or no group is enabled.
  void validate() const;
};

/// Everything a feature evaluation needs besides the trajectory. A plain struct: fill it once per
/// plan (or per IOC demonstration) and share it between threads (it is only read).
struct FeatureContext {
  const HumanModel* model = nullptr;  ///< required
  const Scene* scene = nullptr;       ///< static obstacles; nullptr = none
  bool has_partner = false;           ///< distance features and partner collisions need it
  Configuration partner = Configuration::Zero();  ///< static partner configuration
  /// kNumDof × H configurations executed before the first waypoint, oldest first. The smoothness
  /// stencils use the last 3; H = 0 pads with copies of the first waypoint; 0 < H < 3 repeats
  /// the oldest column. Circular DoFs must be continuous with the trajectory (caller unwraps).
  Matrix history;
  /// Obstacle (index in scene->obstacles()) holding the goal, for the contact rule; −1 = none.
  int goal_obstacle = -1;
  ContactRule contact;
};

/// Per-thread workspace of FeatureSet::evaluate*. Create it with FeatureSet::make_workspace(N);
/// evaluating a longer trajectory grows it once (allocation), later evaluations of at most that
/// length allocate nothing.
struct FeatureWorkspace {
  /// Trajectory padded with 3 history configurations before and 3 copies of the last waypoint
  /// after: kNumDof × (N + 6); column 3 + i is waypoint i.
  Matrix padded;
  /// Joint centres of the padded trajectory, (3·kNumPoints) × (N + 6), rows 3k..3k+2 = Point k
  /// (filled only when a task-space, distance or obstacle term is enabled).
  Matrix points;
  /// Forward-kinematics scratch of the current waypoint and of the partner.
  KinematicsData fk, partner_fk;
  /// Arm spheres of the current waypoint (ArmSphereLayout of the context's model).
  std::vector<Sphere> spheres;
  ArmSphereLayout layout;
  const HumanModel* layout_model = nullptr;  ///< model `layout` was computed for
  /// Bounding spheres of the obstacles and partner capsules (broad phase).
  struct Collider {
    Vector3 centre = Vector3::Zero();
    double bound = 0.0;  ///< radius of a sphere around centre containing the whole primitive
    int obstacle = -1;   ///< scene obstacle index, or −1 for partner capsule `capsule`
    int capsule = -1;
  };
  std::vector<Collider> colliders;
  std::vector<int> near;                ///< colliders near the current waypoint's arm
  std::vector<int> active;              ///< colliders near the current arm segment
  std::vector<double> active_distance;  ///< their signed distance at the segment's centre
  PartnerBody partner_body;

  /// Result of the last evaluation: some arm sphere penetrates an obstacle or the partner's body
  /// (clearance below 0, contact rule applied), for the IOC sampler's rejection test.
  bool in_collision = false;
};

/// Names of all 37 features in the stable order (independent of enabled groups).
const std::vector<std::string>& all_feature_names();

/// An immutable set of feature terms. All methods are const and thread-safe; each thread brings
/// its own FeatureWorkspace.
class FeatureSet {
 public:
  /// @throws InputError if the options are invalid.
  explicit FeatureSet(const FeatureSetOptions& options = {});

  const FeatureSetOptions& options() const { return options_; }
  /// Names of the enabled features, in the stable order.
  const std::vector<std::string>& names() const { return names_; }
  int size() const { return int(names_.size()); }
  /// Index of a feature. @throws InputError for an unknown or disabled name, listing valid ones.
  int index(std::string_view name) const;

  /// Workspace for trajectories of up to `num_waypoints` waypoints.
  FeatureWorkspace make_workspace(Index num_waypoints) const;

  /// Raw features Φ of a trajectory.
  /// @param phi size() entries.
  /// @pre trajectory has kNumDof rows, at least 1 waypoint, dt > 0; context.model set.
  void evaluate(const Trajectory& trajectory,
                const FeatureContext& context,
                FeatureWorkspace* workspace,
                Eigen::Ref<Vector> phi) const;

  /// Raw features Φ, the weighted total w·Φ (returned) and its per-waypoint decomposition c:
  /// distance, posture and obstacle terms are summed per waypoint, trajectory-level smoothness
  /// terms are spread uniformly (w_s·Φ_s / N on every waypoint), so Σ_i c_i = w·Φ.
  /// @param weights size() effective weights (normalisation included).
  /// @param per_waypoint N entries.
  /// @param phi size() entries.
  double evaluate_weighted(const Trajectory& trajectory,
                           const FeatureContext& context,
                           const Vector& weights,
                           FeatureWorkspace* workspace,
                           Eigen::Ref<Vector> per_waypoint,
                           Eigen::Ref<Vector> phi) const;

 private:
  double evaluate_impl(const Trajectory& trajectory,
                       const FeatureContext& context,
                       const double* weights,
                       FeatureWorkspace* workspace,
                       double* per_waypoint,
                       Eigen::Ref<Vector> phi) const;

  FeatureSetOptions options_;
  std::vector<std::string> names_;
  // Offset of each group in Φ, −1 if disabled.
  int smoothness_ = -1, distance_ = -1, posture_ = -1, obstacle_ = -1;
};

/// Number of features per group.
inline constexpr int kNumSmoothnessFeatures = 8, kNumDistanceFeatures = 16,
                     kNumPostureFeatures = 12, kNumFeatures = 37;

/// The 12 DoFs of the resting-posture terms, in feature order.
const std::array<int, kNumPostureFeatures>& posture_dofs();

/// The 4 points of the distance terms, in feature order (pelvis, wrist, elbow, shoulder).
const std::array<Point, 4>& distance_points();

/// CHOMP obstacle potential of a clearance d (m) with clearance ε: 0 if d ≥ ε,
/// (d − ε)²/(2ε) if 0 ≤ d < ε, −d + ε/2 if d < 0.
inline double obstacle_potential(double d, double clearance) {
  if (d >= clearance) return 0.0;
  if (d >= 0.0) {
    const double e = d - clearance;
    return e * e / (2.0 * clearance);
  }
  return -d + 0.5 * clearance;
}

/// Distance feature map of the reference: 5·6^(−d/0.16) for d < 0.8 m, else 0.
double distance_potential(double d);

}  // namespace reachcast
