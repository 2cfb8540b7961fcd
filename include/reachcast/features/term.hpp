#pragma once
/// A feature term: a named group of raw, unweighted features Φ_term(ξ) of a trajectory ξ, with
/// its per-waypoint weighted contribution. A FeatureSet is the ordered sum of terms; every term
/// reads the same shared kinematics of the trajectory, computed once per evaluation.
///
/// To add a term: derive from FeatureTerm in its own header and source, and register it in
/// src/features/registry.cpp (docs/features.md, "Adding a term").

#include <memory>
#include <optional>
#include <span>
#include <string>
#include <vector>

#include "reachcast/core/trajectory.hpp"
#include "reachcast/core/types.hpp"
#include "reachcast/model/kinematics.hpp"
#include "reachcast/scene/partner.hpp"
#include "reachcast/scene/scene.hpp"

namespace reachcast {

/// Everything a feature evaluation needs besides the trajectory. A plain struct: fill it once per
/// plan (or per IOC demonstration) and share it between threads (it is only read).
struct FeatureContext {
  const HumanModel* model = nullptr;  ///< required
  const Scene* scene = nullptr;       ///< static obstacles; nullptr = none
  /// The partner, held static over the trajectory (human_partner_state, Partner::state_at);
  /// empty: no partner (the distance terms are 0, the arm is checked against the scene only).
  std::optional<PartnerState> partner;
  /// A forecast of the partner, one state per waypoint (N entries, waypoint i facing state i);
  /// when set it replaces `partner`. Not owned: the states must outlive the evaluations.
  std::span<const PartnerState> partner_forecast;
  /// kNumDof × H configurations executed before the first waypoint, oldest first. The smoothness
  /// stencils use the last 3; H = 0 pads with copies of the first waypoint; 0 < H < 3 repeats
  /// the oldest column. Circular DoFs must be continuous with the trajectory (caller unwraps).
  Matrix history;
  /// Obstacle (index in scene->obstacles()) holding the goal, for the contact rule; −1 = none.
  int goal_obstacle = -1;
  ContactRule contact;

  bool has_partner() const { return partner.has_value() || !partner_forecast.empty(); }
  /// The partner facing waypoint i. @pre has_partner().
  const PartnerState& partner_at(Index i) const {
    return partner_forecast.empty() ? *partner : partner_forecast[std::size_t(i)];
  }
};

/// What the shared kinematics stage computes for a set's terms.
struct KinematicsNeeds {
  bool joint_centres = false;  ///< joint centres of every waypoint
  bool padding = false;        ///< and of the padding columns (needs joint_centres)

  KinematicsNeeds& operator|=(const KinematicsNeeds& other) {
    joint_centres = joint_centres || other.joint_centres;
    padding = padding || other.padding;
    return *this;
  }
};

/// The kinematics of one trajectory that every term reads: computed once per evaluation by
/// compute_kinematics. Its matrices keep their size between evaluations (they only grow).
struct TrajectoryKinematics {
  /// Columns of padding on each side: half the 7-point jerk stencil.
  static constexpr int kPadding = 3;
  static constexpr int kRows = 3 * kNumPoints;

  Index num_waypoints = 0;
  double dt = 0.0;
  /// kNumDof × (N + 2·kPadding): the trajectory with history configurations before (the last
  /// kPadding of FeatureContext::history, or copies of waypoint 0) and copies of the last
  /// waypoint after; column kPadding + i is waypoint i.
  Matrix configurations;
  /// kRows × (N + 2·kPadding): joint centres of those columns, rows 3k..3k+2 = Point k. Filled
  /// for the waypoints when KinematicsNeeds::joint_centres, for the padding too with `padding`.
  Matrix joint_centres;

