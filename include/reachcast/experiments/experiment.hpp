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
/// Conditions. Every method comes from the registry (prediction/registry.hpp); a method that
/// re-plans (PredictorEntry::can_replan) also gets re-planning rows (partner following its
/// recording), the others single-plan rows only. Every prediction is on the same time grid,
/// round(duration / 0.01) steps over the recorded duration (grid_waypoints, the re-planner's
/// executed grid), because the DTW totals are unnormalised and would otherwise depend on each
/// method's number of waypoints.
///
/// Runs and seeds. Run k of test motion m uses the seed RandomStream(seed, m, k).next_u64() for
/// every stochastic method (common random numbers across methods). The deterministic methods
/// (min-jerk, nearest-neighbour, GMM-GMR) give the same prediction in every run, so they run once
/// and their row is written for run 0 only: their mean, min and max over motions × runs equal
/// those over motions; only σ's divisor differs (n − 1 instead of n·runs − 1). Rows are computed
/// in parallel over (method, replan, motion, run) with STOMP single-threaded inside, so every
/// number is bit-identical for any thread count.
///
/// A method that cannot run in the experiment's context (GMM-GMR without a scene for its goal
/// classes) is skipped with a warning in the report; rows of a method that needs the partner
/// are skipped for test motions without one.

#include <cstdint>
#include <functional>
#include <string>
#include <vector>

#include "reachcast/evaluation/scores.hpp"
#include "reachcast/io/recording.hpp"
#include "reachcast/learning/learn.hpp"
#include "reachcast/learning/sampler.hpp"
#include "reachcast/model/human_model.hpp"
#include "reachcast/planning/replanner.hpp"
#include "reachcast/planning/stomp.hpp"
#include "reachcast/prediction/registry.hpp"
#include "reachcast/scene/scene.hpp"

namespace reachcast {

/// Options shared by the protocols. The planner, re-planner and learner options are nested as
/// they are; the experiment sets only what its protocol decides (which rows re-plan, which
/// demonstrations are cut, the threads of learning).
struct ExperimentOptions {
  int runs = 10;           ///< stochastic runs per test motion (the paper's 10)
  std::uint64_t seed = 1;  ///< seed of the predictions (see the file comment)
  int threads = 0;         ///< worker threads (0 = all cores); results do not depend on it
  std::vector<std::string> methods = default_methods();
  bool replan_rows = true;  ///< also the re-planning rows of the methods that re-plan
  /// Weights files to use instead of learning (single plans / re-planning); empty = learn them.
  std::string weights_noreplan, weights_replan;
  bool force = false;    ///< overwrite an existing output folder
  int plot_motions = 3;  ///< test motions whose palm paths are plotted
  /// "K/N": compute only the K-th of N disjoint parts of the rows (1 ≤ K ≤ N) and write a part
  /// that merge_experiment joins with the others; "1/1" computes everything.
  std::string shard = "1/1";
  /// Every plan runs its iteration cap (no early stop), one thread per plan (rows run in
  /// parallel).
  StompOptions stomp = [] {
    StompOptions o;
    o.convergence_tolerance = 0.0;
    o.num_threads = 1;
    return o;
  }();
  ReplanOptions replan;  ///< `replan` itself is set per row
  /// The paper's regulariser θ = 0.01; `demos.cut` is set per weight set and `threads` is the
  /// experiment's.
  LearnOptions learn = [] {
    LearnOptions o;
    o.regularizer = "0.01";
    return o;
  }();
  /// Progress lines (one per finished row, with elapsed time and ETA); empty = silent.
  std::function<void(const std::string&)> progress;

