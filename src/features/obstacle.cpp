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
  const HumanModel& model = *context.model;
  auto& ws = static_cast<ObstacleWorkspace&>(*workspace);
  if (ws.layout_model != &model) {
    ws.layout = arm_sphere_layout(model);
    ws.layout_model = &model;
    ws.clearance.reserve(ws.layout, 64);
  }
  const Index n = kinematics.num_waypoints;
  const double dt = kinematics.dt;
  const double eps = clearance_;
  double* per_waypoint = weights ? out.per_waypoint : nullptr;
  const double weight = per_waypoint ? weights[0] : 0.0;

  // Colliders: the scene's, then the partner's (replaced per waypoint with a forecast).
  ws.colliders.clear();
  if (has_obstacles(context)) ws.colliders.add(*context.scene);
  const int num_scene = ws.colliders.size();
  const bool forecast = !context.partner_forecast.empty();
  if (!forecast && context.partner) ws.colliders.add(*context.partner);

  const double last_time = double(n - 1) * dt;
  const double window =
      context.contact.window * (1.0 + 1e-12) + 1e-12;  // waypoints exactly at the edge count
  const bool contact_rule = context.contact.enabled && context.goal_obstacle >= 0;
  double sum = 0.0;
  for (Index i = 0; i < n; ++i) {
    if (forecast) {
      ws.colliders.truncate(num_scene);
      ws.colliders.add(context.partner_forecast[std::size_t(i)]);
    }
    const bool in_window = contact_rule && last_time - double(i) * dt <= window;
    const double smallest =
        arm_clearance(model, ws.layout, kinematics.centres(i), ws.colliders,
                      in_window ? context.goal_obstacle : -1, eps, &ws.clearance);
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

}  // namespace reachcast
