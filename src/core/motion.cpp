#include "reachcast/core/motion.hpp"

#include <algorithm>

namespace reachcast {

Configuration sample_motion_at(const Motion& motion, double t) {
  const Index n = motion.num_frames();
  if (n == 1 || t <= motion.times[0]) return motion.positions.col(0);
  if (t >= motion.times[n - 1]) return motion.positions.col(n - 1);
  const auto* begin = motion.times.data();
  const Index i = Index(std::upper_bound(begin, begin + n, t) - begin) - 1;
  const double a = (t - motion.times[i]) / (motion.times[i + 1] - motion.times[i]);
  return (1 - a) * motion.positions.col(i) + a * motion.positions.col(i + 1);
}

}  // namespace reachcast
