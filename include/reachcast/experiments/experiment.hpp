#pragma once
/// The evaluation protocols of the T-RO 2016 paper (generalisation among participants,
/// leave-one-out on a goal region, significant interference) over the project's predictors, with
/// their outputs: scores.csv, one prediction file per row, the two weight files, report.md and
/// SVG plots.
///
/// Every protocol has the same core (run_experiment):
///  1. joint limits derived from the training active recordings (derive_joint_limits), used by
///     every method;
///  2. two weight sets learned on the training pairs, as in the original: from whole
///     demonstrations (single-plan `ioc` rows) and from demonstrations cut every 0.1 s
///     (re-planning `ioc` rows, LearnOptions::demos.cut);
///  3. for every test motion, method and run: a prediction of the recorded reach (its start, its
///     final palm position as the goal, its duration, the partner's recording, the scene),
///     scored with score_prediction against the recording.
///
/// Conditions. `ioc`, `aggressive`, `conservative` are Goal Set STOMP predictions through
/// predict_reach, with re-planning (partner following its recording) and without (partner at its
/// first configuration). `min-jerk`, `nearest-neighbour` and the GMM-GMR methods do not re-plan
/// and get replan = no only. Every prediction is on the same time grid, round(duration / 0.01)
/// steps over the recorded duration (the re-planner's executed grid), because the DTW totals are
/// unnormalised and would otherwise depend on each method's number of waypoints.
///
/// Runs and seeds. Run k of test motion m uses the seed RandomStream(seed, m, k).next_u64() for
/// every stochastic method (common random numbers across methods). The deterministic methods
/// (min-jerk, nearest-neighbour, GMM-GMR) give the same prediction in every run, so they run once
/// and their row is written for run 0 only: their mean, min and max over motions × runs equal
/// those over motions; only σ's divisor differs (n − 1 instead of n·runs − 1). Rows are computed
/// in parallel over (method, replan, motion, run) with STOMP single-threaded inside, so every
/// number is bit-identical for any thread count.
///
/// GMM-GMR needs goal classes: the nearest scene obstacle of each final palm (goal_class).
/// Without a scene the GMM rows are skipped, with a warning in the report.

#include <cstdint>
#include <functional>
#include <string>
#include <vector>

#include "reachcast/evaluation/scores.hpp"
#include "reachcast/experiments/methods.hpp"
#include "reachcast/io/recording.hpp"
#include "reachcast/learning/sampler.hpp"
#include "reachcast/model/human_model.hpp"
#include "reachcast/planning/stomp.hpp"
#include "reachcast/scene/scene.hpp"

namespace reachcast {

/// Options shared by the protocols.
struct ExperimentOptions {
  int runs = 10;           ///< stochastic runs per test motion (the paper's 10)
  std::uint64_t seed = 1;  ///< seed of the predictions (see the file comment)
  int threads = 0;         ///< worker threads (0 = all cores); results do not depend on it
  int samples = 300;       ///< IOC samples per demonstration
  std::string regularizer = "0.01";  ///< IOC L1 regulariser: θ ≥ 0 or "auto" (paper: 0.01)
  std::uint64_t learn_seed = SamplerOptions{}.seed;  ///< seed of the IOC sampler (original's)
  int max_iterations = 200;  ///< STOMP iterations of a plan (the original's 200)
  /// Stop a plan early by StompOptions' convergence test. Off by default: the original ran every
  /// plan for its 200 iterations, and on the 58/15 T-RO split stopping early (after 10–20
  /// iterations, typically) costs 0.9 task / 3.8 joint DTW points (docs/results.md).
  bool converge = false;
  int replan_iterations = 0;  ///< iterations of the re-plans after the first (0 = max_iterations)
  bool replan_rows = true;    ///< also the re-planning rows of the STOMP methods
  SeedTiming seed_timing = StompOptions{}.seed_timing;  ///< timing of the first plan's seed
  bool end_at_rest = StompOptions{}.end_at_rest;        ///< StompOptions::end_at_rest
  /// StompOptions::limits_in_sampling_metric (false: the original's joint-limit metric).
  bool limits_in_sampling_metric = StompOptions{}.limits_in_sampling_metric;
  /// SamplerOptions::limits_in_sampling_metric of the IOC sampler.
  bool sampler_limits_in_sampling_metric = SamplerOptions{}.limits_in_sampling_metric;
  std::vector<std::string> methods = default_methods();
  /// Weights files to use instead of learning (single plans / re-planning); empty = learn them.
  /// Lets several experiments share one learning, e.g. to compare planner options.
  std::string weights_noreplan, weights_replan;
  bool force = false;    ///< overwrite an existing output folder
  int plot_motions = 3;  ///< test motions whose palm paths are plotted
  /// Progress lines (one per finished row, with elapsed time and ETA); empty = silent.
  std::function<void(const std::string&)> progress;

