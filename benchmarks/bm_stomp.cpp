// Goal Set STOMP. Budgets (DESIGN.md, "Performance budgets"): one iteration of 20 rollouts (5
// reused) with all features ≤ 0.5 ms; one full prediction ≤ 100 ms at 200 iterations (≤ 40 ms when
// converged); a warm-started re-plan ≤ 20 ms; the bare update ≤ 0.2 ms. For scale, MoveIt's STOMP
// core spends 1.2–1.5 ms per iteration at 23 DoF × 100 waypoints × 10 rollouts with no cost at all
// (BM_StompBare).
//
// The reach is the first T-RO training pair (human_one active, human_two the partner held at its
// first frame) with the table scene. The cost has all 40 features with learned-like weights: each
// term's effective weight is 1 / |Φ_k| of the recorded motion, so every term contributes about 1
// (the obstacle term keeps its hand-set weight 1000).
//
// Arguments: threads (1, 2). Counters: `time_per_iteration` (plan time / STOMP iterations, setup
// included; BM_StompIteration warm-starts from STOMP's projected IK seed so the setup is one
// projection and one evaluation) and `iterations` (STOMP iterations per plan).
#include <benchmark/benchmark.h>

#include <cmath>
#include <memory>

#include "reachcast/features/feature_set.hpp"
#include "reachcast/io/recording.hpp"
#include "reachcast/model/joint_limits.hpp"
#include "reachcast/pipeline.hpp"
#include "reachcast/planning/feature_cost.hpp"
#include "reachcast/planning/replanner.hpp"
#include "reachcast/planning/stomp.hpp"
#include "support/data.hpp"

namespace reachcast {
namespace {

constexpr int kWaypoints = 100;

struct Fixture {
  HumanModel model = HumanModel::load_default();
  Scene scene = Scene::load((testing::shared_data() / "tro2016" / "scene.json").string());
  JointLimits training_limits = JointLimits::load(default_limits_path());
  LoadedPair pair = load_pair(pair_folders((testing::tro_training() / "human_one").string(),
                                           (testing::tro_training() / "human_two").string())[0]);
  RecordedReach reach = recorded_reach(model, pair.active, &pair.partner, &scene, training_limits);
  JointLimits limits = reach.request.limits;
  FeatureSet features;  // all 40
  FeatureContext context;
  Vector weights;
  std::unique_ptr<FeatureCost> cost;
  Trajectory seed;  // STOMP's projected IK seed (warm start of the per-iteration runs)

  Fixture() {
    context.model = &model;
    context.scene = &scene;
    context.partner = human_partner_state(model, pair.partner.positions.col(0));
    context.goal_obstacle = reach.request.goal_obstacle;
    // Learned-like weights from the recorded motion (the limits' 2π lift), resampled.
    Recording wrapped = wrap_into_limits(pair.active, training_limits);
    const Trajectory recorded = to_trajectory(wrapped, kWaypoints);
    FeatureWorkspace ws = features.make_workspace(kWaypoints);
    Vector phi(features.size());
    features.evaluate(recorded, context, &ws, phi);
    weights.resize(features.size());
    for (int k = 0; k < features.size(); ++k) weights[k] = 1.0 / std::max(std::abs(phi[k]), 1e-6);
    cost = std::make_unique<FeatureCost>(features, context, weights);
    // STOMP's own seed (IK with the pelvis fallback, projected): a plan of 0 iterations.
    StompOptions options;
    options.max_iterations = 0;
    seed = GoalSetStomp(model, options).plan(problem(false), *cost).trajectory;
  }

