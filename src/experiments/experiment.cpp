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
#include "reachcast/baselines/min_jerk.hpp"
#include "reachcast/baselines/nearest_neighbour.hpp"
#include "reachcast/baselines/request.hpp"
#include "reachcast/core/atomic_file.hpp"
#include "reachcast/core/error.hpp"
#include "reachcast/core/parallel.hpp"
#include "reachcast/core/random.hpp"
#include "reachcast/experiments/report.hpp"
#include "reachcast/experiments/selection.hpp"
#include "reachcast/learning/learn.hpp"
#include "reachcast/model/kinematics.hpp"
#include "reachcast/pipeline.hpp"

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

/// The re-planner's executed grid: round(duration / 0.01) steps (at least 2).
int grid_waypoints(double duration) {
  return int(std::max<long long>(2, std::llround(duration / 0.01))) + 1;
}

PredictionRequest request_of(const RecordedReach& reach,
                             const Scene* scene,
                             const JointLimits& limits) {
  PredictionRequest r;
  r.start = reach.start;
  r.history = reach.history;
  r.goal = reach.goal;
  r.duration = reach.duration;
  r.has_partner = reach.has_partner;
  if (reach.has_partner) r.partner = reach.partner.positions.col(0);
  r.scene = scene;
  // As predict_reach: a recorded start is feasible even where the training data never went.
  r.limits = limits_including(limits, reach.start, 0.01);
  r.num_waypoints = grid_waypoints(reach.duration);
  return r;
}

std::string file_safe(const std::string& name) {
  std::string out;
  for (char c : name) {
    if (std::isalnum(static_cast<unsigned char>(c)) || c == '-' || c == '_' || c == '.') out += c;
  }
  return out.empty() ? std::string("motion") : out;
}

/// One row to compute.
struct Task {
  int method = 0;  // into the parsed methods
  bool replan = false;
  int motion = 0;
  int run = 0;
  int row = 0;        // into the result rows (canonical order)
  double cost = 1.0;  // rough relative cost, for the ETA
};

/// Output of a task besides its row.
struct TaskOutput {
  Matrix palm;  // 3 × N palm path (plotted motions, run 0)
  int recognised = std::numeric_limits<int>::min();
};

/// Refuses an output folder that cannot be used, before any work.
void check_output(const std::string& out_dir, bool force) {
  check_output_folder(out_dir);
  const fs::path out(out_dir);
  std::error_code ec;
  if (!fs::exists(out, ec)) return;
  check_input(force, out_dir,
              ": exists, expected a new output folder (or --force to overwrite it)");
  // --force replaces files by files and folders by folders, never one by the other.
  for (const char* folder : {"predictions", "plots"}) check_output_folder((out / folder).string());
  for (const char* file :
       {"scores.csv", "report.md", "weights-noreplan.json", "weights-replan.json"}) {
    check_output_file((out / file).string());
  }
}

void prepare_output(const std::string& out_dir, bool force) {
  check_output(out_dir, force);
  const fs::path out(out_dir);
  if (fs::exists(out)) {
    // Stale predictions of another method list would be mistaken for results of this run.
    fs::remove_all(out / "predictions");
    fs::remove_all(out / "plots");
  }
  std::error_code ec;
  fs::create_directories(out, ec);
  check_input(!ec, out_dir, ": cannot create the folder (", ec.message(), ")");
}

}  // namespace

void ExperimentOptions::validate() const {
  check_option(runs >= 1, "--runs: ", runs, ", expected at least 1");
  check_option(threads >= 0 && threads <= kMaxThreads, "--threads: ", threads,
               ", expected 0 (all cores) to ", kMaxThreads);
  check_option(samples >= 1, "--samples: ", samples, ", expected at least 1");
  parse_regularizer(regularizer);
  check_option(max_iterations >= 1, "--iterations: ", max_iterations, ", expected at least 1");
  check_option(replan_iterations >= 0, "--replan-iterations: ", replan_iterations,
               ", expected 0 (same as --iterations) or more");
  check_option(plot_motions >= 0, "plot_motions: ", plot_motions, ", expected 0 or more");
  parse_methods(methods);
}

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

