#include "reachcast/evaluation/statistics.hpp"

#include <algorithm>
#include <cmath>

#include "reachcast/core/error.hpp"

namespace reachcast {

Summary summarize(const std::vector<double>& values) {
  check_input(!values.empty(), "summarize: no value, expected at least 1");
  Summary s;
  s.count = int(values.size());
  s.min = s.max = values.front();
  double sum = 0;
  for (size_t k = 0; k < values.size(); ++k) {
    check_input(std::isfinite(values[k]), "summarize: value[", k, "] = ", values[k],
                ", expected a finite value");
    sum += values[k];
    s.min = std::min(s.min, values[k]);
    s.max = std::max(s.max, values[k]);
  }
  s.mean = sum / double(s.count);
  if (s.count > 1) {
    double squares = 0;
    for (const double v : values) squares += (v - s.mean) * (v - s.mean);
    s.stddev = std::sqrt(squares / double(s.count - 1));
  }
  return s;
}

}  // namespace reachcast
