// experiment: the paper's evaluation protocols (generalization, leave-one-out, interference).
#include <iostream>
#include <memory>

#include "commands.hpp"
#include "reachcast/core/error.hpp"
#include "reachcast/experiments/experiment.hpp"

namespace reachcast::cli {
namespace {

struct CommonArgs {
  std::string scene, output;
  std::vector<std::string> methods = default_methods();
  std::string seed_timing = "minimum-jerk";
  bool original_limit_metric = false, original_sample_limits = false;
  ExperimentOptions options;
  bool no_replan_rows = false;
};

void add_common(CLI::App* cmd, CommonArgs* args) {
  cmd->add_option("--scene", args->scene, "Scene JSON (obstacles; goal classes of GMM-GMR)");
  cmd->add_option("--runs", args->options.runs, "Runs per test motion of the stochastic methods")
      ->capture_default_str()
      ->check(CLI::Range(1, 1000));
  cmd->add_option("--seed", args->options.seed, "Seed of the predictions")
      ->capture_default_str()
      ->check(kSeed);
  cmd->add_option("--threads", args->options.threads, "Worker threads (0 = all cores)")
      ->capture_default_str()
      ->check(CLI::Range(0, 1024));
  cmd->add_option("--samples", args->options.samples, "IOC samples per demonstration")
      ->capture_default_str()
      ->check(CLI::Range(1, 100000));
  cmd->add_option("--regularizer", args->options.regularizer,
                  "IOC L1 regulariser: a number >= 0 or 'auto' (cross-validation)")
      ->capture_default_str();
  cmd->add_option("--iterations", args->options.max_iterations, "STOMP iterations per plan")
      ->capture_default_str()
      ->check(CLI::Range(1, 100000));
  cmd->add_option("--replan-iterations", args->options.replan_iterations,
                  "Iterations of the re-plans after the first (0 = --iterations)")
      ->capture_default_str()
      ->check(CLI::Range(0, 100000));
  cmd->add_option("--seed-timing", args->seed_timing,
                  "Timing of the STOMP seed's line: minimum-jerk or uniform (the original's)")
      ->capture_default_str();
  cmd->add_flag("--end-at-rest", args->options.end_at_rest,
                "STOMP's free end rests (the motion stops at the goal) instead of the original's");
  cmd->add_flag("--original-limit-metric", args->original_limit_metric,
                "Project onto the joint limits in the original's metric (end held at rest)");
  cmd->add_flag("--original-sample-limits", args->original_sample_limits,
                "Project IOC samples onto the joint limits in the original's metric");
  cmd->add_flag("--converge", args->options.converge,
                "Stop each plan early when its cost stops improving (default: all iterations)");
  cmd->add_flag("--no-replan-rows", args->no_replan_rows,
                "Only single-plan rows (skips the cut weights and all re-planning)");
  cmd->add_option("--methods", args->methods,
                  "Comma-separated methods: ioc, aggressive, conservative, min-jerk, "
                  "nearest-neighbour, gmm-gmr-P, gmm-gmr-joint-P (P = prefix %)")
      ->delimiter(',')
      ->default_str([] {
        std::string list;
        for (const auto& m : default_methods()) list += (list.empty() ? "" : ",") + m;
        return list;
      }());
  cmd->add_option("--weights-noreplan", args->options.weights_noreplan,
                  "Weights JSON for the single-plan ioc rows instead of learning them")
      ->check(CLI::ExistingFile);
  cmd->add_option("--weights-replan", args->options.weights_replan,
                  "Weights JSON for the re-planning ioc rows instead of learning them")
      ->check(CLI::ExistingFile);
  cmd->add_flag("--force", args->options.force, "Overwrite an existing output folder");
  cmd->add_option("-o,--output", args->output, "Output folder")->required();
}

ExperimentOptions finish(const CommonArgs& args) {
  ExperimentOptions o = args.options;
  o.methods = args.methods;
  o.replan_rows = !args.no_replan_rows;
  o.seed_timing = parse_seed_timing(args.seed_timing);
  o.limits_in_sampling_metric = !args.original_limit_metric;
  o.sampler_limits_in_sampling_metric = !args.original_sample_limits;
  o.progress = [](const std::string& line) { std::cerr << line << std::endl; };
  o.validate();  // bad text is exit 2 before any work
  return o;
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
  auto gen_args = std::make_shared<CommonArgs>();
  auto gen_dirs = std::make_shared<std::pair<std::string, std::string>>();
  gen->add_option("--train", gen_dirs->first, "Training folder (human_one/, human_two/)")
      ->required();
  gen->add_option("--test", gen_dirs->second,
                  "Test folder (human_one/, human_two/ optional: partner-free without it)")
      ->required();
  add_common(gen, gen_args.get());
  gen->callback([gen_args, gen_dirs] {
    const ExperimentOptions o = finish(*gen_args);
    const HumanModel model = HumanModel::load_default();
    print(run_generalization(gen_dirs->first, gen_dirs->second, gen_args->scene, model, o,
                             gen_args->output),
          gen_args->output);
  });

  auto* loo = cmd->add_subcommand("leave-one-out",
                                  "Hold out the motions of one goal region, train on the others");
  auto loo_args = std::make_shared<CommonArgs>();
  auto loo_dirs = std::make_shared<std::pair<std::string, std::string>>();
  loo->add_option("--data", loo_dirs->first, "Folder of pairs (human_one/, human_two/)")
      ->required();
  loo->add_option("--region", loo_dirs->second,
                  "Obstacle name of the held-out goal region (default: the region with the "
                  "fewest motions among those with at least 2)");
  add_common(loo, loo_args.get());
  loo->callback([loo_args, loo_dirs] {
    const ExperimentOptions o = finish(*loo_args);
    const HumanModel model = HumanModel::load_default();
    print(run_leave_one_out(loo_dirs->first, loo_args->scene, loo_dirs->second, model, o,
                            loo_args->output),
          loo_args->output);
  });

  auto* itf = cmd->add_subcommand(
      "interference",
      "Predict the test motions in which the partner comes close to the active hand");
  auto itf_args = std::make_shared<CommonArgs>();
  auto itf_dirs = std::make_shared<std::pair<std::string, std::string>>();
  auto threshold = std::make_shared<double>(0.3);
  itf->add_option("--train", itf_dirs->first, "Training folder (human_one/, human_two/)")
      ->required();
  itf->add_option("--test", itf_dirs->second, "Test folder (human_one/, human_two/)")->required();
  itf->add_option("--threshold", *threshold,
                  "Selection: partner body point within this distance of the active wrist or "
                  "palm at the same frame (m)")
      ->capture_default_str();
  add_common(itf, itf_args.get());
  itf->callback([itf_args, itf_dirs, threshold] {
    const ExperimentOptions o = finish(*itf_args);
    const HumanModel model = HumanModel::load_default();
    print(run_interference(itf_dirs->first, itf_dirs->second, itf_args->scene, *threshold, model, o,
                           itf_args->output),
          itf_args->output);
  });
}

}  // namespace reachcast::cli
