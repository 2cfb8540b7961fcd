// learn: feature weights from recorded reaches (Goalset-PIIRL sampling + IOC).
#include <iostream>

#include "commands.hpp"
#include "reachcast/core/atomic_file.hpp"
#include "reachcast/core/error.hpp"
#include "reachcast/io/recording.hpp"
#include "reachcast/learning/learn.hpp"
#include "reachcast/model/joint_limits.hpp"

namespace reachcast::cli {

void add_learn(CLI::App& app) {
  auto* cmd = app.add_subcommand(
      "learn", "Learn feature weights from recorded reaches (Goalset-PIIRL sampling + IOC)");
  struct Args {
    std::string recordings, partners, scene, limits, output, regularizer = "auto",
                                                             objective = "paper";
    bool cut = false;
    int samples = 300, threads = 0;
    double sampler_sigma = SamplerOptions{}.sigma;
    bool original_sample_limits = false;
    std::uint64_t seed = SamplerOptions{}.seed;
  };
  auto args = std::make_shared<Args>();
  cmd->add_option("--recordings", args->recordings,
                  "Folder of the predicted person's recordings (e.g. training/human_one)")
      ->required();
  cmd->add_option("--partners", args->partners,
                  "Folder of the partner's recordings, paired by frame-range prefix")
      ->required();
  cmd->add_option("--scene", args->scene, "Scene JSON (obstacles)")->required();
  cmd->add_flag("--cut", args->cut, "Also learn from the sub-motions starting every 0.1 s");
  cmd->add_option("--samples", args->samples, "Samples per demonstration")
      ->capture_default_str()
      ->check(CLI::Range(1, 100000));
  cmd->add_option("--regularizer", args->regularizer,
                  "L1 regulariser: 'auto' (cross-validation over the original's sweep) or θ >= 0")
      ->capture_default_str();
  cmd->add_option("--objective", args->objective, "IOC loss: paper (log-likelihood) or original")
      ->capture_default_str();
  cmd->add_option("--limits", args->limits,
                  "Joint-limits JSON (default: derived from the --recordings folder)");
  cmd->add_flag("--original-sample-limits", args->original_sample_limits,
                "Project IOC samples onto the joint limits in the original's metric");
  cmd->add_option("--sampler-sigma", args->sampler_sigma,
                  "IOC sampling noise: sigma x range/3 per DoF (the original's 1e-4)")
      ->capture_default_str()
      ->check(kPositive);
  cmd->add_option("--seed", args->seed, "Seed of the sampler")->capture_default_str()->check(kSeed);
  cmd->add_option("--threads", args->threads, "Worker threads (0 = all cores)")
      ->capture_default_str()
      ->check(CLI::Range(0, 1024));
  cmd->add_option("-o,--output", args->output, "Output weights JSON")->required();
  cmd->callback([args] {
    check_output_file(args->output);  // before the learning, not after
    LearnOptions options;
    options.demos.cut = args->cut;
    options.sampler.samples = args->samples;
    options.sampler.sigma = args->sampler_sigma;
    options.sampler.limits_in_sampling_metric = !args->original_sample_limits;
    options.sampler.seed = args->seed;
    options.ioc.objective = parse_objective(args->objective, "--objective");
    parse_regularizer(args->regularizer);  // bad text is exit 2 before any work
    options.regularizer = args->regularizer;
    options.threads = args->threads;
    options.progress = [](const std::string& line) { std::cerr << line << std::endl; };

    const HumanModel model = HumanModel::load_default();
    const Scene scene = Scene::load(args->scene);
    std::vector<LoadedPair> loaded;
    const JointLimits limits =
        load_training(args->recordings, args->partners, args->limits, model, &loaded);

    const LearnResult result = learn_from_loaded_pairs(loaded, &scene, limits, model, options);
    for (const auto& w : result.warnings) std::cerr << "warning: " << w << "\n";
    FeatureWeights weights = result.weights;
    weights.info["command"] = "\"learn\"";
    save_weights(weights, args->output);
    std::cout << result.brief_report() << "\nweights written to " << args->output << "\n";
    if (!result.usable()) {
      throw UnusableResult{"learn: " + std::string(to_string(result.status)) +
                           (result.message.empty() ? "" : ": " + result.message)};
    }
  });
}

}  // namespace reachcast::cli
