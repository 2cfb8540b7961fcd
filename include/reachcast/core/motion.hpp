#pragma once
/// A motion of the human model on the frames it was recorded at.

#include <string>

#include "reachcast/core/types.hpp"

namespace reachcast {

/// Configurations at non-uniform times, as stored in a recording (time steps of about 0.01 s,
/// between 0.002 and 0.018 s in the data sets). Read by io/recording.hpp; the evaluation scores
/// these frames as they are, without resampling.
struct Motion {
  std::string name;  ///< e.g. the file name "[0235-0413]_human1_.csv"
  Vector times;      ///< seconds from the first frame: times[0] = 0, strictly increasing
  Matrix positions;  ///< kNumDof × F, one column per frame, metres and radians

  Index num_frames() const { return positions.cols(); }
  double duration() const { return times.size() > 0 ? times[times.size() - 1] : 0.0; }
};

/// Linear interpolation of a motion on its own times at t (clamped to its span).
Configuration sample_motion_at(const Motion& motion, double t);

}  // namespace reachcast
