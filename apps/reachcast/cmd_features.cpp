// features: the named feature values of recorded reaches; demo: the main job.
#include <filesystem>
#include <iostream>

#include <nlohmann/json.hpp>

#include "commands.hpp"
#include "reachcast/core/atomic_file.hpp"
#include "reachcast/core/error.hpp"
#include "reachcast/experiments/experiment.hpp"
#include "reachcast/experiments/report.hpp"
#include "reachcast/features/feature_set.hpp"
#include "reachcast/io/csv.hpp"
#include "reachcast/pipeline.hpp"

namespace reachcast::cli {

void add_features(CLI::App& app) {
  auto* cmd =
      app.add_subcommand("features", "Named, unweighted feature values of a recorded reach");
  struct Args {
    std::string recording, partner, scene;
    int waypoints = 100;
    bool json = false;
  };
  auto args = std::make_shared<Args>();
  cmd->add_option("--recording", args->recording,
                  "Active person's recording (50- or 12-column CSV)")
      ->required();
  cmd->add_option("--partner", args->partner, "Partner's recording of the same window");
  cmd->add_option("--scene", args->scene, "Scene JSON (obstacles)");
  cmd->add_option("--waypoints", args->waypoints, "Waypoints the motion is resampled to")
      ->capture_default_str()
      ->check(CLI::Range(2, 100000));
  cmd->add_flag("--json", args->json, "One JSON document instead of CSV");
  cmd->callback([args] {
    const HumanModel model = HumanModel::load_default();
    const Recording active = read_recording(args->recording);
    Recording partner;
    if (!args->partner.empty()) partner = read_recording(args->partner);
    Scene scene;
    if (!args->scene.empty()) scene = Scene::load(args->scene);
    const FeatureSet set;
    const Vector phi = recorded_features(
        model, set, active, args->partner.empty() ? nullptr : &partner, &scene, args->waypoints);
    if (args->json) {
      nlohmann::ordered_json values;
      for (int k = 0; k < set.size(); ++k) values[set.names()[k]] = phi[k];
      const nlohmann::ordered_json doc = {{"recording", args->recording},
                                          {"partner", args->partner},
                                          {"scene", args->scene},
                                          {"waypoints", args->waypoints},
                                          {"features", values}};
      std::cout << doc.dump(2) << "\n";
      return;
    }
    std::cout << "feature,value\n";
    for (int k = 0; k < set.size(); ++k) {
      std::cout << set.names()[k] << "," << format_number(phi[k]) << "\n";
    }
  });
}

void add_demo(CLI::App& app) {
  auto* cmd = app.add_subcommand(
      "demo",
      "The main job on the recordings embedded in the repository: learn, predict, evaluate");
  struct Args {
    std::string data;  ///< empty: the embedded recordings
    std::string output = "reachcast-demo";
    DemoOptions options;
  };
  auto args = std::make_shared<Args>();
  std::string places;
  for (const auto& dir : embedded_data_dirs())
    places.append(places.empty() ? "" : ", ").append(dir);
  cmd->add_option("--data", args->data,
                  "Folder with human_one/, human_two/ and scene.json (default: the embedded "
                  "recordings, tro2016/ in the first of: " +
                      places + ")");
  cmd->add_option("-o,--output", args->output, "Output folder (overwritten)")
      ->capture_default_str();
  cmd->add_option("--threads", args->options.threads, "Worker threads (0 = all cores)")
      ->capture_default_str()
      ->check(CLI::Range(0, 1024));
  cmd->add_option("--samples", args->options.samples, "IOC samples per demonstration")
      ->capture_default_str();
  cmd->add_option("--seed", args->options.seed, "Seed")->capture_default_str()->check(kSeed);
  cmd->callback([args] {
    if (args->data.empty()) args->data = embedded_data_dir() + "/tro2016";
    const HumanModel model = HumanModel::load_default();
    args->options.progress = [](const std::string& line) { std::cerr << line << std::endl; };
    const ExperimentResult result =
        run_demo(args->data, model, args->options, args->output, [](const std::string& line) {
          std::cout << line << "\n\n" << std::flush;
        });
    std::cout << condition_means_table(result) << "\n"
              << result.rows.size() << " predictions (" << result.failed_rows << " not ok) in "
              << format_number(result.seconds)
              << " s; report: " << (std::filesystem::path(args->output) / "report.md").string()
              << "\n";
    if (result.viewer.empty()) {
      std::cout
          << "viewer: not built (run scripts/install-deps.sh, then configure and build again)\n";
    } else {
      std::cout << "viewer: " << result.viewer
                << " (recorded, ioc and min-jerk of the test motions and their online "
                   "prediction; open it in a browser)\n";
    }
  });
}

}  // namespace reachcast::cli
