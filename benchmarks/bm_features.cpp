// Full feature evaluation (all 40 features: smoothness, partner distances, posture, obstacles) of a
// real 100-waypoint T-RO reach with its partner and the table. STOMP evaluates ~15 of these per
// iteration, so this bounds the cost side of the ≤ 0.5 ms iteration budget (DESIGN.md: ≤ 15 µs
// each).
#include <benchmark/benchmark.h>

#include "reachcast/features/feature_set.hpp"
#include "reachcast/io/recording.hpp"
#include "support/data.hpp"

namespace reachcast {
namespace {

struct Fixture {
  HumanModel model = HumanModel::load_default();
  Scene scene = Scene::load((testing::shared_data() / "tro2016" / "scene.json").string());
  LoadedPair pair = load_pair(pair_folders((testing::tro_training() / "human_one").string(),
                                           (testing::tro_training() / "human_two").string())[0]);
  Trajectory trajectory = to_trajectory(pair.active, 100);
  FeatureContext context;
  Fixture() {
    context.model = &model;
    context.scene = &scene;
    context.partner = human_partner_state(model, pair.partner.positions.col(0));
    KinematicsData fk;
    forward_kinematics(model, trajectory.positions.col(99), &fk);
    context.goal_obstacle = scene.nearest_obstacle(fk.point(Point::palm));
  }
};

void BM_FeaturesAll100(benchmark::State& state) {
  static const Fixture f;
  const FeatureSet set;
  FeatureWorkspace ws = set.make_workspace(100);
  Vector phi(set.size()), per_waypoint(100);
  const Vector weights = Vector::Ones(set.size());
  for (auto _ : state) {
    benchmark::DoNotOptimize(
        set.evaluate_weighted(f.trajectory, f.context, weights, &ws, per_waypoint, phi));
  }
}
BENCHMARK(BM_FeaturesAll100);

void BM_FeaturesOneGroup100(benchmark::State& state) {
  static const Fixture f;
  static const char* kNames[] = {"smoothness", "distance", "posture", "obstacle"};
  FeatureSetOptions options;
  options.groups = {kNames[state.range(0)]};
  const FeatureSet set(options);
  FeatureWorkspace ws = set.make_workspace(100);
  Vector phi(set.size());
  for (auto _ : state) {
    set.evaluate(f.trajectory, f.context, &ws, phi);
    benchmark::DoNotOptimize(phi.data());
  }
  state.SetLabel(kNames[state.range(0)]);
}
BENCHMARK(BM_FeaturesOneGroup100)->DenseRange(0, 3);

}  // namespace
}  // namespace reachcast

BENCHMARK_MAIN();
