#include "reachcast/io/recording.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <map>
#include <numbers>
#include <regex>

#include "reachcast/core/atomic_file.hpp"
#include "reachcast/core/error.hpp"
#include "reachcast/core/input.hpp"
#include "reachcast/io/csv.hpp"
#include "reachcast/io/read_recording.hpp"
#include "reachcast/model/kinematics.hpp"

namespace reachcast {
namespace {

constexpr double kPi = std::numbers::pi;
constexpr double kTwoPi = 2.0 * std::numbers::pi;

const HumanModel& model_or_default(const HumanModel* model) {
  if (model) return *model;
  static const HumanModel default_model = HumanModel::load_default();
  return default_model;
}

// Multiple of 2π that brings `value` nearest to `reference`.
double nearest_turns(double value, double reference) {
  return std::round((reference - value) / kTwoPi);
}

void dt_statistics(const std::vector<double>& time, RecordingReport* report) {
  report->dt_min = report->dt_median = report->dt_max = 0;
  if (time.size() < 2) return;
  std::vector<double> dt(time.size() - 1);
  for (size_t f = 1; f < time.size(); ++f) dt[f - 1] = time[f] - time[f - 1];
  std::sort(dt.begin(), dt.end());
  report->dt_min = dt.front();
  report->dt_max = dt.back();
  const size_t mid = dt.size() / 2;
  report->dt_median = dt.size() % 2 ? dt[mid] : 0.5 * (dt[mid - 1] + dt[mid]);
}

// Positions at `times` (non-decreasing, within [0, duration]) by linear
// interpolation.
// Linear interpolation of frames at `frame_times` at the ascending `times` (clamped to the span).
template <class FrameTimes>
Matrix interpolate_frames(const FrameTimes& frame_times,
                          const Matrix& positions,
                          const std::vector<double>& times) {
  Matrix out(positions.rows(), Index(times.size()));
  const Index frames = positions.cols();
  Index k = 0;  // segment [k, k + 1]
  for (size_t i = 0; i < times.size(); ++i) {
    if (frames == 1) {
      out.col(Index(i)) = positions.col(0);
      continue;
    }
    const double t = times[i];
    while (k + 2 < frames && frame_times[size_t(k) + 1] <= t) ++k;
    const double t0 = frame_times[size_t(k)], t1 = frame_times[size_t(k) + 1];
    const double s = std::clamp((t - t0) / (t1 - t0), 0.0, 1.0);
    out.col(Index(i)) = (1 - s) * positions.col(k) + s * positions.col(k + 1);
  }
  return out;
}

Matrix interpolate(const Recording& r, const std::vector<double>& times) {
  return interpolate_frames(r.time, r.positions, times);
}

// .csv files of a folder by frame-range prefix.
std::map<std::string, std::string> files_by_prefix(const std::string& dir) {
  static const std::regex prefix(R"(^(\[\d+-\d+\]))");
  std::error_code ec;
  check_input(std::filesystem::is_directory(dir, ec), dir,
              ": not a folder (expected a folder of recordings named "
              "[BBBB-EEEE]_humanK_.csv)");
  std::map<std::string, std::string> files;
  std::filesystem::directory_iterator entries(dir, ec);
  check_input(!ec, dir, ": cannot list the folder (", ec.message(), ")");
  for (const auto& entry : entries) {
    if (!entry.is_regular_file(ec) || entry.path().extension() != ".csv") continue;
    const std::string name = entry.path().filename().string();
    std::smatch m;
    check_input(std::regex_search(name, m, prefix), entry.path().string(),
                ": file name has no frame-range prefix (expected e.g. "
                "[0235-0413]_human1_.csv)");
    auto [it, inserted] = files.emplace(m[1].str(), entry.path().string());
    check_input(inserted, entry.path().string(), ": same frame range ", m[1].str(), " as ",
                it->second, " (expected one file per range)");
  }
  check_input(!files.empty(), dir, ": no .csv recording in the folder");
  return files;
}

}  // namespace

const std::array<int, 3>& euler_group_dofs(EulerGroup group) {
  // The torso's X-Z-Y is left alone: it stays far from its singularity in the
  // data.
  static const std::array<std::array<int, 3>, kNumEulerGroups> groups = {{
      {dof::kShoulderY1, dof::kShoulderX, dof::kShoulderY2},
      {dof::kElbowZ, dof::kElbowX, dof::kElbowY},
      {dof::kWristZ, dof::kWristX, dof::kWristY},
  }};
  return groups[size_t(group)];
}

// Proper (i, j, i): R_i(π) reverses axis j, so R_i(a)R_j(b)R_i(c) =
// R_i(a+π)R_j(−b)R_i(c−π). Tait–Bryan (i, j, k): R_i(π)R_j(π) = R_k(π), so
// R_i(π)R_j(π−b)R_k(π) = R_j(b). Both hold for any axis signs (a sign turns +π
// into −π, the same rotation).
std::array<double, 3> other_euler_branch(const std::array<double, 3>& v, bool proper) {
  if (proper) return {v[0] + kPi, -v[1], v[2] - kPi};
  return {v[0] + kPi, kPi - v[1], v[2] + kPi};
}

void RecordingOptions::validate() const {
  check_option(jump_threshold > 0, "RecordingOptions::jump_threshold = ", jump_threshold,
               ": must be > 0");
  check_option(wrist_jump_threshold > 0,
               "RecordingOptions::wrist_jump_threshold = ", wrist_jump_threshold, ": must be > 0");
  check_option(unwrap || !repair_euler,
               "RecordingOptions::repair_euler = true with unwrap = false: "
               "the repair chooses "
               "among 2π shifts, so it needs unwrap = true");
  check_option(joint_centre_rate >= 1.0 / kMaxTimeStep && joint_centre_rate <= 1.0 / kMinTimeStep,
               "RecordingOptions::joint_centre_rate = ", joint_centre_rate, ": must be in [",
               1.0 / kMaxTimeStep, ", ", 1.0 / kMinTimeStep, "] Hz");
}

int RecordingReport::repairs() const {
  int n = 0;
  for (int c : unwrapped_wraps) n += c;
  for (int c : branch_switched_frames) n += c;
  return n;
}

std::string RecordingReport::summary() const {
  int wraps = 0;
  for (int c : unwrapped_wraps) wraps += c;
  std::string s = detail::concat(
      wraps, " 2π wraps unwrapped; branch-switched frames shoulder ", branch_switched_frames[0],
      ", elbow ", branch_switched_frames[1], ", wrist ", branch_switched_frames[2], "; ",
      remaining_jumps.size(), " remaining jumps; ", wrist_jumps.size(), " wrist jumps; dt ", dt_min,
      "/", dt_median, "/", dt_max, " s (min/median/max)");
  if (fit.fitted) {
    s += detail::concat("; fit elbow rms/max ", fit.elbow_rms, "/", fit.elbow_max, " m, wrist ",
                        fit.wrist_rms, "/", fit.wrist_max, " m, direction ", fit.direction_rms, "/",
                        fit.direction_max, " rad, ", fit.unconverged_frames, " unconverged frames");
  }
  return s;
}

void clean_recording(Recording* recording, const RecordingOptions& options) {
  options.validate();
  const HumanModel& model = model_or_default(options.model);
  Matrix& q = recording->positions;
  const Index frames = q.cols();
  RecordingReport& report = recording->report;
  const FitResidual fit = report.fit;
  report = RecordingReport{};
  report.fit = fit;

  std::array<bool, kNumDof> in_group{};
  if (options.repair_euler) {
    for (int g = 0; g < kNumEulerGroups; ++g) {
      for (int i : euler_group_dofs(EulerGroup(g))) in_group[size_t(i)] = true;
    }
  }
  if (options.unwrap) {
    for (int i = 0; i < kNumDof; ++i) {
      if (!model.is_circular(i) || in_group[size_t(i)]) continue;
      for (Index f = 1; f < frames; ++f) {
        // q(i, f − 1) is already shifted, so k is the change of the total shift
        // at this frame.
        const double k = nearest_turns(q(i, f), q(i, f - 1));
        q(i, f) += kTwoPi * k;
        if (k != 0) ++report.unwrapped_wraps[size_t(i)];
      }
    }
  }
  if (options.repair_euler) {
    for (int g = 0; g < kNumEulerGroups; ++g) {
      const auto& idx = euler_group_dofs(EulerGroup(g));
      const bool proper = model.joint(idx[0]).axis_index == model.joint(idx[2]).axis_index;
      std::array<double, 3> last_turns{};  // 2π shifts of the previous frame within its branch
      bool last_other = false;
      for (Index f = 1; f < frames; ++f) {
        const std::array<double, 3> raw = {q(idx[0], f), q(idx[1], f), q(idx[2], f)};
        const std::array<double, 3> prev = {q(idx[0], f - 1), q(idx[1], f - 1), q(idx[2], f - 1)};
        const std::array<std::array<double, 3>, 2> branch = {raw, other_euler_branch(raw, proper)};
        std::array<std::array<double, 3>, 2> turns{};
        std::array<double, 2> cost{};
        for (int b = 0; b < 2; ++b) {
          for (int a = 0; a < 3; ++a) {
            turns[size_t(b)][size_t(a)] =
                nearest_turns(branch[size_t(b)][size_t(a)], prev[size_t(a)]);
            const double d = branch[size_t(b)][size_t(a)] + kTwoPi * turns[size_t(b)][size_t(a)] -
                             prev[size_t(a)];
            cost[size_t(b)] += d * d;
          }
        }
        // Keep the file's branch unless the other one is clearly closer.
        const int b = cost[1] < cost[0] - 1e-12 ? 1 : 0;
        for (int a = 0; a < 3; ++a) {
          q(idx[size_t(a)], f) =
              branch[size_t(b)][size_t(a)] + kTwoPi * turns[size_t(b)][size_t(a)];
          // A change of branch is not a wrap: count changes of the shift within
          // one branch.
          if ((b == 1) == last_other && turns[size_t(b)][size_t(a)] != last_turns[size_t(a)]) {
            ++report.unwrapped_wraps[size_t(idx[size_t(a)])];
          }
          last_turns[size_t(a)] = turns[size_t(b)][size_t(a)];
        }
        last_other = b == 1;
        if (b == 1) ++report.branch_switched_frames[size_t(g)];
      }
    }
  }

  KinematicsData fk;
  Vector3 previous_wrist = Vector3::Zero();
  for (Index f = 0; f < frames; ++f) {
    forward_kinematics(model, q.col(f), &fk);
    const Vector3 wrist = fk.point(Point::wrist);
    if (f > 0) {
      const double d = (wrist - previous_wrist).norm();
      if (d > options.wrist_jump_threshold) report.wrist_jumps.push_back({f, d});
      for (int i = 0; i < kNumDof; ++i) {
        const double step = std::abs(q(i, f) - q(i, f - 1));
        if (model.is_circular(i) && step > options.jump_threshold) {
          report.remaining_jumps.push_back({i, f, step});
        }
      }
    }
    previous_wrist = wrist;
  }
  dt_statistics(recording->time, &report);
}

Recording read_configuration_csv(const std::string& path, const RecordingOptions& options) {
  options.validate();
  return parse_configuration_csv(
      read_input_file(path, "configuration CSV", {kMaxRecordingBytes, kMaxLineBytes}), path,
      options);
}

Recording parse_configuration_csv(std::string_view text,
                                  const std::string& source,
                                  const RecordingOptions& options) {
  options.validate();
  check_input(text.find_first_not_of(" \t\r\n") != std::string_view::npos, source,
              ": empty file (expected rows of ", kRecordingColumns,
              " comma-separated numbers, the configuration format)");
  CsvReadOptions csv;
  csv.expected_columns = kRecordingColumns;
  csv.allow_header = false;
  const CsvTable table = parse_csv(text, source, csv);
  const Index frames = table.num_rows();
  check_input(frames >= 2, table.where(0), ": ", frames,
              " frame, expected at least 2 (a motion needs a start and an end)");
  Recording r;
  r.path = source;
  r.time.resize(size_t(frames));
  r.positions.resize(kNumDof, frames);
  std::array<int, kRecordingColumns> dof_of_column;
  dof_of_column.fill(-1);
  const auto& columns = dof_csv_columns();
  for (int i = 0; i < kNumDof; ++i) dof_of_column[size_t(columns[size_t(i)])] = i;
  for (Index f = 0; f < frames; ++f) {
    const double dt = table.values(f, 0);
    if (f > 0) {
      check_input(dt >= kMinTimeStep && dt <= kMaxTimeStep, table.where(f), ":1: time step ", dt,
                  " s, expected a value in [", kMinTimeStep, ", ", kMaxTimeStep,
                  "] after the first row (seconds since the previous frame)");
      r.time[size_t(f)] = r.time[size_t(f) - 1] + dt;
    }
    for (int c = 1; c < kRecordingColumns; ++c) {
      const double v = table.values(f, c);
      if (std::abs(v) <= kMaxCoordinate) continue;
      const int d = dof_of_column[size_t(c)];
      throw InputError(detail::concat(
          table.where(f), ":", c + 1, ": ",
          d >= 0 ? std::string(dof_names()[size_t(d)]) : detail::concat("column ", c), " = ", v,
          ", expected a value in [-", kMaxCoordinate, ", ", kMaxCoordinate, "] (m or rad)"));
    }
    for (int i = 0; i < kNumDof; ++i) r.positions(i, f) = table.values(f, columns[size_t(i)]);
  }
  check_input(std::isfinite(r.duration()), source, ": duration ", r.duration(),
              " s, expected a finite duration");
  clean_recording(&r, options);
  return r;
}

Motion to_motion(const Recording& recording) {
  Motion m;
  m.name = std::filesystem::path(recording.path).filename().string();
  m.times = Eigen::Map<const Vector>(recording.time.data(), Index(recording.time.size()));
  m.positions = recording.positions;
  return m;
}

Recording resample(const Recording& recording, double dt) {
  check_argument(dt > 0 && std::isfinite(dt), "resample: dt = ", dt, ": must be > 0");
  check_argument(recording.num_frames() > 0, "resample: the recording has no frame");
  const double duration = recording.duration();
  std::vector<double> times;
  for (long k = 0;; ++k) {
    const double t = double(k) * dt;
    if (t >= duration - 1e-9) break;
    times.push_back(t);
  }
  times.push_back(duration);
  Recording out;
  out.path = recording.path;
  out.positions = interpolate(recording, times);
  out.time = std::move(times);
  out.report = recording.report;
  dt_statistics(out.time, &out.report);
  return out;
}

Matrix interpolate(const Motion& motion, const std::vector<double>& times) {
  check_input(motion.num_frames() >= 1, motion.name, ": no frame to interpolate");
  return interpolate_frames(motion.times, motion.positions, times);
}

Trajectory to_trajectory(const Recording& recording, int num_waypoints) {
  check_argument(num_waypoints >= 2, "to_trajectory: num_waypoints = ", num_waypoints,
                 ": must be >= 2");
  check_input(recording.num_frames() >= 2, recording.path,
              ": a trajectory needs at least 2 frames, found ", recording.num_frames());
  const double duration = recording.duration();
  Trajectory traj;
  traj.dt = duration / double(num_waypoints - 1);
  std::vector<double> times(static_cast<size_t>(num_waypoints));
  for (int i = 0; i < num_waypoints; ++i) times[size_t(i)] = double(i) * traj.dt;
  times.back() = duration;
  traj.positions = interpolate(recording, times);
  return traj;
}

void write_configuration_csv(const std::string& path, const Trajectory& trajectory) {
  check_argument(trajectory.positions.rows() == kNumDof,
                 "write_configuration_csv: ", trajectory.positions.rows(), " rows, expected ",
                 kNumDof);
  check_input(std::isfinite(trajectory.dt) && (trajectory.dt > 0 || trajectory.num_waypoints() < 2),
              path, ": cannot write time step ", trajectory.dt, " (expected a positive number)");
  std::array<int, kRecordingColumns> dof_of_column;
  dof_of_column.fill(-1);
  for (int i = 0; i < kNumDof; ++i) dof_of_column[size_t(dof_csv_columns()[size_t(i)])] = i;
  std::string out;
  out.reserve(size_t(trajectory.num_waypoints()) * 400);
  char buf[40];
  for (Index w = 0; w < trajectory.num_waypoints(); ++w) {
    for (int c = 0; c < kRecordingColumns; ++c) {
      double v = 0;
      const int d = dof_of_column[size_t(c)];
      if (c == 0) {
        v = w == 0 ? 0.0 : trajectory.dt;
      } else if (d >= 0) {
        v = trajectory.positions(d, w);
        check_input(std::isfinite(v), path, ": cannot write ", v, " for ", dof_names()[size_t(d)],
                    " at waypoint ", w, " (expected finite values)");
      }
      if (c > 0) out += ',';
      if (v == 0) {
        out += '0';
      } else {
        std::snprintf(buf, sizeof buf, "%.17g", v);
        out += buf;
      }
    }
    out += '\n';
  }
  write_file_atomically(path, out);
}

std::vector<RecordingPair> pair_folders(const std::string& active_dir,
                                        const std::string& partner_dir) {
  const auto active = files_by_prefix(active_dir);
  const auto partner = files_by_prefix(partner_dir);
  std::vector<RecordingPair> pairs;
  for (const auto& [prefix, path] : active) {
    const auto it = partner.find(prefix);
    check_input(it != partner.end(), path, ": no partner recording with prefix ", prefix, " in ",
                partner_dir);
    pairs.push_back({std::filesystem::path(path).stem().string(), path, it->second});
  }
  for (const auto& [prefix, path] : partner) {
    check_input(active.count(prefix) > 0, path, ": no active recording with prefix ", prefix,
                " in ", active_dir);
  }
  std::sort(pairs.begin(), pairs.end(),
            [](const RecordingPair& a, const RecordingPair& b) { return a.name < b.name; });
  return pairs;
}

std::vector<RecordingPair> single_recordings(const std::string& dir) {
  std::error_code ec;
  check_input(std::filesystem::is_directory(dir, ec), dir,
              ": not a folder (expected a folder of .csv recordings)");
  std::vector<RecordingPair> files;
  std::filesystem::directory_iterator entries(dir, ec);
  check_input(!ec, dir, ": cannot list the folder (", ec.message(), ")");
  for (const auto& entry : entries) {
    if (!entry.is_regular_file(ec) || entry.path().extension() != ".csv") continue;
    files.push_back({entry.path().stem().string(), entry.path().string(), ""});
  }
  check_input(!files.empty(), dir, ": no .csv recording in the folder");
  std::sort(files.begin(), files.end(),
            [](const RecordingPair& a, const RecordingPair& b) { return a.name < b.name; });
  return files;
}

LoadedPair load_pair(const RecordingPair& pair, const RecordingOptions& options) {
  if (pair.partner_path.empty()) return {pair.name, read_recording(pair.active_path, options), {}};
  LoadedPair out{pair.name, read_recording(pair.active_path, options),
                 read_recording(pair.partner_path, options)};
  check_input(out.active.num_frames() == out.partner.num_frames(), pair.active_path, " has ",
              out.active.num_frames(), " frames but ", pair.partner_path, " has ",
              out.partner.num_frames(), " (expected the same time window, row for row)");
  return out;
}

JointLimits derive_joint_limits(const std::vector<Recording>& recordings,
                                const HumanModel& model,
                                double margin,
                                double relative_margin) {
  check_argument(margin >= 0, "derive_joint_limits: margin = ", margin, ": must be >= 0");
  check_argument(relative_margin >= 0, "derive_joint_limits: relative_margin = ", relative_margin,
                 ": must be >= 0");
  Index total = 0;
  for (const auto& r : recordings) total += r.num_frames();
  check_input(total > 0, "derive_joint_limits: no frame in the ", recordings.size(),
              " recordings (expected at least one)");
  JointLimits limits;
  limits.margin = margin;
  for (int i = 0; i < kNumDof; ++i) {
    limits.circular[size_t(i)] = model.is_circular(i);
    limits.bounded[size_t(i)] = true;
    // Range of each recording along its own (unwrapped, continuous) values.
    std::vector<std::pair<double, double>> ranges;
    for (const auto& r : recordings) {
      if (r.num_frames() == 0) continue;
      ranges.emplace_back(r.positions.row(i).minCoeff(), r.positions.row(i).maxCoeff());
    }
    if (!model.is_circular(i)) {
      double lo = ranges[0].first, hi = ranges[0].second;
      for (const auto& [a, b] : ranges) lo = std::min(lo, a), hi = std::max(hi, b);
      const double m = std::max(margin, relative_margin * (hi - lo));
      limits.lower[i] = lo - m;
      limits.upper[i] = hi + m;
      continue;
    }
    // Shortest arc covering every recording's range as a whole (not only its
    // frames: a recording that jumps over part of the circle must still lie in
    // one 2π lift of the limits). Its complement is the largest gap of the
    // union of the ranges, copied one turn each way.
    std::vector<std::pair<double, double>> arcs;
    bool full = false;
    for (const auto& [a, b] : ranges) {
      full = full || b - a >= kTwoPi;
      const double s = wrap_into(a, -kPi);
      for (int turn = -1; turn <= 1; ++turn)
        arcs.emplace_back(s + turn * kTwoPi, s + b - a + turn * kTwoPi);
    }
    std::sort(arcs.begin(), arcs.end());
    double gap = 0, start = 0, reach = arcs[0].second;
    for (size_t k = 1; k < arcs.size(); ++k) {
      // Gaps that begin in [−π, π) are each gap of the circle exactly once.
      if (arcs[k].first > reach && reach >= -kPi && reach < kPi && arcs[k].first - reach > gap) {
        gap = arcs[k].first - reach;
        start = arcs[k].first;
      }
      reach = std::max(reach, arcs[k].second);
    }
    const double arc = kTwoPi - gap;
    const double m = std::max(margin, relative_margin * arc);
    if (full || gap == 0 || arc + 2 * m >= kTwoPi) {
      limits.bounded[size_t(i)] = false;
      limits.lower[i] = -kPi;
      limits.upper[i] = kPi;
      continue;
    }
    double lower = wrap_into(start - m, -kPi);
    if (lower <= -kPi) lower += kTwoPi;  // into (−π, π]
    limits.lower[i] = lower;
    limits.upper[i] = lower + arc + 2 * m;
  }
  return limits;
}

Recording wrap_into_limits(const Recording& recording, const JointLimits& limits) {
  Recording out = recording;
  if (out.num_frames() == 0) return out;
  for (int i = 0; i < kNumDof; ++i) {
    if (!limits.circular[size_t(i)]) continue;
    const double from =
        limits.bounded[size_t(i)] ? 0.5 * (limits.lower[i] + limits.upper[i]) - kPi : -kPi;
    const double first = out.positions(i, 0);
    const double shift = kTwoPi * std::round((wrap_into(first, from) - first) / kTwoPi);
    out.positions.row(i).array() += shift;
  }
  return out;
}

}  // namespace reachcast
