#pragma once
// Joint centres of many configurations at once, for the feature kinematics and the batched
// forward kinematics: the results of forward_kinematics' `points`, equal to them value for value.

#include "../../core/detail/simd.hpp"
#include "reachcast/core/types.hpp"
#include "reachcast/model/human_model.hpp"

namespace reachcast::detail {

/// Joint centres of the n configurations at q + i·q_stride (kNumDof values each) into
/// points + i·points_stride (3·kNumPoints values each, Point k at 3k). Computes no frames and
/// allocates nothing; the configurations are processed in blocks, structure of arrays, by the
/// kernel variant `kernel` (simd.hpp; one this CPU does not run throws std::invalid_argument).
void joint_centres_batch(const HumanModel& model,
                         const double* q,
                         Index q_stride,
                         Index n,
                         double* points,
                         Index points_stride,
                         SimdKernel kernel = SimdKernel::best);

}  // namespace reachcast::detail
