// inspect, joints, limits: commands over single recordings and folders of them.
#include <cstdlib>
#include <filesystem>
#include <iostream>
#include <numbers>

#include <nlohmann/json.hpp>

#include "commands.hpp"
#include "reachcast/core/atomic_file.hpp"
#include "reachcast/core/error.hpp"
#include "reachcast/io/csv.hpp"
#include "reachcast/io/read_recording.hpp"
#include "reachcast/model/kinematics.hpp"

namespace reachcast::cli {
namespace {

// Units of the fit residual in text: millimetres and degrees.
void print_fit(const FitResidual& fit) {
  const double mm = 1e3, deg = 180.0 / std::numbers::pi;
  std::cout << "fit: joint centres fitted to the model (elbow rms "
            << format_number(fit.elbow_rms * mm) << " mm, max " << format_number(fit.elbow_max * mm)
            << " mm; wrist rms " << format_number(fit.wrist_rms * mm) << " mm, max "
            << format_number(fit.wrist_max * mm) << " mm; hand direction rms "
            << format_number(fit.direction_rms * deg) << " deg, max "
            << format_number(fit.direction_max * deg) << " deg; " << fit.unconverged_frames
            << " frame(s) not converged)\n";
}

void print_inspect(const Recording& r) {
  const auto& names = dof_names();
  std::cout << "file: " << r.path << "\n"
            << "frames: " << r.num_frames() << "\n"
            << "duration: " << format_number(r.duration()) << " s\n";
  if (r.report.dt_median > 0) {
    std::cout << "rate: " << format_number(1.0 / r.report.dt_median) << " Hz (time step min "
              << format_number(r.report.dt_min) << ", median " << format_number(r.report.dt_median)
              << ", max " << format_number(r.report.dt_max) << " s)\n";
  }
  if (r.report.fit.fitted) print_fit(r.report.fit);
  std::cout << "dof,min,max,first,last\n";
  for (int d = 0; d < kNumDof; ++d) {
    const auto row = r.positions.row(d);
    std::cout << names[d] << "," << format_number(row.minCoeff()) << ","
              << format_number(row.maxCoeff()) << "," << format_number(row(0)) << ","
              << format_number(row(row.size() - 1)) << "\n";
  }
  std::cout << "problems: " << r.report.summary() << "\n";
  for (const auto& jump : r.report.remaining_jumps) {
    std::cout << "  angle jump: " << names[jump.dof] << " at frame " << jump.frame << " by "
              << format_number(jump.size) << " rad\n";
  }
  for (const auto& jump : r.report.wrist_jumps) {
    std::cout << "  wrist jump: frame " << jump.frame << " by " << format_number(jump.size)
              << " m\n";
  }
}

// The same facts as print_inspect, in SI units (m, rad, s), as one JSON document.
void print_inspect_json(const Recording& r) {
  using json = nlohmann::ordered_json;
  const auto& names = dof_names();
  const RecordingReport& report = r.report;
  json doc;
  doc["file"] = r.path;
  doc["format"] = report.fit.fitted ? "joint-centres" : "configuration";
  doc["frames"] = r.num_frames();
  doc["duration"] = r.duration();
  doc["rate"] = report.dt_median > 0 ? json(1.0 / report.dt_median) : json(nullptr);
  doc["time_step"] = {{"min", report.dt_min}, {"median", report.dt_median}, {"max", report.dt_max}};
  json dofs = json::array();
  for (int d = 0; d < kNumDof; ++d) {
    const auto row = r.positions.row(d);
    dofs.push_back({{"name", names[d]},
                    {"min", row.minCoeff()},
                    {"max", row.maxCoeff()},
                    {"first", row(0)},
                    {"last", row(row.size() - 1)}});
  }
  doc["dofs"] = dofs;
  json angle_jumps = json::array(), wrist_jumps = json::array();
  for (const auto& jump : report.remaining_jumps) {
    angle_jumps.push_back({{"dof", names[jump.dof]}, {"frame", jump.frame}, {"size", jump.size}});
  }
  for (const auto& jump : report.wrist_jumps) {
    wrist_jumps.push_back({{"frame", jump.frame}, {"size", jump.size}});
  }
  doc["problems"] = {{"summary", report.summary()},
                     {"repairs", report.repairs()},
                     {"angle_jumps", angle_jumps},
                     {"wrist_jumps", wrist_jumps}};
  const FitResidual& fit = report.fit;
  doc["fit"] = fit.fitted ? json{{"elbow_rms", fit.elbow_rms},
                                 {"elbow_max", fit.elbow_max},
                                 {"wrist_rms", fit.wrist_rms},
                                 {"wrist_max", fit.wrist_max},
                                 {"direction_rms", fit.direction_rms},
                                 {"direction_max", fit.direction_max},
                                 {"unconverged_frames", fit.unconverged_frames}}
                          : json(nullptr);
  std::cout << doc.dump(2) << "\n";
}

void print_joints(const Recording& r) {
  const HumanModel model = HumanModel::load_default();
  std::string out = "frame,time";
  for (auto name : point_names()) {
    for (const char* axis : {"_x", "_y", "_z"}) out.append(",").append(name).append(axis);
  }
  out += ",palm_qw,palm_qx,palm_qy,palm_qz\n";
  KinematicsData fk;
  Vector row(2 + 3 * kNumPoints + 4);
  for (Index f = 0; f < r.num_frames(); ++f) {
    forward_kinematics(model, r.positions.col(f), &fk);
    row[0] = double(f);
    row[1] = r.time[size_t(f)];
    for (int k = 0; k < kNumPoints; ++k) row.segment<3>(2 + 3 * k) = fk.points[k];
    const Quaternion q = fk.palm_orientation();
    row.tail<4>() << q.w(), q.x(), q.y(), q.z();
    out += std::to_string(f);
    for (Index c = 1; c < row.size(); ++c) out.append(",").append(format_number(row[c]));
    out += "\n";
  }
  std::cout << out;
}

}  // namespace

void add_inspect(CLI::App& app) {
  auto* cmd = app.add_subcommand("inspect",
                                 "Frames, duration, rate, DoF ranges and problems of a recording");
  struct Args {
    std::string file;
    bool json = false;
  };
  auto args = std::make_shared<Args>();
  cmd->add_option("FILE", args->file, kRecordingHelp)->required();
  cmd->add_flag("--json", args->json, "One JSON document instead of text");
  cmd->callback([args] {
    const Recording r = read_recording(args->file);
    args->json ? print_inspect_json(r) : print_inspect(r);
  });
}

void add_joints(CLI::App& app) {
  auto* cmd = app.add_subcommand(
      "joints", "Joint centres and palm quaternion of every frame of a recording (CSV on stdout)");
  auto file = std::make_shared<std::string>();
  cmd->add_option("FILE", *file, kRecordingHelp)->required();
  cmd->callback([file] { print_joints(read_recording(*file)); });
}

void add_limits(CLI::App& app) {
  auto* cmd = app.add_subcommand(
      "limits", "Joint limits from training recordings: per DoF min/max plus a margin (JSON)");
  struct Args {
    std::vector<std::string> data;
    std::string output;
    double margin = 0.02, relative_margin = 0.05;
  };
  auto args = std::make_shared<Args>();
  cmd->add_option(
         "--data", args->data,
         "Folders of recordings, 50- or 12-column (e.g. training/human_one training/human_two)")
      ->required();
  cmd->add_option("--margin", args->margin, "Absolute margin (m or rad)")->capture_default_str();
  cmd->add_option("--relative-margin", args->relative_margin, "Margin as a fraction of the range")
      ->capture_default_str();
  cmd->add_option("-o,--output", args->output, "Output JSON file")->required();
  cmd->callback([args] {
    check_output_file(args->output);  // before reading the recordings, not after
    const HumanModel model = HumanModel::load_default();
    std::vector<Recording> recordings;
    for (const auto& dir : args->data) {
      check_input(std::filesystem::is_directory(dir), dir,
                  ": not a folder (expected a folder of CSV recordings)");
      std::vector<std::string> files;
      for (const auto& e : std::filesystem::directory_iterator(dir)) {
        if (e.path().extension() == ".csv") files.push_back(e.path().string());
      }
      check_input(!files.empty(), dir, ": no .csv recordings in this folder");
      std::sort(files.begin(), files.end());
      for (const auto& f : files) recordings.push_back(read_recording(f));
    }
    JointLimits limits =
        derive_joint_limits(recordings, model, args->margin, args->relative_margin);
    std::string source;
    for (const auto& dir : args->data) source.append(source.empty() ? "" : " ").append(dir);
    limits.source = source;
    limits.save(args->output);
    std::cout << "limits from " << recordings.size() << " recordings written to " << args->output
              << "\n";
  });
}

std::vector<std::string> embedded_data_dirs() {
  if (const char* env = std::getenv("REACHCAST_EMBEDDED_DATA")) return {env};
  // An installed program uses its own share/reachcast/data, even if the source tree it was built
  // from is still there; a program in the build tree has no such folder beside it.
  if (const std::string share = installed_share_dir();
      !share.empty() && std::filesystem::is_directory(share + "/data"))
    return {share + "/data"};
  return {(std::filesystem::path(REACHCAST_SOURCE_DIR) / "data").string()};
}

std::string embedded_data_dir() {
  const std::vector<std::string> dirs = embedded_data_dirs();
  std::string looked;
  for (const auto& dir : dirs) {
    if (std::filesystem::is_directory(std::filesystem::path(dir) / "tro2016")) return dir;
    looked.append(looked.empty() ? "" : ", ").append(dir);
  }
  throw InputError("demo: no embedded recordings (tro2016/) in " + looked +
                   "; give --data DIR or set REACHCAST_EMBEDDED_DATA");
}

}  // namespace reachcast::cli
