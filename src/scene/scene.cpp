#include "reachcast/scene/scene.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <map>

#include <nlohmann/json.hpp>

#include "../core/detail/json_input.hpp"
#include "reachcast/core/error.hpp"
#include "reachcast/core/input.hpp"

namespace reachcast {
namespace {

using nlohmann::json;

constexpr const char* kValidShapes = "box, cylinder, sphere, capsule";

std::string shown(const json& value) { return detail::shown_json(value); }

// Validates one scene file; every message is "<file>: <field path>: <what was found/expected>".
class SceneReader {
 public:
  explicit SceneReader(const std::string& file) : file_(file) {}

  [[noreturn]] void fail(const std::string& field, const std::string& what) const {
    throw InputError(file_ + ": " + field + ": " + what);
  }

  const json& member(const json& object,
                     const std::string& path,
                     const char* key,
                     const char* needed_for) const {
    auto it = object.find(key);
    if (it == object.end()) fail(path + "." + key, std::string("missing (") + needed_for + ")");
    return *it;
  }

  enum class Sign { any, positive, non_negative };

  // Every number of a scene is a length (m) or an angle (rad), at most kMaxCoordinate in
  // magnitude.
  double number(const json& value, const std::string& field, Sign sign) const {
    const std::string limit = detail::concat(kMaxCoordinate);
    const std::string expected = sign == Sign::positive ? "expected a number in (0, " + limit + "]"
                                 : sign == Sign::non_negative
                                     ? "expected a number in [0, " + limit + "]"
                                     : "expected a number in [-" + limit + ", " + limit + "]";
    const bool ok = value.is_number() && std::isfinite(value.get<double>()) &&
                    std::abs(value.get<double>()) <= kMaxCoordinate &&
                    (sign != Sign::positive || value.get<double>() > 0.0) &&
                    (sign != Sign::non_negative || value.get<double>() >= 0.0);
    if (!ok) fail(field, expected + ", found " + shown(value));
    return value.get<double>();
  }

  Vector3 triple(const json& value, const std::string& field, bool positive) const {
    const std::string expected =
        positive ? "expected 3 positive numbers" : "expected an array of 3 numbers";
    const Sign sign = positive ? Sign::positive : Sign::any;
    if (!value.is_array()) fail(field, expected + ", found " + shown(value));
    if (value.size() != 3) fail(field, expected + ", found " + shown(value));
    Vector3 v;
    for (int k = 0; k < 3; ++k) {
      v[k] = number(value[k], field + "[" + std::to_string(k) + "]", sign);
    }
    return v;
  }

  void check_units(const json& root) const {
    auto it = root.find("units");
    if (it == root.end()) return;
    if (!it->is_object())
      fail("units",
           "expected an object {\"length\": \"m\", \"angle\": \"rad\"}, found " + shown(*it));
    for (const auto& [key, want] :
         {std::pair<const char*, const char*>{"length", "m"}, {"angle", "rad"}}) {
      auto u = it->find(key);
      if (u != it->end() && !(u->is_string() && u->get<std::string>() == want)) {
        fail(std::string("units.") + key,
             std::string("expected \"") + want + "\" (SI units only), found " + shown(*u));
      }
    }
  }

