// recovery: the ground-truth recovery study of Goalset-PIIRL (plan with known weights, learn them
// back, compare weights and predictions).
#include <iostream>

#include "commands.hpp"
#include "reachcast/core/atomic_file.hpp"
#include "reachcast/core/error.hpp"
#include "reachcast/experiments/recovery.hpp"
#include "reachcast/io/recording.hpp"
#include "reachcast/model/joint_limits.hpp"
#include "reachcast/pipeline.hpp"

namespace reachcast::cli {

void add_recovery(CLI::App& app) {
  auto* cmd = app.add_subcommand(
      "recovery",
      "Ground-truth recovery study: plan reaches with known weights, learn them back (IOC), "
      "compare the weights and the predictions");
  struct Args {
    std::string recordings, partners, scene, limits, output;
    int motions = RecoveryOptions{}.motions, samples = RecoveryOptions{}.samples,
        iterations = StompOptions{}.max_iterations, threads = 0;
    double sampler_sigma = SamplerOptions{}.sigma;
    std::uint64_t seed = RecoveryOptions{}.seed;
  };
  auto args = std::make_shared<Args>();
  cmd->add_option("--recordings", args->recordings,
                  "Folder of the predicted person's recordings (e.g. training/human_one)")
      ->required();
  cmd->add_option("--partners", args->partners,
                  "Folder of the partner's recordings, paired by frame-range prefix")
      ->required();
  cmd->add_option("--scene", args->scene, "Scene JSON (obstacles)")->required();
  cmd->add_option("--motions", args->motions, "Recorded reaches used (the first ones)")
      ->capture_default_str()
      ->check(CLI::Range(1, 100000));
  cmd->add_option("--samples", args->samples, "IOC samples per synthetic demonstration")
      ->capture_default_str()
      ->check(CLI::Range(1, 100000));
  cmd->add_option("--iterations", args->iterations, "STOMP iterations per plan")
      ->capture_default_str()
      ->check(CLI::Range(1, 100000));
  cmd->add_option("--limits", args->limits,
                  "Joint-limits JSON (default: derived from the --recordings folder)");
  cmd->add_option("--sampler-sigma", args->sampler_sigma,
                  "IOC sampling noise: sigma x range/3 per DoF (the original's 1e-4)")
      ->capture_default_str()
      ->check(kPositive);
  cmd->add_option("--seed", args->seed, "Seed of the study")->capture_default_str()->check(kSeed);
  cmd->add_option("--threads", args->threads, "Worker threads (0 = all cores)")
      ->capture_default_str()
      ->check(CLI::Range(0, 1024));
  cmd->add_option("-o,--output", args->output, "Write the report as Markdown");
  cmd->callback([args] {
    if (!args->output.empty()) check_output_file(args->output);  // before the study, not after
    RecoveryOptions options;
    options.motions = args->motions;
    options.samples = args->samples;
    options.sampler.sigma = args->sampler_sigma;
    options.stomp.max_iterations = args->iterations;
    options.seed = args->seed;
    options.threads = args->threads;
    options.progress = [](const std::string& line) { std::cerr << line << std::endl; };

    const HumanModel model = HumanModel::load_default();
    const Scene scene = Scene::load(args->scene);
    const TrainingData training =
        load_training(args->recordings, args->partners, args->limits, model);

    const RecoveryResult result = recover(training.pairs, &scene, training.limits, model, options);
    for (const auto& w : result.warnings) std::cerr << "warning: " << w << "\n";
    const std::string report = result.markdown();
    std::cout << report << "\n" << result.brief_report() << "\n";
    if (!args->output.empty()) {
      write_file_atomically(args->output, report);
      std::cout << "report written to " << args->output << "\n";
    }
    if (!result.usable()) {
      throw UnusableResult{"recovery: " + std::string(to_string(result.status)) +
                           (result.message.empty() ? "" : ": " + result.message)};
    }
  });
}

}  // namespace reachcast::cli
