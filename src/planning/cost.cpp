#include "reachcast/planning/cost.hpp"

#include "reachcast/core/error.hpp"

namespace reachcast {

CostWorkspace::~CostWorkspace() = default;
TrajectoryCost::~TrajectoryCost() = default;
CostFactory::~CostFactory() = default;

bool TrajectoryCost::in_collision(const Configuration&, CostWorkspace*) const { return false; }

QuadraticCost::QuadraticCost(Matrix target, double target_weight, double acceleration_weight)
    : target_(std::move(target)),
      target_weight_(target_weight),
      acceleration_weight_(acceleration_weight) {
  check_argument(target_.size() == 0 || target_.rows() == kNumDof, "QuadraticCost: target has ",
                 target_.rows(), " rows, expected ", kNumDof);
  check_argument(target_weight >= 0 && acceleration_weight >= 0,
                 "QuadraticCost: weights must be >= 0");
}

std::unique_ptr<CostWorkspace> QuadraticCost::make_workspace(int) const {
  return std::make_unique<CostWorkspace>();
}

double QuadraticCost::evaluate(const Trajectory& trajectory,
                               CostWorkspace*,
                               Eigen::Ref<Vector> per_waypoint) const {
  const Matrix& x = trajectory.positions;
  const Index n = x.cols();
  check_argument(per_waypoint.size() == n, "QuadraticCost::evaluate(): per_waypoint has ",
                 per_waypoint.size(), " entries, expected ", n);
  const bool has_target = target_.size() > 0 && target_weight_ > 0;
  check_argument(!has_target || target_.cols() == n, "QuadraticCost::evaluate(): target has ",
                 target_.cols(), " waypoints, trajectory ", n);
  double total = 0;
  for (Index i = 0; i < n; ++i) {
    double c = 0;
    if (has_target) c += target_weight_ * (x.col(i) - target_.col(i)).squaredNorm();
    if (acceleration_weight_ > 0 && i > 0 && i + 1 < n) {
      c += acceleration_weight_ * (x.col(i + 1) - 2 * x.col(i) + x.col(i - 1)).squaredNorm();
    }
    per_waypoint[i] = c;
    total += c;
  }
  return total;
}

}  // namespace reachcast
