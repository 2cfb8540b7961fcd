#include "reachcast/features/obstacle.hpp"

#include <algorithm>

#include "reachcast/scene/clearance.hpp"

namespace reachcast {
namespace {

struct ObstacleWorkspace : TermWorkspace {
  ArmSphereLayout layout;
  const HumanModel* layout_model = nullptr;  // model `layout` was computed for
  ColliderSet colliders;
  ClearanceWorkspace clearance;
};

bool has_obstacles(const FeatureContext& context) {
  return context.scene != nullptr && !context.scene->empty();
}

// The arm's clearance at each waypoint of one trajectory: the scene's colliders, then the
// partner's (replaced per waypoint with a forecast).
class WaypointClearance {
 public:
  WaypointClearance(const FeatureContext& context,
                    const TrajectoryKinematics& kinematics,
                    ObstacleWorkspace* ws)
      : context_(context), kinematics_(kinematics), ws_(*ws) {
    const HumanModel& model = *context.model;
    if (ws_.layout_model != &model) {
      ws_.layout = arm_sphere_layout(model);
      ws_.layout_model = &model;
      ws_.clearance.reserve(ws_.layout, 64);
    }
    ws_.colliders.clear();
    if (has_obstacles(context)) ws_.colliders.add(*context.scene);
    num_scene_ = ws_.colliders.size();
    forecast_ = !context.partner_forecast.empty();
    if (!forecast_ && context.partner) ws_.colliders.add(*context.partner);
    last_time_ = double(kinematics.num_waypoints - 1) * kinematics.dt;
    window_ = context.contact.window * (1.0 + 1e-12) + 1e-12;  // waypoints at the edge count
    contact_rule_ = context.contact.enabled && context.goal_obstacle >= 0;
  }

  /// The smallest clearance at waypoint i, those below `threshold` listed in ws.clearance.
  double operator()(Index i, double threshold) {
    if (forecast_) {
      ws_.colliders.truncate(num_scene_);
      ws_.colliders.add(context_.partner_forecast[std::size_t(i)]);
    }
    const bool in_window = contact_rule_ && last_time_ - double(i) * kinematics_.dt <= window_;
    return arm_clearance(*context_.model, ws_.layout, kinematics_.centres(i), ws_.colliders,
                         in_window ? context_.goal_obstacle : -1, threshold, &ws_.clearance);
  }

 private:
  const FeatureContext& context_;
  const TrajectoryKinematics& kinematics_;
  ObstacleWorkspace& ws_;
  int num_scene_ = 0;
  bool forecast_ = false, contact_rule_ = false;
  double last_time_ = 0.0, window_ = 0.0;
};

}  // namespace

ObstacleTerm::ObstacleTerm(const FeatureSetOptions& options)
    : FeatureTerm("obstacle", {"penetration"}, Split::per_waypoint),
      clearance_(options.obstacle_clearance) {}

bool ObstacleTerm::active(const FeatureContext& context) const {
  return has_obstacles(context) || context.has_partner();
}

std::unique_ptr<TermWorkspace> ObstacleTerm::make_workspace(Index) const {
  auto ws = std::make_unique<ObstacleWorkspace>();
  ws->colliders.reserve(64);
  ws->clearance.near.reserve(64);
  ws->clearance.active.reserve(64);
  ws->clearance.active_distance.reserve(64);
  return ws;
}

void ObstacleTerm::evaluate(const FeatureContext& context,
                            const TrajectoryKinematics& kinematics,
                            const double* weights,
                            TermWorkspace* workspace,
                            const TermOutput& out) const {
  auto& ws = static_cast<ObstacleWorkspace&>(*workspace);
  WaypointClearance clearance_at(context, kinematics, &ws);
  const Index n = kinematics.num_waypoints;
  const double dt = kinematics.dt;
  const double eps = clearance_;
  double* per_waypoint = weights ? out.per_waypoint : nullptr;
  const double weight = per_waypoint ? weights[0] : 0.0;
  double sum = 0.0;
  for (Index i = 0; i < n; ++i) {
    const double smallest = clearance_at(i, eps);
    double waypoint_sum = 0.0;
    const double* clearance = ws.clearance.clearance.data();
    for (int k = 0; k < ws.clearance.num_listed; ++k) {
      waypoint_sum += obstacle_potential(clearance[k], eps);
    }
    if (smallest < 0.0) {
      *out.in_collision = true;
      out.penetration[i] = std::max(out.penetration[i], -smallest);
    }
    const double value = waypoint_sum * dt;
    sum += value;
    if (per_waypoint) per_waypoint[i] += weight * value;
  }
  out.phi[0] = sum;
}

bool ObstacleTerm::exceeds_penetration(const FeatureContext& context,
                                       const TrajectoryKinematics& kinematics,
                                       TermWorkspace* workspace,
                                       const double* allowed_depth,
                                       const TermOutput&) const {
  auto& ws = static_cast<ObstacleWorkspace&>(*workspace);
  WaypointClearance clearance_at(context, kinematics, &ws);
  // Clearances listed below 0 instead of ε: a penetrating sphere's clearance is exact below any
  // threshold ≥ 0, so the depth is evaluate()'s. From the last waypoint, where the hand meets the
  // boxes, so that a rejection comes early.
  for (Index i = kinematics.num_waypoints - 1; i >= 0; --i) {
    if (-clearance_at(i, 0.0) > allowed_depth[i]) return true;
  }
  return false;
}

}  // namespace reachcast
