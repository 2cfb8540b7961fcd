// One online update (goal posterior over the candidate goals + their remainders). Budget
// (DESIGN.md, "Performance budgets"): ≤ 50 ms at the 95th percentile on one core with up to 6
// candidate goals.
//
// The reach is the first T-RO training pair (partner included) with the table scene; the
// candidate goals are those of the 73 training reaches (one per target box), the duration model
// is fitted on them, and the cost has all 40 features with learned-like weights (each term's
// effective weight 1 / |Φ_k| of the recorded motion). Each benchmark iteration observes the next
// 0.1 s of the reach and runs one update (the replay restarts, untimed, at the end of the reach).
// Counters: `median_ms`, `p95_ms` of the timed updates, `goals`.
#include <benchmark/benchmark.h>

#include <algorithm>
#include <cmath>
#include <vector>

#include "reachcast/features/feature_set.hpp"
#include "reachcast/io/recording.hpp"
#include "reachcast/pipeline.hpp"
#include "reachcast/prediction/online.hpp"
#include "support/data.hpp"

namespace reachcast {
namespace {

struct Fixture {
  HumanModel model = HumanModel::load_default();
  Scene scene = Scene::load((testing::shared_data() / "tro2016" / "scene.json").string());
  TrainingData training = load_training((testing::tro_training() / "human_one").string(),
                                        (testing::tro_training() / "human_two").string(),
                                        "",
                                        model);
  FeatureWeights weights;
  OnlineModel online;

  Fixture() {
    std::vector<Recording> actives;
    for (const auto& p : training.pairs) actives.push_back(p.active);
    online.goals = candidate_goals(model, actives, &scene);
    online.duration = fit_duration_model(model, actives);
    online.beta = 1.0;
    const FeatureSet features;
    const LoadedPair& pair = training.pairs[0];
    FeatureContext context;
    context.model = &model;
    context.scene = &scene;
    context.partner = human_partner_state(model, pair.partner.positions.col(0));
    const Trajectory recorded = to_trajectory(wrap_into_limits(pair.active, training.limits), 60);
    FeatureWorkspace ws = features.make_workspace(60);
    Vector phi(features.size());
    features.evaluate(recorded, context, &ws, phi);
    Vector w(features.size());
    for (int k = 0; k < features.size(); ++k) w[k] = 1.0 / std::max(std::abs(phi[k]), 1e-6);
    w[features.index("obstacle/penetration")] = 1000.0;
    weights = FeatureWeights::from_vector(features, w);
  }
};

const Fixture& fixture() {
  static const Fixture f;
  return f;
}

void run_updates(benchmark::State& state, int start_iterations) {
  const Fixture& f = fixture();
  OnlineOptions options;
  options.threads = 1;
  options.start_iterations = start_iterations;
  OnlinePredictor predictor(f.model, f.weights, &f.scene, f.online, f.training.limits, options);
  const Recording& a = f.training.pairs[0].active;
  const Recording& b = f.training.pairs[0].partner;
  Index frame = 0;
  std::vector<double> latencies;
  // Observes frames until an update is due; true if one is.
  auto advance = [&] {
    while (frame < a.num_frames()) {
      const Configuration q = b.positions.col(frame);
      predictor.observe(a.time[size_t(frame)], a.positions.col(frame), &q);
      frame++;
      if (predictor.update_due()) return true;
    }
    return false;
  };
  for (auto _ : state) {
    state.PauseTiming();
    if (!advance()) {
      predictor.reset();
      frame = 0;
      advance();
    }
    state.ResumeTiming();
    const OnlineUpdate u = predictor.update();
    benchmark::DoNotOptimize(u.most_likely);
    latencies.push_back(u.latency_seconds * 1e3);
  }
  std::sort(latencies.begin(), latencies.end());
  if (!latencies.empty()) {
    state.counters["median_ms"] = latencies[latencies.size() / 2];
    state.counters["p95_ms"] =
        latencies[std::min(latencies.size() - 1, size_t(std::ceil(0.95 * latencies.size())) - 1)];
  }
  state.counters["goals"] = double(f.online.goals.size());
}
// The default options: every goal's plan from the start at the first update.
void BM_OnlineUpdate(benchmark::State& state) { run_updates(state, 0); }
BENCHMARK(BM_OnlineUpdate)->Unit(benchmark::kMillisecond)->Iterations(60);

// OnlineOptions::start_iterations = 10: the start plans spread over the first four updates.
void BM_OnlineUpdateSpreadStart(benchmark::State& state) { run_updates(state, 10); }
BENCHMARK(BM_OnlineUpdateSpreadStart)->Unit(benchmark::kMillisecond)->Iterations(60);

}  // namespace
}  // namespace reachcast

BENCHMARK_MAIN();
