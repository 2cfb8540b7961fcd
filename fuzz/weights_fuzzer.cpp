// Fuzzes the weights reader (parse_weights), the weights of the default feature set, and the
// joint limits a weights file may carry.
#include "fuzz_support.hpp"
#include "reachcast/features/feature_set.hpp"
#include "reachcast/features/weights.hpp"
#include "reachcast/model/joint_limits.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace reachcast;
  static const FeatureSet set;
  fuzz::run([&] {
    const FeatureWeights w = parse_weights(fuzz::text_of(data, size), "fuzz.json");
    for (const auto& [name, value] : w.weights) fuzz::require(std::isfinite(value), "a weight");
    const Vector effective = w.effective_weights(set);
    fuzz::require(effective.size() == set.size(), "effective weights of the wrong size");
    const auto limits = w.info.find("joint_limits");
    if (limits != w.info.end()) JointLimits::from_json(limits->second, "fuzz.json: joint_limits");
  });
  return 0;
}
