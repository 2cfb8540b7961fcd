#include "reachcast/features/term.hpp"

#include <algorithm>

#include "../model/detail/joint_centres_batch.hpp"

namespace reachcast {

void compute_kinematics(const HumanModel& model,
                        const Trajectory& trajectory,
                        const Matrix& history,
                        const KinematicsNeeds& needs,
                        KinematicsData* /*scratch: unused, the batch needs none*/,
                        TrajectoryKinematics* kinematics) {
  constexpr int kPad = TrajectoryKinematics::kPadding;
  constexpr int kRows = TrajectoryKinematics::kRows;
  TrajectoryKinematics& k = *kinematics;
  const Matrix& q = trajectory.positions;
  const Index n = q.cols();
  const Index columns = n + 2 * kPad;
  k.num_waypoints = n;
  k.dt = trajectory.dt;

  // Padded configurations.
  Matrix& padded = k.configurations;
  if (padded.cols() < columns || padded.rows() != kNumDof) padded.resize(kNumDof, columns);
  const Index h = history.cols();
  for (int c = 0; c < kPad; ++c) {
    padded.col(c) = h == 0 ? q.col(0) : history.col(std::max<Index>(0, h - kPad + c));
  }
  padded.middleCols(kPad, n) = q;
  for (int c = 0; c < kPad; ++c) padded.col(kPad + n + c) = q.col(n - 1);
  if (!needs.joint_centres) return;

  // Joint centres of the waypoints, then of the padding: forward kinematics of the history
  // configurations, or copies of the first waypoint; copies of the last waypoint after.
  Matrix& points = k.joint_centres;
  if (points.cols() < columns || points.rows() != kRows) points.resize(kRows, columns);
  detail::joint_centres_batch(model, q.data(), kNumDof, n, points.data() + kPad * kRows, kRows);
  if (!needs.padding) return;
  if (h == 0) {
    for (int c = 0; c < kPad; ++c) points.col(c) = points.col(kPad);
  } else {
    detail::joint_centres_batch(model, padded.data(), kNumDof, kPad, points.data(), kRows);
  }
  for (int c = 0; c < kPad; ++c) points.col(kPad + n + c) = points.col(kPad + n - 1);
}

TermWorkspace::~TermWorkspace() = default;

FeatureTerm::FeatureTerm(std::string group, const std::vector<std::string>& features, Split split)
    : group_(std::move(group)), split_(split) {
  for (const auto& f : features) names_.push_back(group_ + "/" + f);
}

FeatureTerm::~FeatureTerm() = default;

bool FeatureTerm::active(const FeatureContext&) const { return true; }

bool FeatureTerm::checks_collisions() const { return false; }

bool FeatureTerm::exceeds_penetration(const FeatureContext& context,
                                      const TrajectoryKinematics& kinematics,
                                      TermWorkspace* workspace,
                                      const double* allowed_depth,
                                      const TermOutput& out) const {
  evaluate(context, kinematics, nullptr, workspace, out);
  for (Index i = 0; i < kinematics.num_waypoints; ++i) {
    if (out.penetration[i] > allowed_depth[i]) return true;
  }
  return false;
}

double FeatureTerm::fixed_scale(int, const Configuration&) const { return 1.0; }

std::unique_ptr<TermWorkspace> FeatureTerm::make_workspace(Index) const { return nullptr; }

}  // namespace reachcast
