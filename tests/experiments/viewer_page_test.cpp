// The viewer page: its bodies are the model's forward kinematics, the embedded JSON holds every
// frame at the stated precision and every online update of a stream, nothing in the page refers
// outside it, bad input is refused.
#include "reachcast/experiments/viewer_page.hpp"

#include <filesystem>
#include <fstream>
#include <string>

#include <unistd.h>

#include <gmock/gmock.h>
#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "reachcast/core/error.hpp"
#include "reachcast/features/feature_set.hpp"
#include "reachcast/model/kinematics.hpp"
#include "reachcast/prediction/online.hpp"
#include "reachcast/prediction/stream.hpp"
#include "support/data.hpp"

namespace reachcast {
namespace {

namespace fs = std::filesystem;
using ::testing::HasSubstr;

const fs::path kData = fs::path(REACHCAST_SOURCE_DIR) / "data" / "tro2016";

Recording active() {
  return read_configuration_csv((kData / "human_one" / "[0282-0414]_human1_.csv").string());
}
Recording partner() {
  return read_configuration_csv((kData / "human_two" / "[0282-0414]_human2_.csv").string());
}

/// The JSON of the page's data element, parsed.
nlohmann::json page_data(const std::string& page) {
  const std::string open = R"(<script type="application/json" id="reachcast-data">)";
  const auto begin = page.find(open);
  EXPECT_NE(begin, std::string::npos);
  const auto start = begin + open.size();
  const auto end = page.find("</script>", start);
  EXPECT_NE(end, std::string::npos);
  return nlohmann::json::parse(page.substr(start, end - start));
}

TEST(ViewerPage, ModelBodyIsTheForwardKinematicsAsPartnerCapsules) {
  const HumanModel model = HumanModel::load_default();
  const Recording r = active();
  const ViewerBody body = model_body(model, r, "recorded", ViewerRole::recorded);
  ASSERT_EQ(Index(body.time.size()), r.num_frames());
  ASSERT_EQ(body.points.cols(), r.num_frames());
  const auto index = [&](const std::string& name) {
    const auto it = std::find(body.point_names.begin(), body.point_names.end(), name);
    EXPECT_NE(it, body.point_names.end()) << name;
    return int(it - body.point_names.begin());
  };
  KinematicsData fk;
  for (Index f = 0; f < r.num_frames(); f += 10) {
    forward_kinematics(model, r.positions.col(f), &fk);
    for (const auto& [name, point] : {std::pair{"shoulder", Point::shoulder},
                                      {"elbow", Point::elbow},
                                      {"wrist", Point::wrist},
                                      {"palm", Point::palm},
                                      {"torso", Point::torso}}) {
      EXPECT_LT((body.points.block<3, 1>(3 * index(name), f) - fk.point(point)).norm(), 1e-12)
          << name << " frame " << f;
    }
    // Every link is the partner capsule of that configuration, so the page shows what the
    // planner keeps away from.
    const PartnerBody capsules = partner_body(model, fk);
    for (size_t k = 0; k < body.links.size(); ++k) {
      const ViewerLink& link = body.links[k];
      const Capsule& c = capsules[k];
      EXPECT_DOUBLE_EQ(link.radius, c.radius) << link.name;
      EXPECT_LT((body.points.block<3, 1>(3 * link.a, f) - c.a).norm(), 1e-12) << link.name;
      EXPECT_LT((body.points.block<3, 1>(3 * link.b, f) - c.b).norm(), 1e-12) << link.name;
    }
  }
  EXPECT_EQ(body.path_point, index("palm"));
}

TEST(ViewerPage, EmbedsEveryFrameOfEveryMotion) {
  if (!viewer_available()) GTEST_SKIP() << "built without the browser viewer";
  const HumanModel model = HumanModel::load_default();
  const Recording r = active(), p = partner();
  Recording prediction = resample(r, 0.01);
  const ViewerEpisode episode = recorded_episode(model, "pair", r, &p, {prediction}, {"resampled"});
  const Scene scene = Scene::load((kData / "scene.json").string());
  const std::string page = viewer_page("title", scene, {episode});

  const auto data = page_data(page);
  EXPECT_EQ(data["format"], "reachcast-viewer-1");
  ASSERT_EQ(data["obstacles"].size(), scene.obstacles().size());
  for (size_t k = 0; k < scene.obstacles().size(); ++k) {
    EXPECT_EQ(data["obstacles"][k]["name"], scene.obstacles()[k].name);
  }
  const auto& bodies = data["episodes"][0]["bodies"];
  ASSERT_EQ(bodies.size(), 3u);
  for (size_t b = 0; b < bodies.size(); ++b) {
    const ViewerBody& expected = episode.bodies[b];
    const auto& time = bodies[b]["time"];
    const auto& positions = bodies[b]["positions"];
    EXPECT_EQ(bodies[b]["label"], expected.label);
    ASSERT_EQ(time.size(), expected.time.size());
    ASSERT_EQ(positions.size(), size_t(expected.points.size()));
    for (size_t f = 0; f < time.size(); ++f) {
      EXPECT_NEAR(time[f].get<double>(), expected.time[f], 0.5e-5 + 1e-12);
    }
    // Frame-major: frame f, point p, axis c at 3·(f·P + p) + c.
    for (Index f = 0; f < expected.points.cols(); ++f) {
      for (Index row = 0; row < expected.points.rows(); ++row) {
        const size_t at = size_t(f * expected.points.rows() + row);
        EXPECT_NEAR(positions[at].get<double>(), expected.points(row, f), 0.5e-4 + 1e-12);
      }
    }
  }
  EXPECT_EQ(bodies[0]["role"], "recorded");
  EXPECT_EQ(bodies[1]["role"], "partner");
  EXPECT_EQ(bodies[2]["role"], "predicted");
  EXPECT_EQ(bodies[2]["time"].size(), size_t(prediction.num_frames()));
}

TEST(ViewerPage, NothingInThePageRefersOutsideIt) {
  if (!viewer_available()) GTEST_SKIP() << "built without the browser viewer";
  const HumanModel model = HumanModel::load_default();
  // A label that would end the data element if it were written as is.
  const ViewerEpisode episode =
      recorded_episode(model, "</script><!-- x", active(), nullptr, {active()}, {"<b>label</b>"});
  const std::string page = viewer_page("</script>", Scene{}, {episode});
  EXPECT_EQ(page_data(page)["episodes"][0]["name"], "</script><!-- x");
  EXPECT_EQ(page_data(page)["episodes"][0]["bodies"][1]["label"], "<b>label</b>");
  for (const char* external : {" src=", " href=", "<link", "@import", "<iframe"}) {
    EXPECT_EQ(page.find(external), std::string::npos) << external;
  }
}

TEST(ViewerPage, BodiesOfPointsOnlyAreShownAlike) {
  if (!viewer_available()) GTEST_SKIP() << "built without the browser viewer";
  // A joint-centre recording: shoulder, elbow, wrist and a hand marker, no model.
  ViewerBody body;
  body.label = "markers";
  body.time = {0.0, 0.01, 0.02};
  body.point_names = {"shoulder", "elbow", "wrist", "marker"};
  body.points = Matrix::Random(12, 3);
  body.links = {{"upper_arm", 0, 1, 0.05}, {"forearm", 1, 2, 0.04}, {"hand", 2, 3, 0.04}};
  body.path_point = 3;
  const auto data = page_data(viewer_page("points", Scene{}, {{"markers", {body}, {}}}));
  const auto& b = data["episodes"][0]["bodies"][0];
  EXPECT_EQ(b["points"].size(), 4u);
  EXPECT_EQ(b["positions"].size(), 36u);
  EXPECT_EQ(b["links"][2]["b"], 3);
  EXPECT_EQ(b["path"], 3);
}

TEST(ViewerPage, MalformedInputIsAnInputError) {
  const HumanModel model = HumanModel::load_default();
  Recording shorter = partner();
  shorter.positions.conservativeResize(Eigen::NoChange, shorter.num_frames() - 1);
  shorter.time.pop_back();
  try {
    recorded_episode(model, "pair", active(), &shorter, {}, {});
    FAIL() << "a partner of another length was accepted";
  } catch (const InputError& e) {
    EXPECT_THAT(e.what(), HasSubstr("[0282-0414]_human2_.csv"));
    EXPECT_THAT(e.what(), HasSubstr("[0282-0414]_human1_.csv"));
  }
  if (!viewer_available()) return;
  EXPECT_THROW(viewer_page("t", Scene{}, {}), InputError);
  const ViewerBody good = model_body(model, active(), "recorded", ViewerRole::recorded);
  ViewerBody backwards = good;
  backwards.time[2] = backwards.time[1];
  ViewerBody bad_link = good;
  bad_link.links[0].b = 99;
  ViewerBody bad_radius = good;
  bad_radius.links[1].radius = 0;
  ViewerBody bad_path = good;
  bad_path.path_point = 9;
  ViewerBody not_finite = good;
  not_finite.points(0, 3) = std::numeric_limits<double>::quiet_NaN();
  for (const ViewerBody& b : {backwards, bad_link, bad_radius, bad_path, not_finite}) {
    EXPECT_THROW(viewer_page("t", Scene{}, {{"e", {b}, {}}}), InputError);
  }
  EXPECT_NO_THROW(viewer_page("t", Scene{}, {{"e", {good}, {}}}));
}

// A folder per process and test (tests may run in parallel processes).
fs::path temp_dir() {
  const fs::path dir =
      fs::temp_directory_path() / ("reachcast_viewer_test_" + std::to_string(::getpid()) + "_" +
                                   ::testing::UnitTest::GetInstance()->current_test_info()->name());
  fs::create_directories(dir);
  return dir;
}

/// The updates of an online predictor over the embedded pair (a smoothness cost, fast plans).
std::vector<OnlineUpdate> streamed_updates(const HumanModel& model) {
  std::vector<Recording> actives;
  for (const auto& f : fs::directory_iterator(kData / "human_one")) {
    actives.push_back(read_configuration_csv(f.path().string()));
  }
  const Scene scene = Scene::load((kData / "scene.json").string());
  const FeatureSet set;
  Vector w = Vector::Zero(set.size());
  w[set.index("smoothness/task_length")] = 1.0;
  OnlineModel online;
  online.goals = candidate_goals(model, actives, &scene);
  online.duration = fit_duration_model(model, actives);
  online.beta = 20.0;
  OnlineOptions options;
  options.num_waypoints = 20;
  options.first_iterations = options.iterations = 3;
  const Recording a = active(), b = partner();
  OnlinePredictor predictor(model, FeatureWeights::from_vector(set, w), &scene, online,
                            JointLimits::load(default_limits_path()), options);
  return replay_recording(&predictor, a, &b);
}

TEST(ViewerPage, ReadsTheUpdatesOfAStreamAndEmbedsThem) {
  const HumanModel model = HumanModel::load_default();
  const std::vector<OnlineUpdate> updates = streamed_updates(model);
  ASSERT_GT(updates.size(), 3u);
  const fs::path file = temp_dir() / "stream.jsonl";
  {
    std::ofstream out(file);
    for (size_t u = 0; u < updates.size(); ++u) {
      out << update_json(updates[u]) << "\n";
      if (u == 1) out << stream_error_json(7, {2, "not a number"}) << "\n\n";  // skipped
    }
  }
  const std::vector<ViewerUpdate> read = read_stream_updates(file.string());
  ASSERT_EQ(read.size(), updates.size());
  for (size_t u = 0; u < read.size(); ++u) {
    const OnlineUpdate& e = updates[u];
    EXPECT_EQ(read[u].time, e.time);
    ASSERT_EQ(read[u].goal_names.size(), e.goals.size());
    for (size_t g = 0; g < e.goals.size(); ++g) {
      EXPECT_EQ(read[u].goal_names[g], e.goals[g].name);
      EXPECT_EQ(read[u].probabilities[g], e.goals[g].probability);
      EXPECT_EQ(read[u].goal_positions[g], e.goals[g].position);
    }
    EXPECT_EQ(read[u].most_likely, e.most_likely);
    const GoalForecast& best = e.goals[size_t(e.most_likely)];
    ASSERT_EQ(read[u].remainder_palm.cols(), best.palm.cols());
    EXPECT_EQ(read[u].remainder_palm, best.palm);
    ASSERT_EQ(read[u].remainder_time.size(), size_t(best.remainder.num_waypoints()));
    EXPECT_EQ(read[u].remainder_time.front(), e.time);
  }
  if (!viewer_available()) return;
  ViewerEpisode episode = recorded_episode(model, "pair", active(), nullptr, {}, {});
  episode.online = read;
  const auto data = page_data(viewer_page("t", Scene{}, {episode}));
  const auto& online = data["episodes"][0]["online"];
  ASSERT_EQ(online.size(), read.size());
  for (size_t u = 0; u < read.size(); ++u) {
    EXPECT_NEAR(online[u]["time"].get<double>(), read[u].time, 0.5e-5 + 1e-12);
    EXPECT_EQ(online[u]["most_likely"], read[u].most_likely);
    for (size_t g = 0; g < read[u].goal_names.size(); ++g) {
      EXPECT_NEAR(online[u]["goals"][g]["probability"].get<double>(), read[u].probabilities[g],
                  0.5e-4 + 1e-12);
    }
    ASSERT_EQ(online[u]["remainder"]["palm"].size(), size_t(3 * read[u].remainder_palm.cols()));
  }
}

TEST(ViewerPage, MalformedStreamOutputNamesTheLine) {
  const fs::path file = temp_dir() / "stream.jsonl";
  const std::string update =
      R"({"time": 0.5, "frames": 3, "goals": [{"name": "a", "position": [1, 2, 3], )"
      R"("probability": 1, "arrival_time": 1, "status": "ok"}], "most_likely": "a", )"
      R"("remainder": null, "status": "ok", "latency_ms": 1})";
  auto refuses = [&](const std::string& text, const std::string& what) {
    std::ofstream(file) << text;
    try {
      read_stream_updates(file.string());
      ADD_FAILURE() << "accepted: " << text;
    } catch (const InputError& e) {
      EXPECT_THAT(e.what(), HasSubstr(file.string() + ":2"));
      EXPECT_THAT(e.what(), HasSubstr(what));
    }
  };
  refuses(update + "\n{\"time\": 0.6}\n", "expected an update of reachcast stream");
  refuses(update + "\nnot json\n", "not a JSON object");
  refuses(update + "\n" + update + "\n", "expected after the previous update");
  std::string bad = update;
  bad.replace(bad.find("\"probability\": 1"), 16, "\"probability\": 2");
  refuses(update + "\n" + bad + "\n", "expected a probability in [0, 1]");
}

TEST(ViewerPage, RefusesWithTheFixWhenBuiltWithoutTheViewer) {
  if (viewer_available()) GTEST_SKIP() << "built with the browser viewer";
  const HumanModel model = HumanModel::load_default();
  const ViewerBody body = model_body(model, active(), "recorded", ViewerRole::recorded);
  try {
    viewer_page("t", Scene{}, {{"e", {body}, {}}});
    FAIL() << "a page without the bundled viewer";
  } catch (const InputError& e) {
    EXPECT_THAT(e.what(), HasSubstr("scripts/install-deps.sh"));
  }
}

}  // namespace
}  // namespace reachcast
