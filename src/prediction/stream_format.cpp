#include "reachcast/prediction/stream_format.hpp"

#include <cerrno>
#include <cmath>
#include <cstdlib>
#include <optional>

#include <nlohmann/json.hpp>

#include "reachcast/core/error.hpp"
#include "reachcast/core/input.hpp"
#include "reachcast/io/recording.hpp"
#include "reachcast/model/human_model.hpp"

namespace reachcast {
namespace {

nlohmann::ordered_json point_json(const Vector3& p) {
  return nlohmann::ordered_json::array({p.x(), p.y(), p.z()});
}

}  // namespace

bool parse_stream_frame(const std::string& line,
                        bool first,
                        StreamFrame* frame,
                        StreamError* error) {
  if (line.size() > kMaxLineBytes) {
    *error = {0, "line of " + std::to_string(line.size()) + " bytes, expected at most 65536"};
    return false;
  }
  std::vector<double> values;
  size_t begin = 0;
  for (int field = 1;; ++field) {
    const size_t end = std::min(line.find(',', begin), line.size());
    std::string cell = line.substr(begin, end - begin);
    while (!cell.empty() && (cell.back() == ' ' || cell.back() == '\r' || cell.back() == '\t')) {
      cell.pop_back();
    }
    size_t lead = 0;
    while (lead < cell.size() && (cell[lead] == ' ' || cell[lead] == '\t')) ++lead;
    cell.erase(0, lead);
    char* stop = nullptr;
    errno = 0;
    const double v = cell.empty() ? 0.0 : std::strtod(cell.c_str(), &stop);
    if (cell.empty() || stop != cell.c_str() + cell.size() || !std::isfinite(v)) {
      *error = {field, "'" + excerpt(cell) + "', expected a finite number"};
      return false;
    }
    if (field > 1 && field <= 2 * kRecordingColumns && (field - 1) % kRecordingColumns != 0 &&
        std::abs(v) > kMaxCoordinate) {
      *error = {field, std::to_string(v) + ", expected a value in [-100, 100] (m or rad)"};
      return false;
    }
    values.push_back(v);
    if (end == line.size()) break;
    begin = end + 1;
  }
  if (values.size() != size_t(kRecordingColumns) &&
      values.size() != size_t(2 * kRecordingColumns)) {
    *error = {0, std::to_string(values.size()) +
                     " fields, expected 50 (active person) or 100 (active person, then partner)"};
    return false;
  }
  if (!first && (values[0] < kMinTimeStep || values[0] > kMaxTimeStep)) {
    *error = {1, "time step " + std::to_string(values[0]) + " s, expected in [1e-06, 1] s"};
    return false;
  }
  frame->time_step = first ? 0.0 : values[0];
  const auto& columns = dof_csv_columns();
  for (int d = 0; d < kNumDof; ++d) frame->active[d] = values[size_t(columns[size_t(d)])];
  frame->has_partner = values.size() == size_t(2 * kRecordingColumns);
  if (frame->has_partner) {
    for (int d = 0; d < kNumDof; ++d) {
      frame->partner[d] = values[size_t(kRecordingColumns + columns[size_t(d)])];
    }
  }
  return true;
}

std::string update_json(const OnlineUpdate& u) {
  nlohmann::ordered_json j;
  j["time"] = u.time;
  j["frames"] = u.frames;
  j["goals"] = nlohmann::ordered_json::array();
  for (const auto& g : u.goals) {
    j["goals"].push_back({{"name", g.name},
                          {"position", point_json(g.position)},
                          {"probability", g.probability},
                          {"arrival_time", g.arrival_time},
                          {"status", g.status}});
  }
  j["most_likely"] = u.most_likely >= 0 ? u.goals[size_t(u.most_likely)].name : "";
  nlohmann::ordered_json r = nullptr;
  if (u.most_likely >= 0 && u.goals[size_t(u.most_likely)].reported) {
    const GoalForecast& g = u.goals[size_t(u.most_likely)];
    r = nlohmann::ordered_json::object();
    r["goal"] = g.name;
    r["times"] = nlohmann::ordered_json::array();
    r["palm"] = nlohmann::ordered_json::array();
    r["configurations"] = nlohmann::ordered_json::array();
    for (Index i = 0; i < g.remainder.num_waypoints(); ++i) {
      r["times"].push_back(u.time + g.remainder.dt * double(i));
      r["palm"].push_back(point_json(Vector3(g.palm.col(i))));
      const Configuration q = g.remainder.positions.col(i);
      r["configurations"].push_back(std::vector<double>(q.data(), q.data() + kNumDof));
    }
  }
  j["remainder"] = r;
  j["status"] = u.status;
  j["latency_ms"] = u.latency_seconds * 1e3;
  return j.dump();
}

std::string stream_error_json(int line, const StreamError& error) {
  nlohmann::ordered_json j;
  j["error"] = error.message;
  j["line"] = line;
  j["field"] = error.field;
  return j.dump();
}

std::optional<OnlineUpdate> parse_update_json(const std::string& line, const std::string& source) {
  check_input(line.size() <= kMaxJsonBytes, source, ": a line of ", line.size(),
              " bytes, expected at most ", kMaxJsonBytes);
  check_json_nesting(line, source);
  nlohmann::json j;
  try {
    j = nlohmann::json::parse(line);
  } catch (const nlohmann::json::exception& e) {
    throw InputError(source + ": not a JSON object (" + excerpt(e.what()) +
                     "), expected a line of reachcast stream");
  }
  if (j.is_object() && j.contains("error")) return std::nullopt;  // a malformed input line
  OnlineUpdate u;
  try {
    u.time = j.at("time").get<double>();
    u.frames = j.at("frames").get<int>();
    u.status = j.at("status").get<std::string>();
    u.latency_seconds = j.at("latency_ms").get<double>() * 1e-3;
    check_input(std::isfinite(u.time) && std::isfinite(u.latency_seconds), source,
                ": time or latency out of range, expected finite numbers");
    const std::string best = j.at("most_likely").get<std::string>();
    for (const auto& g : j.at("goals")) {
      GoalForecast f;
      f.name = g.at("name").get<std::string>();
      const auto& p = g.at("position");
      check_input(p.is_array() && p.size() == 3, source, ": goal ", excerpt(f.name),
                  ": position of ", p.size(), " values, expected [x, y, z]");
      f.position = Vector3(p[0].get<double>(), p[1].get<double>(), p[2].get<double>());
      f.probability = g.at("probability").get<double>();
      f.arrival_time = g.at("arrival_time").get<double>();
      f.status = g.at("status").get<std::string>();
      check_input(f.probability >= 0 && f.probability <= 1, source, ": goal ", excerpt(f.name),
                  ": probability ", f.probability, ", expected a probability in [0, 1]");
      check_input(f.position.allFinite() && std::isfinite(f.arrival_time), source, ": goal ",
                  excerpt(f.name), ": a position or arrival time out of range, expected finite");
      if (f.name == best && u.most_likely < 0) u.most_likely = int(u.goals.size());
      u.goals.push_back(std::move(f));
    }
    check_input(best.empty() || u.most_likely >= 0, source, ": most_likely '", excerpt(best),
                "' is not one of the goals");
    const auto& r = j.at("remainder");
    if (!r.is_null()) {
      check_input(u.most_likely >= 0 && r.at("goal").get<std::string>() == best, source,
                  ": the remainder's goal is not the most likely goal '", excerpt(best), "'");
      const auto& times = r.at("times");
      const auto& palm = r.at("palm");
      const auto& configurations = r.at("configurations");
      const size_t n = times.size();
      check_input(times.is_array() && palm.is_array() && configurations.is_array() && n >= 2 &&
                      palm.size() == n && configurations.size() == n,
                  source, ": the remainder has ", n, " times, ", palm.size(), " palm points and ",
                  configurations.size(), " configurations, expected as many, at least 2");
      GoalForecast& g = u.goals[size_t(u.most_likely)];
      g.reported = true;
      g.palm.resize(3, Index(n));
      g.remainder.positions.resize(kNumDof, Index(n));
      const double t0 = times[0].get<double>();
      g.remainder.dt = (times[n - 1].get<double>() - t0) / double(n - 1);
      for (size_t i = 0; i < n; ++i) {
        const double t = times[i].get<double>();
        check_input(std::abs(t - (t0 + g.remainder.dt * double(i))) <= 1e-9 * (1 + std::abs(t)),
                    source, ": remainder time ", i, " = ", t,
                    " s, expected times evenly spaced from the update's");
        check_input(palm[i].is_array() && palm[i].size() == 3 && configurations[i].is_array() &&
                        configurations[i].size() == kNumDof,
                    source, ": remainder waypoint ", i, ": expected a palm point [x, y, z] and ",
                    kNumDof, " configuration values");
        for (int c = 0; c < 3; ++c) g.palm(c, Index(i)) = palm[i][size_t(c)].get<double>();
        for (int d = 0; d < kNumDof; ++d) {
          g.remainder.positions(d, Index(i)) = configurations[i][size_t(d)].get<double>();
        }
      }
      check_input(
          g.remainder.positions.allFinite() && g.palm.allFinite() && std::isfinite(g.remainder.dt),
          source, ": the remainder has a value out of range, expected finite numbers");
    }
  } catch (const nlohmann::json::exception& e) {
    throw InputError(source + ": " + excerpt(e.what()) +
                     ", expected an update of reachcast stream (docs/formats.md)");
  }
  return u;
}

}  // namespace reachcast
