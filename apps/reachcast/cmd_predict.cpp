// predict: one reach of a recording, predicted with any registered method.
#include <cstdio>
#include <iostream>

#include <nlohmann/json.hpp>

#include "commands.hpp"
#include "option_args.hpp"
#include "reachcast/core/atomic_file.hpp"
#include "reachcast/core/error.hpp"
#include "reachcast/experiments/human_robot.hpp"
#include "reachcast/io/read_recording.hpp"
#include "reachcast/pipeline.hpp"
#include "reachcast/prediction/registry.hpp"

namespace reachcast::cli {

void add_predict(CLI::App& app) {
  auto* cmd = app.add_subcommand(
      "predict",
      "Predict a recorded reach from its first frame to its final palm position over its duration");
  struct Args {
    std::string recording, partner, scene, preset, weights, limits, training, output;
    std::string robot, robot_map, robot_trajectory, robot_scenario;
    bool json = false;
  };
  auto args = std::make_shared<Args>();
  cmd->add_option("--recording", args->recording,
                  "Active person's recording (50- or 12-column CSV)")
      ->required();
  auto* partner_option =
      cmd->add_option("--partner", args->partner, "Partner's recording of the same window");
  auto* robot =
      cmd->add_option("--partner-robot", args->robot,
                      "A robot as the partner instead: its URDF (e.g. models/pr2_like.urdf)");
  robot->excludes(partner_option);
  cmd->add_option("--partner-map", args->robot_map,
                  "With --partner-robot: JSON mapping the distance points to robot links")
      ->needs(robot);
  auto* trajectory = cmd->add_option("--partner-trajectory", args->robot_trajectory,
                                     "With --partner-robot: joint trajectory CSV (time, joints)");
  auto* scenario =
      cmd->add_option("--partner-scenario", args->robot_scenario,
                      "With --partner-robot: scenario JSON of straight-line end-effector moves");
  trajectory->needs(robot)->excludes(scenario);
  scenario->needs(robot);
  cmd->add_option("--scene", args->scene, "Scene JSON (obstacles)");
  auto* preset = cmd->add_option("--preset", args->preset,
                                 "Hand-tuned cost: aggressive or conservative (= --method)");
  auto* weights = cmd->add_option("--weights", args->weights,
                                  "Learned weights file (reachcast learn), for --method ioc");
  preset->excludes(weights);
  cmd->add_option("--limits", args->limits,
                  "Joint limits JSON (default: the weights file's, else the shipped T-RO limits)");
  cmd->add_option("--training", args->training,
                  "Folder of training pairs (human_one/, human_two/) for the data-driven methods");
  cmd->add_option("-o,--output", args->output, "Predicted motion (50-column CSV)")->required();
  cmd->add_flag("--json", args->json,
                "One JSON document on stdout instead of the text line (the motion is still "
                "written to -o)");
  auto options = add_options<PredictOptions>(cmd);
  cmd->callback([args, options] {
    check_output_file(args->output);  // before the prediction, not after
    PredictOptions o = options->build();
    if (!args->preset.empty()) o.method = args->preset;
    check_input(!predictors().find(o.method).learns || !args->weights.empty(),
                "predict: ", o.method,
                " needs learned weights: give --weights W.json (reachcast learn), or "
                "--preset aggressive|conservative or another --method");
    const bool with_robot = !args->robot.empty();
    check_input(
        !with_robot || !args->robot_map.empty(),
        "predict: --partner-robot needs --partner-map M.json (e.g. models/pr2_like_map.json)");
    check_input(!with_robot || !args->robot_trajectory.empty() || !args->robot_scenario.empty(),
                "predict: --partner-robot needs its motion: --partner-trajectory T.csv or "
                "--partner-scenario SC.json");
    RobotSetup robot_setup;
    if (with_robot) {
      robot_setup = load_robot_setup(args->robot, args->robot_map, args->robot_trajectory,
                                     args->robot_scenario);
      for (const auto& w : robot_setup.warnings) std::cerr << "warning: " << w << "\n";
    }
    const HumanModel model = HumanModel::load_default();
    PredictInputs inputs;
    if (!args->weights.empty()) {
      inputs.weights = std::make_shared<const FeatureWeights>(load_weights(args->weights));
    }
    const JointLimits limits = resolve_limits(args->limits, inputs.weights.get());
    TrainingData training;
    if (!args->training.empty()) {
      training =
          load_training(args->training + "/human_one", args->training + "/human_two", "", model);
      inputs.training = &training.pairs;
    }
    const Recording active = read_recording(args->recording);
    Recording partner;
    if (!args->partner.empty()) partner = read_recording(args->partner);
    Scene scene;
    if (!args->scene.empty()) scene = Scene::load(args->scene);
    RecordedReach reach =
        recorded_reach(model, active, args->partner.empty() ? nullptr : &partner, &scene, limits);
    if (with_robot) reach.request.partner = robot_setup.partner();
    const Prediction result = predict(model, reach.request, o, inputs);
    write_configuration_csv(args->output, result.trajectory);
    if (args->json) {
      // SI units (m, s), unlike the text line's mm and ms.
      const nlohmann::ordered_json doc = {{"method", o.method},
                                          {"status", result.status},
                                          {"usable", result.usable()},
                                          {"report", result.brief_report()},
                                          {"output", args->output},
                                          {"recording", args->recording},
                                          {"waypoints", result.trajectory.positions.cols()},
                                          {"duration", result.trajectory.duration()},
                                          {"plans", result.plans},
                                          {"iterations", result.iterations},
                                          {"goal_error", result.goal_error},
                                          {"recognised", result.recognised},
                                          {"seconds", result.seconds},
                                          {"seed", o.seed}};
      std::cout << doc.dump(2) << "\n";
    } else {
      std::printf(
          "%s: %s, %d plan(s), %d iterations, final goal error %.2f mm, %.1f ms, seed %llu -> "
          "%s\n",
          o.method.c_str(), result.status.c_str(), result.plans, result.iterations,
          result.goal_error * 1e3, result.seconds * 1e3, static_cast<unsigned long long>(o.seed),
          args->output.c_str());
    }
    if (!result.usable()) {
      throw UnusableResult{"prediction not usable: " + result.brief_report()};
    }
  });
}

}  // namespace reachcast::cli