  /// Column of waypoint i (−kPadding ≤ i < N + kPadding).
  static Index column(Index i) { return kPadding + i; }
  /// Configuration value of DoF d at waypoint i.
  double q(int d, Index i) const { return configurations(d, column(i)); }
  /// The kNumPoints joint centres of waypoint i, 3 values each (Point k at 3k).
  const double* centres(Index i) const { return joint_centres.data() + column(i) * kRows; }
  Eigen::Map<const Vector3> point(Point p, Index i) const {
    return Eigen::Map<const Vector3>(centres(i) + 3 * int(p));
  }
};

/// Fills `kinematics` for a trajectory and its history (FeatureContext::history): the padded
/// configurations always, the joint centres as `needs` says. `scratch` is forward-kinematics
/// scratch. Allocates only when the trajectory is longer than any before.
void compute_kinematics(const HumanModel& model,
                        const Trajectory& trajectory,
                        const Matrix& history,
                        const KinematicsNeeds& needs,
                        KinematicsData* scratch,
                        TrajectoryKinematics* kinematics);

/// Per-thread scratch of a term (derive from it).
class TermWorkspace {
 public:
  virtual ~TermWorkspace();
};

/// Where a term writes what it computes.
struct TermOutput {
  double* phi = nullptr;  ///< the term's size() raw features (zero on entry)
  /// N per-waypoint costs to add to (a per_waypoint term, with weights); nullptr otherwise.
  double* per_waypoint = nullptr;
  /// A term that checks collisions sets *in_collision when an arm sphere penetrates something,
  /// and raises penetration[i] (N entries, ≥ 0) to the deepest penetration (m) at waypoint i.
  bool* in_collision = nullptr;
  double* penetration = nullptr;
};

/// A group of named feature terms. Immutable and thread-safe: all state of an evaluation lives
/// in the workspace.
class FeatureTerm {
 public:
  /// How the term's weighted cost w·Φ_term is split over the waypoints.
  enum class Split {
    per_waypoint,  ///< the term adds each waypoint's weighted values to TermOutput::per_waypoint
    uniform        ///< trajectory-level: the set adds w·Φ_term / N to every waypoint
  };

  /// @param group e.g. "distance"; the feature names are "<group>/<feature>".
  FeatureTerm(std::string group, const std::vector<std::string>& features, Split split);
  virtual ~FeatureTerm();

  const std::string& group() const { return group_; }
  /// Full names "<group>/<feature>", in Φ order.
  const std::vector<std::string>& names() const { return names_; }
  int size() const { return int(names_.size()); }
  Split split() const { return split_; }

  /// Kinematics the term reads (the set computes their union once per evaluation).
  virtual KinematicsNeeds needs() const = 0;
  /// Whether the term can be nonzero in `context` (e.g. distances need a partner). An inactive
  /// term is not evaluated: its Φ entries are 0 and it adds no cost.
  virtual bool active(const FeatureContext& context) const;
  /// Whether the term checks collisions (TermOutput::in_collision and penetration).
  virtual bool checks_collisions() const;
  /// Scale of feature k in the fixed normalisation (the reference's constants).
  /// @param dof_range per-DoF range (rad or m), e.g. joint-limit max − min.
  /// @throws InputError if a range it needs is not finite and positive.
  virtual double fixed_scale(int k, const Configuration& dof_range) const;
  /// Scratch for trajectories of up to `num_waypoints` waypoints; nullptr if none is needed.
  virtual std::unique_ptr<TermWorkspace> make_workspace(Index num_waypoints) const;

  /// Evaluates the term: its raw features into out.phi and, with `weights` (size() effective
  /// weights; nullptr: unweighted) and a per_waypoint split, adds each waypoint's weighted
  /// values to out.per_waypoint[i], so that they sum to w·Φ_term (up to rounding).
  /// @pre active(context); `kinematics` computed with at least needs().
  virtual void evaluate(const FeatureContext& context,
                        const TrajectoryKinematics& kinematics,
                        const double* weights,
                        TermWorkspace* workspace,
                        const TermOutput& out) const = 0;
  /// Whether the arm penetrates deeper than allowed_depth[i] (N entries, ≥ 0) at some waypoint
  /// i, by the depths evaluate() reports in TermOutput::penetration; may stop at the first such
  /// waypoint. For a test that rejects a trajectory before the terms are evaluated. The default
  /// evaluates the term (out.phi holds size() entries, out.penetration N zeros) and compares.
  /// @pre checks_collisions(), active(context).
  virtual bool exceeds_penetration(const FeatureContext& context,
                                   const TrajectoryKinematics& kinematics,
                                   TermWorkspace* workspace,
                                   const double* allowed_depth,
                                   const TermOutput& out) const;

 private:
  std::string group_;
  std::vector<std::string> names_;
  Split split_;
};

}  // namespace reachcast
