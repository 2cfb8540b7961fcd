// features: the named feature values of recorded reaches; demo: the main job.
#include <filesystem>
#include <iomanip>
#include <iostream>
#include <map>

#include "commands.hpp"
#include "reachcast/core/error.hpp"
#include "reachcast/evaluation/statistics.hpp"
#include "reachcast/experiments/experiment.hpp"
#include "reachcast/features/feature_set.hpp"
#include "reachcast/io/csv.hpp"
#include "reachcast/io/recording.hpp"
#include "reachcast/model/kinematics.hpp"

namespace reachcast::cli {
namespace {

/// Features of a recorded reach: the active motion resampled to `waypoints` waypoints over its
/// duration, the partner held at its first configuration, no history (the recording's start).
Vector recorded_features(const HumanModel& model,
                         const FeatureSet& set,
                         const Recording& active,
                         const Recording* partner,
                         const Scene* scene,
                         int waypoints) {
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
  auto* cmd =
      app.add_subcommand("features", "Named, unweighted feature values of a recorded reach");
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
    const Vector phi = recorded_features(
        model, set, active, args->partner.empty() ? nullptr : &partner, &scene, args->waypoints);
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
    std::string data = embedded_data_dir() + "/tro2016";
    std::string output = "reachcast-demo";
    int threads = 0;
    int samples = 60;
    std::uint64_t seed = 1;
  };
  auto args = std::make_shared<Args>();
  cmd->add_option("--data", args->data, "Folder with human_one/, human_two/ and scene.json")
      ->capture_default_str();
  cmd->add_option("-o,--output", args->output, "Output folder (overwritten)")
      ->capture_default_str();
  cmd->add_option("--threads", args->threads, "Worker threads (0 = all cores)")
      ->capture_default_str()
      ->check(CLI::Range(0, 1024));
  cmd->add_option("--samples", args->samples, "IOC samples per demonstration")
      ->capture_default_str();
  cmd->add_option("--seed", args->seed, "Seed")->capture_default_str()->check(kSeed);
  cmd->callback([args] {
    namespace fs = std::filesystem;
    const fs::path root(args->data);
    const HumanModel model = HumanModel::load_default();
    // Every fourth embedded pair is a test motion, the others train: a small generalisation
    // experiment (the full ones run with `reachcast experiment`, see docs/results.md).
    ExperimentInput input;
    input.protocol = "generalization";
    input.scene_path = (root / "scene.json").string();
    input.scene = Scene::load(input.scene_path);
    const auto pairs = load_training_pairs(root.string(), model);
    for (size_t i = 0; i < pairs.size(); ++i) {
      if (i % 4 == 3) {
        TestMotion t;
        t.name = pairs[i].name;
        t.active = pairs[i].active;
        t.partner = pairs[i].partner;
        t.has_partner = true;
        input.test.push_back(std::move(t));
      } else {
        input.train.push_back(pairs[i]);
      }
    }
    input.train_source = input.test_source = root.string();
    input.notes.push_back("demo: every fourth embedded pair is a test motion, the others train");
    ExperimentOptions options;
    options.runs = 1;
    options.seed = args->seed;
    options.threads = args->threads;
    options.samples = args->samples;
    options.max_iterations = 100;
    options.replan_iterations = 30;
    options.force = true;
    options.progress = [](const std::string& line) { std::cerr << line << std::endl; };
    std::cout << "reachcast demo: " << input.train.size() << " training and " << input.test.size()
              << " test reaches from " << root.string() << "; learning, predicting with ioc and "
              << "the baselines, scoring (progress on stderr)\n\n";
    const ExperimentResult result = run_experiment(input, model, options, args->output);

    // Mean DTW per condition (the report has the full tables).
    std::map<std::string, std::vector<double>> task, joints;
    std::vector<std::string> order;
    for (const auto& row : result.rows) {
      const std::string key = row.method + (row.replan ? " (re-planning)" : "");
      if (!task.count(key)) order.push_back(key);
      task[key].push_back(row.scores.dtw_task);
      joints[key].push_back(row.scores.dtw_joints);
    }
    std::cout << std::left << std::setw(30) << "method" << std::right << std::setw(12) << "DTW task"
              << std::setw(12) << "DTW joints"
              << "\n";
    for (const auto& key : order) {
      const Summary t = summarize(task[key]), j = summarize(joints[key]);
      std::cout << std::left << std::setw(30) << key << std::right << std::fixed
                << std::setprecision(2) << std::setw(12) << t.mean << std::setw(12) << j.mean
                << "\n";
    }
    std::cout << "\n"
              << result.rows.size() << " predictions (" << result.failed_rows << " not ok) in "
              << std::setprecision(1) << result.seconds
              << " s; report: " << (fs::path(args->output) / "report.md").string() << "\n";
  });
}

}  // namespace reachcast::cli
