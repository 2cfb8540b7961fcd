#pragma once
/// Joint-centre recordings (12-column CSV of the uola set: shoulder, elbow,
/// wrist and a hand marker per frame) and their fit to configurations of the
/// 23-DoF model.

#include <string>
#include <string_view>
#include <vector>

#include "reachcast/core/types.hpp"
#include "reachcast/io/recording.hpp"
#include "reachcast/model/human_model.hpp"

namespace reachcast {

/// Shoulder, elbow, wrist and hand-marker positions per frame at a fixed rate.
struct JointCentreRecording {
  std::string path;
  double rate = 100;         ///< frames per second
  std::vector<double> time;  ///< seconds, time[f] = f / rate
  Matrix points;             ///< 12 × F: rows 0–2 shoulder, 3–5 elbow, 6–8 wrist, 9–11
                             ///< marker (m)

  Index num_frames() const { return points.cols(); }
  Vector3 shoulder(Index f) const { return points.block<3, 1>(0, f); }
  Vector3 elbow(Index f) const { return points.block<3, 1>(3, f); }
  Vector3 wrist(Index f) const { return points.block<3, 1>(6, f); }
  /// Marker on the back of the hand, about 5 cm beyond the wrist: gives the
  /// hand's direction only.
  Vector3 marker(Index f) const { return points.block<3, 1>(9, f); }
};

/// Reads the 12-column joint-centre CSV (no header, metres); the frame rate is
/// not in the file.
/// @throws InputError "file:line:field: ..." as read_configuration_csv (limits,
/// column count, numbers, at least 2 frames, values within ±kMaxCoordinate m),
/// and for a rate outside [1 / kMaxTimeStep, 1 / kMinTimeStep] Hz.
JointCentreRecording read_joint_centre_csv(const std::string& path, double rate = 100);

/// Reads joint-centre CSV text as read_joint_centre_csv does; `source` names it
/// in messages.
JointCentreRecording parse_joint_centre_csv(std::string_view text,
                                            const std::string& source,
                                            double rate = 100);

/// Writes the 12-column joint-centre CSV (no header, one row per frame, numbers that read back
/// exactly), atomically. The frame rate is not written.
/// @throws InputError if a value is not finite or the file cannot be written.
void write_joint_centre_csv(const std::string& path, const JointCentreRecording& recording);

/// How joint centres are turned into configurations.
struct FitOptions {
  /// TorsoX, TorsoZ, TorsoY held during the fit (no torso points are recorded).
  Vector3 torso = Vector3::Zero();
  /// rShoulderTransX/Y/Z held at the model's nominal offsets (forward, up,
  /// right in the torso).
  Vector3 shoulder_offset{0.05, 0.20, 0.15};
  /// true: the pelvis yaw faces the horizontal direction from the first frame's
  /// shoulder to the last frame's wrist (the reach); false, or if that
  /// direction is shorter than 1 cm: `yaw`.
  bool estimate_yaw = true;
  double yaw = 0.0;          ///< PelvisRotZ (rad) when not estimated
  int max_iterations = 100;  ///< damped Gauss–Newton iterations per frame and stage
  double tolerance = 1e-10;  ///< stop when the residual norm is below this (m, or unit vector)

  /// @throws OptionError naming the field, its value and the
  /// constraint.
  void validate() const;
};

/// Per frame: segment lengths from the points (rArmTrans = |shoulder − elbow|,
/// rForeArmTrans = |elbow − wrist|), pelvis translated so that the model's
/// shoulder is on the recorded shoulder (yaw, torso and shoulder offsets held),
/// then the shoulder and elbow angles by damped Gauss–Newton on the elbow and
/// wrist positions and the wrist angles so that the hand's −y axis points at
/// the marker, each warm-started from the previous frame (the first from the
/// resting posture). Angles the points do not determine (twists) stay near
/// their warm start. Residual in report.fit.
/// @throws InputError for an empty recording or a marker on the wrist.
Recording fit_configurations(const JointCentreRecording& recording,
                             const HumanModel& model,
                             const FitOptions& options = {});

}  // namespace reachcast
