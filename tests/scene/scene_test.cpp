#include "reachcast/scene/scene.hpp"

#include <unistd.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <initializer_list>
#include <set>
#include <string>

#include <gtest/gtest.h>

#include "reachcast/core/error.hpp"
#include "reachcast/core/input.hpp"
#include "support/data.hpp"
#include "support/tolerance.hpp"

namespace reachcast {
namespace {

namespace fs = std::filesystem;
using testing::read_numbers;
using testing::shared_data;

fs::path scene_file() { return shared_data() / "tro2016" / "scene.json"; }

// Writes `text` to a file unique to this test and process.
fs::path write_temp(const std::string& text) {
  const auto* info = ::testing::UnitTest::GetInstance()->current_test_info();
  const fs::path path = fs::temp_directory_path() / ("reachcast_" + std::string(info->name()) +
                                                     "_" + std::to_string(::getpid()) + ".json");
  std::ofstream(path) << text;
  return path;
}

// Loading must throw one line naming the file and every expected part.
void expect_error(const fs::path& path, std::initializer_list<const char*> parts) {
  try {
    Scene::load(path.string());
    ADD_FAILURE() << "no error for " << path;
  } catch (const InputError& e) {
    const std::string message = e.what();
    EXPECT_NE(message.find(path.string()), std::string::npos) << message;
    EXPECT_EQ(message.find('\n'), std::string::npos) << message;
    for (const char* part : parts) EXPECT_NE(message.find(part), std::string::npos) << message;
  }
}

void expect_error(const std::string& json, std::initializer_list<const char*> parts) {
  const fs::path path = write_temp(json);
  expect_error(path, parts);
  fs::remove(path);
}

std::string one(const std::string& obstacle) { return R"({"obstacles": [)" + obstacle + "]}"; }

TEST(SceneJson, ErrorsNameTheFileAndTheField) {
  expect_error(fs::temp_directory_path() / "reachcast_no_such_scene.json", {"cannot open"});
  expect_error(std::string("{\n  \"obstacles\": [\n    {\"name\": \"a\",, }\n  ]\n}"),
               {"invalid JSON", "line 3"});
  expect_error(std::string(R"({"description": "no list"})"), {"obstacles: missing"});
  expect_error(std::string(R"({"obstacles": {"name": "a"}})"), {"obstacles: expected an array"});
  expect_error(one(R"({"name": "a", "shape": "cone", "radius": 1, "xyz": [0, 0, 0]})"),
               {"obstacles[0].shape", "\"cone\"", "box, cylinder, sphere, capsule"});
  expect_error(one(R"({"name": "a", "shape": "box", "size": [1, 2], "xyz": [0, 0, 0]})"),
               {"obstacles[0].size", "expected 3 positive numbers, found an array of 2 elements"});
  expect_error(one(R"({"name": "a", "shape": "box", "size": [1, 0, 2], "xyz": [0, 0, 0]})"),
               {"obstacles[0].size[1]", "(0, 100]", "found 0"});
  expect_error(one(R"({"name": "a", "shape": "sphere", "radius": -0.1, "xyz": [0, 0, 0]})"),
               {"obstacles[0].radius", "(0, 100]", "-0.1"});
  expect_error(one(R"({"name": "a", "shape": "capsule", "radius": 0.1, "length": -1,
                       "xyz": [0, 0, 0]})"),
               {"obstacles[0].length", "[0, 100]"});
  expect_error(one(R"({"name": "a", "shape": "sphere", "radius": 1, "xyz": [0, "x", 0]})"),
               {"obstacles[0].xyz[1]", "expected a number", "\"x\""});
  expect_error(one(R"({"name": "a", "shape": "cylinder", "length": 1, "xyz": [0, 0, 0]})"),
               {"obstacles[0].radius: missing", "cylinder"});
  expect_error(one(R"({"name": "a", "shape": "box", "sise": [1, 1, 1], "size": [1, 1, 1],
                       "xyz": [0, 0, 0]})"),
               {"obstacles[0]", "unknown member \"sise\""});
  expect_error(one(R"({"name": "a", "shape": "sphere", "radius": 1, "xyz": [0, 0, 0]},
                      {"name": "a", "shape": "sphere", "radius": 1, "xyz": [1, 0, 0]})"),
               {"obstacles[1].name", "duplicate", "obstacles[0]"});
  expect_error(std::string(R"({"units": {"length": "mm"}, "obstacles": []})"),
               {"units.length", "\"m\"", "\"mm\""});
}

