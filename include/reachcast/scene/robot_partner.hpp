#pragma once
/// A robot as the partner: any URDF (read with urdfdom), a mapping of the distance features' four
/// points to its links, collision primitives from its <collision> elements, and a motion given as
/// a joint trajectory or generated as straight-line end-effector moves (minimum-jerk timing, the
/// robot's own damped-least-squares IK). docs/formats.md describes the files.

#include <array>
#include <memory>
#include <string>
#include <string_view>
#include <vector>

#include <Eigen/Geometry>

#include "reachcast/core/types.hpp"
#include "reachcast/scene/geometry.hpp"
#include "reachcast/scene/partner.hpp"

namespace reachcast {

using Isometry3 = Eigen::Isometry3d;

/// One joint of a robot: a fixed placement in its parent link, then a motion about or along
/// `axis` (unit, joint frame) for the movable ones.
struct RobotJoint {
  enum class Type { fixed, revolute, prismatic };
  std::string name;
  Type type = Type::fixed;
  int parent = -1, child = -1;  ///< link indices
  Isometry3 origin = Isometry3::Identity();
  Vector3 axis = Vector3::UnitZ();
  int dof = -1;  ///< index in the robot's configuration, −1 for a fixed joint
};

/// A collision primitive attached to a link: an Obstacle placed in the link frame.
struct RobotShape {
  int link = -1;
  Obstacle local;
};

/// An immutable robot: kinematic tree, joint limits, collision primitives. Share between threads.
class RobotModel {
 public:
  /// Reads a URDF. Every <collision> element of every link becomes a primitive: box, cylinder and
  /// sphere as they are; an STL mesh (ASCII or binary) its bounding box, with a line in
  /// `warnings` (nullptr: dropped).
  /// @throws InputError naming the file and the element: unreadable or invalid URDF, a floating or
  /// planar joint, a mesh that is not STL or cannot be read, no collision element at all.
  static RobotModel load(const std::string& urdf_path,
                         std::vector<std::string>* warnings = nullptr);
  /// The robot shipped with reachcast (models/pr2_like.urdf) and its files.
  static std::string default_urdf_path();
  static std::string default_map_path();
  static std::string default_scenario_path();

  const std::string& source() const { return source_; }
  int num_links() const { return int(link_names_.size()); }
  int num_dofs() const { return int(dof_names_.size()); }
  /// Movable joints (revolute, continuous, prismatic) in tree order: the configuration's order.
  const std::vector<std::string>& dof_names() const { return dof_names_; }
  const std::vector<std::string>& link_names() const { return link_names_; }
  /// Index of a link or a movable joint by name, −1 if there is none.
  int link_index(std::string_view name) const;
  int dof_index(std::string_view name) const;
  /// Joint limits (±infinity for continuous joints).
  const Vector& lower() const { return lower_; }
  const Vector& upper() const { return upper_; }
  const std::vector<RobotJoint>& joints() const { return joints_; }
  const std::vector<RobotShape>& shapes() const { return shapes_; }

  /// World poses of every link at configuration q (num_dofs values), the root placed at `base`.
  void link_poses(const Vector& q, const Isometry3& base, std::vector<Isometry3>* poses) const;
  /// World position Jacobian (3 × num_dofs) of the point `offset` (link frame) of `link`.
  Matrix point_jacobian(const std::vector<Isometry3>& poses,
                        const Vector& q,
                        int link,
                        const Vector3& offset) const;

 private:
  std::string source_;
  std::vector<std::string> link_names_, dof_names_;
  std::vector<RobotJoint> joints_;  ///< parents before children
  std::vector<int> parent_joint_;   ///< per link, −1 for the root
  Vector lower_, upper_;
  std::vector<RobotShape> shapes_;
};

/// A point of a robot link: the link's frame origin moved by `offset` (link frame, m).
struct LinkPoint {
  int link = -1;
  Vector3 offset = Vector3::Zero();
};

/// The four distance points on the robot, in distance_points() order (pelvis, wrist, elbow,
/// shoulder).
struct PartnerMapping {
  std::array<LinkPoint, kNumDistancePoints> points;

