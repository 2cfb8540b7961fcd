#include "reachcast/experiments/viewer_page.hpp"

#include <algorithm>
#include <cctype>
#include <cmath>
#include <filesystem>
#include <map>
#include <nlohmann/json.hpp>

#include "reachcast/core/atomic_file.hpp"
#include "reachcast/core/error.hpp"
#include "reachcast/core/input.hpp"
#include "reachcast/experiments/experiment.hpp"
#include "reachcast/io/read_recording.hpp"
#include "reachcast/model/kinematics.hpp"
#include "reachcast/prediction/stream_format.hpp"

#ifdef REACHCAST_HAVE_VIEWER
#include "experiments/detail/viewer_bundle.hpp"
#endif

namespace reachcast {
namespace {

namespace fs = std::filesystem;
using nlohmann::json;

/// Rounds to a multiple of `step`, so that the page holds short numbers.
double rounded(double value, double step) { return std::round(value / step) * step; }

void check_body(const ViewerBody& body, const std::string& where) {
  const Index frames = Index(body.time.size());
  const Index num_points = Index(body.point_names.size());
  check_input(frames >= 1, where, ": no frame, expected at least one");
  for (Index f = 0; f < frames; ++f) {
    check_input(std::isfinite(body.time[size_t(f)]) &&
                    (f == 0 || body.time[size_t(f)] > body.time[size_t(f - 1)]),
                where, ": time[", f, "] = ", body.time[size_t(f)],
                ", expected finite times increasing from frame to frame");
  }
  check_input(
      num_points >= 1 && body.points.rows() == 3 * num_points && body.points.cols() == frames,
      where, ": points are ", body.points.rows(), " x ", body.points.cols(), ", expected ",
      3 * num_points, " x ", frames, " (3 rows per named point, one column per frame)");
  check_input(body.points.allFinite(), where, ": a point is not finite");
  for (const auto& link : body.links) {
    check_input(link.a >= 0 && link.a < num_points && link.b >= 0 && link.b < num_points, where,
                ": link ", link.name, " joins points ", link.a, " and ", link.b,
                ", expected indices below ", num_points);
    check_input(std::isfinite(link.radius) && link.radius > 0, where, ": link ", link.name,
                " has radius ", link.radius, ", expected a positive number of metres");
  }
  check_input(body.path_point >= -1 && body.path_point < num_points, where, ": path point ",
              body.path_point, ", expected -1 or an index below ", num_points);
}

json body_json(const ViewerBody& body) {
  json time = json::array(), positions = json::array(), links = json::array();
  for (double t : body.time) time.push_back(rounded(t, 1e-5));
  for (Index f = 0; f < body.points.cols(); ++f) {
    for (Index r = 0; r < body.points.rows(); ++r)
      positions.push_back(rounded(body.points(r, f), 1e-4));
  }
  for (const auto& link : body.links) {
    links.push_back({{"name", link.name}, {"a", link.a}, {"b", link.b}, {"radius", link.radius}});
  }
  return {{"label", body.label}, {"role", to_string(body.role)}, {"visible", body.visible},
          {"time", time},        {"points", body.point_names},   {"positions", positions},
          {"links", links},      {"path", body.path_point}};
}

json obstacle_json(const Obstacle& o) {
  json rotation = json::array();
  for (int r = 0; r < 3; ++r) {
    for (int c = 0; c < 3; ++c) rotation.push_back(o.rotation(r, c));
  }
  return {{"name", o.name},
          {"shape", to_string(o.shape)},
          {"size", {o.size.x(), o.size.y(), o.size.z()}},
          {"radius", o.radius},
          {"length", o.length},
          {"position", {o.position.x(), o.position.y(), o.position.z()}},
          {"rotation", rotation}};
}

void check_updates(const std::vector<ViewerUpdate>& updates, const std::string& where) {
  for (size_t u = 0; u < updates.size(); ++u) {
    const ViewerUpdate& x = updates[u];
    const std::string at = where + ": online update " + std::to_string(u + 1);
    check_input(std::isfinite(x.time) && (u == 0 || x.time > updates[u - 1].time), at, ": time ",
                x.time, " s, expected finite times increasing from update to update");
    check_input(x.goal_positions.size() == x.goal_names.size() &&
                    x.probabilities.size() == x.goal_names.size(),
                at, ": ", x.goal_names.size(), " goal names, ", x.goal_positions.size(),
                " positions and ", x.probabilities.size(), " probabilities, expected one each");
    for (size_t g = 0; g < x.goal_names.size(); ++g) {
      check_input(x.goal_positions[g].allFinite() && std::isfinite(x.probabilities[g]) &&
                      x.probabilities[g] >= 0 && x.probabilities[g] <= 1,
                  at, ": goal ", x.goal_names[g],
                  " has a non-finite position or a probability outside [0, 1]");
    }
    check_input(x.most_likely >= -1 && x.most_likely < int(x.goal_names.size()), at,
                ": most likely goal ", x.most_likely, ", expected -1 or an index below ",
                x.goal_names.size());
    check_input(x.remainder_palm.cols() == Index(x.remainder_time.size()) &&
                    (x.remainder_time.empty() || x.remainder_palm.rows() == 3) &&
                    x.remainder_palm.allFinite(),
                at, ": the remainder has ", x.remainder_time.size(), " times and a ",
                x.remainder_palm.rows(), " x ", x.remainder_palm.cols(),
                " palm path, expected 3 x (times) finite positions");
  }
}

json update_json(const ViewerUpdate& u) {
  json goals = json::array(), time = json::array(), palm = json::array();
  for (size_t g = 0; g < u.goal_names.size(); ++g) {
    const Vector3& p = u.goal_positions[g];
    goals.push_back(
        {{"name", u.goal_names[g]},
         {"position", {rounded(p.x(), 1e-4), rounded(p.y(), 1e-4), rounded(p.z(), 1e-4)}},
         {"probability", rounded(u.probabilities[g], 1e-4)}});
  }
  for (double t : u.remainder_time) time.push_back(rounded(t, 1e-5));
  for (Index i = 0; i < u.remainder_palm.cols(); ++i) {
    for (int c = 0; c < 3; ++c) palm.push_back(rounded(u.remainder_palm(c, i), 1e-4));
  }
  return {{"time", rounded(u.time, 1e-5)},
          {"goals", goals},
          {"most_likely", u.most_likely},
          {"remainder", {{"time", time}, {"palm", palm}}}};
}

/// JSON inside an HTML <script> element: every '<' escaped, so no "</script" or "<!--" occurs.
[[maybe_unused]] std::string script_safe(const std::string& text) {
  std::string out;
  out.reserve(text.size());
  for (char c : text) {
    if (c == '<') {
      out += "\\u003c";
    } else {
      out += c;
    }
  }
  return out;
}

}  // namespace

bool viewer_available() {
#ifdef REACHCAST_HAVE_VIEWER
  return true;
#else
  return false;
#endif
}

void require_viewer() {
  check_input(viewer_available(),
              "view: this reachcast was built without the browser viewer (its npm packages were "
              "missing, or REACHCAST_BUILD_VIEWER was OFF): run scripts/install-deps.sh, then "
              "configure and build again");
}

const char* to_string(ViewerRole role) {
  switch (role) {
    case ViewerRole::recorded:
      return "recorded";
    case ViewerRole::partner:
      return "partner";
    case ViewerRole::predicted:
      return "predicted";
  }
  return "recorded";
}

ViewerBody model_body(const HumanModel& model,
                      const Recording& motion,
                      const std::string& label,
                      ViewerRole role) {
  ViewerBody body;
  body.label = label;
  body.role = role;
  body.time = motion.time;
  body.point_names = {"pelvis_low", "pelvis_high", "torso", "torso_top", "head",
                      "shoulder",   "elbow",       "wrist", "palm"};
  body.links = {{"pelvis", 0, 1, 0},    {"torso", 2, 3, 0},   {"head", 4, 4, 0},
                {"upper_arm", 5, 6, 0}, {"forearm", 6, 7, 0}, {"hand", 7, 8, 0}};
  const PartnerPart parts[] = {PartnerPart::pelvis,    PartnerPart::torso,   PartnerPart::head,
                               PartnerPart::upper_arm, PartnerPart::forearm, PartnerPart::hand};
  body.path_point = 8;
  body.points.resize(3 * Index(body.point_names.size()), motion.num_frames());
  KinematicsData fk;
  for (Index f = 0; f < motion.num_frames(); ++f) {
    forward_kinematics(model, motion.positions.col(f), &fk);
    const PartnerBody capsules = partner_body(model, fk);
    for (size_t k = 0; k < body.links.size(); ++k) {
      const Capsule& c = capsules[size_t(parts[k])];
      body.links[k].radius = c.radius;
      body.points.block<3, 1>(3 * body.links[k].a, f) = c.a;
      body.points.block<3, 1>(3 * body.links[k].b, f) = c.b;
    }
  }
  return body;
}

ViewerEpisode recorded_episode(const HumanModel& model,
                               const std::string& name,
                               const Recording& recording,
                               const Recording* partner,
                               const std::vector<Recording>& predictions,
                               const std::vector<std::string>& labels) {
  check_argument(predictions.size() == labels.size(), "recorded_episode: ", predictions.size(),
                 " predictions but ", labels.size(), " labels");
  ViewerEpisode episode;
  episode.name = name;
  episode.bodies.push_back(model_body(model, recording, "recorded", ViewerRole::recorded));
  if (partner != nullptr) {
    check_input(partner->num_frames() == recording.num_frames(), partner->path, ": ",
                partner->num_frames(), " frames, but the recording ", recording.path, " has ",
                recording.num_frames(), "; expected the partner's recording of the same window");
    episode.bodies.push_back(model_body(model, *partner, "partner", ViewerRole::partner));
  }
  for (size_t k = 0; k < predictions.size(); ++k) {
    episode.bodies.push_back(model_body(model, predictions[k], labels[k], ViewerRole::predicted));
  }
  return episode;
}

std::string viewer_page(const std::string& title,
                        const Scene& scene,
                        const std::vector<ViewerEpisode>& episodes) {
  require_viewer();
  check_input(!episodes.empty(), "view: no motion to show, expected at least one episode");
  json data = {{"format", "reachcast-viewer-1"}, {"title", title}};
  data["obstacles"] = json::array();
  for (const auto& o : scene.obstacles()) data["obstacles"].push_back(obstacle_json(o));
  data["episodes"] = json::array();
  for (const auto& episode : episodes) {
    json bodies = json::array();
    for (const auto& body : episode.bodies) {
      check_body(body, episode.name + ": " + body.label);
      bodies.push_back(body_json(body));
    }
    check_input(!bodies.empty(), "view: episode ", episode.name, " has no motion");
    json e = {{"name", episode.name}, {"bodies", bodies}};
    if (!episode.online.empty()) {
      check_updates(episode.online, episode.name);
      e["online"] = json::array();
      for (const auto& u : episode.online) e["online"].push_back(update_json(u));
    }
    data["episodes"].push_back(e);
  }
#ifdef REACHCAST_HAVE_VIEWER
  return detail::viewer_page_head() + script_safe(data.dump()) + detail::viewer_page_tail();
#else
  return {};
#endif
}

ViewerUpdate viewer_update(const OnlineUpdate& update) {
  ViewerUpdate u;
  u.time = update.time;
  u.most_likely = update.most_likely;
  for (const auto& g : update.goals) {
    u.goal_names.push_back(g.name);
    u.goal_positions.push_back(g.position);
    u.probabilities.push_back(g.probability);
  }
  if (update.most_likely >= 0 && update.goals[size_t(update.most_likely)].reported) {
    const GoalForecast& g = update.goals[size_t(update.most_likely)];
    u.remainder_palm = g.palm;
    for (Index i = 0; i < g.remainder.num_waypoints(); ++i) {
      u.remainder_time.push_back(update.time + g.remainder.dt * double(i));
    }
  }
  return u;
}

std::vector<ViewerUpdate> read_stream_updates(const std::string& path) {
  const std::string text = read_input_file(path, "stream output (JSON lines)", InputFileLimits{});
  std::vector<ViewerUpdate> updates;
  size_t line_number = 0, begin = 0;
  while (begin < text.size()) {
    size_t end = text.find('\n', begin);
    if (end == std::string::npos) end = text.size();
    const std::string line = text.substr(begin, end - begin);
    begin = end + 1;
    ++line_number;
    if (line.find_first_not_of(" \t\r") == std::string::npos) continue;
    const std::string at = path + ":" + std::to_string(line_number);
    const std::optional<OnlineUpdate> parsed = parse_update_json(line, at);
    if (!parsed) continue;  // the error object of a malformed input line
    updates.push_back(viewer_update(*parsed));
    check_input(updates.size() < 2 || updates.back().time > updates[updates.size() - 2].time, at,
                ": time ", updates.back().time, " s, expected after the previous update's ",
                updates.size() < 2 ? 0.0 : updates[updates.size() - 2].time, " s");
  }
  return updates;
}

std::vector<ViewerEpisode> experiment_episodes(const HumanModel& model,
                                               const ExperimentInput& input,
                                               const ExperimentResult& result,
                                               const std::string& out_dir,
                                               const std::vector<std::string>& conditions) {
  std::vector<ViewerEpisode> episodes;
  for (const auto& test : input.test) {
    std::vector<Recording> predictions;
    std::vector<std::string> labels;
    for (const auto& row : result.rows) {
      const std::string condition = condition_name(row.method, row.replan);
      const bool wanted = conditions.empty() || std::find(conditions.begin(), conditions.end(),
                                                          condition) != conditions.end();
      if (row.motion != test.name || row.run != 0 || !wanted) continue;
      const fs::path file =
          fs::path(out_dir) / "predictions" / condition / (test.name + "-run0.csv");
      if (!fs::exists(file)) continue;  // a non-finite prediction is scored but not written
      predictions.push_back(read_recording(file.string()));
      labels.push_back(condition);
    }
    episodes.push_back(recorded_episode(model, test.name, test.active,
                                        test.has_partner ? &test.partner : nullptr, predictions,
                                        labels));
  }
  return episodes;
}

std::string write_experiment_viewer_pages(const HumanModel& model,
                                          const ExperimentInput& input,
                                          const ExperimentResult& result,
                                          const std::string& out_dir) {
  std::string section = "\n## Viewer\n\n";
  if (!viewer_available()) {
    return section +
           "No viewer pages: this reachcast was built without the browser viewer (run "
           "scripts/install-deps.sh, then configure and build again).\n";
  }
  section +=
      "One page per test motion (open in a browser, nothing is fetched): the recording, the "
      "partner, the scene and every condition's run-0 prediction; ioc and min-jerk are shown "
      "when it opens, the legend toggles the others.\n\n";
  // Pages of an earlier run into the same folder would be mistaken for this one's.
  fs::remove_all(fs::path(out_dir) / "viewer");
  const auto episodes = experiment_episodes(model, input, result, out_dir);
  for (const auto& episode : episodes) {
    // The ioc and min-jerk conditions open shown, the others hidden, to keep the first view
    // legible.
    ViewerEpisode shown = episode;
    for (auto& body : shown.bodies) {
      if (body.role == ViewerRole::predicted) {
        body.visible = body.label.rfind("ioc-", 0) == 0 || body.label.rfind("min-jerk-", 0) == 0;
      }
    }
    const std::string file = "viewer/" + file_safe(episode.name) + ".html";
    write_file_atomically((fs::path(out_dir) / file).string(),
                          viewer_page(input.protocol + " experiment", input.scene, {shown}));
    section += "- [" + episode.name + "](" + file + ")\n";
  }
  return section;
}

}  // namespace reachcast
