#pragma once
/// The paper's hand-tuned cost functions, with the original's values (reference §2, §4.6).
///
/// - `aggressive`: squared accelerations at weight 0.01 (STOMP's control cost: raw second
///   differences of the 23 DoFs, no 1/dt²) plus the obstacle term at weight 1000 (the CHOMP
///   potential with clearance ε = 0.04 m on the arm spheres against the table and the partner).
/// - `conservative`: the same plus the 16 partner distances f(d) = 5·6^(−d/0.16) for d < 0.8 m
///   (`distance/*`, integrated over time), each at weight 10.
///
/// These weights act on raw features (normalisation mode none). Learned weights act on features
/// normalised by their range over the IOC samples: a learned weight w_k corresponds to the raw
/// weight w_k·scale_k = w_k / range_k (FeatureWeights::effective_weights), so a preset weight of
/// 10 on a distance term equals a normalised weight of 10·range_k. With the sample ranges of the
/// T-RO training data (distance terms typically vary by 1e-3–1e-1 between samples) the
/// conservative preset's distance weights are small on the normalised scale, while the obstacle
/// weight 1000 is shared by every method (it is not learned).

#include <memory>
#include <string>

#include "reachcast/core/enum_names.hpp"
#include "reachcast/features/feature_set.hpp"
#include "reachcast/features/weights.hpp"
#include "reachcast/planning/feature_cost.hpp"

namespace reachcast {

enum class Preset { aggressive, conservative };
template <>
struct EnumNames<Preset> {
  static constexpr std::array<std::pair<Preset, std::string_view>, 2> values{
      {{Preset::aggressive, "aggressive"}, {Preset::conservative, "conservative"}}};
};
/// "aggressive" or "conservative". @throws InputError otherwise, naming the valid ones.
Preset parse_preset(const std::string& name);

/// A cost function: which features, their weights (on raw features) and the cost options.
struct PresetCost {
  FeatureSetOptions features;
  FeatureWeights weights;
  FeatureCostOptions options;
};

PresetCost preset_cost(Preset preset);
/// The preset as the planner's cost factory.
std::shared_ptr<const FeatureCostFactory> preset_costs(Preset preset);

}  // namespace reachcast
