#pragma once
/// The planner's cost from the feature terms: c(ξ) = w·Φ(ξ) (effective weights, normalisation
/// included) with the obstacle weight set by hand (the original's 1000, reference §2), plus an
/// optional squared-acceleration control cost for weight sets without smoothness terms.

#include <memory>
#include <vector>

#include "reachcast/features/feature_set.hpp"
#include "reachcast/planning/cost.hpp"

namespace reachcast {

struct FeatureCostOptions {
  /// Effective weight of `obstacle/penetration` if the set has it; NaN keeps the given weight.
  double obstacle_weight = 1000.0;
  /// Weight of Σ_d (ξ_{i+1} − 2ξ_i + ξ_{i−1})² (raw second differences) on every interior
  /// waypoint; the original's baselines use 0.01 (STOMP's acceleration control cost).
  double control_weight = 0.0;
};

/// TrajectoryCost over a FeatureSet. Holds references to the set and the context's pointees
/// (model, scene): they must outlive the cost.
class FeatureCost : public TrajectoryCost {
 public:
  /// @param weights features.size() effective weights.
  /// @param forecast the partner at each waypoint of the trajectories this cost will evaluate
  ///   (empty: the context's partner, held); it replaces the context's partner, and its first
  ///   state is the partner in_collision checks against.
  /// @throws std::invalid_argument for a wrong weight count or a context without model.
  FeatureCost(const FeatureSet& features,
              FeatureContext context,
              Vector weights,
              FeatureCostOptions options = {},
              std::vector<PartnerState> forecast = {});
  // The context's forecast points into this object.
  FeatureCost(const FeatureCost&) = delete;
  FeatureCost& operator=(const FeatureCost&) = delete;

  const FeatureContext& context() const { return context_; }
  const Vector& weights() const { return weights_; }

  std::unique_ptr<CostWorkspace> make_workspace(int num_waypoints) const override;
  double evaluate(const Trajectory& trajectory,
                  CostWorkspace* workspace,
                  Eigen::Ref<Vector> per_waypoint) const override;
  /// Arm spheres penetrating an obstacle or the partner at q (needs a term that checks
  /// collisions, such as the obstacle term).
  bool in_collision(const Configuration& q, CostWorkspace* workspace) const override;

 private:
  const FeatureSet* features_;
  std::vector<PartnerState> forecast_;
  FeatureContext context_;
  FeatureContext probe_context_;  // in_collision's: the partner at the plan's start, held
  Vector weights_;
  FeatureCostOptions options_;
};

/// The feature cost of each plan: the partner forecast at every waypoint from its known future
/// (Partner::future_known, e.g. a robot following its own trajectory); a partner whose future is
/// not known (a recorded human) extrapolated at its velocity over the last
/// PlanContext::velocity_window for up to PlanContext::partner_velocity_horizon, or held at the
/// plan's start (horizon 0, or a plan at time 0 with no past); the plan's history and goal
/// obstacle, the default contact rule.
class FeatureCostFactory : public CostFactory {
 public:
  /// @param weights features->size() effective weights.
  FeatureCostFactory(std::shared_ptr<const FeatureSet> features,
                     Vector weights,
                     FeatureCostOptions options = {});

  const FeatureSet& features() const { return *features_; }
  const Vector& weights() const { return weights_; }
  const FeatureCostOptions& options() const { return options_; }

  /// The FeatureContext of a plan, the partner held at the plan's start (make() adds the forecast).
  FeatureContext feature_context(const PlanContext& plan) const;
  std::unique_ptr<TrajectoryCost> make(const PlanContext& plan) const override;

 private:
  std::shared_ptr<const FeatureSet> features_;
  Vector weights_;
  FeatureCostOptions options_;
};

}  // namespace reachcast
