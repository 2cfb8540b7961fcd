// learn: feature weights from recorded reaches (Goalset-PIIRL sampling + IOC).
#include <iostream>

#include <nlohmann/json.hpp>

#include "commands.hpp"
#include "option_args.hpp"
#include "reachcast/core/atomic_file.hpp"
#include "reachcast/core/error.hpp"
#include "reachcast/pipeline.hpp"
#include "reachcast/prediction/online.hpp"

namespace reachcast::cli {

void add_learn(CLI::App& app) {
  auto* cmd = app.add_subcommand(
      "learn", "Learn feature weights from recorded reaches (Goalset-PIIRL sampling + IOC)");
  struct Args {
    std::string recordings, partners, scene, limits, output;
    bool online = false;
    bool json = false;
  };
  auto args = std::make_shared<Args>();
  cmd->add_option("--recordings", args->recordings,
                  "Folder of the predicted person's recordings (e.g. training/human_one)")
      ->required();
  cmd->add_option("--partners", args->partners,
                  "Folder of the partner's recordings, paired by frame-range prefix (default: "
                  "single-person recordings of any name)");
  cmd->add_option("--scene", args->scene, "Scene JSON (obstacles; default: none)");
  cmd->add_option("--limits", args->limits,
                  "Joint-limits JSON (default: derived from the --recordings folder)");
  cmd->add_option("-o,--output", args->output, "Output weights JSON")->required();
  cmd->add_flag("--online", args->online,
                "Also store the online model (candidate goals, duration model, temperature) for "
                "`reachcast stream`");
  cmd->add_flag("--json", args->json,
                "One JSON document on stdout instead of the text report (the weights are still "
                "written to -o)");
  auto options = add_options<LearnOptions>(cmd);
  cmd->callback([args, options] {
    check_output_file(args->output);  // before the learning, not after
    LearnOptions o = options->build();
    o.progress = [](const std::string& line) { std::cerr << line << std::endl; };
    const HumanModel model = HumanModel::load_default();
    const Scene scene = args->scene.empty() ? Scene() : Scene::load(args->scene);
    const Scene* scene_ptr = scene.empty() ? nullptr : &scene;
    const TrainingData training =
        load_training(args->recordings, args->partners, args->limits, model);
    const LearnResult result = learn(model, training, scene_ptr, o);
    for (const auto& w : result.warnings) std::cerr << "warning: " << w << "\n";
    FeatureWeights weights = result.weights;
    weights.info["command"] = "\"learn\"";
    if (args->online) {
      OnlineOptions online;
      online.threads = o.threads;
      store_online_model(
          fit_online_model(model, training.pairs, scene_ptr, weights, training.limits, online),
          &weights);
    }
    save_weights(weights, args->output);
    if (args->json) {
      nlohmann::ordered_json named;
      for (const auto& [name, value] : weights.weights) named[name] = value;
      const nlohmann::ordered_json doc = {{"status", to_string(result.status)},
                                          {"usable", result.usable()},
                                          {"message", result.message},
                                          {"report", result.brief_report()},
                                          {"output", args->output},
                                          {"iterations", result.ioc.iterations},
                                          {"demonstrations", result.num_demonstrations},
                                          {"used_demonstrations", result.num_used_demonstrations},
                                          {"regularizer", result.regularizer},
                                          {"warnings", result.warnings},
                                          {"weights", named}};
      std::cout << doc.dump(2) << "\n";
    } else {
      std::cout << result.brief_report() << "\nweights written to " << args->output << "\n";
    }
    if (!result.usable()) {
      throw UnusableResult{"learn: " + std::string(to_string(result.status)) +
                           (result.message.empty() ? "" : ": " + result.message)};
    }
  });
}

}  // namespace reachcast::cli
