#include "reachcast/experiments/recovery.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <limits>
#include <sstream>

#include "reachcast/core/error.hpp"
#include "reachcast/core/parallel.hpp"
#include "reachcast/core/random.hpp"
#include "reachcast/evaluation/dtw.hpp"
#include "reachcast/evaluation/motion_samples.hpp"
#include "reachcast/learning/demonstration.hpp"
#include "reachcast/model/kinematics.hpp"
#include "reachcast/pipeline.hpp"
#include "reachcast/planning/feature_cost.hpp"

namespace reachcast {

namespace {

using Clock = std::chrono::steady_clock;

double since(Clock::time_point t0) {
  return std::chrono::duration<double>(Clock::now() - t0).count();
}

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
constexpr const char* kObstacle = "obstacle/penetration";

// Stages of the per-plan seeds: RandomStream(seed, stage, motion).
enum Stage : std::uint64_t {
  kDemonstrationPlan = 1,
  kTruePrediction = 2,
  kLearnedPrediction = 3,
  kUniformPrediction = 4,
  kScaleSampling = 5,
  kLearnSampling = 6,
};

std::uint64_t derived_seed(std::uint64_t seed, Stage stage, std::size_t motion = 0) {
  return RandomStream(seed, stage, std::uint64_t(motion)).next_u64();
}

/// cos(a, b); NaN if both are zero, 0 if one is.
double cosine(const Vector& a, const Vector& b) {
  const double na = a.norm(), nb = b.norm();
  if (na == 0.0 && nb == 0.0) return kNaN;
  if (na == 0.0 || nb == 0.0) return 0.0;
  return a.dot(b) / (na * nb);
}

std::string group_of(const std::string& name) { return name.substr(0, name.find('/')); }

Motion as_motion(const Trajectory& trajectory, const std::string& name) {
  Motion motion;
  motion.name = name;
  motion.positions = trajectory.positions;
  motion.times.resize(trajectory.positions.cols());
  for (Index i = 0; i < motion.times.size(); ++i) motion.times[i] = double(i) * trajectory.dt;
  return motion;
}

RecoverySummary summarize_scores(const std::vector<RecoveryMotion>& motions,
                                 RecoveryScore RecoveryMotion::*which) {
  std::vector<double> task, joints;
  for (const auto& m : motions) {
    task.push_back((m.*which).dtw_task);
    joints.push_back((m.*which).dtw_joints);
  }
  RecoverySummary s;
  if (!motions.empty()) {
    s.task = summarize(task);
    s.joints = summarize(joints);
  }
  return s;
}

double ratio(double a, double b) { return b > 0 ? a / b : kNaN; }

std::string format(const char* pattern, double value) {
  if (!std::isfinite(value)) return "—";
  char buffer[64];
  std::snprintf(buffer, sizeof buffer, pattern, value);
  return buffer;
}

}  // namespace

std::map<std::string, double> default_recovery_weights() {
  return {{"smoothness/config_acceleration", 100.0},
          {"smoothness/task_jerk", 100.0},
          {"posture/TorsoX", 50.0},
          {"posture/rElbowZ", 50.0},
          {"distance/wrist-wrist", 50.0}};
}

void RecoveryOptions::validate() const {
  check_option(motions >= 1, "RecoveryOptions::motions = ", motions, ": must be ≥ 1");
  check_option(samples >= 1, "RecoveryOptions::samples = ", samples, ": must be ≥ 1");
  check_option(scale_samples >= 0, "RecoveryOptions::scale_samples = ", scale_samples,
               ": must be ≥ 0");
  check_option(threads >= 0 && threads <= kMaxThreads, "RecoveryOptions::threads = ", threads,
               ": must be in [0, ", kMaxThreads, "]");
  check_option(std::isfinite(obstacle_weight) && obstacle_weight >= 0,
               "RecoveryOptions::obstacle_weight = ", obstacle_weight, ": must be finite and ≥ 0");
  stomp.validate();
  SamplerOptions s = sampler;
  s.samples = samples;
  s.validate();
  ioc.validate();
  const FeatureSet features;
  bool positive = false;
  for (const auto& [name, w] : true_weights) {
    check_option(name != kObstacle, "true weight '", name,
                 "': the obstacle weight is fixed (RecoveryOptions::obstacle_weight), not learned");
    features.index(name);  // throws for an unknown name, listing the valid ones
    check_option(std::isfinite(w) && w >= 0, "true weight '", name, "' = ", w,
                 ": expected a finite number ≥ 0");
    positive = positive || w > 0;
  }
  check_option(positive, "true weights: none is positive (expected at least one weight > 0)");
}

const char* to_string(RecoveryResult::Status status) {
  switch (status) {
    case RecoveryResult::Status::ok:
      return "ok";
    case RecoveryResult::Status::not_converged:
      return "not_converged";
    case RecoveryResult::Status::no_demonstrations:
      return "no_demonstrations";
    case RecoveryResult::Status::no_samples:
      return "no_samples";
    case RecoveryResult::Status::no_features:
      return "no_features";
  }
  return "unknown";
}

double RecoveryResult::cosine() const { return cosines.empty() ? kNaN : cosines.front().learned; }

double RecoveryResult::uniform_cosine() const {
  return cosines.empty() ? kNaN : cosines.front().uniform;
}

std::string RecoveryResult::brief_report() const {
  char buffer[400];
  std::snprintf(buffer, sizeof buffer,
                "recovery %s: %zu motions, %d demonstrations learned from, cosine %.3f (uniform "
                "%.3f), DTW learned/true task %.3f joints %.3f (uniform %.3f, %.3f), %.1f s",
                to_string(status), motions.size(), num_demonstrations, cosine(), uniform_cosine(),
                ratio_task, ratio_joints, uniform_ratio_task, uniform_ratio_joints, seconds_total);
  std::string report = buffer;
  if (!message.empty()) report += "; " + message;
  return report;
}

std::string RecoveryResult::markdown() const {
  std::ostringstream out;
  out << "# Ground-truth recovery (Goalset-PIIRL)\n\n";
  out << "Status: " << to_string(status) << (message.empty() ? "" : " — " + message) << "  \n";
  out << "Motions: " << motions.size() << ", demonstrations learned from: " << num_demonstrations
      << ", samples accepted: " << samples.accepted << " of " << samples.attempts
      << " attempts, seed " << seed << "  \n";
  out << "Learning: " << ioc.brief_report() << "  \n";
  out << "Time: " << format("%.1f", seconds_total) << " s (scale " << format("%.1f", seconds_scale)
      << ", demonstrations " << format("%.1f", seconds_demonstrations) << ", sampling "
      << format("%.1f", seconds_sampling) << ", learning " << format("%.1f", seconds_learning)
      << ", predictions " << format("%.1f", seconds_predictions) << ")\n\n";

  out << "## Cosine similarity to the true weights (normalised learned features)\n\n";
  out << "| group | features | true > 0 | learned > 0 | learned | uniform |\n";
  out << "|---|---:|---:|---:|---:|---:|\n";
  for (const auto& c : cosines) {
    out << "| " << c.group << " | " << c.features << " | " << c.true_nonzero << " | "
        << c.learned_nonzero << " | " << format("%.3f", c.learned) << " | "
        << format("%.3f", c.uniform) << " |\n";
  }

  out << "\n## DTW against the synthetic demonstrations (mean ± std over motions)\n\n";
  out << "| weights | task space | joint centres | task / true | joints / true |\n";
  out << "|---|---:|---:|---:|---:|\n";
  const auto row = [&](const char* label, const RecoverySummary& s, double rt, double rj) {
    out << "| " << label << " | " << format("%.3f", s.task.mean) << " ± "
        << format("%.3f", s.task.stddev) << " | " << format("%.3f", s.joints.mean) << " ± "
        << format("%.3f", s.joints.stddev) << " | " << format("%.3f", rt) << " | "
        << format("%.3f", rj) << " |\n";
  };
  row("learned", learned, ratio_task, ratio_joints);
  row("true", truth, 1.0, 1.0);
  row("uniform", uniform, uniform_ratio_task, uniform_ratio_joints);

  out << "\n## Weights (normalised learned features; nonzero true or learned)\n\n";
  out << "| feature | true | learned |\n|---|---:|---:|\n";
  for (std::size_t k = 0; k < names.size(); ++k) {
    const double t = true_weights[Index(k)], l = learned_weights[Index(k)];
    if (t == 0.0 && std::abs(l) < 1e-9) continue;
    out << "| " << names[k] << " | " << format("%.4g", t) << " | " << format("%.4g", l) << " |\n";
  }
  if (!warnings.empty()) {
    out << "\n## Warnings\n\n";
    for (const auto& w : warnings) out << "- " << w << "\n";
  }
  return out.str();
}

RecoveryResult recover(const std::vector<LoadedPair>& pairs,
                       const Scene* scene,
                       const JointLimits& training_limits,
                       const HumanModel& model,
                       const RecoveryOptions& options) {
  const auto t0 = Clock::now();
  options.validate();
  check_input(!pairs.empty(), "recovery: no recording pair (expected at least one)");
  const auto say = [&](const std::string& line) {
    if (options.progress) options.progress(line);
  };

  RecoveryResult result;
  result.seed = options.seed;
  const std::size_t count = std::min(pairs.size(), std::size_t(options.motions));
  if (count < std::size_t(options.motions)) {
    result.warnings.push_back("only " + std::to_string(count) + " pairs, " +
                              std::to_string(options.motions) + " motions asked for");
  }

  // The recorded reaches, and limits containing each start (what predict_reach plans within).
  std::vector<RecordedReach> reaches;
  JointLimits limits = training_limits;
  for (std::size_t p = 0; p < count; ++p) {
    reaches.push_back(
        recorded_reach(model, pairs[p].active, &pairs[p].partner, scene, training_limits));
    limits = limits_including(limits, reaches.back().request.start, 0.01);
  }

  const auto feature_set = std::make_shared<const FeatureSet>();
  const FeatureSet& features = *feature_set;
  SamplerOptions sampler = options.sampler;
  sampler.threads = options.threads;

  // 1. Scale of the true weights: range over the recorded demonstrations and their samples.
  {
    const auto t1 = Clock::now();
    std::vector<Demonstration> recorded;
    for (std::size_t p = 0; p < count; ++p) {
      const Motion partner = to_motion(pairs[p].partner);
      auto d = make_demonstrations(reaches[p].recorded, &partner, model, scene,
                                   DemonstrationOptions{}, int(p));
      recorded.push_back(std::move(d.front()));
    }
    FeatureData phis;
    if (options.scale_samples > 0) {
      SamplerOptions s = sampler;
      s.samples = options.scale_samples;
      s.seed = derived_seed(options.seed, kScaleSampling);
      phis = sample_demonstrations(recorded, model, scene, limits, features, s).data;
    }
    if (phis.num_demonstrations() < 2) {
      // No samples (or scale_samples = 0): the recorded demonstrations' own range.
      if (options.scale_samples > 0) {
        result.warnings.push_back(
            "scale: too few recorded demonstrations with samples; range over the recorded "
            "demonstrations only");
      }
      phis = FeatureData{};
      phis.names = features.names();
      for (std::size_t p = 0; p < recorded.size(); ++p) {
        const FeatureContext context = feature_context(recorded[p], model, scene);
        FeatureWorkspace workspace =
            features.make_workspace(recorded[p].trajectory.num_waypoints());
        Vector phi(features.size());
        features.evaluate(recorded[p].trajectory, context, &workspace, phi);
        phis.add(phi, Matrix(features.size(), 0), int(p));
      }
    }
    result.true_normalization = normalization_from_range(phis.phi, features.names());
    result.seconds_scale = since(t1);
  }
  Vector true_effective = Vector::Zero(features.size());
  for (const auto& [name, w] : options.true_weights) {
    const int k = features.index(name);
    true_effective[k] = w * result.true_normalization.scale[k];
    if (w > 0 && result.true_normalization.scale[k] == 0.0) {
      result.warnings.push_back("true weight '" + name +
                                "': zero range over the recorded data, effective weight 0");
    }
  }
  say("recovery: scale of the true weights from " + std::to_string(count) + " recorded motions");

  GoalSetStomp stomp = [&] {
    StompOptions s = options.stomp;
    s.num_threads = options.threads;
    return GoalSetStomp(model, s);
  }();
  ReplanOptions single;
  single.replan = false;
  const auto cost_of = [&](const Vector& effective) {
    FeatureCostOptions o;
    o.obstacle_weight = options.obstacle_weight;
    o.control_weight = 0.0;
    return FeatureCostFactory(feature_set, effective, o);
  };
  // One plan of a reach within the limits containing every start.
  const auto plan = [&](const RecordedReach& reach, const CostFactory& costs, std::uint64_t seed) {
    PredictionRequest request = reach.request;
    request.limits = limits;
    request.seed = seed;
    return predict_motion(stomp, request, costs, single);
  };

  // 2. Synthetic demonstrations: one plan under the true cost per recorded reach.
  const auto t2 = Clock::now();
  const FeatureCostFactory true_cost = cost_of(true_effective);
  std::vector<RecordedReach> synthetic;
  std::vector<Demonstration> demos;
  for (std::size_t p = 0; p < count; ++p) {
    const RecordedReach& reach = reaches[p];
    const ReplanResult planned =
        plan(reach, true_cost, derived_seed(options.seed, kDemonstrationPlan, p));
    const std::string& name = reach.request.name;
    if (planned.status == ReplanStatus::plan_failed) {
      result.warnings.push_back(name + ": true-cost plan failed (" + planned.message +
                                "); motion left out");
      continue;
    }
    RecoveryMotion motion;
    motion.name = name;
    motion.demonstration = planned.status;
    motion.goal_error = planned.goal_error;
    result.motions.push_back(motion);

    RecordedReach s = reach;
    s.recorded = as_motion(planned.executed, name + " (synthetic)");
    const Configuration end = planned.executed.positions.rightCols<1>();
    s.request.goal = palm_point(model, end);
    if (scene && !scene->empty()) s.request.goal_obstacle = scene->nearest_obstacle(s.request.goal);
    const Motion partner = to_motion(pairs[p].partner);
    auto d = make_demonstrations(s.recorded, &partner, model, scene, DemonstrationOptions{},
                                 int(demos.size()));
    demos.push_back(std::move(d.front()));
    synthetic.push_back(std::move(s));
  }
  result.seconds_demonstrations = since(t2);
  say("recovery: " + std::to_string(synthetic.size()) + " synthetic demonstrations planned in " +
      format("%.1f", result.seconds_demonstrations) + " s");
  if (synthetic.empty()) {
    result.status = RecoveryResult::Status::no_demonstrations;
    result.message = "no true-cost plan was usable";
    result.seconds_total = since(t0);
    return result;
  }

  // 3. Learning from the synthetic demonstrations.
  const auto t3 = Clock::now();
  sampler.samples = options.samples;
  sampler.seed = derived_seed(options.seed, kLearnSampling);
  const SamplerResult sampled = sample_demonstrations(
      demos, model, scene, limits, features, sampler, [&](int done, int total) {
        say("sampling: " + std::to_string(done) + "/" + std::to_string(total) + " demonstrations");
      });
  result.seconds_sampling = since(t3);
  result.samples = sampled.total;
  result.num_demonstrations = sampled.data.num_demonstrations();
  say(sampled.brief_report());
  if (!sampled.usable()) {
    result.status = RecoveryResult::Status::no_samples;
    result.message =
        "no synthetic demonstration has an accepted sample (" + sampled.brief_report() + ")";
    result.seconds_total = since(t0);
    return result;
  }
  if (sampled.status != SamplerResult::Status::ok) result.warnings.push_back(sampled.message);

  const auto t4 = Clock::now();
  IocOptions ioc = options.ioc;
  ioc.fixed_weights = {{kObstacle, options.obstacle_weight}};
  result.ioc = learn_weights(sampled.data, ioc);
  result.seconds_learning = since(t4);
  say(result.ioc.brief_report());
  if (result.ioc.status == IocResult::Status::no_learnable_features ||
      result.ioc.status == IocResult::Status::no_samples) {
    result.status = result.ioc.status == IocResult::Status::no_samples
                        ? RecoveryResult::Status::no_samples
                        : RecoveryResult::Status::no_features;
    result.message = result.ioc.brief_report();
    result.seconds_total = since(t0);
    return result;
  }
  result.status =
      result.ioc.usable() ? RecoveryResult::Status::ok : RecoveryResult::Status::not_converged;
  if (!result.ioc.usable()) result.message = result.ioc.brief_report();

  // 4. Weights in the normalised space of the learned features.
  const auto& names = result.ioc.names;
  const Index num_learned = Index(result.ioc.learned.size());
  result.names = result.ioc.learned;
  result.true_weights.resize(num_learned);
  result.learned_weights.resize(num_learned);
  for (Index j = 0; j < num_learned; ++j) {
    const std::string& name = result.names[std::size_t(j)];
    const Index k = Index(std::find(names.begin(), names.end(), name) - names.begin());
    // Same effective weight: t · scale_learned = w_true · scale_true.
    result.true_weights[j] =
        true_effective[features.index(name)] / result.ioc.normalization.scale[k];
    result.learned_weights[j] = result.ioc.weights[k];
  }
  const double mean_true = num_learned > 0 ? result.true_weights.mean() : 0.0;
  result.uniform_weights = Vector::Constant(num_learned, mean_true);
  std::vector<std::string> groups = features.groups();
  groups.insert(groups.begin(), "all");
  for (const std::string& group : groups) {
    std::vector<Index> rows;
    for (Index j = 0; j < num_learned; ++j) {
      if (group == "all" || group_of(result.names[std::size_t(j)]) == group) {
        rows.push_back(j);
      }
    }
    if (rows.empty()) continue;
    Vector t(Index(rows.size())), l(Index(rows.size())), u(Index(rows.size()));
    GroupCosine c;
    c.group = group;
    c.features = int(rows.size());
    for (std::size_t i = 0; i < rows.size(); ++i) {
      t[Index(i)] = result.true_weights[rows[i]];
      l[Index(i)] = result.learned_weights[rows[i]];
      u[Index(i)] = result.uniform_weights[rows[i]];
      c.true_nonzero += t[Index(i)] > 0;
      c.learned_nonzero += l[Index(i)] > 0;
    }
    c.learned = cosine(l, t);
    c.uniform = cosine(u, t);
    result.cosines.push_back(c);
  }

  // 5. Predictions of each synthetic reach with the three weight vectors.
  const auto t5 = Clock::now();
  const auto effective_of = [&](const Vector& normalised) {
    Vector effective = Vector::Zero(features.size());
    for (Index j = 0; j < num_learned; ++j) {
      const std::string& name = result.names[std::size_t(j)];
      const Index k = Index(std::find(names.begin(), names.end(), name) - names.begin());
      effective[features.index(name)] = normalised[j] * result.ioc.normalization.scale[k];
    }
    return effective;
  };
  const FeatureCostFactory learned_cost = cost_of(effective_of(result.learned_weights));
  const FeatureCostFactory uniform_cost = cost_of(effective_of(result.uniform_weights));
  const auto score = [&](const RecordedReach& reach, const MotionSamples& demo,
                         const CostFactory& cost, Stage stage, std::size_t m) {
    const ReplanResult predicted = plan(reach, cost, derived_seed(options.seed, stage, m));
    const MotionSamples samples = sample_motion(model, predicted.executed);
    RecoveryScore s;
    s.dtw_task = dtw_task_space(demo, samples);
    s.dtw_joints = dtw_joint_centres(demo, samples);
    s.status = predicted.status;
    return s;
  };
  for (std::size_t m = 0; m < synthetic.size(); ++m) {
    const MotionSamples demo = sample_motion(model, synthetic[m].recorded);
    RecoveryMotion& motion = result.motions[m];
    motion.learned = score(synthetic[m], demo, learned_cost, kLearnedPrediction, m);
    motion.truth = score(synthetic[m], demo, true_cost, kTruePrediction, m);
    motion.uniform = score(synthetic[m], demo, uniform_cost, kUniformPrediction, m);
    say("predictions: " + std::to_string(m + 1) + "/" + std::to_string(synthetic.size()) +
        " motions");
  }
  result.learned = summarize_scores(result.motions, &RecoveryMotion::learned);
  result.truth = summarize_scores(result.motions, &RecoveryMotion::truth);
  result.uniform = summarize_scores(result.motions, &RecoveryMotion::uniform);
  result.ratio_task = ratio(result.learned.task.mean, result.truth.task.mean);
  result.ratio_joints = ratio(result.learned.joints.mean, result.truth.joints.mean);
  result.uniform_ratio_task = ratio(result.uniform.task.mean, result.truth.task.mean);
  result.uniform_ratio_joints = ratio(result.uniform.joints.mean, result.truth.joints.mean);
  result.seconds_predictions = since(t5);
  result.seconds_total = since(t0);
  return result;
}

}  // namespace reachcast
