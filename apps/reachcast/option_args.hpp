#pragma once
// The command line of an options struct: --profile, --set KEY=VALUE and the flags its table
// declares, all read through the struct's one description (core/options.hpp).

#include <cstdint>
#include <memory>
#include <string>
#include <utility>
#include <vector>

#include <CLI/CLI.hpp>

#include "reachcast/core/options.hpp"

namespace reachcast::cli {

/// Registers the options of S on `cmd`; build() gives them after parsing: the profile's values,
/// then the flags in the order given, then each --set, validated.
template <class S>
class OptionArgs {
 public:
  explicit OptionArgs(CLI::App* cmd) {
    cmd->add_option("--profile", profile_,
                    "Option profile: " + enum_choices<Profile>() +
                        " (the 2016 code's behaviour where ours differs; docs/decisions.md)")
        ->capture_default_str();
    cmd->add_option("--set", sets_,
                    "Set any option, KEY=VALUE (repeatable; `reachcast options` lists the keys)");
    const S defaults{};
    const std::vector<OptionLine> lines = S::fields().lines(defaults, defaults);
    for (const FlaggedField& f : S::fields().flagged()) {
      std::string value;
      for (const auto& line : lines) {
        if (line.key == f.key) value = line.value;
      }
      const std::string key = f.key, flag = f.flag.name;
      const std::string help = f.help + " [" + key + (value.empty() ? "" : " = " + value) + "]";
      switch (f.flag.style) {
        case OptionFlag::Style::value:
          cmd->add_option_function<std::string>(
                 f.flag.name,
                 [this, key, flag](const std::string& v) {
                   given_.push_back({key, flag, v});
                 },
                 help)
              ->take_last();
          break;
        case OptionFlag::Style::sets_true:
        case OptionFlag::Style::sets_false: {
          const std::string text = f.flag.style == OptionFlag::Style::sets_true ? "true" : "false";
          cmd->add_flag_function(
              f.flag.name,
              [this, key, flag, text](std::int64_t) {
                given_.push_back({key, flag, text});
              },
              help);
          break;
        }
      }
    }
  }

  /// @throws OptionError for an unknown profile, key or a bad value, naming the flag given.
  S build() const {
    S options = options_for<S>(parse_enum<Profile>(profile_, "--profile"));
    for (const Given& g : given_) {
      try {
        S::fields().set(&options, g.key, g.text);
      } catch (const OptionError& e) {
        throw OptionError(g.flag + ": " + e.what());
      }
    }
    for (const auto& assignment : sets_) set_option(&options, assignment);
    try {
      options.validate();
    } catch (const OptionError& e) {
      throw OptionError(flag_of(e.what()) + e.what());
    }
    return options;
  }

 private:
  struct Given {
    std::string key, flag, text;
  };

  /// "--flag: " when a validation message names the field of a flag given ("sampler.sigma = -1",
  /// "SamplerOptions::samples = 0" or "runs: 0"), so that the user sees what they typed; else "".
  std::string flag_of(const std::string& message) const {
    for (const Given& g : given_) {
      const std::string field = g.key.substr(g.key.rfind('.') + 1);
      for (const char* after : {" = ", ": "}) {
        const std::size_t at = message.find(field + after);
        const bool starts = at != std::string::npos &&
                            (at == 0 || message[at - 1] == '.' || message[at - 1] == ':');
        if (starts) return g.flag + ": ";
      }
    }
    return "";
  }

  std::string profile_ = "default";
  std::vector<std::string> sets_;
  std::vector<Given> given_;
};

/// Makes OptionArgs<S> for `cmd`, kept alive by the returned pointer (capture it in the callback).
template <class S>
std::shared_ptr<OptionArgs<S>> add_options(CLI::App* cmd) {
  return std::make_shared<OptionArgs<S>>(cmd);
}

}  // namespace reachcast::cli
