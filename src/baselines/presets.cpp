#include "reachcast/baselines/presets.hpp"

#include "reachcast/core/error.hpp"

namespace reachcast {

Preset parse_preset(const std::string& name) { return parse_enum<Preset>(name, "preset"); }

PresetCost preset_cost(Preset preset) {
  PresetCost cost;
  cost.features.groups = {"obstacle"};
  if (preset == Preset::conservative) cost.features.groups.push_back("distance");
  cost.features.obstacle_clearance = 0.04;
  cost.options.control_weight = 0.01;
  cost.options.obstacle_weight = 1000.0;
  cost.weights.normalization.mode = FeatureNormalization::Mode::none;
  cost.weights.weights["obstacle/penetration"] = 1000.0;
  if (preset == Preset::conservative) {
    const FeatureSet set(cost.features);
    for (const auto& name : set.terms()[std::size_t(set.find_group("distance"))]->names()) {
      cost.weights.weights[name] = 10.0;
    }
  }
  cost.weights.info["preset"] = "\"" + to_string(preset) + "\"";
  return cost;
}

std::shared_ptr<const FeatureCostFactory> preset_costs(Preset preset) {
  const PresetCost p = preset_cost(preset);
  auto features = std::make_shared<const FeatureSet>(p.features);
  Vector weights = p.weights.effective_weights(*features);
  return std::make_shared<const FeatureCostFactory>(std::move(features), std::move(weights),
                                                    p.options);
}

}  // namespace reachcast
