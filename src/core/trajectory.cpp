#include <algorithm>

#include "reachcast/core/motion.hpp"
#include "reachcast/core/trajectory.hpp"

namespace reachcast {

Configuration sample_trajectory(const Trajectory& trajectory, double t) {
  const Index n = trajectory.num_waypoints();
  if (n == 1 || t <= 0) return trajectory.positions.col(0);
  const double s = t / trajectory.dt;
  const Index i = std::min<Index>(Index(s), n - 2);
  const double a = std::clamp(s - double(i), 0.0, 1.0);
  return (1 - a) * trajectory.positions.col(i) + a * trajectory.positions.col(i + 1);
}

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
