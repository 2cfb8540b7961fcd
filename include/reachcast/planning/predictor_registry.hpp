#pragma once
/// How prediction methods are registered: a method is an entry (its name, what it needs and a
/// factory of its Predictor) that a module declares next to its implementation; the list of all
/// entries is prediction/registry.hpp. These types sit in `planning`, beside the Predictor
/// interface, so that the baselines declare their entries without depending on the prediction
/// module.

#include <any>
#include <functional>
#include <map>
#include <memory>
#include <mutex>
#include <string>
#include <vector>

#include "reachcast/features/weights.hpp"
#include "reachcast/model/human_model.hpp"
#include "reachcast/model/joint_limits.hpp"
#include "reachcast/planning/feature_cost.hpp"
#include "reachcast/planning/predictor.hpp"
#include "reachcast/planning/replanner.hpp"
#include "reachcast/planning/stomp.hpp"
#include "reachcast/scene/scene.hpp"

namespace reachcast {

struct LoadedPair;

/// What a method's factory may use. The caller fills what its methods need: training pairs for
/// the data-driven baselines, learned weights for the learned methods (PredictorEntry::learns).
struct PredictorContext {
  const HumanModel* model = nullptr;                  ///< required
  const std::vector<LoadedPair>* training = nullptr;  ///< training pairs; nullptr = none
  const Scene* scene = nullptr;                       ///< nullptr = no scene
  StompOptions stomp;                                 ///< the planner of the STOMP methods
  ReplanOptions replan;                               ///< their re-planner (`replan` set per row)
  /// Learned weights for single plans (whole demonstrations) and for re-planning (demonstrations
  /// cut every step). The learned methods refuse to be made without them.
  std::shared_ptr<const FeatureWeights> weights_single, weights_replan;
  int threads = 0;  ///< threads of fitting (GMM-GMR); results do not depend on it

  /// A value shared by the predictors made from this context (e.g. one fitted model for several
  /// methods of a family): made by `make` on first use under `key`, then reused. Thread-safe.
  template <class T>
  std::shared_ptr<const T> shared(const std::string& key,
                                  const std::function<std::shared_ptr<const T>()>& make) const {
    std::lock_guard<std::mutex> lock(cache_->mutex);
    auto it = cache_->values.find(key);
    if (it == cache_->values.end()) {
      it = cache_->values.emplace(key, std::any(make())).first;
    }
    return std::any_cast<std::shared_ptr<const T>>(it->second);
  }

 private:
  struct Cache {
    std::mutex mutex;
    std::map<std::string, std::any> values;
  };
  std::shared_ptr<Cache> cache_ = std::make_shared<Cache>();
};

/// One method, or a family of methods with a parameter in the name (gmm-gmr-P).
struct PredictorEntry {
  std::string name;         ///< the name, or the pattern of the family, e.g. "gmm-gmr-P"
  std::string help;         ///< one line for the command line's help and the report
  bool learns = false;      ///< needs PredictorContext::weights_*
  bool can_replan = false;  ///< offers re-planning rows
  /// True if `method` names this entry (default: equal to `name`).
  std::function<bool(const std::string& method)> matches;
  /// The predictor of `method` (single plan or re-planning), or nullptr when it cannot run in this
  /// context, with the reason in `*why` (e.g. no scene for the goal classes).
  /// @throws InputError for invalid parameters or data.
  std::function<std::unique_ptr<Predictor>(
      const std::string& method, bool replan, const PredictorContext& context, std::string* why)>
      make;
};

/// Methods by name.
class PredictorRegistry {
 public:
  /// Adds an entry. @throws std::invalid_argument for a name that is already registered.
  void add(PredictorEntry entry);
  /// The entry of `method`. @throws OptionError naming the method and listing the valid names.
  const PredictorEntry& find(const std::string& method) const;
  const std::vector<PredictorEntry>& entries() const { return entries_; }
  /// "ioc, aggressive, ..." for help texts and messages.
  std::string names() const;

 private:
  std::vector<PredictorEntry> entries_;
};

/// The feature cost of a weights file: all feature groups, effective weights, the obstacle term's
/// weight as the file gives it (1000 when it has none).
std::shared_ptr<const FeatureCostFactory> feature_costs(const FeatureWeights& weights);

/// A Goal Set STOMP predictor on `costs` with the context's planner options.
std::unique_ptr<Predictor> make_stomp_predictor(const std::string& name,
                                                const PredictorContext& context,
                                                std::shared_ptr<const CostFactory> costs,
                                                bool replan);

}  // namespace reachcast