  /// The 2016 code's planner and sampler (StompOptions / LearnOptions::original_2016()).
  static ExperimentOptions original_2016();
  static const OptionTable<ExperimentOptions>& fields();
  /// @throws OptionError naming the option, its value and the constraint.
  void validate() const;
};

/// A motion to predict: the active person's recording and, if there is one, the partner's.
struct TestMotion {
  std::string name;  ///< file name without .csv, e.g. "[0235-0413]_human1_"
  Recording active;
  Recording partner;
  bool has_partner = false;
};

/// How a protocol's input is made: the protocol and its arguments (what a merge of the parts of
/// a sharded run rebuilds the input from).
struct ExperimentSpec {
  std::string protocol;     ///< "generalization", "leave-one-out" or "interference"
  std::string train, test;  ///< folders (generalization, interference)
  std::string data;         ///< folder (leave-one-out)
  std::string scene;        ///< scene JSON, empty for none
  std::string region;       ///< held-out region (leave-one-out), empty for the default choice
  double threshold = 0.3;   ///< partner distance of the selection (interference), m
};

/// Everything a protocol hands to run_experiment.
struct ExperimentInput {
  ExperimentSpec spec;   ///< how it was made; empty protocol for inputs built in code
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
  int recognised = -1;   ///< goal class the method recognised, −1 if it does not classify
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
  /// Times of the recorded frames (s); empty: not known (no speed profile).
  Vector recorded_times;
  /// Per condition: its method (empty if not known) and the step of its waypoints (s).
  std::vector<std::string> methods;
  std::vector<double> predicted_dt;
  /// The partner's joint centres (3·kNumPoints × F, Point order), empty without a partner.
  Matrix partner_points;
};

/// Palm error over normalised time of one condition: ‖palm_pred(τ) − palm_rec(τ)‖ at τ = k/K
/// (both motions linear in time over the same duration), the mean over the test motions (run 0).
struct ErrorCurve {
  std::string method;
  bool replan = false;
  std::vector<double> tau, mean;  ///< mean error in metres
  int motions = 0;
};

/// What an experiment produced (also written to the output folder).
struct ExperimentResult {
  std::string protocol;
  /// Sorted by method order, replan, motion, run; a shard's (shard K/N) are the rows it computed.
  std::vector<ScoreRow> rows;
  std::vector<ClassificationAccuracy> accuracy;
  std::vector<PathPlot> paths;
  std::vector<ErrorCurve> palm_error;  ///< per condition, in the rows' condition order
  std::vector<std::string> warnings;
  std::vector<std::string> learning;  ///< brief reports of the two weight sets
  int failed_rows = 0;                ///< rows whose status is not ok
  double seconds = 0.0;
  std::string viewer;  ///< the demo's viewer page (run_demo), empty if not written
};

/// A motion name as a file name: letters, digits, '-', '_' and '.' only ("motion" if none).
std::string file_safe(const std::string& name);

/// Part K of N of a sharded run (1-based).
struct ShardSpec {
  int index = 1, count = 1;
};
/// "K/N". @throws OptionError unless 1 ≤ K ≤ N ≤ 100000.
ShardSpec parse_shard(const std::string& text);

/// The defaults of ExperimentOptions (one instance).
const ExperimentOptions& experiment_defaults();

/// Refuses an output folder that cannot be used (exists without `force`, or is not a folder),
/// before any work. @throws InputError naming the folder.
void check_experiment_output(const std::string& out_dir, bool force);
/// check_experiment_output, then creates the folder (removing the outputs of an earlier run).
void prepare_experiment_output(const std::string& out_dir, bool force);

/// The input of a protocol. @throws InputError for unreadable folders or an unknown protocol.
ExperimentInput experiment_input(const ExperimentSpec& spec, const HumanModel& model);

/// run_experiment on the input of `spec`.
ExperimentResult run_protocol(const ExperimentSpec& spec,
                              const HumanModel& model,
                              const ExperimentOptions& options,
                              const std::string& out_dir);

/// Joins the parts of a sharded run (the output folders of every shard K/N of one experiment)
/// into the outputs of one unsharded run: the same scores.csv rows, predictions, weights and
/// report. The input is rebuilt from the parts' spec, the options from their records, the
/// learned weights are the parts' (every shard learns them identically).
/// @throws InputError for a folder that is not a part, parts of different experiments, a
/// missing or repeated shard, or an existing `out_dir` without `force`.
ExperimentResult merge_experiment(const std::vector<std::string>& part_dirs,
                                  const HumanModel& model,
                                  const std::string& out_dir,
                                  bool force = false,
                                  const std::function<void(const std::string&)>& progress = {});

/// Folder name of a condition: "<method>-replan" or "<method>-noreplan".
std::string condition_name(const std::string& method, bool replan);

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

/// Training pairs of a folder with human_one/ and human_two/ (pair_folders, load_pair); without
/// human_two/, the recordings of human_one/ (any names) without a partner.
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

/// Options of the demo (the main job on the embedded recordings).
struct DemoOptions {
  int threads = 0;
  int samples = 60;  ///< IOC samples per demonstration
  std::uint64_t seed = 1;
  std::function<void(const std::string&)> progress;
};

/// The main job on a folder of pairs with scene.json (the embedded subset): every fourth pair is
/// a test motion, the others train; a small generalisation experiment with every method (one
/// run, 100 iterations, 30 per re-plan), written to `out_dir` (overwritten), then online
/// prediction of every test motion frame by frame (the re-planning weights, an online model
/// fitted on the training pairs): OUT/online/<motion>.jsonl, the lines `reachcast stream` would
/// write. `announce` receives one line saying what is about to run and one summing up the online
/// part. With the viewer built it also writes OUT/viewer.html (recorded, ioc and min-jerk of every
/// test motion, with its online updates) and names it in ExperimentResult::viewer.
ExperimentResult run_demo(const std::string& data_dir,
                          const HumanModel& model,
                          const DemoOptions& options,
                          const std::string& out_dir,
                          const std::function<void(const std::string&)>& announce = {});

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
