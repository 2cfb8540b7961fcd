#include "reachcast/scene/robot_partner.hpp"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <limits>
#include <sstream>

#include <urdf_parser/urdf_parser.h>
#include <nlohmann/json.hpp>

#include "../core/detail/json_input.hpp"
#include "reachcast/core/error.hpp"
#include "reachcast/core/input.hpp"

namespace reachcast {
namespace {

namespace fs = std::filesystem;
using nlohmann::json;

constexpr double kInf = std::numeric_limits<double>::infinity();
// Largest STL mesh read for its bounding box: 256 MiB.
constexpr std::size_t kMaxMeshBytes = std::size_t(256) << 20;

Isometry3 to_isometry(const urdf::Pose& pose) {
  Isometry3 t = Isometry3::Identity();
  double x, y, z, w;
  pose.rotation.getQuaternion(x, y, z, w);
  t.linear() = Quaternion(w, x, y, z).normalized().toRotationMatrix();
  t.translation() = Vector3(pose.position.x, pose.position.y, pose.position.z);
  return t;
}

std::string names_excerpt(const std::vector<std::string>& names) {
  std::string text;
  for (const auto& n : names) text += (text.empty() ? "" : ", ") + n;
  return excerpt(text, 200);
}

// The file a URDF mesh names: file:// and plain paths relative to the URDF's folder;
// package://PKG/rest as rest under the URDF's folder or one of its parents.
fs::path mesh_path(const std::string& filename, const fs::path& urdf_dir) {
  std::string name = filename;
  if (name.rfind("file://", 0) == 0) name = name.substr(7);
  if (name.rfind("package://", 0) == 0) {
    std::string rest = name.substr(10);
    const auto slash = rest.find('/');
    rest = slash == std::string::npos ? rest : rest.substr(slash + 1);
    for (fs::path dir = urdf_dir; !dir.empty(); dir = dir.parent_path()) {
      if (fs::exists(dir / rest)) return dir / rest;
      if (dir == dir.parent_path()) break;
    }
    return urdf_dir / rest;
  }
  const fs::path p(name);
  return p.is_absolute() ? p : urdf_dir / p;
}

// Bounding box (low, high) of the vertices of an STL file, ASCII or binary.
void stl_bounds(const fs::path& path, const std::string& where, Vector3* low, Vector3* high) {
  InputFileLimits limits;
  limits.max_bytes = kMaxMeshBytes;
  const std::string data = read_input_file(path.string(), "STL mesh", limits);
  *low = Vector3::Constant(kInf);
  *high = Vector3::Constant(-kInf);
  int vertices = 0;
  auto add = [&](const Vector3& v) {
    check_input(v.allFinite(), where, ": mesh ", path.string(), ": a vertex is not finite");
    *low = low->cwiseMin(v);
    *high = high->cwiseMax(v);
    ++vertices;
  };
  std::uint32_t count = 0;
  if (data.size() >= 84) std::memcpy(&count, data.data() + 80, 4);
  const bool binary = data.size() >= 84 && data.size() == 84 + std::size_t(count) * 50;
  if (binary) {
    for (std::uint32_t f = 0; f < count; ++f) {
      const char* facet = data.data() + 84 + std::size_t(f) * 50;
      for (int v = 0; v < 3; ++v) {
        float xyz[3];
        std::memcpy(xyz, facet + 12 + 12 * v, 12);
        add(Vector3(xyz[0], xyz[1], xyz[2]));
      }
    }
  } else {
    check_input(data.rfind("solid", 0) == 0, where, ": mesh ", path.string(),
                ": neither a binary STL (84-byte header, 50 bytes per facet) nor an ASCII STL "
                "(starting with 'solid')");
    std::istringstream in(data);
    std::string word;
    while (in >> word) {
      if (word != "vertex") continue;
      Vector3 v;
      check_input(bool(in >> v[0] >> v[1] >> v[2]), where, ": mesh ", path.string(),
                  ": a 'vertex' without 3 numbers");
      add(v);
    }
  }
  check_input(vertices > 0, where, ": mesh ", path.string(), ": no vertex");
}

// A URDF <collision> element as an Obstacle in its link's frame.
bool collision_shape(const urdf::Collision& collision,
                     const std::string& where,
                     const fs::path& urdf_dir,
                     Obstacle* shape,
                     std::vector<std::string>* warnings) {
  if (!collision.geometry) return false;
  const Isometry3 origin = to_isometry(collision.origin);
  shape->position = origin.translation();
  shape->rotation = origin.linear();
  const urdf::Geometry& g = *collision.geometry;
  switch (g.type) {
    case urdf::Geometry::BOX: {
      const auto& b = static_cast<const urdf::Box&>(g);
      shape->shape = ShapeType::box;
      shape->size = Vector3(b.dim.x, b.dim.y, b.dim.z);
      check_input((shape->size.array() > 0).all() && shape->size.allFinite(), where,
                  ": box size must be 3 positive numbers");
      return true;
    }
    case urdf::Geometry::CYLINDER: {
      const auto& c = static_cast<const urdf::Cylinder&>(g);
      shape->shape = ShapeType::cylinder;
      shape->radius = c.radius;
      shape->length = c.length;
      check_input(
          c.radius > 0 && c.length > 0 && std::isfinite(c.radius) && std::isfinite(c.length), where,
          ": cylinder radius and length must be positive");
      return true;
    }
    case urdf::Geometry::SPHERE: {
      const auto& s = static_cast<const urdf::Sphere&>(g);
      shape->shape = ShapeType::sphere;
      shape->radius = s.radius;
      check_input(s.radius > 0 && std::isfinite(s.radius), where,
                  ": sphere radius must be positive");
      return true;
    }
    case urdf::Geometry::MESH: {
      const auto& m = static_cast<const urdf::Mesh&>(g);
      std::string ext = fs::path(m.filename).extension().string();
      std::transform(ext.begin(), ext.end(), ext.begin(),
                     [](unsigned char c) { return char(std::tolower(c)); });
      check_input(ext == ".stl", where, ": mesh '", excerpt(m.filename),
                  "' is not an STL file: only STL meshes are read (as their bounding box); "
                  "convert it to STL or use a box, cylinder or sphere");
      const fs::path file = mesh_path(m.filename, urdf_dir);
      Vector3 low, high;
      stl_bounds(file, where, &low, &high);
      const Vector3 scale(m.scale.x, m.scale.y, m.scale.z);
      low = low.cwiseProduct(scale);
      high = high.cwiseProduct(scale);
      const Vector3 a = low.cwiseMin(high), b = low.cwiseMax(high);
      shape->shape = ShapeType::box;
      shape->size = (b - a).cwiseMax(Vector3::Constant(1e-6));
      shape->position = origin * (0.5 * (a + b));
      if (warnings) {
        warnings->push_back(where + ": mesh " + file.filename().string() +
                            " approximated by its bounding box");
      }
      return true;
    }
  }
  return false;
}

}  // namespace

RobotModel RobotModel::load(const std::string& urdf_path, std::vector<std::string>* warnings) {
  InputFileLimits limits;
  const std::string text = read_input_file(urdf_path, "robot URDF", limits);
  urdf::ModelInterfaceSharedPtr urdf = urdf::parseURDF(text);
  check_input(urdf != nullptr, urdf_path, ": not a valid URDF (urdfdom could not parse it)");
  check_input(urdf->getRoot() != nullptr, urdf_path, ": URDF without a root link");
  const fs::path urdf_dir = fs::path(urdf_path).parent_path();

  RobotModel robot;
  robot.source_ = urdf_path;
  std::vector<double> lower, upper;
  // Depth-first from the root: every joint comes after its parent link's joint.
  std::vector<urdf::LinkConstSharedPtr> stack = {urdf->getRoot()};
  std::vector<int> stack_parent = {-1};
  while (!stack.empty()) {
    const urdf::LinkConstSharedPtr link = stack.back();
    const int parent_joint = stack_parent.back();
    stack.pop_back();
    stack_parent.pop_back();
    const int index = int(robot.link_names_.size());
    robot.link_names_.push_back(link->name);
    robot.parent_joint_.push_back(parent_joint);
    if (parent_joint >= 0) robot.joints_[std::size_t(parent_joint)].child = index;

    int k = 0;
    for (const auto& collision : link->collision_array) {
      const std::string where =
          urdf_path + ": link '" + link->name + "' collision " + std::to_string(k++);
      Obstacle shape;
      shape.name = link->name;
      if (collision && collision_shape(*collision, where, urdf_dir, &shape, warnings)) {
        robot.shapes_.push_back({index, shape});
      }
    }
    // Children in reverse so that they come out of the stack in the URDF's order.
    for (auto it = link->child_joints.rbegin(); it != link->child_joints.rend(); ++it) {
      const urdf::Joint& j = **it;
      RobotJoint joint;
      joint.name = j.name;
      joint.parent = index;
      joint.origin = to_isometry(j.parent_to_joint_origin_transform);
      const std::string where = urdf_path + ": joint '" + j.name + "'";
      switch (j.type) {
        case urdf::Joint::FIXED:
          joint.type = RobotJoint::Type::fixed;
          break;
        case urdf::Joint::REVOLUTE:
        case urdf::Joint::CONTINUOUS:
        case urdf::Joint::PRISMATIC: {
          joint.type = j.type == urdf::Joint::PRISMATIC ? RobotJoint::Type::prismatic
                                                        : RobotJoint::Type::revolute;
          const Vector3 axis(j.axis.x, j.axis.y, j.axis.z);
          check_input(axis.allFinite() && axis.norm() > 1e-9, where,
                      ": axis must be a non-zero vector");
          joint.axis = axis.normalized();
          joint.dof = int(robot.dof_names_.size());
          robot.dof_names_.push_back(j.name);
          double lo = -kInf, hi = kInf;
          if (j.type != urdf::Joint::CONTINUOUS && j.limits) {
            lo = j.limits->lower;
            hi = j.limits->upper;
            check_input(std::isfinite(lo) && std::isfinite(hi) && lo <= hi, where, ": limit lower ",
                        lo, " > upper ", hi, " (expected lower <= upper)");
          }
          lower.push_back(lo);
          upper.push_back(hi);
          break;
        }
        default:
          throw InputError(where +
                           ": floating and planar joints are not supported "
                           "(expected fixed, revolute, continuous or prismatic)");
      }
      robot.joints_.push_back(joint);
      stack.push_back(j.child_link_name.empty() ? nullptr : urdf->getLink(j.child_link_name));
      check_input(stack.back() != nullptr, where, ": child link '", j.child_link_name,
                  "' does not exist");
      stack_parent.push_back(int(robot.joints_.size()) - 1);
    }
  }
  check_input(!robot.shapes_.empty(), urdf_path,
              ": no <collision> geometry in any link (expected box, cylinder, sphere or STL "
              "mesh collision elements: the partner's body for the obstacle term)");
  robot.lower_ = Eigen::Map<const Vector>(lower.data(), Index(lower.size()));
  robot.upper_ = Eigen::Map<const Vector>(upper.data(), Index(upper.size()));
  return robot;
}

namespace {
std::string shipped_model_file(const char* name) {
  if (const char* dir = std::getenv("REACHCAST_MODEL_DIR")) return (fs::path(dir) / name).string();
  for (const char* dir : {REACHCAST_SOURCE_MODEL_DIR, REACHCAST_INSTALL_MODEL_DIR}) {
    const fs::path p = fs::path(dir) / name;
    if (fs::exists(p)) return p.string();
  }
  return (fs::path(REACHCAST_SOURCE_MODEL_DIR) / name).string();
}
}  // namespace

std::string RobotModel::default_urdf_path() { return shipped_model_file("pr2_like.urdf"); }
std::string RobotModel::default_map_path() { return shipped_model_file("pr2_like_map.json"); }
std::string RobotModel::default_scenario_path() {
  return shipped_model_file("pr2_like_tro2016_scenario.json");
}

int RobotModel::link_index(std::string_view name) const {
  for (int k = 0; k < num_links(); ++k) {
    if (link_names_[std::size_t(k)] == name) return k;
  }
  return -1;
}

int RobotModel::dof_index(std::string_view name) const {
  for (int k = 0; k < num_dofs(); ++k) {
    if (dof_names_[std::size_t(k)] == name) return k;
  }
  return -1;
}

void RobotModel::link_poses(const Vector& q,
                            const Isometry3& base,
                            std::vector<Isometry3>* poses) const {
  check_argument(q.size() == num_dofs(), "RobotModel::link_poses: ", q.size(), " values for ",
                 num_dofs(), " joints");
  poses->resize(link_names_.size());
  (*poses)[0] = base;
  for (const RobotJoint& j : joints_) {
    Isometry3 t = (*poses)[std::size_t(j.parent)] * j.origin;
    if (j.type == RobotJoint::Type::revolute) {
      t.rotate(Eigen::AngleAxisd(q[j.dof], j.axis));
    } else if (j.type == RobotJoint::Type::prismatic) {
      t.translate(q[j.dof] * j.axis);
    }
    (*poses)[std::size_t(j.child)] = t;
  }
}

Matrix RobotModel::point_jacobian(const std::vector<Isometry3>& poses,
                                  const Vector& q,
                                  int link,
                                  const Vector3& offset) const {
  Matrix jacobian = Matrix::Zero(3, num_dofs());
  const Vector3 x = poses[std::size_t(link)] * offset;
  for (int j = parent_joint_[std::size_t(link)]; j >= 0;) {
    const RobotJoint& joint = joints_[std::size_t(j)];
    if (joint.dof >= 0) {
      // The joint frame before its own motion: the parent's pose times the origin.
      const Isometry3 frame = poses[std::size_t(joint.parent)] * joint.origin;
      const Vector3 axis = frame.linear() * joint.axis;
      if (joint.type == RobotJoint::Type::revolute) {
        jacobian.col(joint.dof) = axis.cross(x - frame.translation());
      } else {
        jacobian.col(joint.dof) = axis;
      }
    }
    j = parent_joint_[std::size_t(joint.parent)];
  }
  (void)q;
  return jacobian;
}

namespace {

// Reads the small JSON files of the robot; every message is "<file>: <member>: <problem>".
class RobotJsonReader {
 public:
  explicit RobotJsonReader(std::string source) : source_(std::move(source)) {}

