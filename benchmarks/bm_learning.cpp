// Goalset-PIIRL. Budget (DESIGN.md, "Performance budgets"): sampling + learning on the 73 T-RO
// training motions × 300 samples ≤ 60 s on 2 cores (BM_LearnTro73).
//
// BM_Sampler: 300 samples around each of the first 4 training demonstrations with the original's
// sampler options (jerk metric, σ = 1e-4 × range/3, up to 20 attempts per sample); counters
// `samples_per_s` (accepted) and `attempts_per_s` (drawn, projected and collision-checked).
// Argument: threads. BM_LearnTro73 runs the whole `reachcast learn` pipeline once (regulariser
// 0.01 as the experiments use; with `auto` the cross-validation adds its own time) on 2 threads.
#include <benchmark/benchmark.h>

#include "reachcast/features/feature_set.hpp"
#include "reachcast/io/recording.hpp"
#include "reachcast/learning/demonstration.hpp"
#include "reachcast/learning/learn.hpp"
#include "reachcast/learning/sampler.hpp"
#include "reachcast/pipeline.hpp"
#include "support/data.hpp"

namespace reachcast {
namespace {

std::vector<LoadedPair> training_pairs(const HumanModel& model, std::size_t count) {
  RecordingOptions reading;
  reading.model = &model;
  const auto paths = pair_folders((testing::tro_training() / "human_one").string(),
                                  (testing::tro_training() / "human_two").string());
  std::vector<LoadedPair> pairs;
  for (std::size_t i = 0; i < paths.size() && i < count; ++i)
    pairs.push_back(load_pair(paths[i], reading));
  return pairs;
}

void BM_Sampler(benchmark::State& state) {
  const HumanModel model = HumanModel::load_default();
  const Scene scene = Scene::load((testing::shared_data() / "tro2016" / "scene.json").string());
  const JointLimits limits = JointLimits::load(default_limits_path());
  std::vector<Demonstration> demos;
  for (LoadedPair pair : training_pairs(model, 4)) {
    pair.active = wrap_into_limits(pair.active, limits);
    for (auto& d : make_demonstrations(pair, model, &scene, {}, int(demos.size()))) {
      demos.push_back(std::move(d));
    }
  }
  const FeatureSet features;
  SamplerOptions options;
  options.threads = int(state.range(0));
  Index accepted = 0, attempts = 0;
  for (auto _ : state) {
    const SamplerResult r = sample_demonstrations(demos, model, &scene, limits, features, options);
    accepted += r.total.accepted;
    attempts += r.total.attempts;
    benchmark::DoNotOptimize(r.data);
  }
  state.counters["samples_per_s"] =
      benchmark::Counter(double(accepted), benchmark::Counter::kIsRate);
  state.counters["attempts_per_s"] =
      benchmark::Counter(double(attempts), benchmark::Counter::kIsRate);
}
BENCHMARK(BM_Sampler)->Arg(1)->Arg(2)->Unit(benchmark::kSecond)->UseRealTime();

void BM_LearnTro73(benchmark::State& state) {
  const HumanModel model = HumanModel::load_default();
  const Scene scene = Scene::load((testing::shared_data() / "tro2016" / "scene.json").string());
  const std::vector<LoadedPair> pairs = training_pairs(model, 1000);
  const JointLimits limits = JointLimits::load(default_limits_path());
  LearnOptions options;
  options.regularizer = "0.01";
  options.threads = 2;
  for (auto _ : state) {
    const LearnResult r = learn_from_loaded_pairs(pairs, &scene, limits, model, options);
    if (!r.usable()) state.SkipWithError(r.brief_report().c_str());
    state.counters["sampling_s"] = r.seconds.sampling;
    state.counters["learning_s"] = r.seconds.learning;
  }
}
BENCHMARK(BM_LearnTro73)->Iterations(1)->Unit(benchmark::kSecond)->UseRealTime();

}  // namespace
}  // namespace reachcast

BENCHMARK_MAIN();