TEST(SceneJson, InputBeyondTheReadersLimitsIsRefused) {
  expect_error(R"({"obstacles": )" + std::string(100000, '[') + std::string(100000, ']') + "}",
               {"nested deeper than the limit of 64 levels", "line 1, column 78"});
  expect_error(one(R"({"name": "a", "shape": "sphere", "radius": 0.1, "xyz": [1e400, 0, 0]})"),
               {"invalid JSON", "out of the range of a double"});
  std::string many;
  for (int i = 0; i <= kMaxObstacles; ++i) {
    many += (i ? ", " : "") + std::string(R"({"name": "b)") + std::to_string(i) +
            R"(", "shape": "sphere", "radius": 0.1, "xyz": [0, 0, 0]})";
  }
  expect_error(one(many), {"obstacles: found 1001 obstacles, more than the limit of 1000"});
  expect_error(one(R"({"name": "a", "shape": "sphere", "radius": 0.1, "xyz": [0, 1000, 0]})"),
               {"obstacles[0].xyz[1]", "[-100, 100]", "1000"});
  expect_error(one(R"({"name": "a", "shape": "box", "size": [1, 200, 1], "xyz": [0, 0, 0]})"),
               {"obstacles[0].size[1]", "(0, 100]"});
  expect_error(one(R"({"name": "a", "shape": "box", "size": [1, 1, 1], "xyz": [0, 0, 0],
                       "rpy": [0, 0, -1e300]})"),
               {"obstacles[0].rpy[2]", "[-100, 100]"});
  expect_error(fs::temp_directory_path(), {"is a folder, expected a scene JSON file"});
}

// A huge value is echoed as an excerpt with its length, never whole or recursively.
TEST(SceneJson, MessagesEchoOnlyAnExcerpt) {
  const std::string name(5'000'000, 'n');
  const std::string obstacle =
      R"({"name": ")" + name + R"(", "shape": "sphere", "radius": 1, "xyz": [0, 0, 0]})";
  const fs::path path = write_temp(one(obstacle + ", " + obstacle));
  try {
    Scene::load(path.string());
    ADD_FAILURE() << "no error";
  } catch (const InputError& e) {
    const std::string message = e.what();
    EXPECT_LT(message.size(), 300u) << message.substr(0, 300);
    EXPECT_NE(message.find("(5000000 characters)"), std::string::npos) << message;
  }
  fs::remove(path);
  expect_error(one(R"({"name": "a", "shape": "sphere", "radius": 1, "xyz": [[[[0]]], 0, 0]})"),
               {"obstacles[0].xyz[0]", "found an array of 1 elements"});
}

TEST(SceneJson, ParseReadsTextAsLoadReadsTheFile) {
  REACHCAST_REQUIRE_DATA();
  std::ifstream in(scene_file());
  const std::string text(std::istreambuf_iterator<char>(in), {});
  const Scene parsed = Scene::parse(text, "text");
  const Scene loaded = Scene::load(scene_file().string());
  ASSERT_EQ(parsed.obstacles().size(), loaded.obstacles().size());
  for (size_t i = 0; i < parsed.obstacles().size(); ++i) {
    EXPECT_EQ(parsed.obstacles()[i].name, loaded.obstacles()[i].name);
    EXPECT_EQ(parsed.obstacles()[i].position, loaded.obstacles()[i].position);
  }
}

TEST(SceneJson, AllShapesLoadWithTheirDimensions) {
  const fs::path path = write_temp(R"({"units": {"length": "m", "angle": "rad"}, "obstacles": [
      {"name": "b", "shape": "box", "size": [0.2, 0.4, 0.6], "xyz": [1, 2, 3], "rpy": [0, 0, 0]},
      {"name": "c", "shape": "cylinder", "radius": 0.1, "length": 0.5, "xyz": [0, 0, 0]},
      {"name": "s", "shape": "sphere", "radius": 0.3, "xyz": [0, 0, 1]},
      {"name": "k", "shape": "capsule", "radius": 0.05, "length": 0, "xyz": [0, 1, 0]}]})");
  const Scene scene = Scene::load(path.string());
  fs::remove(path);
  ASSERT_EQ(scene.obstacles().size(), 4u);
  EXPECT_EQ(scene.obstacles()[0].shape, ShapeType::box);
  EXPECT_NEAR(scene.obstacles()[0].signed_distance(Vector3(1, 2, 3)), -0.1, testing::kUlps);
  EXPECT_EQ(scene.obstacles()[1].shape, ShapeType::cylinder);
  EXPECT_NEAR(scene.obstacles()[1].signed_distance(Vector3(0, 0, 0.45)), 0.2, testing::kUlps);
  EXPECT_NEAR(scene.obstacles()[2].signed_distance(Vector3(0, 0, 2)), 0.7, testing::kUlps);
  EXPECT_NEAR(scene.obstacles()[3].signed_distance(Vector3(0, 1, 1)), 0.95, testing::kUlps);
}

