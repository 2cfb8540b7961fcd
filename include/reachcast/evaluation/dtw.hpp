#pragma once
/// Dynamic time warping (DTW) as in the paper's validation scores: the classic recursion with an
/// unnormalised total.

#include <algorithm>
#include <limits>
#include <utility>
#include <vector>

#include "reachcast/core/types.hpp"
#include "reachcast/evaluation/motion_samples.hpp"

namespace reachcast {

/// DTW total of two sequences of lengths n and m under a cost `cost(i, j)` (0-based frames):
///   D(0,0) = 0,  D(i,0) = D(0,j) = ∞ (i, j ≥ 1),
///   D(i,j) = cost(i−1, j−1) + min(D(i−1,j), D(i,j−1), D(i−1,j−1)),
/// returning D(n,m), not normalised by the path length. O(n·m) time, two rows of O(m) memory.
/// Requires n, m ≥ 1 (checked by the callers below).
template <typename Cost>
double dtw_total(Index n, Index m, Cost&& cost) {
  constexpr double kInf = std::numeric_limits<double>::infinity();
  std::vector<double> previous(size_t(m) + 1, kInf), current(size_t(m) + 1, kInf);
  previous[0] = 0.0;
  for (Index i = 0; i < n; ++i) {
    current[0] = kInf;
    for (Index j = 0; j < m; ++j) {
      const double best =
          std::min({previous[size_t(j) + 1], current[size_t(j)], previous[size_t(j)]});
      current[size_t(j) + 1] = cost(i, j) + best;
    }
    std::swap(previous, current);
  }
  return previous[size_t(m)];
}

/// DTW of two motions under one of the paper's metrics (see MotionMetric), on their frames as
/// given (times are not used).
/// @throws InputError if a motion has no frame, wrong row counts or non-finite values.
double dtw(const MotionSamples& a, const MotionSamples& b, MotionMetric metric);

/// DTW with the joint-centre metric: Σ over torso, shoulder, elbow, wrist, palm of ‖p₁ − p₂‖.
inline double dtw_joint_centres(const MotionSamples& a, const MotionSamples& b) {
  return dtw(a, b, MotionMetric::joint_centres);
}

/// DTW with the task-space metric: ‖Δp_palm‖ + 0.1·acos(min(1, |⟨q₁, q₂⟩|)).
inline double dtw_task_space(const MotionSamples& a, const MotionSamples& b) {
  return dtw(a, b, MotionMetric::task_space);
}

/// DTW of two sequences of points (one column per sample, same row count) with the Euclidean
/// distance between columns as the cost.
/// @throws InputError for an empty sequence, different row counts or non-finite values.
double dtw_euclidean(const Matrix& a, const Matrix& b);

}  // namespace reachcast
