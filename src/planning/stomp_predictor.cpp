#include "reachcast/planning/stomp_predictor.hpp"

#include "reachcast/core/error.hpp"

namespace reachcast {

StompPredictor::StompPredictor(std::string name,
                               const HumanModel& model,
                               std::shared_ptr<const CostFactory> costs,
                               const StompOptions& stomp,
                               ReplanOptions replan_options,
                               bool replan)
    : name_(std::move(name)),
      costs_(std::move(costs)),
      stomp_(model, stomp),
      replan_(std::move(replan_options)) {
  check_argument(costs_ != nullptr, "StompPredictor: no cost factory");
  replan_.replan = replan;
  replan_.validate();
}

ReplanResult StompPredictor::predict_motion(const PredictionRequest& request) const {
  return reachcast::predict_motion(stomp_, request, *costs_, replan_);
}

Prediction StompPredictor::predict(const PredictionRequest& request) const {
  const ReplanResult r = predict_motion(request);
  Prediction p;
  p.trajectory = r.executed;
  if (p.trajectory.num_waypoints() != request.num_waypoints) {
    Trajectory resampled;
    resampled.dt = request.dt();
    resampled.positions.resize(kNumDof, request.num_waypoints);
    for (int i = 0; i < request.num_waypoints; ++i) {
      resampled.positions.col(i) = sample_trajectory(
          r.executed, i + 1 == request.num_waypoints ? request.duration : resampled.dt * i);
    }
    p.trajectory = std::move(resampled);
  }
  p.status = r.status == ReplanStatus::ok ? "ok" : to_string(r.status);
  p.message = r.brief_report();
  p.goal_error = r.goal_error;
  p.seconds = r.elapsed_seconds;
  p.plans = r.plans;
  for (const int i : r.plan_iterations) p.iterations += i;
  return p;
}

}  // namespace reachcast
