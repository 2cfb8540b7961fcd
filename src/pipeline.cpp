#include "reachcast/pipeline.hpp"

#include <algorithm>
#include <cmath>
#include <filesystem>

#include "reachcast/core/error.hpp"
#include "reachcast/model/kinematics.hpp"
#include "reachcast/prediction/registry.hpp"

namespace reachcast {

int grid_waypoints(double duration) {
  return int(std::max<long long>(2, std::llround(duration / 0.01))) + 1;
}

RecordedReach recorded_reach(const HumanModel& model,
                             const Recording& active,
                             const Recording* partner,
                             const Scene* scene,
                             const JointLimits& limits) {
  check_input(active.num_frames() >= 2, active.path, ": ", active.num_frames(),
              " frame(s), expected at least 2 to predict a reach");
  const Recording wrapped = wrap_into_limits(active, limits);
  RecordedReach reach;
  PredictionRequest& r = reach.request;
  r.name = std::filesystem::path(active.path).stem().string();
  r.start = wrapped.positions.col(0);
  r.duration = wrapped.duration();
  r.goal = palm_point(model, wrapped.positions.col(wrapped.num_frames() - 1));
  r.limits = limits_including(limits, r.start, 0.01);
  r.num_waypoints = grid_waypoints(r.duration);
  if (partner) {
    check_input(partner->num_frames() == active.num_frames(), active.path, " and ", partner->path,
                ": ", active.num_frames(), " and ", partner->num_frames(),
                " frames, expected the same time window");
    r.partner = std::make_shared<const RecordedHumanPartner>(model, to_motion(*partner));
  }
  if (scene && !scene->empty()) {
    r.scene = scene;
    r.goal_obstacle = scene->nearest_obstacle(r.goal);
  }
  reach.recorded = to_motion(wrapped);
  return reach;
}

PredictOptions PredictOptions::original_2016() {
  PredictOptions o;
  o.stomp = StompOptions::original_2016();
  o.replan_options = ReplanOptions::original_2016();
  return o;
}

const OptionTable<PredictOptions>& PredictOptions::fields() {
  static const OptionTable<PredictOptions> table = [] {
    using S = PredictOptions;
    OptionTable<S> t;
    t.field("method", &S::method, "the method: " + predictors().names())
        .field("replan", &S::replan, "re-plan every step against the partner's motion")
        .field("seed", &S::seed, "seed of a stochastic method")
        .nested("stomp", &S::stomp)
        .nested("replan_options", &S::replan_options, {"replan"})
        .flag("method", {"--method"})
        .flag("replan", {"--replan", OptionFlag::Style::sets_true})
        .flag("seed", {"--seed"})
        .flag("stomp.num_threads", {"--threads"});
    return t;
  }();
  return table;
}

void PredictOptions::validate() const {
  predictors().find(method);
  stomp.validate();
  replan_options.validate();
}

Prediction predict(const HumanModel& model,
                   const PredictionRequest& request,
                   const PredictOptions& options,
                   const PredictInputs& inputs) {
  options.validate();
  const PredictorEntry& entry = predictors().find(options.method);
  check_input(!options.replan || entry.can_replan, options.method,
              ": does not re-plan, expected a method that does (e.g. ioc) or no --replan");
  PredictorContext context;
  context.model = &model;
  context.training = inputs.training;
  context.scene = request.scene;
  context.stomp = options.stomp;
  context.replan = options.replan_options;
  context.weights_single = inputs.weights;
  context.weights_replan = inputs.replan_weights ? inputs.replan_weights : inputs.weights;
  std::string why;
  const std::unique_ptr<Predictor> predictor =
      entry.make(options.method, options.replan, context, &why);
  check_input(predictor != nullptr, options.method, ": cannot predict here: ", why);
  validate_request(model, request);
  PredictionRequest seeded = request;
  seeded.seed = options.seed;
  return predictor->predict(seeded);
}

TrainingData load_training(const std::string& active_dir,
                           const std::string& partner_dir,
                           const std::string& limits_path,
                           const HumanModel& model) {
  RecordingOptions reading;
  reading.model = &model;
  TrainingData data;
  for (const auto& p : partner_dir.empty() ? single_recordings(active_dir)
                                           : pair_folders(active_dir, partner_dir)) {
    data.pairs.push_back(load_pair(p, reading));
  }
  if (!limits_path.empty()) {
    data.limits = JointLimits::load(limits_path);
    return data;
  }
  std::vector<Recording> actives;
  actives.reserve(data.pairs.size());
  for (const auto& p : data.pairs) actives.push_back(p.active);
  data.limits = derive_joint_limits(actives, model);
  data.limits.source = "derived from " + active_dir;
  return data;
}

LearnResult learn(const HumanModel& model,
                  const TrainingData& training,
                  const Scene* scene,
                  const LearnOptions& options) {
  return learn_from_loaded_pairs(training.pairs, scene, training.limits, model, options);
}

Vector recorded_features(const HumanModel& model,
                         const FeatureSet& set,
                         const Recording& active,
                         const Recording* partner,
                         const Scene* scene,
                         int waypoints) {
  if (partner) {
    check_input(partner->num_frames() == active.num_frames(), active.path, " and ", partner->path,
                ": the pair has ", active.num_frames(), " and ", partner->num_frames(),
                " frames (expected the same time window)");
  }
  const Trajectory trajectory = to_trajectory(active, waypoints);
  FeatureContext context;
  context.model = &model;
  context.scene = scene;
  if (partner) context.partner = human_partner_state(model, partner->positions.col(0));
  if (scene && !scene->empty()) {
    context.goal_obstacle = scene->nearest_obstacle(
        palm_point(model, trajectory.positions.col(trajectory.num_waypoints() - 1)));
  }
  FeatureWorkspace workspace = set.make_workspace(trajectory.num_waypoints());
  Vector phi(set.size());
  set.evaluate(trajectory, context, &workspace, phi);
  return phi;
}

MotionScores evaluate(const HumanModel& model,
                      const Motion& recorded,
                      const Trajectory& predicted) {
  return score_prediction(model, recorded, predicted);
}

bool limits_from_weights(const FeatureWeights& weights, JointLimits* limits) {
  const auto it = weights.info.find("joint_limits");
  if (it == weights.info.end()) return false;
  *limits = JointLimits::from_json(it->second, weights.source + ": joint_limits");
  return true;
}

JointLimits resolve_limits(const std::string& limits_path, const FeatureWeights* weights) {
  if (!limits_path.empty()) return JointLimits::load(limits_path);
  JointLimits limits;
  if (weights && limits_from_weights(*weights, &limits)) return limits;
  return JointLimits::load(default_limits_path());
}

}  // namespace reachcast