  /// Reads the mapping JSON: {"pelvis": {"link": L, "offset": [x, y, z]}, "shoulder": …,
  /// "elbow": …, "wrist": …}; offset optional (0).
  /// @throws InputError naming the file and member: a missing point, a link not in the robot.
  static PartnerMapping load(const std::string& path, const RobotModel& robot);
  static PartnerMapping parse(const std::string& text,
                              const std::string& source,
                              const RobotModel& robot);
};

/// A robot motion: configurations (num_dofs × F) at increasing times (s from the start of the
/// prediction), and where the robot's root stands.
struct RobotTrajectory {
  Vector times;
  Matrix positions;
  Isometry3 base = Isometry3::Identity();

  /// Configuration at time t: linear between frames, held before the first and after the last.
  Vector at(double t) const;
};

/// A joint-trajectory table (a CSV with the header `time` then the robot's movable joint names in
/// any order, one row per frame) as a RobotTrajectory; `lines` are the rows' line numbers.
/// @throws InputError naming `source`: no header, a first column not `time`, a name that is not a
/// movable joint of the robot, a missing or repeated joint, times not increasing, a value outside
/// the joint's limits.
RobotTrajectory robot_trajectory_from_table(const RobotModel& robot,
                                            const std::vector<std::string>& header,
                                            const Matrix& values,
                                            const std::vector<int>& lines,
                                            const std::string& source);

/// Straight-line moves of an end-effector point between given points (docs/formats.md,
/// "Robot scenario").
struct RobotScenario {
  std::string source;
  Isometry3 base = Isometry3::Identity();  ///< where the robot's root stands, world frame
  LinkPoint end_effector;
  std::vector<Vector3> points;  ///< world frame; the robot starts at points[0]
  double start_time = 0.0;      ///< s from the prediction's start when the first move begins
  double move_duration = 1.0;   ///< s per move
  double pause = 0.0;           ///< s held at every point reached
  double rate = 100.0;          ///< frames per second of the generated motion
  Vector seed;                  ///< IK seed of the first point (empty: mid-range)

  /// @throws InputError naming the file and member.
  static RobotScenario load(const std::string& path, const RobotModel& robot);
  static RobotScenario parse(const std::string& text,
                             const std::string& source,
                             const RobotModel& robot);
};

/// Options of the robot's damped-least-squares IK.
struct RobotIkOptions {
  double damping = 0.05;     ///< λ of (JᵀJ + λ²I)⁻¹Jᵀ
  double tolerance = 1e-4;   ///< m, accepted position error
  int max_iterations = 300;  ///< per target
  double max_step = 0.2;     ///< rad or m, largest joint change per iteration
  /// Fraction of the way back to the scenario's seed posture per iteration, in the null space of
  /// the point's Jacobian (a secondary task that keeps the arm's posture; 0: none).
  double posture_gain = 0.05;

  /// @throws OptionError naming the field.
  void validate() const;
};

/// The scenario's motion: minimum-jerk timing s(τ) = 10τ³ − 15τ⁴ + 6τ⁵ along each straight line,
/// solved frame by frame with damped least squares (within the joint limits, warm-started).
/// @throws InputError naming the scenario file and the point when IK cannot reach it (or a point
/// of the line towards it) within the tolerance.
RobotTrajectory generate_robot_motion(const RobotModel& robot,
                                      const RobotScenario& scenario,
                                      const RobotIkOptions& options = {});

/// The robot's PartnerState at configuration q: the mapped points and every collision
/// primitive placed in the world.
PartnerState robot_partner_state(const RobotModel& robot,
                                 const PartnerMapping& mapping,
                                 const Vector& q,
                                 const Isometry3& base);

/// A robot following a trajectory, as the partner of a prediction.
class RobotPartner : public Partner {
 public:
  RobotPartner(std::shared_ptr<const RobotModel> robot,
               PartnerMapping mapping,
               RobotTrajectory trajectory);

  PartnerState state_at(double t) const override;
  /// The robot's trajectory is its own plan: known to whoever predicts around it.
  bool future_known() const override { return true; }
  const RobotModel& robot() const { return *robot_; }
  const RobotTrajectory& trajectory() const { return trajectory_; }
  const PartnerMapping& mapping() const { return mapping_; }

 private:
  std::shared_ptr<const RobotModel> robot_;
  PartnerMapping mapping_;
  RobotTrajectory trajectory_;
};

}  // namespace reachcast
