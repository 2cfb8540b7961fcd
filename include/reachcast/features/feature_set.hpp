#pragma once
/// The named, unweighted feature terms Φ(ξ) of a trajectory ξ and their weighted sum w·Φ.
///
/// A FeatureSet is the ordered sum of FeatureTerm objects (term.hpp), built from the registry of
/// terms (registered_terms()). By default it holds every registered term, 40 features in this
/// order:
///  - smoothness (smoothness.hpp): 11 terms, configuration space, task space on the wrist, palm;
///  - distance (distance.hpp): 16 partner distances `distance/<a>-<b>`, a (active) major;
///  - posture (posture.hpp): 12 resting-posture terms `posture/<DoF>`;
///  - obstacle (obstacle.hpp): `obstacle/penetration`.
/// All but the three palm terms and the obstacle term are the T-RO 2016 stack (reference §3); each
/// term's header gives its definition.
///
/// Evaluation returns raw Φ. Normalisation lives in the weights: the planner and the learner use
/// effective weights w_k·scale_k (FeatureWeights::effective_weights), so w·Φ_normalised equals
/// effective_w·Φ and evaluation does not depend on any normalisation.

#include <functional>
#include <memory>
#include <string>
#include <string_view>
#include <vector>

#include "reachcast/core/trajectory.hpp"
#include "reachcast/core/types.hpp"
#include "reachcast/features/term.hpp"

namespace reachcast {

/// Which terms a FeatureSet holds, and the options of the terms.
struct FeatureSetOptions {
  /// Groups of the terms to evaluate (see registered_terms()); empty = every registered term.
  /// Φ keeps the registry's order whatever the order here.
  std::vector<std::string> groups;
  /// Clearance ε (m) of the CHOMP obstacle potential: spheres closer than ε to an obstacle cost.
  double obstacle_clearance = 0.04;

  /// Whether the options select the term of `group`.
  bool includes(std::string_view group) const;
  /// @throws InputError if ε is not finite and positive, or a group is unknown or repeated.
  void validate() const;
};

/// Builds a term from the set's options.
using FeatureTermFactory = std::shared_ptr<const FeatureTerm> (*)(const FeatureSetOptions&);
/// The factories of every term reachcast knows, in Φ order (src/features/registry.cpp).
const std::vector<FeatureTermFactory>& registered_terms();

/// Per-thread workspace of FeatureSet::evaluate*. Create it with FeatureSet::make_workspace(N);
/// evaluating a longer trajectory grows it once (allocation), later evaluations of at most that
/// length allocate nothing.
struct FeatureWorkspace {
  TrajectoryKinematics kinematics;  ///< the shared kinematics of the last evaluation
  KinematicsData fk;                ///< forward-kinematics scratch of the kinematics stage
  /// Scratch of each term, and the term it was made for.
  std::vector<std::unique_ptr<TermWorkspace>> terms;
  std::vector<const FeatureTerm*> made_for;
  std::vector<char> active;  ///< which terms the last context activated

  /// Result of the last evaluation: some arm sphere penetrates an obstacle or the partner's body
  /// (clearance below 0, contact rule applied), for the IOC sampler's rejection test.
  bool in_collision = false;
  /// Deepest penetration (m, ≥ 0) at each waypoint of the last evaluation (N entries; 0 where
  /// nothing penetrates, and everywhere when the set checks no collisions).
  std::vector<double> penetration;
};

/// Names of the features of every registered term, in Φ order.
const std::vector<std::string>& all_feature_names();

/// An immutable, ordered set of feature terms. All methods are const and thread-safe; each thread
/// brings its own FeatureWorkspace.
class FeatureSet {
 public:
  /// The registered terms the options select. @throws InputError if the options are invalid.
  explicit FeatureSet(const FeatureSetOptions& options = {});
  /// A set of the given terms in this order (e.g. a term not registered yet).
  /// @throws InputError if there is no term or two features share a name.
  explicit FeatureSet(std::vector<std::shared_ptr<const FeatureTerm>> terms);

  /// The options the set was built from (the defaults for a set of given terms).
  const FeatureSetOptions& options() const { return options_; }
  /// Names of the features, in Φ order.
  const std::vector<std::string>& names() const { return names_; }
  int size() const { return int(names_.size()); }
  /// Index of a feature. @throws InputError for an unknown or absent name, listing valid ones.
  int index(std::string_view name) const;
  /// Index of a feature, −1 if the set has none of that name.
  int find(std::string_view name) const;

  /// The terms, in Φ order, and where each one's features start in Φ.
  const std::vector<std::shared_ptr<const FeatureTerm>>& terms() const { return terms_; }
  int offset(int term) const { return offsets_[std::size_t(term)]; }
  /// Index of the term that holds feature k.
  int term_of(int k) const;
  /// Index of the term of `group`, −1 if the set has none.
  int find_group(std::string_view group) const;
  /// Groups of the terms, in Φ order.
  std::vector<std::string> groups() const;
  /// Whether some term checks collisions (FeatureWorkspace::in_collision can be set).
  bool checks_collisions() const { return checks_collisions_; }

  /// Workspace for trajectories of up to `num_waypoints` waypoints.
  FeatureWorkspace make_workspace(Index num_waypoints) const;

  /// Raw features Φ of a trajectory.
  /// @param phi size() entries.
  /// @pre trajectory has kNumDof rows, at least 1 waypoint, dt > 0; context.model set;
  /// context.partner_forecast empty or of N entries.
  void evaluate(const Trajectory& trajectory,
                const FeatureContext& context,
                FeatureWorkspace* workspace,
                Eigen::Ref<Vector> phi) const;

  /// Raw features Φ, the weighted total w·Φ (returned) and its per-waypoint decomposition c:
  /// each per_waypoint term adds its weighted values on their waypoint (in Φ order: distance,
  /// posture, obstacle), trajectory-level terms are spread uniformly (w_s·Φ_s / N on every
  /// waypoint), so Σ_i c_i = w·Φ.
  /// @param weights size() effective weights (normalisation included).
  /// @param per_waypoint N entries.
  /// @param phi size() entries.
  double evaluate_weighted(const Trajectory& trajectory,
                           const FeatureContext& context,
                           const Vector& weights,
                           FeatureWorkspace* workspace,
                           Eigen::Ref<Vector> per_waypoint,
                           Eigen::Ref<Vector> phi) const;

  /// evaluate(), unless the arm penetrates deeper than allowed_depth[i] at some waypoint i (N
  /// entries, ≥ 0; by the depths evaluate() reports in FeatureWorkspace::penetration): then the
  /// terms are skipped, phi and the collision outputs are unspecified, and false is returned.
  /// The check runs first (FeatureTerm::exceeds_penetration), so a rejection costs little.
  /// Otherwise as evaluate(), exactly. For samplers that discard colliding trajectories.
  bool evaluate_within(const Trajectory& trajectory,
                       const FeatureContext& context,
                       FeatureWorkspace* workspace,
                       Eigen::Ref<Vector> phi,
                       std::span<const double> allowed_depth) const;

 private:
  void index_terms();
  double evaluate_impl(const Trajectory& trajectory,
                       const FeatureContext& context,
                       const double* weights,
                       FeatureWorkspace* workspace,
                       double* per_waypoint,
                       Eigen::Ref<Vector> phi,
                       const double* allowed_depth = nullptr,
                       bool* rejected = nullptr) const;

  FeatureSetOptions options_;
  std::vector<std::shared_ptr<const FeatureTerm>> terms_;
  std::vector<int> offsets_;
  std::vector<std::string> names_;
  bool checks_collisions_ = false;
};

}  // namespace reachcast
