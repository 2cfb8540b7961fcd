// view: a self-contained HTML page showing a recording, its partner, the scene and predictions.
#include <filesystem>
#include <iostream>
#include <set>

#include "commands.hpp"
#include "reachcast/core/atomic_file.hpp"
#include "reachcast/core/error.hpp"
#include "reachcast/experiments/viewer_page.hpp"

namespace reachcast::cli {
namespace {

namespace fs = std::filesystem;

/// Legend labels of the prediction files: their names without .csv, or their folders' names
/// (experiment outputs: predictions/<condition>/<motion>-run0.csv) when the names repeat.
std::vector<std::string> prediction_labels(const std::vector<std::string>& paths) {
  const auto unique = [](const std::vector<std::string>& names) {
    return std::set<std::string>(names.begin(), names.end()).size() == names.size();
  };
  std::vector<std::string> stems, folders, both;
  for (const auto& p : paths) {
    const fs::path path(p);
    stems.push_back(path.stem().string());
    folders.push_back(path.parent_path().filename().string());
    both.push_back(folders.back() + "/" + stems.back());
  }
  if (unique(stems)) return stems;
  return unique(folders) ? folders : both;
}

}  // namespace

void add_view(CLI::App& app) {
  auto* cmd = app.add_subcommand(
      "view",
      "Write a self-contained HTML page (3D, in a browser) of a recording, its partner, the scene "
      "and predictions");
  struct Args {
    std::string recording, partner, scene, title, output, online;
    std::vector<std::string> predictions;
  };
  auto args = std::make_shared<Args>();
  cmd->add_option("--recording", args->recording,
                  "Active person's recording (50- or 12-column CSV)")
      ->required();
  cmd->add_option("--partner", args->partner, "Partner's recording of the same window");
  cmd->add_option("--scene", args->scene, "Scene JSON (obstacles)");
  cmd->add_option(
      "--prediction", args->predictions,
      "Predicted motion (50- or 12-column CSV, e.g. from reachcast predict); repeatable");
  cmd->add_option("--online", args->online,
                  "Online updates over the recording: the output of reachcast stream fed with it "
                  "(goal probabilities and the predicted remainder at each update)");
  cmd->add_option("--title", args->title, "Title of the page (default: the recording's name)");
  cmd->add_option("-o,--output", args->output, "HTML page to write")->required();
  cmd->callback([args] {
    require_viewer();
    const HumanModel model = HumanModel::load_default();
    const Recording recording = read_recording(args->recording);
    Recording partner;
    if (!args->partner.empty()) partner = read_recording(args->partner);
    Scene scene;
    if (!args->scene.empty()) scene = Scene::load(args->scene);
    std::vector<Recording> predictions;
    for (const auto& p : args->predictions) predictions.push_back(read_recording(p));
    const std::string name = fs::path(args->recording).stem().string();
    ViewerEpisode episode =
        recorded_episode(model, name, recording, args->partner.empty() ? nullptr : &partner,
                         predictions, prediction_labels(args->predictions));
    if (!args->online.empty()) episode.online = read_stream_updates(args->online);
    const std::string page =
        viewer_page(args->title.empty() ? name : args->title, scene, {episode});
    write_file_atomically(args->output, page);
    std::cout << "viewer page: " << args->output << " (" << recording.num_frames()
              << " recorded frames" << (args->partner.empty() ? "" : ", partner") << ", "
              << predictions.size() << " prediction(s), " << episode.online.size()
              << " online update(s), " << scene.obstacles().size() << " obstacle(s), "
              << (page.size() + 512) / 1024 << " KiB)\n";
  });
}

}  // namespace reachcast::cli
