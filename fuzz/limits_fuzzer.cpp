// Fuzzes the joint-limits reader (JointLimits::from_json) and the limits' own operations.
#include <cmath>

#include "fuzz_support.hpp"
#include "reachcast/model/joint_limits.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace reachcast;
  fuzz::run([&] {
    const JointLimits limits = JointLimits::from_json(fuzz::text_of(data, size), "fuzz.json");
    fuzz::require(limits.lower.allFinite() && limits.upper.allFinite(), "a non-finite limit");
    const Configuration q = limits.clamp(Configuration::Zero());
    fuzz::require(limits.contains(q), "a clamped configuration outside the limits");
    fuzz::require(limits.range().allFinite(), "a non-finite range");
    // The text written back reads back to the same limits.
    const JointLimits again = JointLimits::from_json(limits.to_json(), "fuzz.json (written)");
    fuzz::require(again.lower == limits.lower && again.upper == limits.upper, "a round trip");
  });
  return 0;
}
