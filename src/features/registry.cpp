// The registry of feature terms: one line per term, in Φ order.
#include "reachcast/features/distance.hpp"
#include "reachcast/features/feature_set.hpp"
#include "reachcast/features/obstacle.hpp"
#include "reachcast/features/posture.hpp"
#include "reachcast/features/smoothness.hpp"

namespace reachcast {
namespace {

template <class Term>
std::shared_ptr<const FeatureTerm> make(const FeatureSetOptions& options) {
  return std::make_shared<const Term>(options);
}

}  // namespace

const std::vector<FeatureTermFactory>& registered_terms() {
  static const std::vector<FeatureTermFactory> factories = {
      make<SmoothnessTerm>,
      make<DistanceTerm>,
      make<PostureTerm>,
      make<ObstacleTerm>,
  };
  return factories;
}

}  // namespace reachcast
