#include "reachcast/planning/predictor_registry.hpp"

#include <limits>

#include "reachcast/core/error.hpp"
#include "reachcast/planning/stomp_predictor.hpp"

namespace reachcast {

void PredictorRegistry::add(PredictorEntry entry) {
  check_argument(entry.make != nullptr, "PredictorRegistry::add: entry '", entry.name,
                 "' has no factory");
  for (const auto& e : entries_) {
    check_argument(e.name != entry.name, "PredictorRegistry::add: '", entry.name,
                   "' is registered twice");
  }
  if (!entry.matches) {
    entry.matches = [name = entry.name](const std::string& method) { return method == name; };
  }
  entries_.push_back(std::move(entry));
}

const PredictorEntry& PredictorRegistry::find(const std::string& method) const {
  for (const auto& e : entries_) {
    if (e.matches(method)) return e;
  }
  throw OptionError(
      detail::concat("unknown method '", excerpt(method), "', expected one of ", names()));
}

std::string PredictorRegistry::names() const {
  std::string out;
  for (const auto& e : entries_) out += (out.empty() ? "" : ", ") + e.name;
  return out;
}

std::shared_ptr<const FeatureCostFactory> feature_costs(const FeatureWeights& weights) {
  auto features = std::make_shared<const FeatureSet>();
  FeatureCostOptions options;
  options.control_weight = 0.0;
  // The obstacle term is not learned: keep the weight the file gives it (NaN keeps it).
  options.obstacle_weight = std::numeric_limits<double>::quiet_NaN();
  if (!weights.weights.count("obstacle/penetration")) options.obstacle_weight = 1000.0;
  Vector effective = weights.effective_weights(*features);
  return std::make_shared<const FeatureCostFactory>(std::move(features), std::move(effective),
                                                    options);
}

std::unique_ptr<Predictor> make_stomp_predictor(const std::string& name,
                                                const PredictorContext& context,
                                                std::shared_ptr<const CostFactory> costs,
                                                bool replan) {
  check_argument(context.model != nullptr, "make_stomp_predictor: the context has no model");
  return std::make_unique<StompPredictor>(name, *context.model, std::move(costs), context.stomp,
                                          context.replan, replan);
}

}  // namespace reachcast
