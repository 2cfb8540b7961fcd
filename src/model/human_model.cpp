#include "reachcast/model/human_model.hpp"

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <memory>
#include <sstream>

#include <urdf_parser/urdf_parser.h>

#include "reachcast/core/error.hpp"

namespace reachcast {

const std::array<std::string_view, kNumDof>& dof_names() {
  static const std::array<std::string_view, kNumDof> names = {
      "PelvisTransX",    "PelvisTransY",    "PelvisTransZ", "PelvisRotX", "PelvisRotY",
      "PelvisRotZ",      "TorsoX",          "TorsoZ",       "TorsoY",     "rShoulderTransX",
      "rShoulderTransY", "rShoulderTransZ", "rShoulderY1",  "rShoulderX", "rShoulderY2",
      "rArmTrans",       "rElbowZ",         "rElbowX",      "rElbowY",    "rForeArmTrans",
      "rWristZ",         "rWristX",         "rWristY"};
  return names;
}

const std::array<int, kNumDof>& dof_csv_columns() {
  static const std::array<int, kNumDof> columns = {1,  2,  3,  4,  5,  6,  7,  8,  9,  10, 11, 12,
                                                   17, 18, 19, 20, 21, 22, 23, 24, 25, 26, 27};
  return columns;
}

const std::array<std::string_view, kNumPoints>& point_names() {
  static const std::array<std::string_view, kNumPoints> names = {"pelvis", "torso", "shoulder",
                                                                 "elbow",  "wrist", "palm"};
  return names;
}

namespace {

Matrix3 to_matrix(const urdf::Rotation& r) {
  return Quaternion(r.w, r.x, r.y, r.z).normalized().toRotationMatrix();
}

Vector3 to_vector(const urdf::Vector3& v) { return Vector3(v.x, v.y, v.z); }

/// Transform of the fixed joints from link `from` down to link `to` (to is a descendant of from).
/// Returns false if `to` is not reached through fixed joints only.
bool fixed_chain(const urdf::ModelInterface& urdf,
                 const std::string& from,
                 const std::string& to,
                 Vector3* translation,
                 Matrix3* rotation) {
  *translation = Vector3::Zero();
  *rotation = Matrix3::Identity();
  std::string link = to;
  std::vector<urdf::JointConstSharedPtr> path;
  while (link != from) {
    auto l = urdf.getLink(link);
    if (!l || !l->parent_joint || l->parent_joint->type != urdf::Joint::FIXED) return false;
    path.push_back(l->parent_joint);
    link = l->parent_joint->parent_link_name;
  }
  for (auto it = path.rbegin(); it != path.rend(); ++it) {
    const auto& pose = (*it)->parent_to_joint_origin_transform;
    *translation += *rotation * to_vector(pose.position);
    *rotation = *rotation * to_matrix(pose.rotation);
  }
  return true;
}

double cylinder_radius(const urdf::ModelInterface& urdf,
                       const std::string& link,
                       double fallback,
                       double* length = nullptr) {
  auto l = urdf.getLink(link);
  if (!l || !l->collision || !l->collision->geometry) return fallback;
  const auto& g = l->collision->geometry;
  if (g->type == urdf::Geometry::CYLINDER) {
    auto c = std::static_pointer_cast<urdf::Cylinder>(g);
    if (length) *length = c->length;
    return c->radius;
  }
  if (g->type == urdf::Geometry::SPHERE) return std::static_pointer_cast<urdf::Sphere>(g)->radius;
  if (g->type == urdf::Geometry::BOX) {
    // A box hand is swept as a capsule along its long axis: half its middle extent as radius.
    auto b = std::static_pointer_cast<urdf::Box>(g);
    double e[3] = {b->dim.x, b->dim.y, b->dim.z};
    std::sort(e, e + 3);
    return 0.5 * e[1];
  }
  return fallback;
}

}  // namespace

HumanModel HumanModel::load(const std::string& urdf_path) {
  std::ifstream in(urdf_path);
  check_input(bool(in), urdf_path, ": cannot open the model file (expected a URDF such as ",
              default_urdf_path(), ")");
  std::stringstream text;
  text << in.rdbuf();
  urdf::ModelInterfaceSharedPtr urdf = urdf::parseURDF(text.str());
  check_input(urdf != nullptr, urdf_path, ": not a valid URDF (urdfdom could not parse it)");

  HumanModel model;
  model.source_ = urdf_path;
  const auto& names = dof_names();
  std::string previous_child;
  for (int i = 0; i < kNumDof; ++i) {
    const std::string name(names[i]);
    auto j = urdf->getJoint(name);
    check_input(j != nullptr, urdf_path, ": joint '", name,
                "' is missing (the model needs the 23 planned joints named as in the recordings)");
    Joint& joint = model.joints_[i];
    joint.name = name;
    switch (j->type) {
      case urdf::Joint::PRISMATIC:
        joint.type = JointType::prismatic;
        break;
      case urdf::Joint::REVOLUTE:
      case urdf::Joint::CONTINUOUS:
        joint.type = JointType::revolute;
        joint.circular = true;
        break;
      default:
        throw InputError(detail::concat(urdf_path, ": joint '", name,
                                        "' must be revolute, continuous or prismatic"));
    }
    // Placement: fixed joints between the previous planned joint and this one, then the origin.
    Vector3 t = Vector3::Zero();
    Matrix3 r = Matrix3::Identity();
    if (i > 0) {
      check_input(fixed_chain(*urdf, previous_child, j->parent_link_name, &t, &r), urdf_path,
                  ": joint '", name, "' must follow joint '", names[i - 1],
                  "' (its parent link must be that joint's child, possibly through fixed joints)");
    }
    const auto& pose = j->parent_to_joint_origin_transform;
    joint.origin_translation = t + r * to_vector(pose.position);
    joint.origin_rotation = r * to_matrix(pose.rotation);
    joint.origin_has_rotation = !joint.origin_rotation.isIdentity(1e-15);
    previous_child = j->child_link_name;

    const Vector3 axis = to_vector(j->axis);
    Index k = 0;
    axis.cwiseAbs().maxCoeff(&k);
    check_input(std::abs(std::abs(axis[k]) - 1.0) < 1e-12 && axis.norm() < 1.0 + 1e-12, urdf_path,
                ": joint '", name, "' has axis (", axis.transpose(),
                "); the human model expects a principal axis (±x, ±y or ±z)");
    joint.axis_index = int(k);
    joint.axis_sign = axis[k] > 0 ? 1.0 : -1.0;
  }

  // Palm point: a fixed joint named rPalm below the hand.
  auto palm = urdf->getJoint("rPalm");
  check_input(palm != nullptr && palm->type == urdf::Joint::FIXED, urdf_path,
              ": fixed joint 'rPalm' (the palm point in the hand frame) is missing");
  Vector3 pt;
  Matrix3 pr;
  check_input(fixed_chain(*urdf, previous_child, palm->child_link_name, &pt, &pr), urdf_path,
              ": joint 'rPalm' must hang below the child link of rWristY");
  model.palm_offset_ = pt;

  BodyDimensions& b = model.body_;
  b.pelvis_radius = cylinder_radius(*urdf, "PelvisBody", b.pelvis_radius, &b.pelvis_length);
  b.torso_radius = cylinder_radius(*urdf, "torso", b.torso_radius, &b.torso_length);
  b.head_radius = cylinder_radius(*urdf, "head", b.head_radius);
  if (auto head = urdf->getJoint("HeadBase")) {
    b.head_offset = to_vector(head->parent_to_joint_origin_transform.position);
  }
  b.upper_arm_radius = cylinder_radius(*urdf, "rHumerus", b.upper_arm_radius);
  b.forearm_radius = cylinder_radius(*urdf, "rRadius", b.forearm_radius);
  b.hand_radius = cylinder_radius(*urdf, "rHand", b.hand_radius);

  // Resting posture of the reference (HRICS_natural.cpp, initNaturalBiomech).
  Configuration& q = model.resting_;
  q.setZero();
  q[dof::kShoulderTransX] = 0.05;
  q[dof::kShoulderTransY] = 0.20;
  q[dof::kShoulderTransZ] = 0.15;
  q[dof::kShoulderY1] = -0.593;
  q[dof::kShoulderX] = -0.24;
  q[dof::kShoulderY2] = 1.65;
  q[dof::kArmTrans] = 0.396;
  q[dof::kElbowZ] = 0.30;
  q[dof::kElbowX] = -0.267664;
  q[dof::kElbowY] = -0.245044;
  q[dof::kForeArmTrans] = 0.246;
  q[dof::kWristZ] = 0.0892212;
  q[dof::kWristX] = -0.155823;
  q[dof::kWristY] = 0.111212;
  return model;
}

std::string installed_share_dir() {
  namespace fs = std::filesystem;
  std::error_code error;
  const fs::path program = fs::read_symlink("/proc/self/exe", error);
  if (error) return {};
  return (program.parent_path() / REACHCAST_SHARE_FROM_BIN).lexically_normal().string();
}

std::string HumanModel::default_urdf_path() {
  namespace fs = std::filesystem;
  if (const char* dir = std::getenv("REACHCAST_MODEL_DIR")) {
    return (fs::path(dir) / "human23.urdf").string();
  }
  std::vector<fs::path> dirs = {REACHCAST_SOURCE_MODEL_DIR, REACHCAST_INSTALL_MODEL_DIR};
  if (const std::string share = installed_share_dir(); !share.empty()) {
    dirs.push_back(fs::path(share) / "models");
  }
  for (const fs::path& dir : dirs) {
    const fs::path p = dir / "human23.urdf";
    if (fs::exists(p)) return p.string();
  }
  return (fs::path(REACHCAST_SOURCE_MODEL_DIR) / "human23.urdf").string();
}

HumanModel HumanModel::load_default() { return load(default_urdf_path()); }

int HumanModel::dof_index(std::string_view name) const {
  for (int i = 0; i < kNumDof; ++i) {
    if (joints_[i].name == name) return i;
  }
  std::string valid;
  for (const auto& j : joints_) valid += (valid.empty() ? "" : ", ") + j.name;
  throw InputError(detail::concat("unknown degree of freedom '", name, "' (valid: ", valid, ")"));
}

}  // namespace reachcast
