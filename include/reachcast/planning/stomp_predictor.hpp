#pragma once
/// Goal Set STOMP on a cost as a Predictor: one plan with the partner where it is at the start, or
/// iterative re-planning against the partner's motion (replanner.hpp).

#include <memory>
#include <string>

#include "reachcast/planning/cost.hpp"
#include "reachcast/planning/predictor.hpp"
#include "reachcast/planning/replanner.hpp"
#include "reachcast/planning/stomp.hpp"

namespace reachcast {

class StompPredictor : public Predictor {
 public:
  /// @param replan re-plan every replan_options.step (replan_options.replan is replaced by it).
  /// @throws OptionError for invalid options.
  StompPredictor(std::string name,
                 const HumanModel& model,
                 std::shared_ptr<const CostFactory> costs,
                 const StompOptions& stomp,
                 ReplanOptions replan_options,
                 bool replan);

  const std::string& name() const override { return name_; }
  bool stochastic() const override { return true; }
  bool replans() const override { return replan_.replan; }
  /// The executed motion, resampled to request.num_waypoints if the re-planner's grid differs;
  /// status "ok", or the re-planner's status (ReplanStatus) when it is not.
  Prediction predict(const PredictionRequest& request) const override;

  const GoalSetStomp& stomp() const { return stomp_; }
  const CostFactory& costs() const { return *costs_; }
  /// The full result of the re-planner for a request (plans, their status and times).
  ReplanResult predict_motion(const PredictionRequest& request) const;

 private:
  std::string name_;
  std::shared_ptr<const CostFactory> costs_;
  GoalSetStomp stomp_;
  ReplanOptions replan_;
};

}  // namespace reachcast
