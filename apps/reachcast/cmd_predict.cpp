// predict: one reach of a recording, predicted with learned weights or a preset.
#include <cstdio>
#include <iostream>

#include "commands.hpp"
#include "reachcast/core/atomic_file.hpp"
#include "reachcast/core/error.hpp"
#include "reachcast/io/recording.hpp"
#include "reachcast/pipeline.hpp"

namespace reachcast::cli {

void add_predict(CLI::App& app) {
  auto* cmd = app.add_subcommand(
      "predict",
      "Predict a recorded reach from its first frame to its final palm position over its duration");
  struct Args {
    std::string recording, partner, scene, preset, weights, limits, output;
    std::string seed_timing = "minimum-jerk";
    std::uint64_t seed = 1;
    int threads = 0;
    bool replan = false, end_at_rest = false;
  };
  auto args = std::make_shared<Args>();
  cmd->add_option("--recording", args->recording, "Active person's recording (50-column CSV)")
      ->required();
  cmd->add_option("--partner", args->partner, "Partner's recording of the same window");
  cmd->add_option("--scene", args->scene, "Scene JSON (obstacles)");
  auto* preset =
      cmd->add_option("--preset", args->preset, "Hand-tuned cost: aggressive or conservative")
          ->check(CLI::IsMember({"aggressive", "conservative"}));
  auto* weights =
      cmd->add_option("--weights", args->weights, "Learned weights file (reachcast learn)");
  preset->excludes(weights);
  cmd->add_option("--limits", args->limits,
                  "Joint limits JSON (default: the weights file's, else the shipped T-RO limits)");
  cmd->add_option("--seed", args->seed, "Seed of the stochastic optimiser")
      ->capture_default_str()
      ->check(kSeed);
  cmd->add_option("--threads", args->threads, "Threads (0 = all cores)")
      ->capture_default_str()
      ->check(CLI::Range(0, 1024));
  cmd->add_flag("--end-at-rest", args->end_at_rest,
                "The free end rests (the motion stops at the goal) instead of the original's");
  cmd->add_option("--seed-timing", args->seed_timing,
                  "Timing of the seed's line: minimum-jerk or uniform (the original's)")
      ->capture_default_str();
  cmd->add_flag("--replan", args->replan,
                "Re-plan every 0.1 s with the partner following its recording");
  cmd->add_option("-o,--output", args->output, "Predicted motion (50-column CSV)")->required();
  cmd->callback([args] {
    check_output_file(args->output);  // before the prediction, not after
    check_input(!args->preset.empty() || !args->weights.empty(),
                "predict: give --preset aggressive|conservative or --weights W.json");
    const HumanModel model = HumanModel::load_default();
    CostSpec cost;
    JointLimits limits;
    bool have_limits = false;
    if (!args->weights.empty()) {
      const FeatureWeights w = load_weights(args->weights);
      cost = cost_from_weights(w);
      have_limits = limits_from_weights(w, &limits);
    } else {
      cost = cost_from_preset(parse_preset(args->preset));
    }
    if (!args->limits.empty()) {
      limits = JointLimits::load(args->limits);
    } else if (!have_limits) {
      limits = JointLimits::load(default_limits_path());
    }
    const Recording active = read_configuration_csv(args->recording);
    Recording partner;
    if (!args->partner.empty()) partner = read_configuration_csv(args->partner);
    Scene scene;
    if (!args->scene.empty()) scene = Scene::load(args->scene);
    const RecordedReach reach =
        recorded_reach(model, active, args->partner.empty() ? nullptr : &partner, &scene, limits);

    StompOptions options;
    options.seed = args->seed;
    options.num_threads = args->threads;
    options.seed_timing = parse_seed_timing(args->seed_timing);
    options.end_at_rest = args->end_at_rest;
    const GoalSetStomp stomp(model, options);
    ReplanOptions replan;
    replan.replan = args->replan;
    const ReplanResult result =
        predict_reach(stomp, reach, cost, limits, &scene, replan, args->seed);
    write_configuration_csv(args->output, result.executed);
    int iterations = 0;
    for (int i : result.plan_iterations) iterations += i;
    std::printf(
        "%s: %s, %d plan(s), %d iterations, final goal error %.2f mm, %.1f ms, seed %llu -> %s\n",
        cost.method.c_str(), to_string(result.status).c_str(), result.plans, iterations,
        result.goal_error * 1e3, result.elapsed_seconds * 1e3,
        static_cast<unsigned long long>(args->seed), args->output.c_str());
    if (result.status != ReplanStatus::ok) {
      throw UnusableResult{"prediction not usable: " + result.brief_report()};
    }
  });
}

}  // namespace reachcast::cli
