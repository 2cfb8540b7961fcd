#pragma once
// arm_clearance with a chosen kernel variant, for the tests that run each one.

#include "../../core/detail/simd.hpp"
#include "reachcast/scene/clearance.hpp"

namespace reachcast::detail {

/// arm_clearance computed by the variant `kernel` (one this CPU does not run throws
/// std::invalid_argument).
double arm_clearance_with(SimdKernel kernel,
                          const ArmSphereLayout& layout,
                          const double* joint_centres,
                          const ColliderSet& colliders,
                          int hand_skip,
                          double threshold,
                          ClearanceWorkspace* workspace);

}  // namespace reachcast::detail
