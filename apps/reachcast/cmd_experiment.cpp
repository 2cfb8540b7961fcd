// experiment: the paper's evaluation protocols (generalization, leave-one-out, interference).
#include <cmath>
#include <iostream>
#include <memory>

#include "commands.hpp"
#include "option_args.hpp"
#include "reachcast/core/error.hpp"
#include "reachcast/experiments/experiment.hpp"
#include "reachcast/experiments/human_robot.hpp"
#include "reachcast/experiments/online.hpp"

namespace reachcast::cli {
namespace {

/// The options every protocol shares, and its output folder.
struct Common {
  std::string scene, output;
  std::shared_ptr<OptionArgs<ExperimentOptions>> options;

  ExperimentOptions build() const {
    ExperimentOptions o = options->build();
    o.progress = [](const std::string& line) { std::cerr << line << std::endl; };
    return o;
  }
};

std::shared_ptr<Common> add_common(CLI::App* cmd) {
  auto common = std::make_shared<Common>();
  cmd->add_option("--scene", common->scene, "Scene JSON (obstacles; goal classes of GMM-GMR)");
  cmd->add_option("-o,--output", common->output, "Output folder")->required();
  common->options = add_options<ExperimentOptions>(cmd);
  return common;
}

void print(const ExperimentResult& r, const std::string& out) {
  std::cout << r.protocol << ": " << r.rows.size() << " rows (" << r.failed_rows << " not ok) in "
            << r.seconds << " s -> " << out << "/scores.csv, " << out << "/report.md\n";
  for (const auto& w : r.warnings) std::cerr << "warning: " << w << "\n";
}

}  // namespace

void add_experiment(CLI::App& app) {
  auto* cmd = app.add_subcommand(
      "experiment", "Evaluation protocols of the T-RO 2016 paper: score tables, report, plots");
  cmd->require_subcommand(1);

  auto* gen = cmd->add_subcommand("generalization",
                                  "Train on one folder of pairs, predict every motion of another");
  auto gen_dirs = std::make_shared<std::pair<std::string, std::string>>();
  gen->add_option("--train", gen_dirs->first, "Training folder (human_one/, human_two/)")
      ->required();
  gen->add_option("--test", gen_dirs->second,
                  "Test folder (human_one/, human_two/ optional: partner-free without it)")
      ->required();
  auto gen_common = add_common(gen);
  gen->callback([gen_common, gen_dirs] {
    const ExperimentOptions o = gen_common->build();
    const HumanModel model = HumanModel::load_default();
    print(run_generalization(gen_dirs->first, gen_dirs->second, gen_common->scene, model, o,
                             gen_common->output),
          gen_common->output);
  });

  auto* loo = cmd->add_subcommand("leave-one-out",
                                  "Hold out the motions of one goal region, train on the others");
  auto loo_dirs = std::make_shared<std::pair<std::string, std::string>>();
  loo->add_option("--data", loo_dirs->first, "Folder of pairs (human_one/, human_two/)")
      ->required();
  loo->add_option("--region", loo_dirs->second,
                  "Obstacle name of the held-out goal region (default: the region with the "
                  "fewest motions among those with at least 2)");
  auto loo_common = add_common(loo);
  loo->callback([loo_common, loo_dirs] {
    const ExperimentOptions o = loo_common->build();
    const HumanModel model = HumanModel::load_default();
    print(run_leave_one_out(loo_dirs->first, loo_common->scene, loo_dirs->second, model, o,
                            loo_common->output),
          loo_common->output);
  });

  auto* merge = cmd->add_subcommand(
      "merge", "Join the parts of a sharded run (--shard K/N) into the outputs of one run");
  struct MergeArgs {
    std::vector<std::string> parts;
    std::string output;
    bool force = false;
  };
  auto merge_args = std::make_shared<MergeArgs>();
  merge->add_option("PART", merge_args->parts, "The output folder of every shard")->required();
  merge->add_option("-o,--output", merge_args->output, "Output folder")->required();
  merge->add_flag("--force", merge_args->force, "Overwrite an existing output folder");
  merge->callback([merge_args] {
    const HumanModel model = HumanModel::load_default();
    print(merge_experiment(merge_args->parts, model, merge_args->output, merge_args->force,
                           [](const std::string& line) { std::cerr << line << std::endl; }),
          merge_args->output);
  });

  auto* onl = cmd->add_subcommand(
      "online",
      "Replay each test motion frame by frame; score goal inference and the predicted remainder "
      "at observed fractions 0.1 ... 0.9 (OUT/online.csv, OUT/report.md)");
  struct OnlineArgs {
    std::string train, test, scene, output;
  };
  auto onl_args = std::make_shared<OnlineArgs>();
  onl->add_option("--train", onl_args->train, "Training folder (human_one/, human_two/)")
      ->required();
  onl->add_option("--test", onl_args->test,
                  "Test folder (human_one/, human_two/ optional: partner-free without it)")
      ->required();
  onl->add_option("--scene", onl_args->scene, "Scene JSON (candidate goals, GMM-GMR's classes)");
  onl->add_option("-o,--output", onl_args->output, "Output folder")->required();
  auto onl_options = add_options<OnlineExperimentOptions>(onl);
  onl->callback([onl_args, onl_options] {
    OnlineExperimentOptions o = onl_options->build();
    o.progress = [](const std::string& line) { std::cerr << line << std::endl; };
    const HumanModel model = HumanModel::load_default();
    const OnlineExperimentResult r = run_online_experiment(
        onl_args->train, onl_args->test, onl_args->scene, model, o, onl_args->output);
    std::cout << "online: " << r.rows.size() << " rows in " << r.seconds << " s -> "
              << onl_args->output << "/online.csv, " << onl_args->output << "/report.md\n";
    for (const auto& w : r.warnings) std::cerr << "warning: " << w << "\n";
  });

  auto* hr = cmd->add_subcommand(
      "human-robot",
      "Predict every test motion with a robot as the partner (default: the shipped PR2-like robot "
      "and scenario), with and without re-planning and without the robot");
  struct RobotArgs {
    std::string train, test, robot, map, scenario, trajectory;
  };
  auto hr_args = std::make_shared<RobotArgs>();
  hr->add_option("--train", hr_args->train, "Training folder (human_one/, human_two/)")->required();
  hr->add_option("--test", hr_args->test, "Test folder (human_one/; partners are not used)")
      ->required();
  hr->add_option("--robot", hr_args->robot, "Robot URDF (default: models/pr2_like.urdf)");
  hr->add_option("--robot-map", hr_args->map,
                 "Mapping JSON of the distance points (default: models/pr2_like_map.json)");
  auto* hr_scenario =
      hr->add_option("--scenario", hr_args->scenario,
                     "Robot scenario JSON (default: models/pr2_like_tro2016_scenario.json)");
  hr->add_option("--robot-trajectory", hr_args->trajectory,
                 "Robot joint trajectory CSV instead of a scenario")
      ->excludes(hr_scenario);
  auto hr_common = add_common(hr);
  hr->callback([hr_common, hr_args] {
    const ExperimentOptions o = hr_common->build();
    const RobotSetup setup =
        load_robot_setup(hr_args->robot, hr_args->map, hr_args->trajectory, hr_args->scenario);
    const HumanModel model = HumanModel::load_default();
    const HumanRobotResult r = run_human_robot(hr_args->train, hr_args->test, hr_common->scene,
                                               setup, model, o, hr_common->output);
    std::cout << "human-robot: " << r.rows.size() << " rows (" << r.failed_rows << " not ok) in "
              << r.seconds << " s; robot within 0.15 m of the palm line on "
              << std::lround(100 * r.occlusion_fraction) << " % of the motions -> "
              << hr_common->output << "/scores.csv, " << hr_common->output << "/report.md\n";
    for (const auto& w : r.warnings) std::cerr << "warning: " << w << "\n";
  });

  auto* itf = cmd->add_subcommand(
      "interference",
      "Predict the test motions in which the partner comes close to the active hand");
  auto itf_dirs = std::make_shared<std::pair<std::string, std::string>>();
  auto threshold = std::make_shared<double>(0.3);
  itf->add_option("--train", itf_dirs->first, "Training folder (human_one/, human_two/)")
      ->required();
  itf->add_option("--test", itf_dirs->second, "Test folder (human_one/, human_two/)")->required();
  itf->add_option("--threshold", *threshold,
                  "Selection: partner body point within this distance of the active wrist or "
                  "palm at the same frame (m)")
      ->capture_default_str();
  auto itf_common = add_common(itf);
  itf->callback([itf_common, itf_dirs, threshold] {
    const ExperimentOptions o = itf_common->build();
    const HumanModel model = HumanModel::load_default();
    print(run_interference(itf_dirs->first, itf_dirs->second, itf_common->scene, *threshold, model,
                           o, itf_common->output),
          itf_common->output);
  });
}

}  // namespace reachcast::cli