// The centre of a box lies inside by its smallest half extent; a point just above the top of a
// target box is closest to that box.
TEST(Scene, RealSceneHasTheTableAndSixBoxes) {
  REACHCAST_REQUIRE_DATA();
  const Scene scene = Scene::load(scene_file().string());
  ASSERT_EQ(scene.obstacles().size(), 7u);
  std::set<std::string> names;
  for (int i = 0; i < 7; ++i) {
    const Obstacle& o = scene.obstacles()[i];
    EXPECT_EQ(o.shape, ShapeType::box) << o.name;
    names.insert(o.name);
    EXPECT_NEAR(o.signed_distance(o.position), -0.5 * o.size.minCoeff(), testing::kRoundoff)
        << o.name;
    EXPECT_NEAR((o.rotation.transpose() * o.rotation - Matrix3::Identity()).norm(), 0.0,
                testing::kRoundoff);
  }
  EXPECT_EQ(names.size(), 7u);
  for (int i = 1; i < 7; ++i) {
    const Obstacle& o = scene.obstacles()[i];
    const Vector3 above = o.position + o.rotation * Vector3(0, 0, 0.5 * o.size.z() + 0.01);
    int nearest = -2;
    EXPECT_NEAR(scene.signed_distance(above, -1, &nearest), 0.01, testing::kRoundoff) << o.name;
    EXPECT_EQ(nearest, i) << o.name;
    EXPECT_EQ(scene.nearest_obstacle(above), i) << o.name;
    // Skipping the holding box: the next obstacle is farther.
    int other = -2;
    EXPECT_GT(scene.signed_distance(above, i, &other), 0.01) << o.name;
    EXPECT_NE(other, i);
    EXPECT_GE(other, 0);
  }
}

TEST(Scene, EmptySceneIsInfinitelyFar) {
  const Scene scene;
  int nearest = 5;
  EXPECT_EQ(scene.signed_distance(Vector3::Zero(), -1, &nearest),
            std::numeric_limits<double>::infinity());
  EXPECT_EQ(nearest, -1);
  EXPECT_EQ(scene.nearest_obstacle(Vector3::Zero()), -1);
}

Configuration config_from_row(const std::vector<double>& row) {
  Configuration q;
  for (int i = 0; i < kNumDof; ++i) q[i] = row.at(dof_csv_columns()[i]);
  return q;
}

// A recorded partner frame: every capsule ends on the FK joint centres, with the model's radii.
TEST(PartnerBody, CapsulesSitOnTheJointCentres) {
  REACHCAST_REQUIRE_DATA();
  const HumanModel model = HumanModel::load_default();
  const auto files = testing::csv_files(testing::tro_training() / "human_two");
  ASSERT_FALSE(files.empty());
  const auto rows = read_numbers(files.front());
  KinematicsData fk;
  forward_kinematics(model, config_from_row(rows[rows.size() / 2]), &fk);
  const PartnerBody body = partner_body(model, fk);
  const BodyDimensions& b = model.body();
  auto part = [&](PartnerPart p) -> const Capsule& { return body[int(p)]; };
  auto expect_at = [](const Vector3& actual, const Vector3& expected, const char* what) {
    EXPECT_LT((actual - expected).norm(), 1e-12) << what;
  };

  const Capsule& pelvis = part(PartnerPart::pelvis);
  expect_at(0.5 * (pelvis.a + pelvis.b), fk.point(Point::pelvis), "pelvis centre");
  EXPECT_NEAR((pelvis.b - pelvis.a).head<2>().norm(), 0.0, testing::kRoundoff)
      << "pelvis is vertical";
  EXPECT_NEAR((pelvis.b - pelvis.a).norm(), std::max(0.0, b.pelvis_length - 2 * b.pelvis_radius),
              1e-12);
  EXPECT_EQ(pelvis.radius, b.pelvis_radius);

  const Capsule& torso = part(PartnerPart::torso);
  expect_at(torso.a, fk.point(Point::torso), "torso start");
  EXPECT_NEAR((torso.b - torso.a).norm(), b.torso_length, testing::kRoundoff);
  EXPECT_GT((torso.b - torso.a).z(), 0.8 * b.torso_length) << "torso points up";
  EXPECT_EQ(torso.radius, b.torso_radius);

  const Capsule& head = part(PartnerPart::head);
  EXPECT_EQ(head.a, head.b);
  EXPECT_NEAR((head.a - fk.point(Point::torso)).norm(), b.head_offset.norm(), testing::kRoundoff);
  EXPECT_EQ(head.radius, b.head_radius);

  expect_at(part(PartnerPart::upper_arm).a, fk.point(Point::shoulder), "upper arm start");
  expect_at(part(PartnerPart::upper_arm).b, fk.point(Point::elbow), "upper arm end");
  expect_at(part(PartnerPart::forearm).a, fk.point(Point::elbow), "forearm start");
  expect_at(part(PartnerPart::forearm).b, fk.point(Point::wrist), "forearm end");
  expect_at(part(PartnerPart::hand).a, fk.point(Point::wrist), "hand start");
  expect_at(part(PartnerPart::hand).b, fk.point(Point::palm), "hand end");
  EXPECT_EQ(part(PartnerPart::upper_arm).radius, b.upper_arm_radius);
  EXPECT_EQ(part(PartnerPart::forearm).radius, b.forearm_radius);
  EXPECT_EQ(part(PartnerPart::hand).radius, b.hand_radius);

  // The body distance is the minimum over capsules: at the elbow at least the upper arm's depth.
  EXPECT_LE(signed_distance(body, fk.point(Point::elbow)), -b.upper_arm_radius + 1e-12);
  const Vector3 far = fk.point(Point::pelvis) + Vector3(5, 0, 0);
  double expected = std::numeric_limits<double>::infinity();
  for (const Capsule& c : body) expected = std::min(expected, signed_distance(c, far));
  EXPECT_EQ(signed_distance(body, far), expected);
}

