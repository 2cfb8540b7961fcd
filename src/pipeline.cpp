#include "reachcast/pipeline.hpp"

#include <algorithm>
#include <filesystem>
#include <limits>
#include <optional>

#include "reachcast/core/error.hpp"

namespace reachcast {

RecordedReach recorded_reach(const HumanModel& model,
                             const Recording& active,
                             const Recording* partner,
                             const Scene* scene,
                             const JointLimits& limits) {
  check_input(active.num_frames() >= 2, active.path, ": ", active.num_frames(),
              " frame(s), expected at least 2 to predict a reach");
  const Recording wrapped = wrap_into_limits(active, limits);
  RecordedReach reach;
  reach.name = std::filesystem::path(active.path).stem().string();
  reach.start = wrapped.positions.col(0);
  reach.history.resize(kNumDof, 0);
  reach.duration = wrapped.duration();
  reach.recorded = to_motion(wrapped);
  KinematicsData fk;
  forward_kinematics(model, wrapped.positions.col(wrapped.num_frames() - 1), &fk);
  reach.goal = fk.point(Point::palm);
  if (partner) {
    check_input(partner->num_frames() == active.num_frames(), active.path, " and ", partner->path,
                ": ", active.num_frames(), " and ", partner->num_frames(),
                " frames, expected the same time window");
    reach.has_partner = true;
    reach.partner = to_motion(*partner);
  }
  if (scene && !scene->empty()) reach.goal_obstacle = scene->nearest_obstacle(reach.goal);
  return reach;
}

CostSpec cost_from_weights(const FeatureWeights& weights) {
  CostSpec cost;
  cost.method = "ioc";
  cost.features = std::make_shared<const FeatureSet>();
  cost.weights = weights.effective_weights(*cost.features);
  cost.options.control_weight = 0.0;
  // The obstacle term is not learned: keep the weight the file gives it (NaN keeps it).
  cost.options.obstacle_weight = std::numeric_limits<double>::quiet_NaN();
  if (!weights.weights.count("obstacle/penetration")) cost.options.obstacle_weight = 1000.0;
  return cost;
}

CostSpec cost_from_preset(Preset preset) {
  const PresetCost p = preset_cost(preset);
  CostSpec cost;
  cost.method = to_string(preset);
  cost.features = std::make_shared<const FeatureSet>(p.features);
  cost.weights = p.weights.effective_weights(*cost.features);
  cost.options = p.options;
  return cost;
}

bool limits_from_weights(const FeatureWeights& weights, JointLimits* limits) {
  const auto it = weights.info.find("joint_limits");
  if (it == weights.info.end()) return false;
  *limits = JointLimits::from_json(it->second, weights.source + ": joint_limits");
  return true;
}

std::string default_limits_path() {
  return (std::filesystem::path(HumanModel::default_urdf_path()).parent_path() /
          "tro2016_limits.json")
      .string();
}

JointLimits limits_including(const JointLimits& limits, const Configuration& q, double margin) {
  JointLimits out = limits;
  for (int d = 0; d < kNumDof; ++d) {
    if (!out.bounded[d]) continue;
    out.lower[d] = std::min(out.lower[d], q[d] - margin);
    out.upper[d] = std::max(out.upper[d], q[d] + margin);
  }
  return out;
}

ReplanResult predict_reach(const GoalSetStomp& stomp,
                           const RecordedReach& reach,
                           const CostSpec& cost,
                           const JointLimits& training_limits,
                           const Scene* scene,
                           const ReplanOptions& options,
                           std::uint64_t seed) {
  const JointLimits limits = limits_including(training_limits, reach.start, 0.01);
  ReplanProblem problem;
  problem.start = reach.start;
  problem.history = reach.history;
  problem.goal = reach.goal;
  problem.duration = reach.duration;
  problem.limits = &limits;
  problem.seed = seed;
  // Without re-planning the partner stays at its first configuration (the only plan is at t = 0).
  std::optional<RecordedHumanPartner> partner;
  if (reach.has_partner) partner.emplace(stomp.model(), reach.partner);
  problem.partner = partner ? &*partner : nullptr;

  ReplanCost replan_cost;
  replan_cost.features = cost.features.get();
  replan_cost.context.model = &stomp.model();
  replan_cost.context.scene = scene;
  replan_cost.context.goal_obstacle = reach.goal_obstacle;
  replan_cost.weights = cost.weights;
  replan_cost.options = cost.options;
  return predict_motion(stomp, problem, replan_cost, options);
}

}  // namespace reachcast
