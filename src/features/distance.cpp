#include "reachcast/features/distance.hpp"

#include <cmath>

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
double distance_potential(double d) {
  constexpr double kRate = 1.791759469228055 / 0.16;  // ln 6 / 0.16
  return d < kDistanceCutoff ? 5.0 * std::exp(-kRate * d) : 0.0;
}

DistanceTerm::DistanceTerm(const FeatureSetOptions&)
    : FeatureTerm("distance", pair_names(), Split::per_waypoint) {}

void DistanceTerm::evaluate(const FeatureContext& context,
                            const TrajectoryKinematics& kinematics,
                            const double* weights,
                            TermWorkspace*,
                            const TermOutput& out) const {
  const Index n = kinematics.num_waypoints;
  const double dt = kinematics.dt;
  const auto& points = distance_points();
  double* per_waypoint = weights ? out.per_waypoint : nullptr;
  // Sums and weights in locals (the outputs may alias anything, so accumulating in them would
  // reload and store on every waypoint); each sum runs over the waypoints in order.
  double sum[kNumPairs] = {}, weight[kNumPairs] = {};
  if (per_waypoint) {
    for (int k = 0; k < kNumPairs; ++k) weight[k] = weights[k];
  }
  // A static partner is one state for every waypoint (stride 0).
  const bool forecast = !context.partner_forecast.empty();
  const PartnerState* partner = forecast ? context.partner_forecast.data() : &*context.partner;
  const Index stride = forecast ? 1 : 0;
  for (Index i = 0; i < n; ++i) {
    const PartnerState& state = partner[i * stride];
    const double* centres = kinematics.centres(i);
    double cost = per_waypoint ? per_waypoint[i] : 0.0;
    for (int a = 0; a < kNumDistancePoints; ++a) {
      const Eigen::Map<const Vector3> xa(centres + 3 * int(points[a]));
      for (int b = 0; b < kNumDistancePoints; ++b) {
        const double d2 = (xa - state.points[b]).squaredNorm();
        if (d2 >= kDistanceCutoff * kDistanceCutoff) continue;
        const double value = distance_potential(std::sqrt(d2)) * dt;
        const int k = kNumDistancePoints * a + b;
        sum[k] += value;
        cost += weight[k] * value;
      }
    }
    if (per_waypoint) per_waypoint[i] = cost;
  }
  for (int k = 0; k < kNumPairs; ++k) out.phi[k] = sum[k];
}

}  // namespace reachcast
