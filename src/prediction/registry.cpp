#include "reachcast/prediction/registry.hpp"

#include "reachcast/baselines/gmm_gmr.hpp"
#include "reachcast/baselines/min_jerk.hpp"
#include "reachcast/baselines/nearest_neighbour.hpp"
#include "reachcast/core/error.hpp"

namespace reachcast {

PredictorEntry ioc_entry() {
  PredictorEntry e;
  e.name = "ioc";
  e.help = "Goal Set STOMP on the learned feature weights (Goalset-PIIRL)";
  e.learns = true;
  e.can_replan = true;
  e.make = [](const std::string& method, bool replan, const PredictorContext& context,
              std::string* why) -> std::unique_ptr<Predictor> {
    const auto& weights = replan ? context.weights_replan : context.weights_single;
    if (!weights) {
      *why = std::string("no learned weights for ") + (replan ? "re-planning" : "single plans");
      return nullptr;
    }
    return make_stomp_predictor(method, context, feature_costs(*weights), replan);
  };
  return e;
}

PredictorEntry preset_entry(Preset preset) {
  PredictorEntry e;
  e.name = to_string(preset);
  e.help = preset == Preset::aggressive
               ? "Goal Set STOMP on squared accelerations and obstacles (hand-tuned)"
               : "Goal Set STOMP on squared accelerations, obstacles and partner distances";
  e.can_replan = true;
  e.make = [preset](const std::string& method, bool replan, const PredictorContext& context,
                    std::string*) {
    return make_stomp_predictor(method, context, preset_costs(preset), replan);
  };
  return e;
}

const PredictorRegistry& predictors() {
  static const PredictorRegistry registry = [] {
    PredictorRegistry r;
    r.add(ioc_entry());
    r.add(preset_entry(Preset::aggressive));
    r.add(preset_entry(Preset::conservative));
    r.add(min_jerk_entry());
    r.add(nearest_neighbour_entry());
    r.add(gmm_gmr_entry(false));
    r.add(gmm_gmr_entry(true));
    return r;
  }();
  return registry;
}

std::vector<std::string> default_methods() {
  return {"ioc",
          "aggressive",
          "conservative",
          "min-jerk",
          "nearest-neighbour",
          "gmm-gmr-5",
          "gmm-gmr-10",
          "gmm-gmr-30",
          "gmm-gmr-joint-5",
          "gmm-gmr-joint-10",
          "gmm-gmr-joint-30"};
}

}  // namespace reachcast
