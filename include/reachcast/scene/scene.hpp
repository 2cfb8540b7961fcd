#pragma once
/// The static scene (obstacles from a JSON file), the partner's body as capsules, the predicted
/// arm as spheres, and the contact rule.

#include <array>
#include <string>
#include <vector>

#include "reachcast/model/kinematics.hpp"
#include "reachcast/scene/geometry.hpp"

namespace reachcast {

/// Static obstacles. Immutable after loading.
class Scene {
 public:
  Scene() = default;
  explicit Scene(std::vector<Obstacle> obstacles);
  /// Reads the scene JSON (see docs/formats.md: "obstacles": [{name, shape, size | radius, length,
  /// xyz, rpy}]), within the limits of core/input.hpp (file size, nesting, number of obstacles,
  /// lengths and angles). @throws InputError naming the file, the field path and what was
  /// expected.
  static Scene load(const std::string& path);
  /// Reads scene JSON text as load does; `source` names it in messages.
  static Scene parse(const std::string& text, const std::string& source);

  const std::vector<Obstacle>& obstacles() const { return obstacles_; }
  bool empty() const { return obstacles_.empty(); }
  /// Smallest signed distance from `point` to any obstacle, skipping obstacle `skip` (−1: none).
  /// `nearest` (optional) receives the index of the closest obstacle (−1 if the scene is empty,
  /// distance then +infinity).
  double signed_distance(const Vector3& point, int skip = -1, int* nearest = nullptr) const;
  /// Index of the obstacle whose surface is closest to `point` (−1 if empty): the obstacle that
  /// "holds" a goal point, for the contact rule and for goal regions.
  int nearest_obstacle(const Vector3& point) const;

 private:
  std::vector<Obstacle> obstacles_;
};

/// The partner's body as capsules: pelvis, torso, head (a capsule of zero length), upper arm
/// (shoulder–elbow), forearm (elbow–wrist), hand (wrist–palm). Radii from the model's body
/// dimensions. Right arm only: the left arm is not recorded.
inline constexpr int kNumPartnerCapsules = 6;
/// Index of each capsule in a PartnerBody.
enum class PartnerPart : int { pelvis = 0, torso, head, upper_arm, forearm, hand };
using PartnerBody = std::array<Capsule, kNumPartnerCapsules>;
/// Capsules of the partner at the configuration whose forward kinematics is `partner`:
/// - pelvis: centred on the pelvis point along the pelvis frame's z axis (world z, as the recorded
///   PelvisRotX/Y are zero), inner length pelvis_length − 2·pelvis_radius clamped at 0 (so that
///   the capsule is no taller than the model's cylinder; with the T-RO model a ball of 0.14 m);
/// - torso: from the torso point along the torso frame's z axis for torso_length, torso_radius;
/// - head: a ball of head_radius at torso point + torso_rotation · head_offset;
/// - upper arm shoulder→elbow, forearm elbow→wrist, hand wrist→palm, with the arm radii.
PartnerBody partner_body(const HumanModel& model, const KinematicsData& partner);

/// Smallest signed distance from a point to the partner's body (capsule surfaces).
double signed_distance(const PartnerBody& body, const Vector3& point);

/// The predicted arm as spheres along the upper arm (shoulder→elbow), forearm (elbow→wrist) and
/// hand (wrist→palm), each segment covered by spheres of its body radius spaced one radius apart,
/// as the original's collision points (spacing ratio 1).
struct ArmSphereLayout {
  /// Number of spheres on each segment; fixed per model so a trajectory's spheres fit in one array.
  int upper_arm = 0, forearm = 0, hand = 0;
  /// Body radius of each segment (upper arm, forearm, hand), and the largest.
  double radius[3] = {0.0, 0.0, 0.0};
  double largest_radius = 0.0;
  int total() const { return upper_arm + forearm + hand; }
  /// Index of the first hand sphere (spheres [first_hand(), total()) belong to the hand).
  int first_hand() const { return upper_arm + forearm; }
};
/// Layout for the model's nominal segment lengths: those of the resting posture's forward
/// kinematics (shoulder–elbow, elbow–wrist, wrist–palm); a segment of nominal length L and body
/// radius r gets ceil(L / r) + 1 spheres (at least 2), so the spacing is at most r.
ArmSphereLayout arm_sphere_layout(const HumanModel& model);
/// Fills `spheres` (size layout.total(), caller-owned; no allocation) from a forward-kinematics
/// result: each segment's spheres are spaced evenly from its start joint centre to its end joint
/// centre, so they follow the segment lengths of that configuration.
void arm_spheres(const HumanModel& model,
                 const ArmSphereLayout& layout,
                 const KinematicsData& fk,
                 Sphere* spheres);
/// The same from joint centres: 3·kNumPoints values, Point k at 3k..3k+2 (KinematicsData::points,
/// or a column of forward_kinematics_batch's matrix).
void arm_spheres(const HumanModel& model,
                 const ArmSphereLayout& layout,
                 const double* joint_centres,
                 Sphere* spheres);
/// Only segment `segment`'s spheres (0 upper arm, 1 forearm, 2 hand), at their place in
/// `spheres` (size layout.total()); the same values arm_spheres gives them.
void arm_segment_spheres(const ArmSphereLayout& layout,
                         const double* joint_centres,
                         int segment,
                         Sphere* spheres);

/// Contact rule: people end their reaches touching the target, so the hand's spheres are not
/// checked against the obstacle that holds the goal point during the last `window` seconds.
struct ContactRule {
  bool enabled = true;
  double window = 0.2;  ///< seconds before the end of the motion
};

}  // namespace reachcast
