// Forward kinematics of the 23-DoF model. Budget (DESIGN.md): ≤ 0.1 µs per configuration, batched.
#include <benchmark/benchmark.h>

#include "reachcast/core/random.hpp"
#include "reachcast/model/kinematics.hpp"

namespace reachcast {
namespace {

Matrix random_configurations(const HumanModel& model, int n) {
  RandomStream rng(3);
  Matrix q(kNumDof, n);
  for (int i = 0; i < n; ++i) {
    for (int d = 0; d < kNumDof; ++d)
      q(d, i) = model.resting_posture()[d] + 0.6 * (rng.uniform() - 0.5);
  }
  return q;
}

void BM_ForwardKinematicsSingle(benchmark::State& state) {
  const HumanModel model = HumanModel::load_default();
  const Matrix q = random_configurations(model, 64);
  KinematicsData data;
  Index i = 0;
  for (auto _ : state) {
    forward_kinematics(model, q.col(i), &data);
    benchmark::DoNotOptimize(data.points);
    i = (i + 1) & 63;
  }
  state.SetItemsProcessed(state.iterations());
}
BENCHMARK(BM_ForwardKinematicsSingle);

void BM_ForwardKinematicsBatch100(benchmark::State& state) {
  const HumanModel model = HumanModel::load_default();
  const Matrix q = random_configurations(model, 100);
  Matrix points(3 * kNumPoints, 100), quats(4, 100);
  for (auto _ : state) {
    forward_kinematics_batch(model, q, &points, &quats);
    benchmark::DoNotOptimize(points.data());
  }
  // Items are configurations, so the reported time per item compares with the 0.1 µs budget.
  state.SetItemsProcessed(state.iterations() * 100);
}
BENCHMARK(BM_ForwardKinematicsBatch100);

// Joint centres only (no palm orientation): the batched structure-of-arrays chain the features use.
void BM_JointCentresBatch100(benchmark::State& state) {
  const HumanModel model = HumanModel::load_default();
  const Matrix q = random_configurations(model, 100);
  Matrix points(3 * kNumPoints, 100);
  for (auto _ : state) {
    forward_kinematics_batch(model, q, &points);
    benchmark::DoNotOptimize(points.data());
  }
  state.SetItemsProcessed(state.iterations() * 100);
}
BENCHMARK(BM_JointCentresBatch100);

void BM_PalmJacobian(benchmark::State& state) {
  const HumanModel model = HumanModel::load_default();
  const Matrix q = random_configurations(model, 1);
  KinematicsData data;
  forward_kinematics(model, q.col(0), &data);
  Eigen::Matrix<double, 3, kNumDof> jacobian;
  for (auto _ : state) {
    palm_jacobian(model, data, &jacobian);
    benchmark::DoNotOptimize(jacobian.data());
  }
}
BENCHMARK(BM_PalmJacobian);

}  // namespace
}  // namespace reachcast

BENCHMARK_MAIN();
