#pragma once
/// The online protocol (DESIGN.md, "Online protocol"): every test motion is replayed frame by
/// frame; at the observed fractions 0.1 … 0.9 of its duration each method infers the goal and
/// predicts the rest of the reach from what it has seen, and the remainder is scored with the
/// whole-motion DTW conventions against the recorded rest. Oracle rows are given the true goal
/// (the recorded final palm) and the true remaining duration, which separates goal errors from
/// path errors.
///
/// Methods: `ioc` (OnlinePredictor on the learned cost, updated every 0.1 s), `min-jerk` (a
/// quintic palm path from the observed palm position, velocity and acceleration to the goal,
/// followed by IK; goals inferred by the same cost-difference rule with the palm's straight-line
/// distance as the cost), `gmm-gmr` (GMM-GMR's classifier on the prefix, the class's mean
/// motion from the observed point on). Every inferred row uses the duration model of the online
/// model for the remaining time. Run k of motion m seeds `ioc` with RandomStream(seed, m, k); the
/// deterministic methods run once (run 0).

#include <cstdint>
#include <functional>
#include <string>
#include <vector>

#include "reachcast/learning/learn.hpp"
#include "reachcast/model/human_model.hpp"
#include "reachcast/prediction/online.hpp"

namespace reachcast {

struct OnlineExperimentOptions {
  int runs = 3;
  std::uint64_t seed = 1;
  int threads = 0;  ///< rows in parallel (0 = all cores); results do not depend on it
  bool force = false;
  /// A weights file to use instead of learning (its online model is refitted on the training
  /// data unless it has one).
  std::string weights;
  std::vector<double> fractions{0.1, 0.2, 0.3, 0.4, 0.5, 0.6, 0.7, 0.8, 0.9};
  std::vector<std::string> methods{"ioc", "min-jerk", "gmm-gmr", "nearest-neighbour"};
  /// The paper's regulariser; demonstrations cut every 0.1 s, as the remainders are planned.
  LearnOptions learn = [] {
    LearnOptions o;
    o.regularizer = "0.01";
    o.demos.cut = true;
    return o;
  }();
  OnlineOptions online;
  std::function<void(const std::string&)> progress;

  /// The 2016 code's planner and sampler where ours differ (OnlineOptions and
  /// SamplerOptions::original_2016()).
  static OnlineExperimentOptions original_2016();
  /// The fields for --set (`reachcast options experiment-online`); online.seed and
  /// online.threads are set per row.
  static const OptionTable<OnlineExperimentOptions>& fields();
  /// @throws OptionError naming the field, its value and the constraint.
  void validate() const;
};

/// One line of online.csv.
struct OnlineRow {
  std::string method, goal_source, motion;
  int run = 0;
  double observed = 0.0;
  int goal_correct = 0;
  double goal_probability = 0.0;
  double arrival_error_s = 0.0;
  int frames_remainder = 0;
  double dtw_task_remainder = 0.0, dtw_joints_remainder = 0.0;
  double latency_ms = 0.0;
  double brier = 0.0;  ///< Σ_g (P(g) − [g true])², for the report
};

struct OnlineExperimentResult {
  std::vector<OnlineRow> rows;
  OnlineModel online;
  std::vector<std::string> warnings, notes;
  double seconds = 0.0;
};

/// The header of online.csv.
const std::string& online_csv_header();
/// online.csv text (header, one line per row, numbers with 9 significant digits or more).
std::string online_csv(const std::vector<OnlineRow>& rows);

/// Runs the protocol on the pairs of `train_dir` and the motions of `test_dir` and writes
/// OUT/online.csv, OUT/report.md and the weights used (OUT/weights.json, online model included).
/// @throws InputError for unreadable folders or an existing `out_dir` without options.force.
OnlineExperimentResult run_online_experiment(const std::string& train_dir,
                                             const std::string& test_dir,
                                             const std::string& scene_path,
                                             const HumanModel& model,
                                             const OnlineExperimentOptions& options,
                                             const std::string& out_dir);

}  // namespace reachcast