  Obstacle obstacle(const json& item, const std::string& path) const {
    if (!item.is_object())
      fail(path, "expected an object {name, shape, ...}, found " + shown(item));
    Obstacle o;
    const json& name = member(item, path, "name", "every obstacle needs a unique name");
    if (!name.is_string() || name.get<std::string>().empty()) {
      fail(path + ".name", "expected a non-empty string, found " + shown(name));
    }
    o.name = name.get<std::string>();

    const json& shape = member(item, path, "shape", kValidShapes);
    const std::string shape_name =
        shape.is_string() ? excerpt(shape.get<std::string>()) : shown(shape);
    std::vector<const char*> keys = {"name", "shape", "xyz", "rpy", "description"};
    if (shape_name == "box") {
      o.shape = ShapeType::box;
      o.size = triple(member(item, path, "size", "a box needs \"size\": its 3 full extents"),
                      path + ".size", true);
      keys.push_back("size");
    } else if (shape_name == "cylinder" || shape_name == "capsule") {
      o.shape = shape_name == "cylinder" ? ShapeType::cylinder : ShapeType::capsule;
      const char* needs = o.shape == ShapeType::cylinder
                              ? "a cylinder needs \"radius\" and \"length\""
                              : "a capsule needs \"radius\" and \"length\"";
      o.radius = number(member(item, path, "radius", needs), path + ".radius", Sign::positive);
      // A capsule of zero length is a ball; a cylinder of zero length has no volume.
      o.length = number(member(item, path, "length", needs), path + ".length",
                        o.shape == ShapeType::capsule ? Sign::non_negative : Sign::positive);
      keys.insert(keys.end(), {"radius", "length"});
    } else if (shape_name == "sphere") {
      o.shape = ShapeType::sphere;
      o.radius = number(member(item, path, "radius", "a sphere needs \"radius\""), path + ".radius",
                        Sign::positive);
      keys.push_back("radius");
    } else {
      fail(path + ".shape", "unknown shape " + shown(shape) + " (valid: " + kValidShapes + ")");
    }
    o.position = triple(member(item, path, "xyz", "the centre in the world frame, metres"),
                        path + ".xyz", false);
    auto rpy = item.find("rpy");
    if (rpy != item.end()) {
      const Vector3 a = triple(*rpy, path + ".rpy", false);
      o.rotation = rotation_from_rpy(a[0], a[1], a[2]);
    }
    // Unknown members are usually typos ("sise", "radious") that would otherwise go unnoticed.
    for (auto it = item.begin(); it != item.end(); ++it) {
      if (std::find(keys.begin(), keys.end(), it.key()) == keys.end()) {
        std::string valid;
        for (const char* k : keys) valid += (valid.empty() ? "" : ", ") + std::string(k);
        fail(path, "unknown member \"" + excerpt(it.key()) + "\" (valid for a " + shape_name +
                       ": " + valid + ")");
      }
    }
    return o;
  }

  std::vector<Obstacle> read(const json& root) const {
    if (!root.is_object()) {
      throw InputError(file_ + ": expected a JSON object with an \"obstacles\" array, found " +
                       shown(root));
    }
    check_units(root);
    auto list = root.find("obstacles");
    if (list == root.end()) {
      fail("obstacles", "missing (expected \"obstacles\": [{\"name\", \"shape\", ...}, ...])");
    }
    if (!list->is_array()) fail("obstacles", "expected an array, found " + shown(*list));
    if (list->size() > std::size_t(kMaxObstacles)) {
      fail("obstacles", detail::concat("found ", list->size(),
                                       " obstacles, more than the limit of ", kMaxObstacles));
    }
    std::vector<Obstacle> obstacles;
    std::map<std::string, size_t> seen;
    for (size_t i = 0; i < list->size(); ++i) {
      const std::string path = "obstacles[" + std::to_string(i) + "]";
      Obstacle o = obstacle((*list)[i], path);
      auto [it, inserted] = seen.emplace(o.name, i);
      if (!inserted) {
        fail(path + ".name", "duplicate name \"" + excerpt(o.name) + "\" (also obstacles[" +
                                 std::to_string(it->second) + "]); names must be unique");
      }
      obstacles.push_back(std::move(o));
    }
    return obstacles;
  }

