#include "reachcast/experiments/experiment.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <limits>
#include <map>
#include <memory>
#include <mutex>
#include <optional>

#include "reachcast/baselines/gmm_gmr.hpp"
#include "reachcast/core/atomic_file.hpp"
#include "reachcast/core/error.hpp"
#include "reachcast/core/parallel.hpp"
#include "reachcast/core/random.hpp"
#include "reachcast/experiments/report.hpp"
#include "reachcast/experiments/selection.hpp"
#include "reachcast/experiments/viewer_page.hpp"
#include "reachcast/learning/learn.hpp"
#include "reachcast/model/kinematics.hpp"
#include "reachcast/pipeline.hpp"
#include "reachcast/prediction/registry.hpp"

namespace reachcast {
namespace {

namespace fs = std::filesystem;
using Clock = std::chrono::steady_clock;

double since(Clock::time_point t0) {
  return std::chrono::duration<double>(Clock::now() - t0).count();
}

std::string clock_text(double seconds) {
  const long s = std::lround(std::max(0.0, seconds));
  char buffer[32];
  if (s >= 3600) {
    std::snprintf(buffer, sizeof buffer, "%ld:%02ld:%02ld", s / 3600, (s / 60) % 60, s % 60);
  } else {
    std::snprintf(buffer, sizeof buffer, "%ld:%02ld", s / 60, s % 60);
  }
  return buffer;
}

std::string fixed(double x, int decimals) {
  char buffer[48];
  std::snprintf(buffer, sizeof buffer, "%.*f", decimals, x);
  return buffer;
}

/// "[BBBB-EEEE]" of a recording file name, as pair_folders matches them.
std::string frame_prefix(const fs::path& file) {
  const std::string name = file.filename().string();
  const auto close = name.find(']');
  check_input(!name.empty() && name[0] == '[' && close != std::string::npos, file.string(),
              ": file name without the frame-range prefix, expected \"[BBBB-EEEE]...csv\"");
  return name.substr(0, close + 1);
}

std::vector<fs::path> csv_files(const fs::path& dir) {
  std::vector<fs::path> files;
  for (const auto& e : fs::directory_iterator(dir)) {
    if (e.is_regular_file() && e.path().extension() == ".csv") files.push_back(e.path());
  }
  std::sort(files.begin(), files.end());
  return files;
}

/// Refuses an output folder that cannot be used, before any work.
void check_output(const std::string& out_dir, bool force) {
  check_input(!out_dir.empty(), "-o: empty output folder, expected a folder name");
  const fs::path out(out_dir);
  if (!fs::exists(out)) return;
  check_input(force, out_dir,
              ": exists, expected a new output folder (or --force to overwrite it)");
  check_input(fs::is_directory(out), out_dir, ": exists and is not a folder, expected a folder");
}

void prepare_output(const std::string& out_dir, bool force) {
  check_output(out_dir, force);
  const fs::path out(out_dir);
  if (fs::exists(out)) {
    // Stale predictions of another method list would be mistaken for results of this run.
    fs::remove_all(out / "predictions");
    fs::remove_all(out / "plots");
  }
  fs::create_directories(out);
}

}  // namespace

std::vector<LoadedPair> load_training_pairs(const std::string& dir, const HumanModel& model) {
  const fs::path root(dir);
  const auto pairs = pair_folders((root / "human_one").string(), (root / "human_two").string());
  RecordingOptions reading;
  reading.model = &model;
  std::vector<LoadedPair> loaded;
  loaded.reserve(pairs.size());
  for (const auto& p : pairs) loaded.push_back(load_pair(p, reading));
  return loaded;
}

std::vector<TestMotion> load_test_motions(const std::string& dir,
                                          const HumanModel& model,
                                          std::vector<std::string>* warnings) {
  const fs::path active_dir = fs::path(dir) / "human_one",
                 partner_dir = fs::path(dir) / "human_two";
  check_input(fs::is_directory(active_dir), active_dir.string(),
              ": not a folder, expected the active person's recordings (human_one/)");
  const auto actives = csv_files(active_dir);
  check_input(!actives.empty(), active_dir.string(), ": no .csv file, expected recordings");
  std::map<std::string, fs::path> partners;
  if (fs::is_directory(partner_dir)) {
    for (const auto& p : csv_files(partner_dir)) {
      const std::string prefix = frame_prefix(p);
      const auto [it, inserted] = partners.emplace(prefix, p);
      check_input(inserted, p.string(), " and ", it->second.string(), ": the same frame range ",
                  prefix, ", expected one partner file per range");
    }
  }
  RecordingOptions reading;
  reading.model = &model;
  std::vector<TestMotion> motions;
  std::vector<std::string> missing;
  for (const auto& a : actives) {
    const std::string prefix = frame_prefix(a);
    TestMotion m;
    m.name = a.stem().string();
    const auto it = partners.find(prefix);
    if (it != partners.end()) {
      RecordingPair pair{m.name, a.string(), it->second.string()};
      LoadedPair loaded = load_pair(pair, reading);
      m.active = std::move(loaded.active);
      m.partner = std::move(loaded.partner);
      m.has_partner = true;
    } else {
      m.active = read_configuration_csv(a.string(), reading);
      missing.push_back(m.name);
    }
    motions.push_back(std::move(m));
  }
  if (!missing.empty() && warnings) {
    std::string list;
    for (size_t i = 0; i < missing.size() && i < 5; ++i) list += (i ? ", " : "") + missing[i];
    if (missing.size() > 5) list += ", ...";
    warnings->push_back(std::to_string(missing.size()) + " test recording(s) of " + dir +
                        " without a partner file (partner-free mode: no partner features, no "
                        "gmm-gmr-joint rows): " +
                        list);
  }
  return motions;
}

namespace {

/// A test motion made ready for prediction: its request and what it is scored against.
struct TestReach {
  PredictionRequest request;  ///< partner set by bind(); observed empty
  Motion recorded;            ///< the active recording in the limits' lift, its stored frames
  bool has_partner = false;
  /// The recordings as read, for observed prefixes: a classifier fitted on training recordings
  /// classifies in their lift, not in the limits'.
  Motion raw_active, raw_partner;
};

/// The first `until` seconds of a motion: its frames before `until` and a frame interpolated at
/// exactly `until` (a motion no longer than `until` is returned whole).
Motion motion_prefix(const Motion& motion, double until) {
  if (motion.duration() <= until) return motion;
  Index count = 0;
  while (count < motion.num_frames() && motion.times[count] < until) ++count;
  Motion out;
  out.name = motion.name;
  out.times.resize(count + 1);
  out.positions.resize(kNumDof, count + 1);
  out.times.head(count) = motion.times.head(count);
  out.positions.leftCols(count) = motion.positions.leftCols(count);
  out.times[count] = until;
  out.positions.col(count) = sample_motion_at(motion, until);
  return out;
}

/// One row to compute.
struct Task {
  int condition = 0;  // into the conditions
  int motion = 0;
  int run = 0;
  int row = 0;        // into the result rows (canonical order)
  double cost = 1.0;  // rough relative cost, for the ETA
};

/// A method with or without re-planning, and its predictor.
struct Condition {
  std::string method;
  bool replan = false;
  std::unique_ptr<Predictor> predictor;
  std::string weights_status = "ok";  // learned methods: the learning's status
};

/// Output of a task besides its row.
struct TaskOutput {
  Matrix palm;  // 3 × N palm path (plotted motions, run 0)
  int recognised = -1;
};

}  // namespace

const ExperimentOptions& experiment_defaults() {
  static const ExperimentOptions defaults;
  return defaults;
}

std::string file_safe(const std::string& name) {
  std::string out;
  for (char c : name) {
    if (std::isalnum(static_cast<unsigned char>(c)) || c == '-' || c == '_' || c == '.') out += c;
  }
  return out.empty() ? std::string("motion") : out;
}

std::string condition_name(const std::string& method, bool replan) {
  return method + (replan ? "-replan" : "-noreplan");
}

ExperimentOptions ExperimentOptions::original_2016() {
  ExperimentOptions o;
  const StompOptions original = StompOptions::original_2016();
  o.stomp.seed_timing = original.seed_timing;
  o.stomp.limits_in_sampling_metric = original.limits_in_sampling_metric;
  o.learn.sampler = SamplerOptions::original_2016();
  return o;
}

const OptionTable<ExperimentOptions>& ExperimentOptions::fields() {
  static const OptionTable<ExperimentOptions> table = [] {
    using S = ExperimentOptions;
    OptionTable<S> t;
    t.field("runs", &S::runs, "runs per test motion of the stochastic methods")
        .field("seed", &S::seed, "seed of the predictions")
        .field("threads", &S::threads, "worker threads (0 = all cores)")
        .field("methods", &S::methods,
               "methods to compare, comma-separated: " + predictors().names())
        .field("replan_rows", &S::replan_rows, "also the re-planning rows")
        .field("weights_noreplan", &S::weights_noreplan,
               "weights JSON for the single-plan rows of the learned methods instead of learning")
        .field("weights_replan", &S::weights_replan,
               "weights JSON for the re-planning rows of the learned methods instead of learning")
        .field("force", &S::force, "overwrite an existing output folder")
        .field("plot_motions", &S::plot_motions, "test motions whose palm paths are plotted")
        .nested("stomp", &S::stomp)
        .nested("replan", &S::replan, {"replan"})
        .nested("learn", &S::learn, {"demos.cut", "threads"})
        .flag("runs", {"--runs"})
        .flag("seed", {"--seed"})
        .flag("threads", {"--threads"})
        .flag("methods", {"--methods"})
        .flag("replan_rows", {"--no-replan-rows", OptionFlag::Style::sets_false})
        .flag("weights_noreplan", {"--weights-noreplan"})
        .flag("weights_replan", {"--weights-replan"})
        .flag("force", {"--force", OptionFlag::Style::sets_true})
        .flag("learn.sampler.samples", {"--samples"})
        .flag("learn.regularizer", {"--regularizer"})
        .flag("stomp.max_iterations", {"--iterations"})
        .flag("replan.replan_iterations", {"--replan-iterations"});
    return t;
  }();
  return table;
}

void ExperimentOptions::validate() const {
  check_option(runs >= 1 && runs <= 1000, "runs: ", runs, ", expected 1 to 1000");
  check_option(threads >= 0 && threads <= 1024, "threads: ", threads,
               ", expected 0 (all cores) to 1024");
  check_option(plot_motions >= 0, "plot_motions: ", plot_motions, ", expected 0 or more");
  check_option(stomp.max_iterations >= 1, "stomp.max_iterations: ", stomp.max_iterations,
               ", expected at least 1");
  check_option(!methods.empty(), "methods: empty list, expected one or more of ",
               predictors().names());
  for (size_t i = 0; i < methods.size(); ++i) {
    predictors().find(methods[i]);
    for (size_t j = 0; j < i; ++j) {
      check_option(methods[i] != methods[j], "methods: '", methods[i],
                   "' is listed twice, expected each method once");
    }
  }
  for (const auto* file : {&weights_noreplan, &weights_replan}) {
    check_option(file->empty() || fs::is_regular_file(*file), "weights file '", bounded_text(*file),
                 "' is not a readable file, expected a weights JSON");
  }
  stomp.validate();
  replan.validate();
  learn.validate();
}

ExperimentResult run_experiment(const ExperimentInput& input,
                                const HumanModel& model,
                                const ExperimentOptions& options,
                                const std::string& out_dir) {
  options.validate();
  check_output(out_dir, options.force);
  check_input(!input.train.empty(), input.protocol, ": no training pair in ", input.train_source,
              ", expected at least one");
  check_input(!input.test.empty(), input.protocol, ": no test motion in ", input.test_source,
              ", expected at least one");
  const auto started = Clock::now();
  auto say = [&](const std::string& line) {
    if (options.progress) options.progress(line);
  };

  ExperimentResult result;
  result.protocol = input.protocol;
  result.warnings = input.warnings;
  const Scene* scene = input.scene_path.empty() ? nullptr : &input.scene;
  const fs::path out(out_dir);

  // Every method's joint limits: the training active recordings, never test data.
  std::vector<Recording> train_active;
  for (const auto& p : input.train) train_active.push_back(p.active);
  JointLimits limits = derive_joint_limits(train_active, model);
  limits.source = "derived from the active recordings of " + input.train_source;

  // The test reaches: a recorded start is feasible even where the training data never went, so
  // the limits are widened to contain it (1 cm / 0.01 rad).
  std::vector<TestReach> reaches(input.test.size());
  int partner_free = 0;
  for (size_t m = 0; m < input.test.size(); ++m) {
    const TestMotion& t = input.test[m];
    TestReach& reach = reaches[m];
    RecordedReach recorded =
        recorded_reach(model, t.active, t.has_partner ? &t.partner : nullptr, scene, limits);
    recorded.request.name = t.name;
    reach.request = std::move(recorded.request);
    reach.recorded = std::move(recorded.recorded);
    reach.raw_active = to_motion(t.active);
    reach.has_partner = t.has_partner;
    if (t.has_partner) reach.raw_partner = *reach.request.partner;
    partner_free += !t.has_partner;
    // A goal out of reach is invalid input: refuse it before hours of work, not after.
    validate_request(model, reach.request);
  }
  prepare_output(out_dir, options.force);

  // Learned weights (only if a learned method is compared): whole demonstrations for single
  // plans, cut ones for re-planning.
  bool learned_methods = false;
  for (const auto& m : options.methods) learned_methods |= predictors().find(m).learns;
  PredictorContext context;
  context.model = &model;
  context.training = &input.train;
  context.scene = scene;
  context.stomp = options.stomp;
  context.replan = options.replan;
  context.threads = options.threads;
  std::string single_status = "ok", replan_status = "ok";
  auto learn = [&](bool cut, const std::string& file, std::string* status) {
    const std::string& given = cut ? options.weights_replan : options.weights_noreplan;
    if (!given.empty()) {
      FeatureWeights weights = load_weights(given);
      save_weights(weights, (out / file).string());
      result.learning.push_back(std::string(cut ? "re-planning" : "single-plan") +
                                " weights read from " + given + " -> " + file);
      say(result.learning.back());
      return std::make_shared<const FeatureWeights>(std::move(weights));
    }
    LearnOptions lo = options.learn;
    lo.demos.cut = cut;
    lo.threads = options.threads;
    const std::string tag = cut ? "learn (cut, for re-planning): " : "learn (whole motions): ";
    lo.progress = [&](const std::string& line) { say(tag + line); };
    LearnResult learned = learn_from_loaded_pairs(input.train, scene, limits, model, lo);
    for (const auto& w : learned.warnings) result.warnings.push_back(tag + w);
    FeatureWeights weights = learned.weights;
    weights.info["command"] = "\"experiment " + input.protocol + "\"";
    save_weights(weights, (out / file).string());
    result.learning.push_back(tag + learned.brief_report() + " -> " + file);
    say(result.learning.back());
    *status = to_string(learned.status);
    if (!learned.usable()) {
      result.warnings.push_back(tag + "weights not usable (" + *status +
                                "); the learned rows say so");
    }
    return std::make_shared<const FeatureWeights>(std::move(weights));
  };
  if (learned_methods) {
    context.weights_single = learn(false, "weights-noreplan.json", &single_status);
    if (options.replan_rows) {
      context.weights_replan = learn(true, "weights-replan.json", &replan_status);
    }
  }

  // The conditions: every method, with re-planning rows where it re-plans. A method that cannot
  // run here (e.g. no scene for GMM-GMR's classes) is skipped with a warning, before any row.
  std::vector<Condition> conditions;
  std::vector<std::string> methods;
  for (const auto& name : options.methods) {
    const PredictorEntry& entry = predictors().find(name);
    bool any = false;
    for (bool replan : {false, true}) {
      if (replan && (!entry.can_replan || !options.replan_rows)) continue;
      std::string why;
      std::unique_ptr<Predictor> predictor = entry.make(name, replan, context, &why);
      if (!predictor) {
        result.warnings.push_back(condition_name(name, replan) + " skipped: " + why);
        continue;
      }
      Condition c;
      c.method = name;
      c.replan = replan;
      c.predictor = std::move(predictor);
      if (entry.learns) c.weights_status = replan ? replan_status : single_status;
      conditions.push_back(std::move(c));
      any = true;
    }
    if (any) methods.push_back(name);
  }
  check_input(!conditions.empty(), input.protocol,
              ": none of the methods can run here, expected at least one (see the warnings: ",
              result.warnings.empty() ? std::string() : result.warnings.back(), ")");

  // Rows in canonical order: method, replan no/yes, motion, run.
  std::vector<Task> tasks;
  int skipped_partner = 0;
  for (int ci = 0; ci < int(conditions.size()); ++ci) {
    const Predictor& p = *conditions[size_t(ci)].predictor;
    for (int m = 0; m < int(reaches.size()); ++m) {
      if (p.needs_partner() && !reaches[size_t(m)].has_partner) {
        skipped_partner++;
        continue;
      }
      const int runs = p.stochastic() ? options.runs : 1;
      for (int k = 0; k < runs; ++k) {
        Task t{ci, m, k, int(tasks.size()), 0.05};
        if (p.stochastic()) {
          const double plans = p.replans() ? reaches[size_t(m)].request.duration / 0.1 : 0.0;
          const double ratio =
              options.replan.replan_iterations > 0
                  ? double(options.replan.replan_iterations) / options.stomp.max_iterations
                  : 1.0;
          t.cost = 1.0 + plans * ratio;
        }
        tasks.push_back(t);
      }
    }
  }
  if (skipped_partner > 0) {
    result.warnings.push_back(std::to_string(skipped_partner) +
                              " row(s) of methods that need the partner skipped: test motion "
                              "without a partner");
  }
  result.rows.resize(tasks.size());
  std::vector<TaskOutput> outputs(tasks.size());
  for (const auto& c : conditions) {
    fs::create_directories(out / "predictions" / condition_name(c.method, c.replan));
  }

  // Expensive rows first, so the last ones to finish are short.
  std::vector<int> order(tasks.size());
  for (size_t i = 0; i < order.size(); ++i) order[i] = int(i);
  std::stable_sort(order.begin(), order.end(),
                   [&](int a, int b) { return tasks[size_t(a)].cost > tasks[size_t(b)].cost; });
  double total_cost = 0.0;
  for (const auto& t : tasks) total_cost += t.cost;

  std::mutex progress_mutex;
  double done_cost = 0.0;
  int done = 0;
  const auto rows_started = Clock::now();
  say("predicting " + std::to_string(tasks.size()) + " rows (" + std::to_string(input.test.size()) +
      " test motions, " + std::to_string(methods.size()) + " methods, " +
      std::to_string(options.runs) + " run(s)) on " +
      std::to_string(std::min<size_t>(size_t(resolve_threads(options.threads)), tasks.size())) +
      " thread(s)");

  parallel_for(int(tasks.size()), options.threads, [&](int item, int) {
    const Task& task = tasks[size_t(order[size_t(item)])];
    const Condition& condition = conditions[size_t(task.condition)];
    const Predictor& predictor = *condition.predictor;
    const TestReach& reach = reaches[size_t(task.motion)];
    const auto t0 = Clock::now();

    PredictionRequest request = reach.request;
    if (predictor.stochastic()) {
      request.seed = RandomStream(options.seed, std::uint64_t(task.motion), std::uint64_t(task.run))
                         .next_u64();
    }
    if (predictor.observed_fraction() > 0) {
      const double until = predictor.observed_fraction() * request.duration;
      request.observed = motion_prefix(reach.raw_active, until);
      if (reach.has_partner) request.observed_partner = motion_prefix(reach.raw_partner, until);
    }
    const Prediction prediction = predictor.predict(request);
    std::string status = prediction.status;
    if (condition.weights_status != "ok") status += "+weights_" + condition.weights_status;
    TaskOutput& output = outputs[size_t(task.row)];
    output.recognised = prediction.recognised;

    ScoreRow& row = result.rows[size_t(task.row)];
    row.method = condition.method;
    row.replan = condition.replan;
    row.motion = request.name;
    row.run = task.run;
    const Trajectory& predicted = prediction.trajectory;
    if (predicted.positions.allFinite() && predicted.num_waypoints() >= 2) {
      row.scores = score_prediction(model, reach.recorded, predicted);
      write_configuration_csv((out / "predictions" / condition_name(row.method, row.replan) /
                               (row.motion + "-run" + std::to_string(task.run) + ".csv"))
                                  .string(),
                              predicted);
      if (task.run == 0 && task.motion < options.plot_motions) {
        Matrix points;
        forward_kinematics_batch(model, predicted.positions, &points);
        output.palm = points.middleRows<3>(3 * int(Point::palm));
      }
    } else {
      const double nan = std::numeric_limits<double>::quiet_NaN();
      row.scores = {nan, nan, nan, nan};
      status = "non_finite_prediction";
    }
    row.status = status;
    row.seconds = since(t0);

    std::lock_guard<std::mutex> lock(progress_mutex);
    done++;
    done_cost += task.cost;
    const double elapsed = since(rows_started);
    const double eta = elapsed * (total_cost - done_cost) / std::max(done_cost, 1e-9);
    say("[" + std::to_string(done) + "/" + std::to_string(tasks.size()) + "] " +
        condition_name(row.method, row.replan) + " " + row.motion + " run " +
        std::to_string(task.run) + ": " + status + ", DTW task " + fixed(row.scores.dtw_task, 2) +
        ", joints " + fixed(row.scores.dtw_joints, 2) + " (" + fixed(row.seconds, 2) +
        " s) | elapsed " + clock_text(since(started)) + ", ETA " + clock_text(eta));
  });

  for (const auto& row : result.rows) result.failed_rows += row.status != "ok";

  // Goal classification of the methods that classify the reach (recognised goal classes),
  // against the obstacle holding each recorded goal.
  for (int ci = 0; ci < int(conditions.size()); ++ci) {
    ClassificationAccuracy a;
    a.method = conditions[size_t(ci)].method;
    a.prefix = conditions[size_t(ci)].predictor->observed_fraction();
    bool classifies = false;
    for (const auto& t : tasks) {
      if (t.condition != ci) continue;
      const int recognised = outputs[size_t(t.row)].recognised;
      classifies |= recognised >= 0;
      a.total++;
      a.correct += recognised >= 0 && recognised == reaches[size_t(t.motion)].request.goal_obstacle;
    }
    if (classifies && a.total > 0) result.accuracy.push_back(a);
  }

  // Palm paths of the first test motions.
  for (int m = 0; m < std::min(int(input.test.size()), options.plot_motions); ++m) {
    PathPlot plot;
    plot.motion = input.test[size_t(m)].name;
    Matrix points;
    forward_kinematics_batch(model, reaches[size_t(m)].recorded.positions, &points);
    plot.recorded = points.middleRows<3>(3 * int(Point::palm));
    for (const auto& t : tasks) {
      if (t.motion != m || t.run != 0 || outputs[size_t(t.row)].palm.cols() == 0) continue;
      const Condition& c = conditions[size_t(t.condition)];
      plot.conditions.push_back(condition_name(c.method, c.replan));
      plot.predicted.push_back(outputs[size_t(t.row)].palm);
    }
    result.paths.push_back(std::move(plot));
  }
  result.seconds = since(started);

  // Files.
  write_file_atomically((out / "scores.csv").string(), scores_csv(result.rows));
  const std::vector<OptionLine> option_lines =
      ExperimentOptions::fields().lines(options, experiment_defaults());
  write_file_atomically((out / "options.json").string(), options_json(option_lines) + "\n");
  ReportContext report;
  report.protocol = input.protocol;
  report.methods = methods;
  report.option_lines.push_back("all options: options.json");
  for (const auto& line : option_lines) {
    if (!line.is_default) report.option_lines.push_back(line.key + ": " + line.value);
  }
  if (report.option_lines.size() == 1) report.option_lines.push_back("every option at its default");
  report.data_lines = {
      "training: " + input.train_source + " (" + std::to_string(input.train.size()) + " pairs)",
      "test: " + input.test_source + " (" + std::to_string(input.test.size()) + " motions, " +
          std::to_string(partner_free) + " without partner)",
      "scene: " + (input.scene_path.empty() ? std::string("none") : input.scene_path),
      "joint limits: " + limits.source + " (every method)",
      "rows: " + std::to_string(result.rows.size()) +
          ", not ok: " + std::to_string(result.failed_rows),
      "wall time: " + clock_text(result.seconds) + " (learning and predictions)",
  };
  report.notes = input.notes;
  report.plots = {"plots/dtw_task.svg", "plots/dtw_joints.svg"};
  write_file_atomically((out / "plots" / "dtw_task.svg").string(),
                        dtw_distribution_svg(result.rows, report.methods, 0));
  write_file_atomically((out / "plots" / "dtw_joints.svg").string(),
                        dtw_distribution_svg(result.rows, report.methods, 1));
  for (const auto& plot : result.paths) {
    const std::string file = "plots/paths-" + file_safe(plot.motion) + ".svg";
    write_file_atomically((out / file).string(), palm_paths_svg(plot));
    report.plots.push_back(file);
  }
  const std::string viewer = write_experiment_viewer_pages(model, input, result, out_dir);
  write_file_atomically((out / "report.md").string(), report_markdown(report, result) + viewer);
  say("wrote " + out_dir + " (" + std::to_string(result.rows.size()) + " rows, " +
      clock_text(result.seconds) + ")");
  return result;
}

ExperimentResult run_generalization(const std::string& train_dir,
                                    const std::string& test_dir,
                                    const std::string& scene_path,
                                    const HumanModel& model,
                                    const ExperimentOptions& options,
                                    const std::string& out_dir) {
  options.validate();
  check_output(out_dir, options.force);
  ExperimentInput input;
  input.protocol = "generalization";
  input.train = load_training_pairs(train_dir, model);
  input.test = load_test_motions(test_dir, model, &input.warnings);
  input.train_source = train_dir;
  input.test_source = test_dir;
  input.scene_path = scene_path;
  if (!scene_path.empty()) input.scene = Scene::load(scene_path);
  input.notes.push_back("Every motion of the test folder is predicted.");
  return run_experiment(input, model, options, out_dir);
}

ExperimentResult run_leave_one_out(const std::string& data_dir,
                                   const std::string& scene_path,
                                   const std::string& region,
                                   const HumanModel& model,
                                   const ExperimentOptions& options,
                                   const std::string& out_dir) {
  options.validate();
  check_output(out_dir, options.force);
  check_input(!scene_path.empty(),
              "leave-one-out: no --scene, expected the scene whose boxes define the goal regions");
  ExperimentInput input;
  input.protocol = "leave-one-out";
  input.scene_path = scene_path;
  input.scene = Scene::load(scene_path);
  std::vector<LoadedPair> all = load_training_pairs(data_dir, model);
  std::vector<int> regions;
  std::vector<std::string> names;
  for (const auto& o : input.scene.obstacles()) names.push_back(o.name);
  for (const auto& p : all) regions.push_back(goal_class(model, input.scene, p.active));
  const RegionChoice choice = choose_held_out_region(regions, names, region);
  for (size_t i = 0; i < all.size(); ++i) {
    if (regions[i] == choice.region) {
      TestMotion m;
      m.name = all[i].name;
      m.active = std::move(all[i].active);
      m.partner = std::move(all[i].partner);
      m.has_partner = true;
      input.test.push_back(std::move(m));
    } else {
      input.train.push_back(std::move(all[i]));
    }
  }
  input.train_source = data_dir + " without region " + choice.name;
  input.test_source = data_dir + " region " + choice.name;
  input.notes.push_back(
      "Goal region of a motion: the scene obstacle nearest to its final palm position. Held out: " +
      choice.name + " (" + std::to_string(choice.count) + " motions; " +
      (region.empty() ? "the region with the fewest motions among those with at least 2"
                      : "requested with --region") +
      "); the other " + std::to_string(input.train.size()) + " motions are the training set.");
  return run_experiment(input, model, options, out_dir);
}

ExperimentResult run_interference(const std::string& train_dir,
                                  const std::string& test_dir,
                                  const std::string& scene_path,
                                  double threshold,
                                  const HumanModel& model,
                                  const ExperimentOptions& options,
                                  const std::string& out_dir) {
  options.validate();
  check_output(out_dir, options.force);
  check_input(std::isfinite(threshold) && threshold > 0, "--threshold: ", threshold,
              ", expected a positive distance in metres");
  ExperimentInput input;
  input.protocol = "interference";
  input.train = load_training_pairs(train_dir, model);
  std::vector<TestMotion> all = load_test_motions(test_dir, model, &input.warnings);
  std::vector<double> distances;
  for (const auto& m : all) {
    distances.push_back(m.has_partner ? partner_hand_distance(model, m.active, m.partner)
                                      : std::numeric_limits<double>::quiet_NaN());
  }
  const std::vector<int> selected = select_interfering(distances, threshold);
  std::string list;
  for (int i : selected) {
    list += (list.empty() ? "" : ", ") + all[size_t(i)].name + " (" +
            fixed(distances[size_t(i)], 3) + " m)";
  }
  check_input(!selected.empty(), "interference: no test motion of ", test_dir,
              " has the partner within ", threshold,
              " m of the active hand, expected at least one (raise --threshold)");
  for (int i : selected) input.test.push_back(std::move(all[size_t(i)]));
  input.train_source = train_dir;
  input.test_source = test_dir + " (" + std::to_string(selected.size()) + " of " +
                      std::to_string(all.size()) + " selected)";
  input.scene_path = scene_path;
  if (!scene_path.empty()) input.scene = Scene::load(scene_path);
  input.notes.push_back(
      "Selection: test motions in which some partner body point (pelvis, shoulder, elbow, wrist, "
      "palm) comes within " +
      fixed(threshold, 3) +
      " m of the active wrist or palm at the same frame (forward kinematics of the recordings; "
      "motions without a partner are never selected): " +
      list + ".");
  return run_experiment(input, model, options, out_dir);
}

ExperimentResult run_demo(const std::string& data_dir,
                          const HumanModel& model,
                          const DemoOptions& options,
                          const std::string& out_dir,
                          const std::function<void(const std::string&)>& announce) {
  const fs::path root(data_dir);
  ExperimentInput input;
  input.protocol = "generalization";
  input.scene_path = (root / "scene.json").string();
  input.scene = Scene::load(input.scene_path);
  const auto pairs = load_training_pairs(root.string(), model);
  for (size_t i = 0; i < pairs.size(); ++i) {
    if (i % 4 == 3) {
      TestMotion t;
      t.name = pairs[i].name;
      t.active = pairs[i].active;
      t.partner = pairs[i].partner;
      t.has_partner = true;
      input.test.push_back(std::move(t));
    } else {
      input.train.push_back(pairs[i]);
    }
  }
  input.train_source = input.test_source = root.string();
  input.notes.push_back("demo: every fourth embedded pair is a test motion, the others train");
  ExperimentOptions o;
  o.runs = 1;
  o.seed = options.seed;
  o.threads = options.threads;
  o.learn.sampler.samples = options.samples;
  o.stomp.max_iterations = 100;
  o.replan.replan_iterations = 30;
  o.force = true;
  o.progress = options.progress;
  if (announce) {
    announce("reachcast demo: " + std::to_string(input.train.size()) + " training and " +
             std::to_string(input.test.size()) + " test reaches from " + root.string() +
             "; learning, predicting with ioc and the baselines, scoring (progress on stderr)");
  }
  ExperimentResult result = run_experiment(input, model, o, out_dir);
  if (viewer_available()) {
    const std::string page = (fs::path(out_dir) / "viewer.html").string();
    const auto episodes = experiment_episodes(model, input, result, out_dir,
                                              {"ioc-noreplan", "ioc-replan", "min-jerk-noreplan"});
    write_file_atomically(page, viewer_page("reachcast demo", input.scene, episodes));
    result.viewer = page;
  }
  return result;
}

}  // namespace reachcast
