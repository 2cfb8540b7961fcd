// options: every option key of a command, with its default and meaning.
#include <cstdio>
#include <iostream>

#include "commands.hpp"
#include "reachcast/core/error.hpp"
#include "reachcast/experiments/experiment.hpp"
#include "reachcast/experiments/online.hpp"
#include "reachcast/pipeline.hpp"

namespace reachcast::cli {
namespace {

template <class S>
void print_options(Profile profile, bool json) {
  const std::vector<OptionLine> lines = S::fields().lines(options_for<S>(profile), S{});
  if (json) {
    std::cout << options_json(lines) << "\n";
    return;
  }
  for (const auto& line : lines) {
    std::printf("%s = %s%s\n    %s\n", line.key.c_str(), line.value.c_str(),
                line.is_default ? "" : "  (profile)", line.help.c_str());
  }
}

}  // namespace

void add_options_command(CLI::App& app) {
  auto* cmd = app.add_subcommand(
      "options",
      "The option keys of a command (for --set KEY=VALUE), with their values and meaning");
  struct Args {
    std::string command, profile = "default";
    bool json = false;
  };
  auto args = std::make_shared<Args>();
  cmd->add_option(
         "COMMAND", args->command,
         "predict, learn, experiment (its protocols but online), experiment-online or stream")
      ->required();
  cmd->add_option("--profile", args->profile, "Show the values of a profile")
      ->capture_default_str();
  cmd->add_flag("--json", args->json, "One JSON document instead of text");
  cmd->callback([args] {
    const Profile profile = parse_enum<Profile>(args->profile, "--profile");
    if (args->command == "predict") {
      print_options<PredictOptions>(profile, args->json);
    } else if (args->command == "learn") {
      print_options<LearnOptions>(profile, args->json);
    } else if (args->command == "stream") {
      print_options<OnlineOptions>(profile, args->json);
    } else if (args->command == "experiment-online") {
      print_options<OnlineExperimentOptions>(profile, args->json);
    } else {
      check_option(args->command == "experiment", "options: '", excerpt(args->command),
                   "' is not a command with options, expected predict, learn, experiment, "
                   "experiment-online or stream");
      print_options<ExperimentOptions>(profile, args->json);
    }
  });
}

}  // namespace reachcast::cli
