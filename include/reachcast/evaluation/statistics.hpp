#pragma once
/// Summary statistics of a set of scores (over test motions × runs, as in the paper's tables).

#include <vector>

namespace reachcast {

/// Mean, standard deviation, extremes and count of a set of values.
struct Summary {
  double mean = 0.0;
  /// Sample standard deviation √(Σ(x − mean)² / (n − 1)) (the estimate of the spread of the
  /// scores of the population of motions and runs); 0 when n = 1.
  double stddev = 0.0;
  double min = 0.0;
  double max = 0.0;
  int count = 0;
};

/// Summary of `values`. Two-pass (mean first), so large offsets do not cancel.
/// @throws InputError for an empty set or a non-finite value (naming its index).
Summary summarize(const std::vector<double>& values);

}  // namespace reachcast
