#pragma once
// Subcommands of the reachcast tool. Each registers itself on the CLI11 app and runs through the
// library; errors travel as exceptions to main, which prints one line and sets the exit code.

#include <charconv>
#include <cmath>
#include <cstdint>
#include <string>
#include <vector>

#include <CLI/CLI.hpp>

#include "reachcast/io/read_recording.hpp"

namespace reachcast::cli {

/// Exit codes (DESIGN.md): 0 success, 2 bad input, 3 result not usable.
inline constexpr int kExitBadInput = 2;
inline constexpr int kExitUnusable = 3;

/// Help text of an option naming a recording file (read_recording accepts both formats).
inline constexpr const char* kRecordingHelp =
    "Recording: 50-column configuration CSV or 12-column joint-centre CSV (fitted, 100 Hz)";

/// Thrown by a subcommand whose result was written but is not usable (exit code 3).
struct UnusableResult {
  std::string message;
};

void add_inspect(CLI::App& app);
void add_joints(CLI::App& app);
void add_limits(CLI::App& app);
void add_features(CLI::App& app);
void add_demo(CLI::App& app);
void add_predict(CLI::App& app);
void add_learn(CLI::App& app);
void add_recovery(CLI::App& app);
void add_experiment(CLI::App& app);
void add_options_command(CLI::App& app);
void add_view(CLI::App& app);
void add_stream(CLI::App& app);

/// Accepts a finite number > 0 (CLI::PositiveNumber prints the largest double in its message).
inline const CLI::Validator kPositive(
    [](std::string& text) {
      double v = 0;
      const bool ok = CLI::detail::lexical_cast(text, v) && std::isfinite(v) && v > 0;
      return ok ? std::string() : "expected a positive number, got " + text;
    },
    "POSITIVE");

/// Accepts a seed: a whole number in [0, 2^64 − 1] (CLI11 alone wraps "-1" around).
inline const CLI::Validator kSeed(
    [](std::string& text) {
      std::uint64_t v = 0;
      const auto [end, ec] = std::from_chars(text.data(), text.data() + text.size(), v);
      const bool ok = !text.empty() && ec == std::errc() && end == text.data() + text.size();
      return ok ? std::string()
                : "expected a whole number in [0, 18446744073709551615], got " + text.substr(0, 60);
    },
    "SEED");

/// Where the embedded recordings (data/tro2016) are looked for: $REACHCAST_EMBEDDED_DATA if it is
/// set, else share/reachcast/data beside the program if it exists (an installed program), else the
/// source tree's data/ (a program in the build tree).
std::vector<std::string> embedded_data_dirs();

/// The first of embedded_data_dirs() holding tro2016/.
/// @throws InputError naming every place looked at if none does.
std::string embedded_data_dir();

}  // namespace reachcast::cli
