#pragma once
// Real T-RO motions and training-derived joint limits for the planning tests.

#include <filesystem>
#include <string>
#include <vector>

#include "reachcast/core/types.hpp"
#include "reachcast/io/recording.hpp"
#include "reachcast/model/human_model.hpp"
#include "reachcast/model/joint_limits.hpp"
#include "reachcast/model/kinematics.hpp"
#include "support/data.hpp"

namespace reachcast::testing {

inline std::vector<std::filesystem::path> human_one_files() {
  return csv_files(tro_training() / "human_one");
}

/// Limits from all human_one training motions (default margins).
inline const JointLimits& training_limits(const HumanModel& model) {
  static const JointLimits limits = [&] {
    std::vector<Recording> recordings;
    RecordingOptions options;
    options.model = &model;
    for (const auto& file : human_one_files()) {
      recordings.push_back(read_configuration_csv(file.string(), options));
    }
    return derive_joint_limits(recordings, model);
  }();
  return limits;
}

/// training_limits(model) if the shared data is there, else empty limits: for fixture members,
/// which are built before SetUp's REACHCAST_REQUIRE_DATA() can skip the test.
inline const JointLimits& training_limits_if_present(const HumanModel& model) {
  static const JointLimits none;
  return missing_shared_data().empty() ? training_limits(model) : none;
}

/// Palm position of configuration q.
inline Vector3 palm(const HumanModel& model, const Configuration& q) {
  KinematicsData fk;
  forward_kinematics(model, q, &fk);
  return fk.point(Point::palm);
}

/// A recorded reach in the limits' 2π lift: start, end, the palm at the end, the duration.
struct Reach {
  Matrix motion;
  Configuration start, end;
  Vector3 goal;
  double duration = 0;
};

inline Reach load_reach(const HumanModel& model, const std::filesystem::path& file) {
  RecordingOptions options;
  options.model = &model;
  const Recording recording =
      wrap_into_limits(read_configuration_csv(file.string(), options), training_limits(model));
  Reach r;
  r.motion = recording.positions;
  r.start = r.motion.col(0);
  r.end = r.motion.col(r.motion.cols() - 1);
  r.goal = palm(model, r.end);
  r.duration = recording.duration();
  return r;
}

}  // namespace reachcast::testing