ExperimentResult run_experiment(const ExperimentInput& input,
                                const HumanModel& model,
                                const ExperimentOptions& options,
                                const std::string& out_dir) {
  options.validate();
  check_output(out_dir, options.force);
  std::vector<MethodSpec> methods = parse_methods(options.methods);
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

  // Methods that cannot run here are dropped with a warning, before any work.
  if (!scene) {
    const auto gmm = std::remove_if(methods.begin(), methods.end(),
                                    [](const MethodSpec& m) { return m.is_gmm(); });
    if (gmm != methods.end()) {
      result.warnings.push_back(
          "no scene: the GMM-GMR rows are skipped (their goal classes are the scene's boxes)");
      methods.erase(gmm, methods.end());
    }
    check_input(!methods.empty(), input.protocol,
                ": only GMM-GMR methods given and no --scene, expected a scene for their classes");
  }

  // Every method's joint limits: the training active recordings, never test data.
  std::vector<Recording> train_active, train_partner;
  for (const auto& p : input.train) {
    train_active.push_back(p.active);
    train_partner.push_back(p.partner);
  }
  JointLimits limits = derive_joint_limits(train_active, model);
  limits.source = "derived from the active recordings of " + input.train_source;

  std::vector<RecordedReach> reaches;
  int partner_free = 0;
  for (const auto& t : input.test) {
    reaches.push_back(
        recorded_reach(model, t.active, t.has_partner ? &t.partner : nullptr, scene, limits));
    reaches.back().name = t.name;
    // A goal out of reach is invalid input: refuse it before hours of work, not after.
    validate_request(model, request_of(reaches.back(), scene, limits));
    partner_free += !t.has_partner;
  }
  prepare_output(out_dir, options.force);

  auto has = [&](MethodKind kind) {
    return std::any_of(methods.begin(), methods.end(),
                       [&](const MethodSpec& m) { return m.kind == kind; });
  };

  // Learned weights: whole demonstrations for single plans, cut ones for re-planning.
  std::optional<CostSpec> ioc_single, ioc_replan;
  std::string ioc_single_status = "ok", ioc_replan_status = "ok";
  auto learn = [&](bool cut, const std::string& file, std::string* status) {
    const std::string& given = cut ? options.weights_replan : options.weights_noreplan;
    if (!given.empty()) {
      FeatureWeights weights = load_weights(given);
      save_weights(weights, (out / file).string());
      result.learning.push_back(std::string(cut ? "re-planning" : "single-plan") +
                                " weights read from " + given + " -> " + file);
      say(result.learning.back());
      return cost_from_weights(weights);
    }
    LearnOptions lo;
    lo.demos.cut = cut;
    lo.sampler.samples = options.samples;
    lo.sampler.seed = options.learn_seed;
    lo.sampler.limits_in_sampling_metric = options.sampler_limits_in_sampling_metric;
    lo.regularizer = options.regularizer;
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
      result.warnings.push_back(tag + "weights not usable (" + *status + "); the ioc rows say so");
    }
    return cost_from_weights(weights);
  };
  if (has(MethodKind::ioc)) {
    ioc_single = learn(false, "weights-noreplan.json", &ioc_single_status);
    if (options.replan_rows) ioc_replan = learn(true, "weights-replan.json", &ioc_replan_status);
  }
  const CostSpec aggressive = cost_from_preset(Preset::aggressive);
  const CostSpec conservative = cost_from_preset(Preset::conservative);

  std::unique_ptr<NearestNeighbourPredictor> neighbour;
  if (has(MethodKind::nearest_neighbour)) {
    neighbour = std::make_unique<NearestNeighbourPredictor>(model, training_motions(input.train));
  }

  // GMM-GMR: classes are the goal regions of the final palms.
  std::vector<int> test_labels(input.test.size(), -1);
  std::unique_ptr<GmmGmrPredictor> gmm_active, gmm_joint;
  if (has(MethodKind::gmm_gmr) || has(MethodKind::gmm_gmr_joint)) {
    std::vector<int> labels;
    for (const auto& r : train_active) labels.push_back(goal_class(model, *scene, r));
    for (size_t i = 0; i < input.test.size(); ++i) {
      test_labels[i] = goal_class(model, *scene, input.test[i].active);
    }
    GmmGmrOptions go;
    go.threads = options.threads;
    auto fit = [&](bool joint) {
      const auto t0 = Clock::now();
      auto p = std::make_unique<GmmGmrPredictor>(
          GmmGmrPredictor::fit(train_active, joint ? &train_partner : nullptr, labels, go));
      say(std::string("GMM-GMR (") + (joint ? "joint" : "active") +
          "): " + std::to_string(p->labels().size()) + " classes, " + p->message() + ", " +
          fixed(since(t0), 1) + " s");
      if (!p->usable()) {
        result.warnings.push_back(std::string("GMM-GMR (") + (joint ? "joint" : "active") +
                                  ") not usable, its rows are skipped: " + p->message());
        p.reset();
      }
      return p;
    };
    if (has(MethodKind::gmm_gmr)) gmm_active = fit(false);
    if (has(MethodKind::gmm_gmr_joint)) gmm_joint = fit(true);
  }

  StompOptions so;
  so.max_iterations = options.max_iterations;
  so.seed_timing = options.seed_timing;
  so.end_at_rest = options.end_at_rest;
  so.limits_in_sampling_metric = options.limits_in_sampling_metric;
  if (!options.converge) so.convergence_tolerance = 0.0;
  so.num_threads = 1;  // the rows are the parallel work
  so.seed = options.seed;
  const GoalSetStomp stomp(model, so);

  // Rows in canonical order: method, replan no/yes, motion, run.
  std::vector<Task> tasks;
  int skipped_joint = 0;
  for (int mi = 0; mi < int(methods.size()); ++mi) {
    const MethodSpec& method = methods[size_t(mi)];
    if (method.kind == MethodKind::gmm_gmr && !gmm_active) continue;
    if (method.kind == MethodKind::gmm_gmr_joint && !gmm_joint) continue;
    for (bool replan : {false, true}) {
      if (replan && (!method.stochastic() || !options.replan_rows)) continue;
      for (int m = 0; m < int(input.test.size()); ++m) {
        if (method.kind == MethodKind::gmm_gmr_joint && !input.test[size_t(m)].has_partner) {
          skipped_joint++;
          continue;
        }
        const int runs = method.stochastic() ? options.runs : 1;
        for (int k = 0; k < runs; ++k) {
          Task t{mi, replan, m, k, int(tasks.size()), 0.05};
          if (method.stochastic()) {
            const double plans = replan ? reaches[size_t(m)].duration / 0.1 : 0.0;
            const double ratio = options.replan_iterations > 0
                                     ? double(options.replan_iterations) / options.max_iterations
                                     : 1.0;
            t.cost = 1.0 + plans * ratio;
          }
          tasks.push_back(t);
        }
      }
    }
  }
  if (skipped_joint > 0) {
    result.warnings.push_back(std::to_string(skipped_joint) +
                              " gmm-gmr-joint row(s) skipped: test motion without a partner");
  }
  result.rows.resize(tasks.size());
  std::vector<TaskOutput> outputs(tasks.size());
  for (const auto& t : tasks) {
    fs::create_directories(out / "predictions" /
                           condition_name(methods[size_t(t.method)].name, t.replan));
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
    const MethodSpec& method = methods[size_t(task.method)];
    const RecordedReach& reach = reaches[size_t(task.motion)];
    const TestMotion& test = input.test[size_t(task.motion)];
    const auto t0 = Clock::now();
    Trajectory predicted;
    std::string status;
    TaskOutput& output = outputs[size_t(task.row)];

    if (method.stochastic()) {
      const CostSpec* cost = &aggressive;
      std::string weights_status = "ok";
      if (method.kind == MethodKind::conservative) cost = &conservative;
      if (method.kind == MethodKind::ioc) {
        cost = task.replan ? &*ioc_replan : &*ioc_single;
        weights_status = task.replan ? ioc_replan_status : ioc_single_status;
      }
      ReplanOptions ro;
      ro.replan = task.replan;
      ro.replan_iterations = options.replan_iterations;
      const std::uint64_t seed =
          RandomStream(options.seed, std::uint64_t(task.motion), std::uint64_t(task.run))
              .next_u64();
      const ReplanResult r = predict_reach(stomp, reach, *cost, limits, scene, ro, seed);
      predicted = r.executed;
      status = to_string(r.status);
      if (weights_status != "ok") status += "+weights_" + weights_status;
    } else if (method.kind == MethodKind::min_jerk) {
      const BaselineResult b = predict_min_jerk(model, request_of(reach, scene, limits));
      predicted = b.trajectory;
      status = to_string(b.status);
    } else if (method.kind == MethodKind::nearest_neighbour) {
      const BaselineResult b = neighbour->predict(request_of(reach, scene, limits));
      predicted = b.trajectory;
      status = to_string(b.status);
    } else {
      const GmmGmrPredictor& gmm = method.kind == MethodKind::gmm_gmr ? *gmm_active : *gmm_joint;
      predicted = gmm.predict(test.active, test.has_partner ? &test.partner : nullptr,
                              method.prefix, grid_waypoints(reach.duration), &output.recognised);
      status = "ok";
    }

    ScoreRow& row = result.rows[size_t(task.row)];
    row.method = method.name;
    row.replan = task.replan;
    row.motion = test.name;
    row.run = task.run;
    if (predicted.positions.allFinite() && predicted.num_waypoints() >= 2) {
      row.scores = score_prediction(model, reach.recorded, predicted);
      write_configuration_csv((out / "predictions" / condition_name(method.name, task.replan) /
                               (test.name + "-run" + std::to_string(task.run) + ".csv"))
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
        condition_name(method.name, task.replan) + " " + test.name + " run " +
        std::to_string(task.run) + ": " + status + ", DTW task " + fixed(row.scores.dtw_task, 2) +
        ", joints " + fixed(row.scores.dtw_joints, 2) + " (" + fixed(row.seconds, 2) +
        " s) | elapsed " + clock_text(since(started)) + ", ETA " + clock_text(eta));
  });

  for (const auto& row : result.rows) result.failed_rows += row.status != "ok";

  // GMM-GMR early classification against the goal regions.
  for (const auto& method : methods) {
    if (!method.is_gmm()) continue;
    ClassificationAccuracy a;
    a.method = method.name;
    a.prefix = method.prefix;
    for (const auto& t : tasks) {
      if (methods[size_t(t.method)].name != method.name) continue;
      a.total++;
      a.correct += outputs[size_t(t.row)].recognised == test_labels[size_t(t.motion)];
    }
    if (a.total > 0) result.accuracy.push_back(a);
  }

  // Palm paths of the first test motions.
  KinematicsData fk;
  for (int m = 0; m < std::min(int(input.test.size()), options.plot_motions); ++m) {
    PathPlot plot;
    plot.motion = input.test[size_t(m)].name;
    Matrix points;
    forward_kinematics_batch(model, reaches[size_t(m)].recorded.positions, &points);
    plot.recorded = points.middleRows<3>(3 * int(Point::palm));
    for (const auto& t : tasks) {
      if (t.motion != m || t.run != 0 || outputs[size_t(t.row)].palm.cols() == 0) continue;
      plot.conditions.push_back(condition_name(methods[size_t(t.method)].name, t.replan));
      plot.predicted.push_back(outputs[size_t(t.row)].palm);
    }
    result.paths.push_back(std::move(plot));
  }
  result.seconds = since(started);

  // Files.
  write_file_atomically((out / "scores.csv").string(), scores_csv(result.rows));
  ReportContext context;
  context.protocol = input.protocol;
  std::string method_list;
  for (const auto& m : methods) {
    context.methods.push_back(m.name);
    method_list += (method_list.empty() ? "" : ", ") + m.name;
  }
  context.option_lines = {
      "runs: " + std::to_string(options.runs) +
          " (stochastic methods; deterministic ones run once, row written for run 0)",
      "seed: " + std::to_string(options.seed) +
          " (run k of test motion m: RandomStream(seed, m, k).next_u64())",
      "threads: " + std::to_string(options.threads) + " (results do not depend on it)",
      "IOC samples per demonstration: " + std::to_string(options.samples) + ", sampler seed " +
          std::to_string(options.learn_seed) + ", regulariser " + options.regularizer +
          (options.sampler_limits_in_sampling_metric ? ", sample limits in the sampling metric"
                                                     : ", sample limits in the original's metric"),
      "STOMP iterations: " + std::to_string(options.max_iterations) + ", re-plan iterations: " +
          (options.replan_iterations > 0 ? std::to_string(options.replan_iterations)
                                         : std::string("same")) +
          ", seed timing: " + to_string(options.seed_timing) +
          (options.converge ? ", early stop on convergence" : ", no early stop") +
          (options.end_at_rest ? ", free end at rest" : ", free end (original's)") +
          (options.limits_in_sampling_metric ? ", joint limits in the sampling metric"
                                             : ", joint limits in the original's metric"),
      std::string("re-planning rows: ") + (options.replan_rows ? "yes" : "no"),
      "methods: " + method_list,
  };
  context.data_lines = {
      "training: " + input.train_source + " (" + std::to_string(input.train.size()) + " pairs)",
      "test: " + input.test_source + " (" + std::to_string(input.test.size()) + " motions, " +
          std::to_string(partner_free) + " without partner)",
      "scene: " + (input.scene_path.empty() ? std::string("none") : input.scene_path),
      "joint limits: " + limits.source + " (every method)",
      "rows: " + std::to_string(result.rows.size()) +
          ", not ok: " + std::to_string(result.failed_rows),
      "wall time: " + clock_text(result.seconds) + " (learning and predictions)",
  };
  context.notes = input.notes;
  context.plots = {"plots/dtw_task.svg", "plots/dtw_joints.svg"};
  write_file_atomically((out / "plots" / "dtw_task.svg").string(),
                        dtw_distribution_svg(result.rows, context.methods, 0));
  write_file_atomically((out / "plots" / "dtw_joints.svg").string(),
                        dtw_distribution_svg(result.rows, context.methods, 1));
  for (const auto& plot : result.paths) {
    const std::string file = "plots/paths-" + file_safe(plot.motion) + ".svg";
    write_file_atomically((out / file).string(), palm_paths_svg(plot));
    context.plots.push_back(file);
  }
  write_file_atomically((out / "report.md").string(), report_markdown(context, result));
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

}  // namespace reachcast
