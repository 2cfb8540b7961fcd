#include <algorithm>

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

}  // namespace reachcast
