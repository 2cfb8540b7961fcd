// features and demo: the named feature values of recorded reaches.
#include <filesystem>
#include <iomanip>
#include <iostream>

#include "commands.hpp"
#include "reachcast/core/error.hpp"
#include "reachcast/features/feature_set.hpp"
#include "reachcast/io/csv.hpp"
#include "reachcast/io/recording.hpp"
#include "reachcast/model/kinematics.hpp"

namespace reachcast::cli {
namespace {

/// Features of a recorded reach: the active motion resampled to `waypoints` waypoints over its
/// duration, the partner held at its first configuration, no history (the recording's start).
Vector recorded_features(const HumanModel& model, const FeatureSet& set, const Recording& active,
                         const Recording* partner, const Scene* scene, int waypoints) {
  const Trajectory trajectory = to_trajectory(active, waypoints);
  FeatureContext context;
  context.model = &model;
  context.scene = scene;
  if (partner) {
    context.has_partner = true;
    context.partner = partner->positions.col(0);
  }
  if (scene && !scene->empty()) {
    KinematicsData fk;
    forward_kinematics(model, trajectory.positions.col(trajectory.num_waypoints() - 1), &fk);
    context.goal_obstacle = scene->nearest_obstacle(fk.point(Point::palm));
  }
  FeatureWorkspace workspace = set.make_workspace(trajectory.num_waypoints());
  Vector phi(set.size());
  set.evaluate(trajectory, context, &workspace, phi);
  return phi;
}

}  // namespace

void add_features(CLI::App& app) {
  auto* cmd = app.add_subcommand("features", "Named, unweighted feature values of a recorded reach");
  struct Args {
    std::string recording, partner, scene;
    int waypoints = 100;
  };
  auto args = std::make_shared<Args>();
  cmd->add_option("--recording", args->recording, "Active person's recording (50-column CSV)")
      ->required();
  cmd->add_option("--partner", args->partner, "Partner's recording of the same window");
  cmd->add_option("--scene", args->scene, "Scene JSON (obstacles)");
  cmd->add_option("--waypoints", args->waypoints, "Waypoints the motion is resampled to")
      ->capture_default_str()
      ->check(CLI::Range(2, 100000));
  cmd->callback([args] {
    const HumanModel model = HumanModel::load_default();
    const Recording active = read_configuration_csv(args->recording);
    Recording partner;
    if (!args->partner.empty()) {
      partner = read_configuration_csv(args->partner);
      check_input(partner.num_frames() == active.num_frames(), args->recording, " and ",
                  args->partner, ": the pair has ", active.num_frames(), " and ",
                  partner.num_frames(), " frames (expected the same time window)");
    }
    Scene scene;
    if (!args->scene.empty()) scene = Scene::load(args->scene);
    const FeatureSet set;
    const Vector phi = recorded_features(model, set, active, args->partner.empty() ? nullptr : &partner,
                                         &scene, args->waypoints);
    std::cout << "feature,value\n";
    for (int k = 0; k < set.size(); ++k) {
      std::cout << set.names()[k] << "," << format_number(phi[k]) << "\n";
    }
  });
}

void add_demo(CLI::App& app) {
  auto* cmd = app.add_subcommand(
      "demo", "The main job on the recordings embedded in the repository (data/tro2016)");
  auto data = std::make_shared<std::string>(embedded_data_dir() + "/tro2016");
  cmd->add_option("--data", *data, "Folder with human_one/, human_two/ and scene.json")
      ->capture_default_str();
  cmd->callback([data] {
    namespace fs = std::filesystem;
    const fs::path root(*data);
    const HumanModel model = HumanModel::load_default();
    const Scene scene = Scene::load((root / "scene.json").string());
    const auto pairs =
        pair_folders((root / "human_one").string(), (root / "human_two").string());
    std::cout << "reachcast demo: " << pairs.size() << " recorded reaches in " << root.string()
              << "\n\n";
    const FeatureSet set;
    Matrix phis(set.size(), Index(pairs.size()));
    std::cout << std::left << std::setw(24) << "motion" << std::right << std::setw(8) << "frames"
              << std::setw(10) << "duration" << std::setw(9) << "repairs" << std::setw(13)
              << "angle jumps" << std::setw(13) << "wrist jumps\n";
    for (size_t p = 0; p < pairs.size(); ++p) {
      const LoadedPair pair = load_pair(pairs[p]);
      std::cout << std::left << std::setw(24) << pair.name << std::right << std::setw(8)
                << pair.active.num_frames() << std::setw(9) << std::fixed << std::setprecision(2)
                << pair.active.duration() << "s" << std::setw(9) << pair.active.report.repairs()
                << std::setw(13) << pair.active.report.remaining_jumps.size() << std::setw(12)
                << pair.active.report.wrist_jumps.size() << "\n";
      phis.col(Index(p)) = recorded_features(model, set, pair.active, &pair.partner, &scene, 100);
    }
    std::cout << "\nfeatures over these reaches (min, mean, max):\n";
    for (int k = 0; k < set.size(); ++k) {
      const auto row = phis.row(k);
      std::cout << "  " << std::left << std::setw(34) << set.names()[k] << std::right
                << std::defaultfloat << std::setprecision(6) << std::setw(14) << row.minCoeff()
                << std::setw(14) << row.mean() << std::setw(14) << row.maxCoeff() << "\n";
    }
  });
}

}  // namespace reachcast::cli
