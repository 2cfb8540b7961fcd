#pragma once
/// The 23-DoF human model (upper body and right arm), loaded once from the project's URDF and
/// immutable afterwards. Per-thread workspaces live in KinematicsData (kinematics.hpp).

#include <array>
#include <string>
#include <string_view>
#include <vector>

#include "reachcast/core/types.hpp"

namespace reachcast {

/// Indices of the planned DoFs, in the chain order of the model (and the column order of the
/// recordings, columns 1–12 and 17–27).
namespace dof {
inline constexpr int kPelvisTransX = 0, kPelvisTransY = 1, kPelvisTransZ = 2, kPelvisRotX = 3,
                     kPelvisRotY = 4, kPelvisRotZ = 5, kTorsoX = 6, kTorsoZ = 7, kTorsoY = 8,
                     kShoulderTransX = 9, kShoulderTransY = 10, kShoulderTransZ = 11,
                     kShoulderY1 = 12, kShoulderX = 13, kShoulderY2 = 14, kArmTrans = 15,
                     kElbowZ = 16, kElbowX = 17, kElbowY = 18, kForeArmTrans = 19, kWristZ = 20,
                     kWristX = 21, kWristY = 22;
}  // namespace dof

/// Names of the 23 DoFs as in the recordings and the URDF.
const std::array<std::string_view, kNumDof>& dof_names();

/// Column (0-based, column 0 being the time step) of each DoF in the 50-column recording format.
const std::array<int, kNumDof>& dof_csv_columns();

/// share/reachcast of the prefix the running program is installed in (<its folder>/../share/
/// reachcast, where `cmake --install` puts the model and the embedded data), or empty if the
/// program's path is unknown. Found from the program, so an install moved elsewhere still works.
std::string installed_share_dir();

/// Joint centres computed by forward kinematics.
enum class Point : int { pelvis = 0, torso, shoulder, elbow, wrist, palm };
inline constexpr int kNumPoints = 6;
const std::array<std::string_view, kNumPoints>& point_names();

enum class JointType { revolute, prismatic };

/// One planned joint: a fixed placement in its parent frame followed by a motion along or about a
/// principal axis of that frame (all joints of the human model have axes ±x, ±y or ±z).
struct Joint {
  std::string name;
  JointType type = JointType::revolute;
  Vector3 origin_translation = Vector3::Zero();
  Matrix3 origin_rotation = Matrix3::Identity();
  bool origin_has_rotation = false;
  int axis_index = 0;     ///< 0, 1, 2 for x, y, z
  double axis_sign = 1;   ///< +1 or −1
  bool circular = false;  ///< angle defined modulo 2π (every revolute DoF)
};

/// Radii and lengths of the body primitives (metres), read from the URDF collision elements.
struct BodyDimensions {
  double pelvis_radius = 0.14, pelvis_length = 0.22;
  double torso_radius = 0.17, torso_length = 0.4;
  double head_radius = 0.13;
  Vector3 head_offset{-0.013935, 0.0, 0.454217};  ///< in the torso frame
  double upper_arm_radius = 0.053, forearm_radius = 0.04, hand_radius = 0.05;
};

/// Immutable kinematic description. Cheap to copy; share one instance between threads.
class HumanModel {
 public:
  /// Loads a URDF with the 23 planned joints named as in the recordings (see models/human23.urdf).
  /// @throws InputError naming the file and the missing or malformed element.
  static HumanModel load(const std::string& urdf_path);
  /// Loads the URDF shipped with reachcast: $REACHCAST_MODEL_DIR if set, else the source tree's,
  /// the configured install prefix's, or the one beside the running program
  /// (installed_share_dir()), the first that exists.
  static HumanModel load_default();
  /// Path of the shipped URDF.
  static std::string default_urdf_path();

  const std::array<Joint, kNumDof>& joints() const { return joints_; }
  const Joint& joint(int index) const { return joints_[index]; }
  bool is_circular(int index) const { return joints_[index].circular; }
  /// Index of a DoF by name. @throws InputError listing the valid names.
  int dof_index(std::string_view name) const;
  /// Palm point in the hand frame.
  const Vector3& palm_offset() const { return palm_offset_; }
  const BodyDimensions& body() const { return body_; }
  /// The resting ("comfort") posture of the reference: arm hanging at the side, torso upright.
  /// Pelvis DoFs are zero (the posture features do not use them).
  const Configuration& resting_posture() const { return resting_; }
  const std::string& source() const { return source_; }

 private:
  std::array<Joint, kNumDof> joints_;
  Vector3 palm_offset_{0.0, -0.15, 0.0};
  BodyDimensions body_;
  Configuration resting_;
  std::string source_;
};

}  // namespace reachcast