  /// @throws InputError naming the option, its value and the constraint (options come from the
  /// command line).
  void validate() const;
};

/// A motion to predict: the active person's recording and, if there is one, the partner's.
struct TestMotion {
  std::string name;  ///< file name without .csv, e.g. "[0235-0413]_human1_"
  Recording active;
  Recording partner;
  bool has_partner = false;
};

/// Everything a protocol hands to run_experiment.
struct ExperimentInput {
  std::string protocol;  ///< "generalization", "leave-one-out", "interference"
  std::vector<LoadedPair> train;
  std::vector<TestMotion> test;
  std::string train_source, test_source;  ///< folders, for the report
  std::string scene_path;                 ///< empty: no scene
  Scene scene;
  /// How the test set was chosen and anything else the report should say (one line each).
  std::vector<std::string> notes;
  std::vector<std::string> warnings;
};

/// One line of scores.csv.
struct ScoreRow {
  std::string method;
  bool replan = false;
  std::string motion;
  int run = 0;
  MotionScores scores;
  std::string status;    ///< "ok" or the predictor's status (the row is scored regardless)
  double seconds = 0.0;  ///< wall time of the prediction
};

/// GMM-GMR early classification on the test motions.
struct ClassificationAccuracy {
  std::string method;  ///< e.g. "gmm-gmr-joint-10"
  double prefix = 0.0;
  int correct = 0, total = 0;
};

/// Palm paths for the plots: the recording and run 0 of every condition.
struct PathPlot {
  std::string motion;
  Matrix recorded;                      ///< 3 × F palm positions
  std::vector<std::string> conditions;  ///< condition_name()
  std::vector<Matrix> predicted;        ///< 3 × N palm positions each
};

/// What an experiment produced (also written to the output folder).
struct ExperimentResult {
  std::string protocol;
  std::vector<ScoreRow> rows;  ///< sorted by method order, replan, motion, run
  std::vector<ClassificationAccuracy> accuracy;
  std::vector<PathPlot> paths;
  std::vector<std::string> warnings;
  std::vector<std::string> learning;  ///< brief reports of the two weight sets
  int failed_rows = 0;                ///< rows whose status is not ok
  double seconds = 0.0;
};

/// Runs the comparison of `input` and writes OUT (see the file comment and docs in the report):
/// scores.csv, predictions/<condition>/<motion>-run<k>.csv, weights-noreplan.json,
/// weights-replan.json, report.md, plots/*.svg.
/// @throws InputError for invalid options, an existing `out_dir` without options.force, no
/// training or test motion, a test goal out of reach.
ExperimentResult run_experiment(const ExperimentInput& input,
                                const HumanModel& model,
                                const ExperimentOptions& options,
                                const std::string& out_dir);

/// Test recordings of a folder with human_one/ and (optionally) human_two/: every active .csv
/// file, paired with the partner file of the same frame-range prefix when there is one. Active
/// files without a partner are kept in partner-free mode and named in `warnings`.
/// @throws InputError for a missing human_one folder, one without .csv file, a file name without
/// the "[BBBB-EEEE]" prefix, or a pair of different lengths (naming both files).
std::vector<TestMotion> load_test_motions(const std::string& dir,
                                          const HumanModel& model,
                                          std::vector<std::string>* warnings);

/// Training pairs of a folder with human_one/ and human_two/ (pair_folders, load_pair).
std::vector<LoadedPair> load_training_pairs(const std::string& dir, const HumanModel& model);

/// Generalisation among participants: train on train_dir, test on every motion of test_dir.
ExperimentResult run_generalization(const std::string& train_dir,
                                    const std::string& test_dir,
                                    const std::string& scene_path,
                                    const HumanModel& model,
                                    const ExperimentOptions& options,
                                    const std::string& out_dir);

/// Leave-one-out on a goal region of data_dir (choose_held_out_region on the goal regions of
/// the final palms in `scene_path`, required): test on that region's motions, train on the rest.
ExperimentResult run_leave_one_out(const std::string& data_dir,
                                   const std::string& scene_path,
                                   const std::string& region,
                                   const HumanModel& model,
                                   const ExperimentOptions& options,
                                   const std::string& out_dir);

/// Significant interference: train on train_dir, test on the motions of test_dir whose partner
/// comes within `threshold` metres of the active hand (partner_hand_distance, select_interfering).
/// @throws InputError for a threshold that is not positive, or no motion selected.
ExperimentResult run_interference(const std::string& train_dir,
                                  const std::string& test_dir,
                                  const std::string& scene_path,
                                  double threshold,
                                  const HumanModel& model,
                                  const ExperimentOptions& options,
                                  const std::string& out_dir);

}  // namespace reachcast