// Spheres start and end on the joint centres and leave no gap along any segment, on recorded
// configurations whose segment lengths differ from the nominal ones.
TEST(ArmSpheres, CoverEachSegmentFromJointCentreToJointCentre) {
  REACHCAST_REQUIRE_DATA();
  const HumanModel model = HumanModel::load_default();
  const ArmSphereLayout layout = arm_sphere_layout(model);
  EXPECT_GE(layout.upper_arm, 2);
  EXPECT_GE(layout.forearm, 2);
  EXPECT_GE(layout.hand, 2);
  const BodyDimensions& b = model.body();
  {  // Nominal (resting) lengths: spacing at most one radius.
    KinematicsData rest;
    forward_kinematics(model, model.resting_posture(), &rest);
    const auto spacing = [&](Point from, Point to, int n) {
      return (rest.point(to) - rest.point(from)).norm() / (n - 1);
    };
    EXPECT_LE(spacing(Point::shoulder, Point::elbow, layout.upper_arm), b.upper_arm_radius);
    EXPECT_LE(spacing(Point::elbow, Point::wrist, layout.forearm), b.forearm_radius);
    EXPECT_LE(spacing(Point::wrist, Point::palm, layout.hand), b.hand_radius);
    EXPECT_GT(spacing(Point::shoulder, Point::elbow, layout.upper_arm - 1), b.upper_arm_radius)
        << "one sphere fewer would not do: the count is the smallest";
  }
  const auto files = testing::csv_files(testing::tro_training() / "human_one");
  ASSERT_FALSE(files.empty());
  std::vector<Sphere> spheres(layout.total() + 1);
  spheres.back().radius = -1;  // sentinel: arm_spheres must not write past total()
  for (size_t f = 0; f < files.size(); f += 9) {
    const auto rows = read_numbers(files[f]);
    for (size_t r = 0; r < rows.size(); r += rows.size() / 4) {
      KinematicsData fk;
      forward_kinematics(model, config_from_row(rows[r]), &fk);
      arm_spheres(model, layout, fk, spheres.data());
      EXPECT_EQ(spheres.back().radius, -1);
      struct Segment {
        Point from, to;
        int first, count;
      };
      const Segment segments[] = {{Point::shoulder, Point::elbow, 0, layout.upper_arm},
                                  {Point::elbow, Point::wrist, layout.upper_arm, layout.forearm},
                                  {Point::wrist, Point::palm, layout.first_hand(), layout.hand}};
      for (const Segment& s : segments) {
        const Vector3 a = fk.point(s.from), e = fk.point(s.to);
        EXPECT_LT((spheres[s.first].centre - a).norm(), 1e-12);
        EXPECT_LT((spheres[s.first + s.count - 1].centre - e).norm(), 1e-12);
        for (int k = 0; k <= 200; ++k) {
          const Vector3 p = a + (k / 200.0) * (e - a);
          double gap = std::numeric_limits<double>::infinity();
          for (int i = s.first; i < s.first + s.count; ++i) {
            gap = std::min(gap, signed_distance(spheres[i], p));
          }
          EXPECT_LE(gap, 0.0) << files[f] << " segment point " << k;
        }
      }
    }
  }
}

}  // namespace
}  // namespace reachcast