  StompProblem problem(bool warm) const {
    StompProblem p;
    p.start = reach.request.start;
    p.goal = reach.request.goal;
    p.duration = reach.request.duration;
    p.limits = &limits;
    if (warm) p.initial = &seed;
    return p;
  }
};

const Fixture& fixture() {
  static const Fixture f;
  return f;
}

void run(benchmark::State& state,
         const GoalSetStomp& stomp,
         const StompProblem& problem,
         const TrajectoryCost& cost) {
  std::int64_t iterations = 0;
  std::uint64_t seed = 1;
  for (auto _ : state) {
    StompProblem p = problem;
    p.seed = seed++;  // a new plan every time, not a cached one
    const StompResult r = stomp.plan(p, cost);
    benchmark::DoNotOptimize(r.cost);
    iterations += r.iterations;
  }
  state.counters["iterations"] = double(iterations) / double(state.iterations());
  // Wall time per STOMP iteration (printed with an SI prefix, e.g. 850us).
  state.counters["time_per_iteration"] = benchmark::Counter(
      double(iterations), benchmark::Counter::kIsRate | benchmark::Counter::kInvert);
}

// (a) Goal Set STOMP iterations: 20 rollouts, 5 reused, all 40 features, 50 iterations per plan.
void BM_StompIteration(benchmark::State& state) {
  const Fixture& f = fixture();
  StompOptions options;
  options.max_iterations = 50;
  options.convergence_tolerance = 0;
  options.num_threads = int(state.range(0));
  const GoalSetStomp stomp(f.model, options);
  run(state, stomp, f.problem(true), *f.cost);
  state.SetLabel("budget 0.5 ms/iteration");
}
BENCHMARK(BM_StompIteration)->Arg(1)->Arg(2)->Unit(benchmark::kMillisecond)->UseRealTime();

// (b) A full prediction: IK seed, then 200 iterations (the original) or the default convergence.
void BM_StompPrediction(benchmark::State& state) {
  const Fixture& f = fixture();
  StompOptions options;
  const bool converge = state.range(1) != 0;
  if (!converge) options.convergence_tolerance = 0;
  options.num_threads = int(state.range(0));
  const GoalSetStomp stomp(f.model, options);
  run(state, stomp, f.problem(false), *f.cost);
  state.SetLabel(converge ? "converged, budget 40 ms" : "200 iterations, budget 100 ms");
}
BENCHMARK(BM_StompPrediction)
    ->ArgsProduct({{1, 2}, {0, 1}})
    ->ArgNames({"threads", "converge"})
    ->Unit(benchmark::kMillisecond)
    ->UseRealTime();

// (c) The bare update: squared accelerations only, 23 DoF × 100 waypoints × 10 rollouts, none
// reused; goal set on (free end projected onto the goal) and off (both ends held).
void BM_StompBare(benchmark::State& state) {
  const Fixture& f = fixture();
  StompOptions options;
  options.max_iterations = 50;
  options.convergence_tolerance = 0;
  options.num_rollouts = 10;
  options.num_reused_rollouts = 0;
  options.end = state.range(1) != 0 ? EndCondition::free : EndCondition::fixed;
  options.num_threads = int(state.range(0));
  const GoalSetStomp stomp(f.model, options);
  const QuadraticCost cost(Matrix(), 0.0, 1.0);
  run(state, stomp, f.problem(true), cost);
  state.SetLabel(options.end == EndCondition::free
                     ? "goal set, budget 0.2 ms; MoveIt STOMP core ~1.2-1.5 ms/iteration"
                     : "fixed end, budget 0.2 ms; MoveIt STOMP core ~1.2-1.5 ms/iteration");
}
BENCHMARK(BM_StompBare)
    ->ArgsProduct({{1, 2}, {1, 0}})
    ->ArgNames({"threads", "goal_set"})
    ->Unit(benchmark::kMillisecond)
    ->UseRealTime();

// (d) A warm-started re-plan: the default options (convergence test on) and the re-planner's
// iteration cap, started from the plan of a full prediction, as the re-planner does every 0.1 s
// (budget 20 ms).
void BM_StompWarmReplan(benchmark::State& state) {
  const Fixture& f = fixture();
  StompOptions options;
  options.num_threads = int(state.range(0));
  const GoalSetStomp stomp(f.model, options);
  static const Trajectory previous = [&] {
    StompProblem p = f.problem(false);
    return stomp.plan(p, *f.cost).trajectory;
  }();
  StompProblem p = f.problem(false);
  p.initial = &previous;
  if (ReplanOptions{}.replan_iterations > 0) p.max_iterations = ReplanOptions{}.replan_iterations;
  run(state, stomp, p, *f.cost);
  state.SetLabel("warm start from a full plan, budget 20 ms");
}
BENCHMARK(BM_StompWarmReplan)
    ->ArgName("threads")
    ->Arg(1)
    ->Arg(2)
    ->Unit(benchmark::kMillisecond)
    ->UseRealTime();

// One cost evaluation of the seed (what each rollout pays for the features).
void BM_StompCostEvaluation(benchmark::State& state) {
  const Fixture& f = fixture();
  auto ws = f.cost->make_workspace(kWaypoints);
  Vector per_waypoint(kWaypoints);
  for (auto _ : state) benchmark::DoNotOptimize(f.cost->evaluate(f.seed, ws.get(), per_waypoint));
}
BENCHMARK(BM_StompCostEvaluation)->Unit(benchmark::kMicrosecond);

}  // namespace
}  // namespace reachcast

BENCHMARK_MAIN();
