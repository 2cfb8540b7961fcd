#include "reachcast/planning/feature_cost.hpp"

#include <algorithm>
#include <cmath>

#include "reachcast/core/assert.hpp"
#include "reachcast/core/error.hpp"

namespace reachcast {
namespace {

struct FeatureCostWorkspace : CostWorkspace {
  FeatureWorkspace features;
  Vector phi;
  Trajectory probe;  // the start held for in_collision
};

// The workspace of this cost, which only its own make_workspace() makes.
FeatureCostWorkspace* feature_workspace(CostWorkspace* workspace) {
  REACHCAST_ASSERT(dynamic_cast<FeatureCostWorkspace*>(workspace) != nullptr,
                   "FeatureCost given a workspace another cost made");
  return static_cast<FeatureCostWorkspace*>(workspace);
}

}  // namespace

FeatureCost::FeatureCost(const FeatureSet& features,
                         FeatureContext context,
                         Vector weights,
                         FeatureCostOptions options,
                         std::vector<PartnerState> forecast)
    : features_(&features),
      forecast_(std::move(forecast)),
      context_(std::move(context)),
      weights_(std::move(weights)),
      options_(options) {
  if (!forecast_.empty()) {
    context_.partner.reset();
    context_.partner_forecast = forecast_;
  }
  probe_context_ = context_;
  probe_context_.partner_forecast = {};
  if (!forecast_.empty()) probe_context_.partner = forecast_.front();
  check_argument(context_.model != nullptr, "FeatureCost: FeatureContext::model is not set");
  check_argument(weights_.size() == features.size(), "FeatureCost: ", weights_.size(),
                 " weights for ", features.size(), " features");
  check_argument(std::isfinite(options_.control_weight) && options_.control_weight >= 0,
                 "FeatureCostOptions::control_weight = ", options_.control_weight,
                 ". Violated constraint: control_weight >= 0");
  const int obstacle = features.find("obstacle/penetration");
  if (obstacle >= 0 && !std::isnan(options_.obstacle_weight)) {
    weights_[obstacle] = options_.obstacle_weight;
  }
}

std::unique_ptr<CostWorkspace> FeatureCost::make_workspace(int num_waypoints) const {
  auto ws = std::make_unique<FeatureCostWorkspace>();
  ws->features = features_->make_workspace(num_waypoints);
  ws->phi.resize(features_->size());
  ws->probe.positions.resize(kNumDof, 2);
  return ws;
}

double FeatureCost::evaluate(const Trajectory& trajectory,
                             CostWorkspace* workspace,
                             Eigen::Ref<Vector> per_waypoint) const {
  auto* ws = feature_workspace(workspace);
  double total = features_->evaluate_weighted(trajectory, context_, weights_, &ws->features,
                                              per_waypoint, ws->phi);
  if (options_.control_weight > 0) {
    const Matrix& x = trajectory.positions;
    for (Index i = 1; i + 1 < x.cols(); ++i) {
      const double c =
          options_.control_weight * (x.col(i + 1) - 2 * x.col(i) + x.col(i - 1)).squaredNorm();
      per_waypoint[i] += c;
      total += c;
    }
  }
  return total;
}

bool FeatureCost::in_collision(const Configuration& q, CostWorkspace* workspace) const {
  if (!features_->checks_collisions()) return false;
  auto* ws = feature_workspace(workspace);
  // Two copies of q one (long) step apart: the first lies outside the contact window, so the
  // obstacle holding the goal is checked too.
  ws->probe.positions.col(0) = q;
  ws->probe.positions.col(1) = q;
  ws->probe.dt = 1e3;
  Vector per_waypoint(2);
  features_->evaluate_weighted(ws->probe, probe_context_, weights_, &ws->features, per_waypoint,
                               ws->phi);
  return ws->features.in_collision;
}

FeatureCostFactory::FeatureCostFactory(std::shared_ptr<const FeatureSet> features,
                                       Vector weights,
                                       FeatureCostOptions options)
    : features_(std::move(features)), weights_(std::move(weights)), options_(options) {
  check_argument(features_ != nullptr, "FeatureCostFactory: no feature set");
  check_argument(weights_.size() == features_->size(), "FeatureCostFactory: ", weights_.size(),
                 " weights for ", features_->size(), " features");
}

FeatureContext FeatureCostFactory::feature_context(const PlanContext& plan) const {
  FeatureContext context;
  context.model = plan.model;
  context.scene = plan.scene;
  context.goal_obstacle = plan.goal_obstacle;
  context.history = plan.history;
  if (plan.partner) context.partner = plan.partner->state_at(plan.time);
  return context;
}

std::unique_ptr<TrajectoryCost> FeatureCostFactory::make(const PlanContext& plan) const {
  std::vector<PartnerState> forecast;
  const int n = plan.num_waypoints;
  if (plan.partner && n > 1 && plan.partner->future_known()) {
    forecast.reserve(std::size_t(n));
    for (int i = 0; i < n; ++i) {
      forecast.push_back(plan.partner->state_at(plan.time + plan.duration * i / double(n - 1)));
    }
  } else if (plan.partner && n > 1 && plan.partner_velocity_horizon > 0 && plan.time > 0) {
    // Constant velocity from what has been seen: the states at `time` and one window before.
    const double window = std::min(plan.velocity_window, plan.time);
    const PartnerState now = plan.partner->state_at(plan.time);
    const PartnerState before = plan.partner->state_at(plan.time - window);
    forecast.reserve(std::size_t(n));
    for (int i = 0; i < n; ++i) {
      const double ahead =
          std::min(plan.partner_velocity_horizon, plan.duration * i / double(n - 1));
      forecast.push_back(extrapolate(before, now, ahead / window));
    }
  }
  return std::make_unique<FeatureCost>(*features_, feature_context(plan), weights_, options_,
                                       std::move(forecast));
}

}  // namespace reachcast
