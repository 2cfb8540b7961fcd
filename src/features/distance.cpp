#include "reachcast/features/distance.hpp"

#include <cmath>

#include "../core/detail/fast_exp.hpp"

namespace reachcast {
namespace {

constexpr int kNumPairs = kNumDistancePoints * kNumDistancePoints;

std::vector<std::string> pair_names() {
  const char* const point_names[kNumDistancePoints] = {"pelvis", "wrist", "elbow", "shoulder"};
  std::vector<std::string> names;
  for (const char* a : point_names) {
    for (const char* b : point_names) names.push_back(std::string(a) + "-" + b);
  }
  return names;
}

}  // namespace

// Distance map of the reference (HRICS_human_features.cpp, DistanceFeature::getFeatures).
constexpr double kRate = 1.791759469228055 / 0.16;  // ln 6 / 0.16

double distance_potential(double d) {
  return d < kDistanceCutoff ? 5.0 * detail::exp_nonpositive(-kRate * d) : 0.0;
}

namespace {

// The 16 pairs of one waypoint, structure of arrays (pair k = 4a + b: active point a, partner
// point b).
struct PairPoints {
  double x[kNumPairs], y[kNumPairs], z[kNumPairs];
};

// Sums (per pair) and per-waypoint weighted costs of the distance map along the trajectory: the
// 16 pairs of a waypoint are computed together, without a branch, so the loop vectorises;
// compiled for baseline x86-64 and AVX-512 (no FMA contraction, so both round alike).
__attribute__((target_clones("avx512f", "default"))) void distance_sums(
    const TrajectoryKinematics& kinematics,
    const PartnerState* partner,
    Index partner_stride,
    const double* weights,
    double* per_waypoint,
    double* phi) {
  const Index n = kinematics.num_waypoints;
  const double dt = kinematics.dt;
  const auto& points = distance_points();
  // Sums and weights in locals (the outputs may alias anything, so accumulating in them would
  // reload and store on every waypoint); each sum runs over the waypoints in order.
  double sum[kNumPairs] = {}, weight[kNumPairs] = {};
  if (per_waypoint) {
    for (int k = 0; k < kNumPairs; ++k) weight[k] = weights[k];
  }
  PairPoints a, b;
  for (Index i = 0; i < n; ++i) {
    if (i == 0 || partner_stride != 0) {
      const PartnerState& state = partner[i * partner_stride];
      for (int k = 0; k < kNumPairs; ++k) {
        const Vector3& y = state.points[std::size_t(k % kNumDistancePoints)];
        b.x[k] = y.x();
        b.y[k] = y.y();
        b.z[k] = y.z();
      }
    }
    const double* centres = kinematics.centres(i);
    for (int k = 0; k < kNumPairs; ++k) {
      const double* x = centres + 3 * int(points[std::size_t(k / kNumDistancePoints)]);
      a.x[k] = x[0];
      a.y[k] = x[1];
      a.z[k] = x[2];
    }
    double cost[kNumPairs];
    for (int k = 0; k < kNumPairs; ++k) {
      const double dx = a.x[k] - b.x[k], dy = a.y[k] - b.y[k], dz = a.z[k] - b.z[k];
      const double d2 = (dx * dx + dy * dy) + dz * dz;
      const bool near = d2 < kDistanceCutoff * kDistanceCutoff;
      const double f = 5.0 * detail::exp_nonpositive(-kRate * std::sqrt(near ? d2 : 0.0));
      const double value = near ? f * dt : 0.0;
      sum[k] += value;
      cost[k] = weight[k] * value;
    }
    if (per_waypoint) {
      // A pairwise tree: the same fixed order on every machine, and no chain of latencies.
      for (int width = kNumPairs / 2; width > 0; width /= 2) {
        for (int k = 0; k < width; ++k) cost[k] += cost[k + width];
      }
      per_waypoint[i] += cost[0];
    }
  }
  for (int k = 0; k < kNumPairs; ++k) phi[k] = sum[k];
}

}  // namespace

DistanceTerm::DistanceTerm(const FeatureSetOptions&)
    : FeatureTerm("distance", pair_names(), Split::per_waypoint) {}

void DistanceTerm::evaluate(const FeatureContext& context,
                            const TrajectoryKinematics& kinematics,
                            const double* weights,
                            TermWorkspace*,
                            const TermOutput& out) const {
  // A static partner is one state for every waypoint (stride 0).
  const bool forecast = !context.partner_forecast.empty();
  const PartnerState* partner = forecast ? context.partner_forecast.data() : &*context.partner;
  distance_sums(kinematics, partner, forecast ? 1 : 0, weights,
                weights ? out.per_waypoint : nullptr, out.phi);
}

}  // namespace reachcast
