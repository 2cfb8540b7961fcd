// The line formats of `reachcast stream`: an update written by update_json reads back by
// parse_update_json to the same values, error objects are recognised, and malformed lines are
// refused naming their source.
#include "reachcast/prediction/stream_format.hpp"

#include <string>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "reachcast/core/error.hpp"
#include "reachcast/core/random.hpp"

namespace reachcast {
namespace {

using ::testing::HasSubstr;

OnlineUpdate random_update(std::uint64_t seed, int goals, int waypoints) {
  RandomStream rng(seed);
  OnlineUpdate u;
  u.time = 3.0 * rng.uniform();
  u.frames = 1 + int(100 * rng.uniform());
  u.latency_seconds = 0.05 * rng.uniform();
  double total = 0;
  for (int g = 0; g < goals; ++g) {
    GoalForecast f;
    f.name = "goal-" + std::to_string(g);
    f.position = Vector3(rng.normal(), rng.normal(), rng.normal());
    f.probability = rng.uniform();
    f.arrival_time = u.time + rng.uniform();
    f.status = g % 2 ? "iteration_limit" : "goal_not_reached";
    total += f.probability;
    u.goals.push_back(f);
  }
  for (auto& f : u.goals) f.probability /= total;
  u.most_likely = int(rng.uniform() * goals);
  GoalForecast& best = u.goals[size_t(u.most_likely)];
  best.reported = true;
  best.remainder.dt = 0.01 + 0.05 * rng.uniform();
  best.remainder.positions.resize(kNumDof, waypoints);
  best.palm.resize(3, waypoints);
  for (int i = 0; i < waypoints; ++i) {
    for (int d = 0; d < kNumDof; ++d) best.remainder.positions(d, i) = rng.normal();
    for (int c = 0; c < 3; ++c) best.palm(c, i) = rng.normal();
  }
  return u;
}

TEST(StreamFormat, AnUpdateReadsBackToTheSameValues) {
  for (std::uint64_t seed = 1; seed <= 20; ++seed) {
    const OnlineUpdate u = random_update(seed, 1 + int(seed % 5), 2 + int(seed % 7));
    const std::optional<OnlineUpdate> back = parse_update_json(update_json(u), "line");
    ASSERT_TRUE(back.has_value());
    EXPECT_EQ(back->time, u.time);
    EXPECT_EQ(back->frames, u.frames);
    EXPECT_EQ(back->status, u.status);
    EXPECT_NEAR(back->latency_seconds, u.latency_seconds, 1e-15);
    EXPECT_EQ(back->most_likely, u.most_likely);
    ASSERT_EQ(back->goals.size(), u.goals.size());
    for (size_t g = 0; g < u.goals.size(); ++g) {
      const GoalForecast &a = back->goals[g], &e = u.goals[g];
      EXPECT_EQ(a.name, e.name);
      EXPECT_EQ(a.position, e.position);
      EXPECT_EQ(a.probability, e.probability);
      EXPECT_EQ(a.arrival_time, e.arrival_time);
      EXPECT_EQ(a.status, e.status);
      EXPECT_EQ(a.reported, e.reported);
      if (!e.reported) continue;
      EXPECT_EQ(a.remainder.positions, e.remainder.positions);
      EXPECT_EQ(a.palm, e.palm);
      EXPECT_NEAR(a.remainder.dt, e.remainder.dt, 1e-12);
    }
  }
}

TEST(StreamFormat, ErrorObjectsAreNotUpdates) {
  EXPECT_FALSE(parse_update_json(stream_error_json(7, {2, "'x', expected a finite number"}), "l")
                   .has_value());
  OnlineUpdate none;  // no frames: no goal is most likely, no remainder
  none.status = "no_frames";
  const auto back = parse_update_json(update_json(none), "l");
  ASSERT_TRUE(back.has_value());
  EXPECT_EQ(back->most_likely, -1);
  EXPECT_TRUE(back->goals.empty());
}

TEST(StreamFormat, MalformedLinesAreRefusedNamingTheirSource) {
  const std::string good = update_json(random_update(3, 3, 4));
  auto refused = [](const std::string& line, const std::string& what) {
    try {
      parse_update_json(line, "out.jsonl:5");
      ADD_FAILURE() << "accepted: " << line;
    } catch (const InputError& e) {
      EXPECT_THAT(e.what(), HasSubstr("out.jsonl:5"));
      EXPECT_THAT(e.what(), HasSubstr(what)) << e.what();
    }
  };
  refused("not json", "not a JSON object");
  refused("[1, 2]", "expected an update of reachcast stream");
  refused(R"({"time": 1})", "expected an update of reachcast stream");
  std::string bad = good;
  bad.replace(bad.find("\"probability\":") + 14, 1, "7");  // a probability of 7…
  refused(bad, "expected a probability in [0, 1]");
  bad = good;
  bad.replace(bad.find("\"most_likely\":\"") + 15, 4, "nope");
  refused(bad, "is not one of the goals");
  bad = good;
  bad.replace(bad.find("\"palm\":[[") + 9, 0, "1,");  // a palm point of 4 values
  refused(bad, "expected a palm point [x, y, z]");
  refused(std::string(80, '[') + std::string(80, ']'), "out.jsonl:5");
}

}  // namespace
}  // namespace reachcast
