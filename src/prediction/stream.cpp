#include "reachcast/prediction/stream.hpp"

#include <cerrno>
#include <cmath>
#include <cstdlib>
#include <istream>
#include <ostream>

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

StreamSummary run_stream(std::istream& in, std::ostream& out, OnlinePredictor* predictor) {
  StreamSummary s;
  std::string line;
  double time = 0.0;
  while (std::getline(in, line)) {
    s.lines++;
    if (line.find_first_not_of(" \t\r") == std::string::npos) continue;
    StreamFrame frame;
    StreamError error;
    const bool first = predictor->frames() == 0;
    bool ok = parse_stream_frame(line, first, &frame, &error);
    if (ok) {
      try {
        predictor->observe(time + frame.time_step, frame.active,
                           frame.has_partner ? &frame.partner : nullptr);
        time += frame.time_step;
      } catch (const InputError& e) {
        error = {0, e.what()};
        ok = false;
      }
    }
    if (!ok) {
      s.errors++;
      out << stream_error_json(s.lines, error) << std::endl;
      continue;
    }
    s.frames++;
    if (predictor->update_due()) {
      out << update_json(predictor->update()) << std::endl;
      s.updates++;
    }
  }
  return s;
}

}  // namespace reachcast
