// stream: online prediction of a reach from frames on stdin, one JSON update per update period.
#include <iostream>

#include "commands.hpp"
#include "option_args.hpp"
#include "reachcast/core/error.hpp"
#include "reachcast/pipeline.hpp"
#include "reachcast/prediction/stream.hpp"

namespace reachcast::cli {

void add_stream(CLI::App& app) {
  auto* cmd = app.add_subcommand(
      "stream",
      "Online prediction: frames on stdin (50 columns, or 100 with the partner's), one JSON update "
      "per 0.1 s of recording time on stdout (docs/formats.md)");
  struct Args {
    std::string weights, scene, goals, limits;
  };
  auto args = std::make_shared<Args>();
  cmd->add_option("--weights", args->weights,
                  "Learned weights with an `online` member (reachcast learn --online)")
      ->required();
  cmd->add_option("--scene", args->scene, "Scene JSON (obstacles)");
  cmd->add_option("--goals", args->goals,
                  "Candidate goals JSON {\"goals\": [{\"name\", \"position\"}]} (default: the "
                  "weights file's)");
  cmd->add_option("--limits", args->limits,
                  "Joint limits JSON (default: the weights file's, else the shipped T-RO limits)");
  auto options = add_options<OnlineOptions>(cmd);
  cmd->callback([args, options] {
    const HumanModel model = HumanModel::load_default();
    const FeatureWeights weights = load_weights(args->weights);
    OnlineModel online;
    const bool stored = online_model_from_weights(weights, &online);
    if (!args->goals.empty()) online.goals = load_goals(args->goals);
    check_input(stored || !args->goals.empty(), args->weights,
                ": online: missing, expected the online model (learn with `reachcast learn "
                "--online`) or candidate goals with --goals FILE");
    if (online.prior.size() != Index(online.goals.size())) online.prior.resize(0);
    const JointLimits limits = resolve_limits(args->limits, &weights);
    Scene scene;
    if (!args->scene.empty()) scene = Scene::load(args->scene);
    OnlinePredictor predictor(model, weights, &scene, online, limits, options->build());
    const StreamSummary s = run_stream(std::cin, std::cout, &predictor);
    std::cerr << "stream: " << s.frames << " frames, " << s.updates << " updates, " << s.errors
              << " malformed line(s)\n";
  });
}

}  // namespace reachcast::cli
