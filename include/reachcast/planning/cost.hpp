#pragma once
/// The cost interface of Goal Set STOMP, so the planner does not depend on how costs are made,
/// and a quadratic cost for tests and benchmarks.

#include <memory>

#include "reachcast/core/motion.hpp"
#include "reachcast/core/trajectory.hpp"
#include "reachcast/core/types.hpp"
#include "reachcast/model/human_model.hpp"
#include "reachcast/scene/partner.hpp"

namespace reachcast {

/// Per-thread scratch of a TrajectoryCost (derive from it).
class CostWorkspace {
 public:
  virtual ~CostWorkspace();
};

/// A trajectory cost with a per-waypoint decomposition (STOMP weights rollouts per time step).
/// Implementations are immutable and thread-safe: all state of an evaluation lives in the
/// workspace. STOMP adds no control cost of its own: a cost without smoothness terms should
/// include one (e.g. QuadraticCost's acceleration term, or FeatureCost::control_weight).
class TrajectoryCost {
 public:
  virtual ~TrajectoryCost();

  /// Scratch for trajectories of `num_waypoints` waypoints.
  virtual std::unique_ptr<CostWorkspace> make_workspace(int num_waypoints) const = 0;

  /// Total cost of the trajectory; `per_waypoint` (N entries) receives its decomposition over
  /// the waypoints (it should sum to the total).
  virtual double evaluate(const Trajectory& trajectory,
                          CostWorkspace* workspace,
                          Eigen::Ref<Vector> per_waypoint) const = 0;

  /// Whether configuration q collides (STOMP refuses a colliding start). Default: never.
  virtual bool in_collision(const Configuration& q, CostWorkspace* workspace) const;
};

class Scene;

/// What the cost of one plan depends on besides its trajectory: where and when the plan starts
/// within the prediction (re-planning makes one plan every step), the surroundings and the
/// motion executed before it.
struct PlanContext {
  const HumanModel* model = nullptr;  ///< required
  const Scene* scene = nullptr;       ///< static obstacles; nullptr = none
  int goal_obstacle = -1;             ///< obstacle holding the goal (contact rule), −1 = none
  /// The partner, time 0 = the prediction's start (nullptr = no partner); the cost reads it at
  /// `time` (and over the plan's horizon if it forecasts).
  std::shared_ptr<const Partner> partner;
  double time = 0.0;      ///< s, the plan's start since the prediction's start
  double duration = 0.0;  ///< s, the plan's duration
  /// Waypoints of the plan's trajectories, evenly spaced over `duration` (0 = not known: a
  /// forecasting cost then holds the partner).
  int num_waypoints = 0;
  /// A partner whose future is not known: moved at its velocity over the last `velocity_window`
  /// s before `time` for up to this long, then held (0: held at `time` throughout).
  double partner_velocity_horizon = 0.0;
  double velocity_window = 0.1;
  /// kNumDof × H configurations executed before the plan's start, oldest first.
  Matrix history;
};

/// Makes the cost of each plan of a prediction. Implementations are immutable and thread-safe.
class CostFactory {
 public:
  virtual ~CostFactory();
  virtual std::unique_ptr<TrajectoryCost> make(const PlanContext& context) const = 0;
};

/// c_i = target_weight·‖ξ_i − ξ*_i‖² + acceleration_weight·‖ξ_{i+1} − 2ξ_i + ξ_{i−1}‖² (interior
/// waypoints; raw second differences, no 1/dt²). With a target only, the minimiser is ξ*; with
/// accelerations only and both ends held, it is the straight line between the ends.
class QuadraticCost : public TrajectoryCost {
 public:
  /// @param target kNumDof × N, or empty (no target term).
  QuadraticCost(Matrix target, double target_weight, double acceleration_weight);

  std::unique_ptr<CostWorkspace> make_workspace(int num_waypoints) const override;
  double evaluate(const Trajectory& trajectory,
                  CostWorkspace* workspace,
                  Eigen::Ref<Vector> per_waypoint) const override;

 private:
  Matrix target_;
  double target_weight_, acceleration_weight_;
};

}  // namespace reachcast
