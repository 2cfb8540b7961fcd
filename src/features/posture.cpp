#include "reachcast/features/posture.hpp"

#include <cmath>

#include "reachcast/core/error.hpp"

namespace reachcast {
namespace {

constexpr double kPi = 3.14159265358979323846;

// Angle difference a − b wrapped into (−π, π]; the fast path is the common small difference.
inline double wrapped_difference(double a, double b) {
  double d = a - b;
  if (d > kPi || d <= -kPi) d -= 2.0 * kPi * std::ceil((d - kPi) / (2.0 * kPi));
  return d;
}

std::vector<std::string> dof_feature_names() {
  std::vector<std::string> names;
  for (int d : posture_dofs()) names.emplace_back(dof_names()[std::size_t(d)]);
  return names;
}

}  // namespace

const std::array<int, kNumPostureDofs>& posture_dofs() {
  static const std::array<int, kNumPostureDofs> dofs = {
      dof::kTorsoX, dof::kTorsoZ, dof::kTorsoY, dof::kShoulderY1, dof::kShoulderX, dof::kShoulderY2,
      dof::kElbowZ, dof::kElbowX, dof::kElbowY, dof::kWristZ,     dof::kWristX,    dof::kWristY};
  return dofs;
}

PostureTerm::PostureTerm(const FeatureSetOptions&)
    : FeatureTerm("posture", dof_feature_names(), Split::per_waypoint) {}

double PostureTerm::fixed_scale(int k, const Configuration& dof_range) const {
  constexpr double kNumOriginalDofs = 70.0;  // HRICS_natural.cpp divides by all Move3D DoFs
  const int d = posture_dofs()[std::size_t(k)];
  check_input(std::isfinite(dof_range[d]) && dof_range[d] > 0, "fixed_normalization: range of ",
              dof_names()[std::size_t(d)], " is ", dof_range[d],
              ", expected a finite range > 0 (rad)");
  return 1.0 / (dof_range[d] * kNumOriginalDofs);
}

void PostureTerm::evaluate(const FeatureContext& context,
                           const TrajectoryKinematics& kinematics,
                           const double* weights,
                           TermWorkspace*,
                           const TermOutput& out) const {
  const HumanModel& model = *context.model;
  const Index n = kinematics.num_waypoints;
  const double dt = kinematics.dt;
  const auto& dofs = posture_dofs();
  const Configuration& rest = model.resting_posture();
  double* per_waypoint = weights ? out.per_waypoint : nullptr;
  double sum[kNumPostureDofs] = {}, weight[kNumPostureDofs] = {}, rest_value[kNumPostureDofs] = {};
  bool circular[kNumPostureDofs] = {};
  for (int m = 0; m < kNumPostureDofs; ++m) {
    if (per_waypoint) weight[m] = weights[m];
    rest_value[m] = rest[dofs[std::size_t(m)]];
    circular[m] = model.is_circular(dofs[std::size_t(m)]);
  }
  const Matrix& q = kinematics.configurations;
  for (Index i = 0; i < n; ++i) {
    const double* column = q.data() + TrajectoryKinematics::column(i) * q.rows();
    double cost = per_waypoint ? per_waypoint[i] : 0.0;
    for (int m = 0; m < kNumPostureDofs; ++m) {
      const double qd = column[dofs[std::size_t(m)]];
      const double diff = circular[m] ? wrapped_difference(qd, rest_value[m]) : qd - rest_value[m];
      const double value = std::abs(diff) * dt;
      sum[m] += value;
      cost += weight[m] * value;
    }
    if (per_waypoint) per_waypoint[i] = cost;
  }
  for (int m = 0; m < kNumPostureDofs; ++m) out.phi[m] = sum[m];
}

}  // namespace reachcast
