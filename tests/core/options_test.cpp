// Option tables: keys through nested structs, values read and printed by one description, clear
// refusals, profiles, and the JSON echo. Every options struct's every field round-trips.
#include "reachcast/core/options.hpp"

#include <map>
#include <string>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "reachcast/experiments/experiment.hpp"
#include "reachcast/experiments/online.hpp"
#include "reachcast/pipeline.hpp"

namespace reachcast {
namespace {

enum class Colour { red, light_blue };

}  // namespace

template <>
struct EnumNames<Colour> {
  static constexpr std::array<std::pair<Colour, std::string_view>, 2> values{
      {{Colour::red, "red"}, {Colour::light_blue, "light-blue"}}};
};

namespace {

struct Inner {
  double gain = 0.5;
  std::vector<double> taps{1, 2};
  static const OptionTable<Inner>& fields() {
    static const OptionTable<Inner> t = [] {
      OptionTable<Inner> table;
      table.field("gain", &Inner::gain, "a gain").field("taps", &Inner::taps, "some taps");
      return table;
    }();
    return t;
  }
};

struct Outer {
  int count = 3;
  bool on = false;
  std::uint64_t seed = 1;
  Colour colour = Colour::red;
  std::string label = "x";
  Inner inner;
  Inner secret;
  static const OptionTable<Outer>& fields() {
    static const OptionTable<Outer> t = [] {
      OptionTable<Outer> table;
      table.field("count", &Outer::count, "a count")
          .field("on", &Outer::on, "a switch")
          .field("seed", &Outer::seed, "a seed")
          .field("colour", &Outer::colour, "a colour")
          .field("label", &Outer::label, "a label")
          .nested("inner", &Outer::inner)
          .nested("secret", &Outer::secret, {"gain"})
          .flag("count", {"--count"})
          .flag("inner.gain", {"--gain"});
      return table;
    }();
    return t;
  }
  static Outer original_2016() {
    Outer o;
    o.count = 7;
    return o;
  }
};

TEST(Options, SetsFieldsThroughNestedKeys) {
  Outer o;
  set_option(&o, "count=5");
  set_option(&o, "on=yes");
  set_option(&o, "seed=18446744073709551615");
  set_option(&o, "colour=light-blue");
  set_option(&o, "inner.gain=2.5e-3");
  set_option(&o, "inner.taps=3, 4,5");
  set_option(&o, "label=a=b");
  EXPECT_EQ(o.count, 5);
  EXPECT_TRUE(o.on);
  EXPECT_EQ(o.seed, 18446744073709551615ull);
  EXPECT_EQ(o.colour, Colour::light_blue);
  EXPECT_DOUBLE_EQ(o.inner.gain, 2.5e-3);
  EXPECT_EQ(o.inner.taps, (std::vector<double>{3, 4, 5}));
  EXPECT_EQ(o.label, "a=b");
}

TEST(Options, RefusesBadKeysAndValuesNamingThem) {
  Outer o;
  auto message = [&](const std::string& assignment) {
    try {
      set_option(&o, assignment);
    } catch (const OptionError& e) {
      return std::string(e.what());
    }
    return std::string("no error");
  };
  EXPECT_NE(message("count=3.5").find("'count'"), std::string::npos);
  EXPECT_NE(message("seed=-1").find("0 to 18446744073709551615"), std::string::npos);
  EXPECT_NE(message("seed=18446744073709551616").find("seed"), std::string::npos);
  EXPECT_NE(message("colour=green").find("red or light-blue"), std::string::npos);
  EXPECT_NE(message("inner.gain=nan").find("finite"), std::string::npos);
  EXPECT_NE(message("inner.gain=1e400").find("finite"), std::string::npos);
  EXPECT_NE(message("nope=1").find("{count, on, seed, colour, label, inner.*, secret.*}"),
            std::string::npos);
  EXPECT_NE(message("inner.nope=1").find("inner.{gain, taps}"), std::string::npos);
  EXPECT_NE(message("inner=1").find("group"), std::string::npos);
  EXPECT_NE(message("count.x=1").find("not a group"), std::string::npos);
  EXPECT_NE(message("secret.gain=1").find("not settable"), std::string::npos);
  EXPECT_NE(message("count").find("key=value"), std::string::npos);
  // A long value is echoed cut short.
  const std::string long_value = message("count=" + std::string(10000, '7'));
  EXPECT_LT(long_value.size(), 200u);
  EXPECT_NE(long_value.find("777..."), std::string::npos);
  EXPECT_EQ(o.count, 3);  // nothing was set by the refused assignments
}

TEST(Options, ListsEveryFieldWithDefaultsAndFlags) {
  Outer o = options_for<Outer>(Profile::original_2016);
  EXPECT_EQ(o.count, 7);
  const auto lines = option_lines(o);
  std::map<std::string, OptionLine> by_key;
  for (const auto& l : lines) by_key[l.key] = l;
  EXPECT_EQ(lines.size(), 8u);  // 5 fields, inner.{gain, taps}, secret.taps (secret.gain hidden)
  EXPECT_FALSE(by_key.at("count").is_default);
  EXPECT_TRUE(by_key.at("inner.gain").is_default);
  EXPECT_EQ(by_key.count("secret.gain"), 0u);
  EXPECT_EQ(by_key.at("colour").value, "red");
  const auto flags = Outer::fields().flagged();
  ASSERT_EQ(flags.size(), 2u);
  EXPECT_EQ(flags[1].key, "inner.gain");
  EXPECT_EQ(flags[1].help, "a gain");
}

TEST(Options, JsonEchoIsNestedAndTyped) {
  Outer o;
  o.label = "quote\" and \\";
  const auto j = nlohmann::json::parse(options_json(option_lines(o)));
  EXPECT_EQ(j["count"], 3);
  EXPECT_EQ(j["on"], false);
  EXPECT_EQ(j["colour"], "red");
  EXPECT_EQ(j["label"], "quote\" and \\");
  EXPECT_DOUBLE_EQ(j["inner"]["gain"].get<double>(), 0.5);
  EXPECT_EQ(j["inner"]["taps"], nlohmann::json::array({1, 2}));
}

// Setting every listed key to its own printed value leaves the struct's listing unchanged: each
// field's reading and printing agree, for every options struct of the library.
template <class S>
void expect_round_trip(const S& options) {
  const auto lines = option_lines(options);
  ASSERT_FALSE(lines.empty());
  S copy = options;
  for (const auto& line : lines) {
    EXPECT_NO_THROW(S::fields().set(&copy, line.key, line.value))
        << line.key << " = " << line.value;
    EXPECT_FALSE(line.help.empty()) << line.key;
  }
  const auto again = option_lines(copy);
  ASSERT_EQ(again.size(), lines.size());
  for (std::size_t i = 0; i < lines.size(); ++i) EXPECT_EQ(again[i].value, lines[i].value);
  for (const auto& f : S::fields().flagged()) {
    bool listed = false;
    for (const auto& line : lines) listed |= line.key == f.key;
    EXPECT_TRUE(listed) << "flag " << f.flag.name << " names an unknown key " << f.key;
  }
}

TEST(Options, EveryLibraryStructRoundTrips) {
  expect_round_trip(StompOptions{});
  expect_round_trip(StompOptions::original_2016());
  expect_round_trip(LearnOptions{});
  expect_round_trip(PredictOptions{});
  expect_round_trip(ExperimentOptions{});
  expect_round_trip(ExperimentOptions::original_2016());
  expect_round_trip(OnlineOptions{});
  expect_round_trip(OnlineOptions::original_2016());
  expect_round_trip(OnlineExperimentOptions{});
  expect_round_trip(OnlineExperimentOptions::original_2016());
}

TEST(Options, TheOnlineOriginalProfileChangesThePlannersChoicesOnly) {
  std::vector<std::string> changed;
  for (const auto& line : option_lines(OnlineExperimentOptions::original_2016())) {
    if (!line.is_default) changed.push_back(line.key + "=" + line.value);
  }
  EXPECT_EQ(changed, (std::vector<std::string>{"learn.sampler.limits_in_sampling_metric=false",
                                               "online.stomp.limits_in_sampling_metric=false",
                                               "online.stomp.seed_timing=uniform"}));
}

TEST(Options, OnlineKeysReachThePlansButNotWhatThePredictorSets) {
  OnlineExperimentOptions o;
  set_option(&o, "online.stomp.num_rollouts=14");
  set_option(&o, "online.first_iterations=25");
  EXPECT_EQ(o.online.stomp.num_rollouts, 14);
  EXPECT_EQ(o.online.first_iterations, 25);
  // Set per plan or per row by the predictor and the experiment: not keys.
  for (const char* hidden : {"online.stomp.num_waypoints=5", "online.stomp.max_iterations=5",
                             "online.stomp.num_threads=2", "online.seed=3", "online.threads=2"}) {
    EXPECT_THROW(set_option(&o, hidden), OptionError) << hidden;
  }
}

TEST(Options, TheOriginalProfileChangesOnlyWhatDiffersFrom2016) {
  std::vector<std::string> changed;
  for (const auto& line : option_lines(ExperimentOptions::original_2016())) {
    if (!line.is_default) changed.push_back(line.key + "=" + line.value);
  }
  EXPECT_EQ(changed, (std::vector<std::string>{
                         "stomp.limits_in_sampling_metric=false", "stomp.seed_timing=uniform",
                         "replan.replan_iterations=0", "replan.partner_velocity_horizon=0",
                         "learn.sampler.limits_in_sampling_metric=false"}));
}

TEST(EnumNames, OneTableGivesNamesParsingAndChoices) {
  EXPECT_EQ(to_string(Colour::light_blue), "light-blue");
  EXPECT_EQ(parse_enum<Colour>("red", "colour"), Colour::red);
  EXPECT_EQ(enum_choices<Colour>(), "red or light-blue");
  EXPECT_THROW(parse_enum<Colour>("blue", "colour"), OptionError);
  EXPECT_EQ(to_string(parse_enum<Profile>("original-2016", "profile")), "original-2016");
}

}  // namespace
}  // namespace reachcast
