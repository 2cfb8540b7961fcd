#pragma once
/// A trajectory of the human model: one column per waypoint, uniform time step.

#include "reachcast/core/types.hpp"

namespace reachcast {

/// Waypoints of the 23-DoF model at a uniform time step. `positions` is kNumDof × N (a column is
/// one configuration, so configurations are contiguous in memory).
struct Trajectory {
  Matrix positions;  ///< kNumDof × N, metres and radians
  double dt = 0.01;  ///< seconds between consecutive waypoints

  Index num_waypoints() const { return positions.cols(); }
  /// Duration from the first to the last waypoint.
  double duration() const { return num_waypoints() > 1 ? dt * double(num_waypoints() - 1) : 0.0; }
};

/// Linear interpolation of a uniformly timed trajectory at time t (clamped to its span).
Configuration sample_trajectory(const Trajectory& trajectory, double t);

}  // namespace reachcast