  [[noreturn]] void fail(const std::string& field, const std::string& what) const {
    throw InputError(source_ + ": " + field + ": " + what);
  }

  double number(const json& v, const std::string& field, double lo, double hi) const {
    if (!v.is_number() || !std::isfinite(v.get<double>()) || v.get<double>() < lo ||
        v.get<double>() > hi) {
      fail(field, detail::concat("expected a number in [", lo, ", ", hi, "], found ",
                                 detail::shown_json(v)));
    }
    return v.get<double>();
  }

  Vector3 triple(const json& v, const std::string& field) const {
    if (!v.is_array() || v.size() != 3) {
      fail(field, "expected an array of 3 numbers, found " + detail::shown_json(v));
    }
    Vector3 x;
    for (int k = 0; k < 3; ++k) {
      x[k] = number(v[std::size_t(k)], field + "[" + std::to_string(k) + "]", -kMaxCoordinate,
                    kMaxCoordinate);
    }
    return x;
  }

  LinkPoint link_point(const json& v, const std::string& field, const RobotModel& robot) const {
    if (!v.is_object()) {
      fail(field,
           "expected {\"link\": NAME, \"offset\": [x, y, z]}, found " + detail::shown_json(v));
    }
    const auto link = v.find("link");
    if (link == v.end() || !link->is_string()) {
      fail(field + ".link", "missing or not a string (the robot link the point is on)");
    }
    LinkPoint p;
    p.link = robot.link_index(link->get<std::string>());
    if (p.link < 0) {
      fail(field + ".link", "link '" + excerpt(link->get<std::string>()) + "' is not in " +
                                robot.source() + " (links: " + names_excerpt(robot.link_names()) +
                                ")");
    }
    if (const auto offset = v.find("offset"); offset != v.end()) {
      p.offset = triple(*offset, field + ".offset");
    }
    return p;
  }

