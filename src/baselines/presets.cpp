#include "reachcast/baselines/presets.hpp"

#include "reachcast/core/error.hpp"

namespace reachcast {

std::string to_string(Preset preset) {
  return preset == Preset::aggressive ? "aggressive" : "conservative";
}

Preset parse_preset(const std::string& name) {
  if (name == "aggressive") return Preset::aggressive;
  if (name == "conservative") return Preset::conservative;
  throw InputError("unknown preset '" + name + "' (valid: aggressive, conservative)");
}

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

}  // namespace reachcast