 private:
  const std::string& file_;
};

}  // namespace

Scene::Scene(std::vector<Obstacle> obstacles) : obstacles_(std::move(obstacles)) {}

Scene Scene::load(const std::string& path) {
  return parse(read_input_file(path, "scene JSON", {kMaxJsonBytes}), path);
}

Scene Scene::parse(const std::string& text, const std::string& source) {
  const json root = detail::parse_json_input<json>(text, source);
  return Scene(SceneReader(source).read(root));
}

double Scene::signed_distance(const Vector3& point, int skip, int* nearest) const {
  double best = std::numeric_limits<double>::infinity();
  int best_index = -1;
  for (int i = 0; i < int(obstacles_.size()); ++i) {
    if (i == skip) continue;
    const double d = obstacles_[i].signed_distance(point);
    if (d < best) {
      best = d;
      best_index = i;
    }
  }
  if (nearest) *nearest = best_index;
  return best;
}

int Scene::nearest_obstacle(const Vector3& point) const {
  int index = -1;
  signed_distance(point, -1, &index);
  return index;
}

PartnerBody partner_body(const HumanModel& model, const KinematicsData& partner) {
  const BodyDimensions& b = model.body();
  PartnerBody body;
  const Vector3& pelvis = partner.point(Point::pelvis);
  // The pelvis frame's z axis: PelvisRotZ turns about it, so its joint frame already has it.
  const Vector3 up = partner.joint_rotation[dof::kPelvisRotZ].col(2);
  const double pelvis_half = 0.5 * std::max(0.0, b.pelvis_length - 2.0 * b.pelvis_radius);
  body[int(PartnerPart::pelvis)] = {pelvis - pelvis_half * up, pelvis + pelvis_half * up,
                                    b.pelvis_radius};
  const Vector3& torso = partner.point(Point::torso);
  body[int(PartnerPart::torso)] = {torso, torso + b.torso_length * partner.torso_rotation.col(2),
                                   b.torso_radius};
  const Vector3 head = torso + partner.torso_rotation * b.head_offset;
  body[int(PartnerPart::head)] = {head, head, b.head_radius};
  body[int(PartnerPart::upper_arm)] = {partner.point(Point::shoulder), partner.point(Point::elbow),
                                       b.upper_arm_radius};
  body[int(PartnerPart::forearm)] = {partner.point(Point::elbow), partner.point(Point::wrist),
                                     b.forearm_radius};
  body[int(PartnerPart::hand)] = {partner.point(Point::wrist), partner.point(Point::palm),
                                  b.hand_radius};
  return body;
}

double signed_distance(const PartnerBody& body, const Vector3& point) {
  double best = std::numeric_limits<double>::infinity();
  for (const Capsule& c : body) best = std::min(best, signed_distance(c, point));
  return best;
}

namespace {

int spheres_for(double length, double radius) {
  return std::max(2, int(std::ceil(length / radius)) + 1);
}

void fill_segment(const Vector3& start, const Vector3& end, double radius, int count, Sphere* out) {
  for (int k = 0; k < count; ++k) {
    const double t = count > 1 ? double(k) / double(count - 1) : 0.0;
    out[k].centre = start + t * (end - start);
    out[k].radius = radius;
  }
}

}  // namespace

ArmSphereLayout arm_sphere_layout(const HumanModel& model) {
  const BodyDimensions& b = model.body();
  check_input(b.upper_arm_radius > 0 && b.forearm_radius > 0 && b.hand_radius > 0, model.source(),
              ": the arm's collision radii must be positive (rHumerus, rRadius, rHand), found ",
              b.upper_arm_radius, ", ", b.forearm_radius, ", ", b.hand_radius);
  KinematicsData fk;
  forward_kinematics(model, model.resting_posture(), &fk);
  auto length = [&](Point from, Point to) { return (fk.point(to) - fk.point(from)).norm(); };
  ArmSphereLayout layout;
  layout.upper_arm = spheres_for(length(Point::shoulder, Point::elbow), b.upper_arm_radius);
  layout.forearm = spheres_for(length(Point::elbow, Point::wrist), b.forearm_radius);
  layout.hand = spheres_for(length(Point::wrist, Point::palm), b.hand_radius);
  layout.radius[0] = b.upper_arm_radius;
  layout.radius[1] = b.forearm_radius;
  layout.radius[2] = b.hand_radius;
  layout.largest_radius = std::max({b.upper_arm_radius, b.forearm_radius, b.hand_radius});
  return layout;
}

void arm_spheres(const HumanModel& model,
                 const ArmSphereLayout& layout,
                 const KinematicsData& fk,
                 Sphere* spheres) {
  static_assert(sizeof(fk.points) == 3 * kNumPoints * sizeof(double));
  arm_spheres(model, layout, fk.points[0].data(), spheres);
}

void arm_spheres(const HumanModel&,
                 const ArmSphereLayout& layout,
                 const double* joint_centres,
                 Sphere* spheres) {
  for (int s = 0; s < 3; ++s) arm_segment_spheres(layout, joint_centres, s, spheres);
}

void arm_segment_spheres(const ArmSphereLayout& layout,
                         const double* joint_centres,
                         int segment,
                         Sphere* spheres) {
  const auto point = [&](Point p) { return Eigen::Map<const Vector3>(joint_centres + 3 * int(p)); };
  constexpr Point kEnds[4] = {Point::shoulder, Point::elbow, Point::wrist, Point::palm};
  const int first[4] = {0, layout.upper_arm, layout.first_hand(), layout.total()};
  fill_segment(point(kEnds[segment]), point(kEnds[segment + 1]), layout.radius[segment],
               first[segment + 1] - first[segment], spheres + first[segment]);
}

}  // namespace reachcast