  json parse(const std::string& text) const {
    return detail::parse_json_input<json>(text, source_);
  }

 private:
  std::string source_;
};

}  // namespace

PartnerMapping PartnerMapping::parse(const std::string& text,
                                     const std::string& source,
                                     const RobotModel& robot) {
  const RobotJsonReader reader(source);
  const json root = reader.parse(text);
  if (!root.is_object()) {
    reader.fail("mapping", "expected an object with pelvis, wrist, elbow, shoulder, found " +
                               detail::shown_json(root));
  }
  const char* const names[kNumDistancePoints] = {"pelvis", "wrist", "elbow", "shoulder"};
  PartnerMapping mapping;
  for (int k = 0; k < kNumDistancePoints; ++k) {
    const auto it = root.find(names[k]);
    if (it == root.end()) {
      reader.fail(names[k], "missing (the mapping needs pelvis, wrist, elbow and shoulder)");
    }
    mapping.points[std::size_t(k)] = reader.link_point(*it, names[k], robot);
  }
  return mapping;
}

PartnerMapping PartnerMapping::load(const std::string& path, const RobotModel& robot) {
  return parse(read_input_file(path, "partner mapping JSON", {}), path, robot);
}

Vector RobotTrajectory::at(double t) const {
  const Index n = times.size();
  if (n == 1 || t <= times[0]) return positions.col(0);
  if (t >= times[n - 1]) return positions.col(n - 1);
  const Index i = Index(std::upper_bound(times.data(), times.data() + n, t) - times.data()) - 1;
  const double s = (t - times[i]) / (times[i + 1] - times[i]);
  return (1.0 - s) * positions.col(i) + s * positions.col(i + 1);
}

RobotTrajectory robot_trajectory_from_table(const RobotModel& robot,
                                            const std::vector<std::string>& header,
                                            const Matrix& values,
                                            const std::vector<int>& lines,
                                            const std::string& source) {
  const std::string expected = "expected the header 'time," +
                               excerpt(names_excerpt(robot.dof_names()), 160) + "' (any order)";
  check_input(!header.empty(), source, ": no header line, ", expected);
  check_input(header[0] == "time", source, ":1: first column '", excerpt(header[0]),
              "', expected 'time' (s)");
  std::vector<int> column_of(std::size_t(robot.num_dofs()), -1);
  for (std::size_t c = 1; c < header.size(); ++c) {
    const int d = robot.dof_index(header[c]);
    check_input(d >= 0, source, ":1: column '", excerpt(header[c]), "' is not a movable joint of ",
                robot.source(), "; ", expected);
    check_input(column_of[std::size_t(d)] < 0, source, ":1: joint '", header[c], "' repeated");
    column_of[std::size_t(d)] = int(c);
  }
  for (int d = 0; d < robot.num_dofs(); ++d) {
    check_input(column_of[std::size_t(d)] >= 0, source, ":1: joint '",
                robot.dof_names()[std::size_t(d)], "' of ", robot.source(), " has no column; ",
                expected);
  }
  check_input(values.rows() >= 1, source, ": no frame");
  RobotTrajectory trajectory;
  trajectory.times = values.col(0);
  trajectory.positions.resize(robot.num_dofs(), values.rows());
  auto line = [&](Index r) {
    return std::size_t(r) < lines.size() ? lines[std::size_t(r)] : int(r) + 2;
  };
  for (Index r = 0; r < values.rows(); ++r) {
    check_input(std::abs(values(r, 0)) <= 1e6, source, ":", line(r), ":1: time ", values(r, 0),
                " s, expected at most 1e6 in magnitude");
    check_input(r == 0 || values(r, 0) > values(r - 1, 0), source, ":", line(r), ":1: time ",
                values(r, 0), " s is not after the previous row's ", r > 0 ? values(r - 1, 0) : 0.0,
                " (expected increasing times)");
    for (int d = 0; d < robot.num_dofs(); ++d) {
      const double v = values(r, column_of[std::size_t(d)]);
      const double lo = robot.lower()[d], hi = robot.upper()[d];
      check_input(v >= lo - 1e-9 && v <= hi + 1e-9 && std::abs(v) <= 1e3, source, ":", line(r), ":",
                  column_of[std::size_t(d)] + 1, ": ", robot.dof_names()[std::size_t(d)], " = ", v,
                  ", expected a value within its limits [", lo, ", ", hi, "]");
      trajectory.positions(d, r) = v;
    }
  }
  return trajectory;
}

RobotScenario RobotScenario::parse(const std::string& text,
                                   const std::string& source,
                                   const RobotModel& robot) {
  const RobotJsonReader reader(source);
  const json root = reader.parse(text);
  if (!root.is_object())
    reader.fail("scenario", "expected an object, found " + detail::shown_json(root));
  RobotScenario s;
  s.source = source;
  for (const auto& [key, value] : root.items()) {
    static const char* const known[] = {"description", "base",       "end_effector",
                                        "points",      "start_time", "move_duration",
                                        "pause",       "rate",       "seed"};
    if (std::find_if(std::begin(known), std::end(known), [&](const char* k) { return key == k; }) ==
        std::end(known)) {
      reader.fail(excerpt(key),
                  "unknown member (expected description, base, end_effector, "
                  "points, start_time, move_duration, pause, rate, seed)");
    }
    (void)value;
  }
  if (const auto base = root.find("base"); base != root.end()) {
    if (!base->is_object()) reader.fail("base", "expected {\"xyz\": [..], \"rpy\": [..]}");
    Vector3 xyz = Vector3::Zero(), rpy = Vector3::Zero();
    if (base->contains("xyz")) xyz = reader.triple((*base)["xyz"], "base.xyz");
    if (base->contains("rpy")) rpy = reader.triple((*base)["rpy"], "base.rpy");
    s.base.linear() = rotation_from_rpy(rpy[0], rpy[1], rpy[2]);
    s.base.translation() = xyz;
  }
  const auto ee = root.find("end_effector");
  if (ee == root.end()) reader.fail("end_effector", "missing (the link point that moves)");
  s.end_effector = reader.link_point(*ee, "end_effector", robot);
  const auto points = root.find("points");
  if (points == root.end() || !points->is_array() || points->size() < 1 || points->size() > 1000) {
    reader.fail("points", "missing or not an array of 1 to 1000 points [x, y, z] (world frame)");
  }
  for (std::size_t k = 0; k < points->size(); ++k) {
    s.points.push_back(reader.triple((*points)[k], "points[" + std::to_string(k) + "]"));
  }
  if (root.contains("start_time"))
    s.start_time = reader.number(root["start_time"], "start_time", -1e3, 1e3);
  if (root.contains("move_duration")) {
    s.move_duration = reader.number(root["move_duration"], "move_duration", 0.05, 1e3);
  }
  if (root.contains("pause")) s.pause = reader.number(root["pause"], "pause", 0.0, 1e3);
  if (root.contains("rate")) s.rate = reader.number(root["rate"], "rate", 1.0, 1000.0);
  s.seed = Vector::Zero(robot.num_dofs());
  for (int d = 0; d < robot.num_dofs(); ++d) {
    const double lo = robot.lower()[d], hi = robot.upper()[d];
    s.seed[d] = std::isfinite(lo) && std::isfinite(hi) ? 0.5 * (lo + hi) : std::clamp(0.0, lo, hi);
  }
  if (const auto seed = root.find("seed"); seed != root.end()) {
    if (!seed->is_object()) reader.fail("seed", "expected {\"joint name\": value, ...}");
    for (const auto& [name, value] : seed->items()) {
      const int d = robot.dof_index(name);
      if (d < 0) {
        reader.fail("seed." + excerpt(name), "not a movable joint of " + robot.source() +
                                                 " (joints: " + names_excerpt(robot.dof_names()) +
                                                 ")");
      }
      s.seed[d] = reader.number(value, "seed." + name, robot.lower()[d], robot.upper()[d]);
    }
  }
  return s;
}

RobotScenario RobotScenario::load(const std::string& path, const RobotModel& robot) {
  return parse(read_input_file(path, "robot scenario JSON", {}), path, robot);
}

void RobotIkOptions::validate() const {
  check_option(std::isfinite(damping) && damping > 0, "RobotIkOptions::damping = ", damping,
               ". Violated constraint: damping > 0");
  check_option(std::isfinite(tolerance) && tolerance > 0, "RobotIkOptions::tolerance = ", tolerance,
               ". Violated constraint: tolerance > 0");
  check_option(max_iterations >= 1, "RobotIkOptions::max_iterations = ", max_iterations,
               ". Violated constraint: max_iterations >= 1");
  check_option(std::isfinite(max_step) && max_step > 0, "RobotIkOptions::max_step = ", max_step,
               ". Violated constraint: max_step > 0");
  check_option(std::isfinite(posture_gain) && posture_gain >= 0 && posture_gain <= 1,
               "RobotIkOptions::posture_gain = ", posture_gain,
               ". Violated constraint: 0 <= posture_gain <= 1");
}

namespace {

// Damped least squares towards `target` from *q, within the joint limits; returns the final
// position error (m).
double solve_ik(const RobotModel& robot,
                const RobotScenario& s,
                const Vector3& target,
                const RobotIkOptions& o,
                Vector* q,
                std::vector<Isometry3>* poses) {
  const LinkPoint& ee = s.end_effector;
  double error = kInf;
  const double l2 = o.damping * o.damping;
  for (int it = 0; it <= o.max_iterations; ++it) {
    robot.link_poses(*q, s.base, poses);
    const Vector3 e = target - (*poses)[std::size_t(ee.link)] * ee.offset;
    error = e.norm();
    if (error <= o.tolerance || it == o.max_iterations) break;
    const Matrix j = robot.point_jacobian(*poses, *q, ee.link, ee.offset);
    const Eigen::Matrix3d a = j * j.transpose() + l2 * Eigen::Matrix3d::Identity();
    const Matrix pseudo_inverse = j.transpose() * a.ldlt().solve(Eigen::Matrix3d::Identity());
    // Damped least squares for the point, and in the null space of J a pull towards the
    // scenario's seed posture, so that the arm stays in the posture the scenario chose.
    // The pull stops half way through the iterations: the damped projector is not exact, and
    // the last iterations converge on the point alone.
    const double gain = 2 * it < o.max_iterations ? o.posture_gain : 0.0;
    const Vector pull = gain * (s.seed - *q);
    Vector dq = pseudo_inverse * e + pull - pseudo_inverse * (j * pull);
    const double largest = dq.cwiseAbs().maxCoeff();
    if (largest > o.max_step) dq *= o.max_step / largest;
    *q = (*q + dq).cwiseMax(robot.lower()).cwiseMin(robot.upper());
  }
  return error;
}

std::string point_text(const Vector3& p) {
  return detail::concat("(", p.x(), ", ", p.y(), ", ", p.z(), ")");
}

}  // namespace

RobotTrajectory generate_robot_motion(const RobotModel& robot,
                                      const RobotScenario& s,
                                      const RobotIkOptions& o) {
  o.validate();
  check_argument(s.end_effector.link >= 0 && s.end_effector.link < robot.num_links() &&
                     !s.points.empty() && s.seed.size() == robot.num_dofs(),
                 "generate_robot_motion: scenario not made for this robot");
  const std::string& ee_name = robot.link_names()[std::size_t(s.end_effector.link)];
  std::vector<Isometry3> poses;
  std::vector<double> times;
  std::vector<Vector> frames;
  Vector q = s.seed;
  const double first_error = solve_ik(robot, s, s.points[0], o, &q, &poses);
  check_input(first_error <= 10 * o.tolerance, s.source, ": points[0] ", point_text(s.points[0]),
              " is out of reach of link '", ee_name, "' (closest ", first_error,
              " m away); move the point or the base");
  double t = s.start_time;
  times.push_back(t);
  frames.push_back(q);
  const int steps = std::max(2, int(std::ceil(s.move_duration * s.rate)));
  for (std::size_t k = 1; k < s.points.size(); ++k) {
    const Vector3 &a = s.points[k - 1], &b = s.points[k];
    for (int i = 1; i <= steps; ++i) {
      const double tau = double(i) / steps;
      const double shape = tau * tau * tau * (10.0 + tau * (-15.0 + 6.0 * tau));
      const Vector3 target = a + shape * (b - a);
      const double error = solve_ik(robot, s, target, o, &q, &poses);
      check_input(error <= 10 * o.tolerance, s.source, ": points[", k, "] ", point_text(b),
                  " cannot be reached by link '", ee_name, "' along the straight line from points[",
                  k - 1, "] (", error, " m away at ", point_text(target),
                  "); move the point or the base");
      times.push_back(t + tau * s.move_duration);
      frames.push_back(q);
    }
    t += s.move_duration;
    if (s.pause > 0) {
      t += s.pause;
      times.push_back(t);
      frames.push_back(q);
    }
  }
  RobotTrajectory trajectory;
  trajectory.base = s.base;
  trajectory.times = Eigen::Map<const Vector>(times.data(), Index(times.size()));
  trajectory.positions.resize(robot.num_dofs(), Index(frames.size()));
  for (std::size_t f = 0; f < frames.size(); ++f) trajectory.positions.col(Index(f)) = frames[f];
  return trajectory;
}

PartnerState robot_partner_state(const RobotModel& robot,
                                 const PartnerMapping& mapping,
                                 const Vector& q,
                                 const Isometry3& base) {
  std::vector<Isometry3> poses;
  robot.link_poses(q, base, &poses);
  PartnerState state;
  for (int k = 0; k < kNumDistancePoints; ++k) {
    const LinkPoint& p = mapping.points[std::size_t(k)];
    state.points[std::size_t(k)] = poses[std::size_t(p.link)] * p.offset;
  }
  state.shapes.reserve(robot.shapes().size());
  for (const RobotShape& shape : robot.shapes()) {
    const Isometry3& pose = poses[std::size_t(shape.link)];
    Obstacle placed = shape.local;
    placed.position = pose * shape.local.position;
    placed.rotation = pose.linear() * shape.local.rotation;
    state.shapes.push_back(std::move(placed));
  }
  return state;
}

RobotPartner::RobotPartner(std::shared_ptr<const RobotModel> robot,
                           PartnerMapping mapping,
                           RobotTrajectory trajectory)
    : robot_(std::move(robot)), mapping_(mapping), trajectory_(std::move(trajectory)) {
  check_argument(robot_ != nullptr, "RobotPartner: no robot");
  check_input(trajectory_.times.size() >= 1 &&
                  trajectory_.positions.cols() == trajectory_.times.size() &&
                  trajectory_.positions.rows() == robot_->num_dofs(),
              robot_->source(), ": robot motion of ", trajectory_.positions.cols(), " frame(s) of ",
              trajectory_.positions.rows(), " joints, expected at least 1 frame of ",
              robot_->num_dofs(), " joints");
  for (const LinkPoint& p : mapping_.points) {
    check_argument(p.link >= 0 && p.link < robot_->num_links(), "RobotPartner: mapping link ",
                   p.link, " not in the robot");
  }
}

PartnerState RobotPartner::state_at(double t) const {
  return robot_partner_state(*robot_, mapping_, trajectory_.at(t), trajectory_.base);
}

}  // namespace reachcast
