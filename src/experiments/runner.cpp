// run_experiment in three stages: plan the rows (reaches, learned weights, conditions, tasks in
// canonical order), compute them (all, one shard, or read back from the parts of a sharded run),
// and write the outputs (the full result, or a part to merge).
#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <limits>
#include <map>
#include <memory>
#include <mutex>

#include <nlohmann/json.hpp>

#include "detail/text.hpp"
#include "reachcast/baselines/gmm_gmr.hpp"
#include "reachcast/core/atomic_file.hpp"
#include "reachcast/core/error.hpp"
#include "reachcast/core/parallel.hpp"
#include "reachcast/core/random.hpp"
#include "reachcast/experiments/experiment.hpp"
#include "reachcast/experiments/report.hpp"
#include "reachcast/experiments/viewer_page.hpp"
#include "reachcast/io/csv.hpp"
#include "reachcast/io/read_recording.hpp"
#include "reachcast/model/kinematics.hpp"
#include "reachcast/pipeline.hpp"
#include "reachcast/prediction/registry.hpp"

namespace reachcast {
namespace {

namespace fs = std::filesystem;
using Clock = std::chrono::steady_clock;
using detail::clock_text;
using detail::fixed;

double since(Clock::time_point t0) {
  return std::chrono::duration<double>(Clock::now() - t0).count();
}

constexpr const char* kPartFile = "part.json";

/// A test motion made ready for prediction: its request and what it is scored against.
struct TestReach {
  PredictionRequest request;
  Motion recorded;  ///< the active recording in the limits' lift, its stored frames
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
  double cost = 1.0;  // rough relative cost, for the ETA and the shards' balance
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

/// Everything the rows need, made before any of them runs.
struct Plan {
  JointLimits limits;
  std::vector<TestReach> reaches;
  int partner_free = 0;
  std::vector<Condition> conditions;
  std::vector<std::string> methods;  ///< methods with at least one condition, in order
  std::vector<Task> tasks;           ///< canonical order: condition, motion, run
  std::vector<std::string> warnings, learning;
  /// The weights the learned methods use (null if none is compared), for the weights plot.
  std::shared_ptr<const FeatureWeights> weights_single, weights_replan;
};

/// The tasks of shard `s`: every count-th task of the expensive-first order, from index − 1, so
/// every part gets a similar share of the long rows.
std::vector<int> shard_rows(const std::vector<Task>& tasks, ShardSpec s) {
  std::vector<int> order(tasks.size());
  for (size_t i = 0; i < order.size(); ++i) order[i] = int(i);
  std::stable_sort(order.begin(), order.end(),
                   [&](int a, int b) { return tasks[size_t(a)].cost > tasks[size_t(b)].cost; });
  std::vector<int> mine;
  for (size_t i = size_t(s.index - 1); i < order.size(); i += size_t(s.count)) {
    mine.push_back(order[i]);
  }
  return mine;
}

Plan plan_experiment(const ExperimentInput& input,
                     const HumanModel& model,
                     const ExperimentOptions& options,
                     const fs::path& out,
                     const std::function<void(const std::string&)>& say) {
  Plan plan;
  const Scene* scene = input.scene_path.empty() ? nullptr : &input.scene;

  // Every method's joint limits: the training active recordings, never test data.
  std::vector<Recording> train_active;
  for (const auto& p : input.train) train_active.push_back(p.active);
  plan.limits = derive_joint_limits(train_active, model);
  plan.limits.source = "derived from the active recordings of " + input.train_source;

  // The test reaches; recorded_reach widens the limits to contain each recorded start.
  plan.reaches.resize(input.test.size());
  for (size_t m = 0; m < input.test.size(); ++m) {
    const TestMotion& t = input.test[m];
    TestReach& reach = plan.reaches[m];
    RecordedReach recorded =
        recorded_reach(model, t.active, t.has_partner ? &t.partner : nullptr, scene, plan.limits);
    recorded.request.name = t.name;
    reach.request = std::move(recorded.request);
    reach.recorded = std::move(recorded.recorded);
    reach.raw_active = to_motion(t.active);
    reach.has_partner = t.has_partner;
    if (t.has_partner) reach.raw_partner = to_motion(t.partner);
    plan.partner_free += !t.has_partner;
    // A goal out of reach is invalid input: refuse it before hours of work, not after.
    validate_request(model, reach.request);
  }
  prepare_experiment_output(out.string(), options.force);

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
      plan.learning.push_back(std::string(cut ? "re-planning" : "single-plan") +
                              " weights read from " + given + " -> " + file);
      say(plan.learning.back());
      return std::make_shared<const FeatureWeights>(std::move(weights));
    }
    LearnOptions lo = options.learn;
    lo.demos.cut = cut;
    lo.threads = options.threads;
    const std::string tag = cut ? "learn (cut, for re-planning): " : "learn (whole motions): ";
    lo.progress = [&](const std::string& line) { say(tag + line); };
    LearnResult learned = learn_from_loaded_pairs(input.train, scene, plan.limits, model, lo);
    for (const auto& w : learned.warnings) plan.warnings.push_back(tag + w);
    FeatureWeights weights = learned.weights;
    weights.info["command"] = "\"experiment " + input.protocol + "\"";
    save_weights(weights, (out / file).string());
    plan.learning.push_back(tag + learned.brief_report() + " -> " + file);
    say(plan.learning.back());
    *status = to_string(learned.status);
    if (!learned.usable()) {
      plan.warnings.push_back(tag + "weights not usable (" + *status +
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
  plan.weights_single = context.weights_single;
  plan.weights_replan = context.weights_replan;

  // The conditions: every method, with re-planning rows where it re-plans. A method that cannot
  // run here (e.g. no scene for GMM-GMR's classes) is skipped with a warning, before any row.
  for (const auto& name : options.methods) {
    const PredictorEntry& entry = predictors().find(name);
    bool any = false;
    for (bool replan : {false, true}) {
      if (replan && (!entry.can_replan || !options.replan_rows)) continue;
      std::string why;
      std::unique_ptr<Predictor> predictor = entry.make(name, replan, context, &why);
      if (!predictor) {
        plan.warnings.push_back(condition_name(name, replan) + " skipped: " + why);
        continue;
      }
      Condition c;
      c.method = name;
      c.replan = replan;
      c.predictor = std::move(predictor);
      if (entry.learns) c.weights_status = replan ? replan_status : single_status;
      plan.conditions.push_back(std::move(c));
      any = true;
    }
    if (any) plan.methods.push_back(name);
  }
  check_input(!plan.conditions.empty(), input.protocol,
              ": none of the methods can run here, expected at least one (",
              plan.warnings.empty() ? std::string() : plan.warnings.back(), ")");

  // Rows in canonical order: method, replan no/yes, motion, run.
  int skipped_partner = 0;
  for (int ci = 0; ci < int(plan.conditions.size()); ++ci) {
    const Predictor& p = *plan.conditions[size_t(ci)].predictor;
    for (int m = 0; m < int(plan.reaches.size()); ++m) {
      if (p.needs_partner() && !plan.reaches[size_t(m)].has_partner) {
        skipped_partner++;
        continue;
      }
      const int runs = p.stochastic() ? options.runs : 1;
      for (int k = 0; k < runs; ++k) {
        Task t{ci, m, k, int(plan.tasks.size()), 0.05};
        if (p.stochastic()) {
          const double plans = p.replans() ? plan.reaches[size_t(m)].request.duration / 0.1 : 0.0;
          const double ratio =
              options.replan.replan_iterations > 0
                  ? double(options.replan.replan_iterations) / options.stomp.max_iterations
                  : 1.0;
          t.cost = 1.0 + plans * ratio;
        }
        plan.tasks.push_back(t);
      }
    }
  }
  if (skipped_partner > 0) {
    plan.warnings.push_back(std::to_string(skipped_partner) +
                            " row(s) of methods that need the partner skipped: test motion "
                            "without a partner");
  }
  for (const auto& c : plan.conditions) {
    fs::create_directories(out / "predictions" / condition_name(c.method, c.replan));
  }
  return plan;
}

std::string prediction_file(const ScoreRow& row) {
  return (fs::path("predictions") / condition_name(row.method, row.replan) /
          (row.motion + "-run" + std::to_string(row.run) + ".csv"))
      .string();
}

/// The palm path of a run-0 row (palm error of every motion, plots of the first ones).
void keep_palm(const HumanModel& model,
               const Task& task,
               const Trajectory& predicted,
               TaskOutput* output) {
  if (task.run != 0) return;
  Matrix points;
  forward_kinematics_batch(model, predicted.positions, &points);
  output->palm = points.middleRows<3>(3 * int(Point::palm));
}

/// Computes the rows `rows` (indices into plan.tasks) in parallel, expensive rows first.
void run_rows(const Plan& plan,
              const std::vector<int>& rows,
              const HumanModel& model,
              const ExperimentOptions& options,
              const fs::path& out,
              const std::function<void(const std::string&)>& say,
              Clock::time_point started,
              ExperimentResult* result,
              std::vector<TaskOutput>* outputs) {
  std::vector<int> order = rows;
  std::stable_sort(order.begin(), order.end(), [&](int a, int b) {
    return plan.tasks[size_t(a)].cost > plan.tasks[size_t(b)].cost;
  });
  double total_cost = 0.0;
  for (const int r : order) total_cost += plan.tasks[size_t(r)].cost;

  std::mutex progress_mutex;
  double done_cost = 0.0;
  int done = 0;
  const auto rows_started = Clock::now();
  say("predicting " + std::to_string(order.size()) + " rows (" +
      std::to_string(plan.reaches.size()) + " test motions, " +
      std::to_string(plan.methods.size()) + " methods, " + std::to_string(options.runs) +
      " run(s)) on " +
      std::to_string(std::min<size_t>(size_t(resolve_threads(options.threads)), order.size())) +
      " thread(s)");

  parallel_for(int(order.size()), options.threads, [&](int item, int) {
    const Task& task = plan.tasks[size_t(order[size_t(item)])];
    const Condition& condition = plan.conditions[size_t(task.condition)];
    const Predictor& predictor = *condition.predictor;
    const TestReach& reach = plan.reaches[size_t(task.motion)];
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
    TaskOutput& output = (*outputs)[size_t(task.row)];
    output.recognised = prediction.recognised;

    ScoreRow& row = result->rows[size_t(task.row)];
    row.method = condition.method;
    row.replan = condition.replan;
    row.motion = request.name;
    row.run = task.run;
    row.recognised = prediction.recognised;
    const Trajectory& predicted = prediction.trajectory;
    if (predicted.positions.allFinite() && predicted.num_waypoints() >= 2) {
      row.scores = score_prediction(model, reach.recorded, predicted);
      write_configuration_csv((out / prediction_file(row)).string(), predicted);
      keep_palm(model, task, predicted, &output);
    } else {
      const double nan = std::numeric_limits<double>::quiet_NaN();
      row.scores = {nan, nan, nan, nan, nan, nan};
      status = "non_finite_prediction";
    }
    row.status = status;
    row.seconds = since(t0);

    std::lock_guard<std::mutex> lock(progress_mutex);
    done++;
    done_cost += task.cost;
    const double elapsed = since(rows_started);
    const double eta = elapsed * (total_cost - done_cost) / std::max(done_cost, 1e-9);
    say("[" + std::to_string(done) + "/" + std::to_string(order.size()) + "] " +
        condition_name(row.method, row.replan) + " " + row.motion + " run " +
        std::to_string(task.run) + ": " + status + ", DTW task " + fixed(row.scores.dtw_task, 2) +
        ", joints " + fixed(row.scores.dtw_joints, 2) + " (" + fixed(row.seconds, 2) +
        " s) | elapsed " + clock_text(since(started)) + ", ETA " + clock_text(eta));
  });
}

// --- parts of a sharded run ---------------------------------------------------------------------

std::string exact(double x) {
  char buffer[40];
  std::snprintf(buffer, sizeof buffer, "%.17g", x);
  return buffer;
}

/// The option lines a part records (every field, so that a merge rebuilds the same options).
std::vector<std::string> option_assignments(const ExperimentOptions& options) {
  std::vector<std::string> out;
  for (const auto& line : ExperimentOptions::fields().lines(options, options)) {
    if (line.key == "shard" || line.key == "force") continue;
    out.push_back(line.key + "=" + line.value);
  }
  return out;
}

void write_part(const ExperimentInput& input,
                const ExperimentOptions& options,
                const Plan& plan,
                const std::vector<int>& rows,
                const ExperimentResult& result,
                const std::vector<TaskOutput>& outputs,
                const fs::path& out) {
  // Numbers as exact text: NaN scores (a non-finite prediction) survive the round trip.
  nlohmann::ordered_json computed = nlohmann::ordered_json::array();
  std::vector<int> sorted = rows;
  std::sort(sorted.begin(), sorted.end());
  for (const int r : sorted) {
    const ScoreRow& row = result.rows[size_t(r)];
    computed.push_back({{"row", r},
                        {"method", row.method},
                        {"replan", row.replan},
                        {"motion", row.motion},
                        {"run", row.run},
                        {"dtw_task", exact(row.scores.dtw_task)},
                        {"dtw_joints", exact(row.scores.dtw_joints)},
                        {"sal_task", exact(row.scores.sal_task)},
                        {"sal_joints", exact(row.scores.sal_joints)},
                        {"sparc_task", exact(row.scores.sparc_task)},
                        {"sparc_joints", exact(row.scores.sparc_joints)},
                        {"status", row.status},
                        {"seconds", exact(row.seconds)},
                        {"recognised", outputs[size_t(r)].recognised}});
  }
  nlohmann::ordered_json j;
  j["reachcast_part"] = 1;
  j["shard"] = options.shard;
  j["rows"] = plan.tasks.size();
  j["spec"] = {{"protocol", input.spec.protocol},  {"train", input.spec.train},
               {"test", input.spec.test},          {"data", input.spec.data},
               {"scene", input.spec.scene},        {"region", input.spec.region},
               {"threshold", input.spec.threshold}};
  j["options"] = option_assignments(options);
  j["computed"] = computed;
  write_file_atomically((out / kPartFile).string(), j.dump(2) + "\n");
}

struct Part {
  fs::path folder;
  ShardSpec shard;
  nlohmann::json json;
};

Part read_part(const fs::path& folder) {
  const fs::path file = folder / kPartFile;
  check_input(fs::is_regular_file(file), folder.string(),
              ": not a part of a sharded experiment (no part.json), expected the output folder "
              "of `reachcast experiment ... --shard K/N`");
  std::ifstream in(file);
  Part p;
  p.folder = folder;
  try {
    p.json = nlohmann::json::parse(in);
    p.shard = parse_shard(p.json.at("shard").get<std::string>());
  } catch (const nlohmann::json::exception&) {
    throw InputError(file.string() + ": not a part written by reachcast (malformed JSON)");
  }
  return p;
}

/// Fills the rows of `plan` from the parts' rows.csv and copies their prediction files.
void load_rows(const Plan& plan,
               const std::vector<Part>& parts,
               const HumanModel& model,
               const fs::path& out,
               ExperimentResult* result,
               std::vector<TaskOutput>* outputs) {
  std::vector<int> seen(plan.tasks.size(), 0);
  RecordingOptions as_written;  // the waypoints exactly as the part wrote them
  as_written.unwrap = false;
  as_written.repair_euler = false;
  as_written.model = &model;
  for (const Part& part : parts) {
    const std::string where = (part.folder / kPartFile).string();
    try {
      for (const auto& c : part.json.at("computed")) {
        const long r = c.at("row").get<long>();
        check_input(r >= 0 && size_t(r) < plan.tasks.size(), where, ": row ", r,
                    " is not a row of this experiment (", plan.tasks.size(), " rows)");
        check_input(seen[size_t(r)]++ == 0, where, ": row ", r, " is in more than one part");
        const Task& task = plan.tasks[size_t(r)];
        const Condition& cond = plan.conditions[size_t(task.condition)];
        const std::string& motion = plan.reaches[size_t(task.motion)].request.name;
        ScoreRow& row = result->rows[size_t(r)];
        row.method = c.at("method").get<std::string>();
        row.replan = c.at("replan").get<bool>();
        row.motion = c.at("motion").get<std::string>();
        row.run = c.at("run").get<int>();
        check_input(row.method == cond.method && row.replan == cond.replan &&
                        row.motion == motion && row.run == task.run,
                    where, ": row ", r, " is ", condition_name(row.method, row.replan), " ",
                    row.motion, " run ", row.run, ", expected ",
                    condition_name(cond.method, cond.replan), " ", motion, " run ", task.run,
                    " (the parts come from a different experiment)");
        auto number = [&](const char* key) { return std::stod(c.at(key).get<std::string>()); };
        row.scores = {number("dtw_task"),   number("dtw_joints"), number("sal_task"),
                      number("sal_joints"), number("sparc_task"), number("sparc_joints")};
        row.status = c.at("status").get<std::string>();
        row.seconds = number("seconds");
        (*outputs)[size_t(r)].recognised = c.at("recognised").get<int>();
        row.recognised = (*outputs)[size_t(r)].recognised;
        const fs::path prediction = part.folder / prediction_file(row);
        if (fs::exists(prediction)) {
          fs::copy_file(prediction, out / prediction_file(row),
                        fs::copy_options::overwrite_existing);
          Trajectory predicted;
          predicted.positions = read_recording(prediction.string(), as_written).positions;
          keep_palm(model, task, predicted, &(*outputs)[size_t(r)]);
        }
      }
    } catch (const nlohmann::json::exception& e) {
      throw InputError(where + ": malformed part (" + excerpt(e.what()) + ")");
    } catch (const std::invalid_argument&) {
      throw InputError(where + ": malformed number in a part row");
    }
  }
  for (size_t r = 0; r < seen.size(); ++r) {
    check_input(seen[r] == 1, "merge: row ", r, " (",
                condition_name(result->rows[r].method, result->rows[r].replan),
                ") is in no part, expected every shard 1..N of the run");
  }
}

void write_outputs(const ExperimentInput& input,
                   const HumanModel& model,
                   const ExperimentOptions& options,
                   const Plan& plan,
                   const std::vector<TaskOutput>& outputs,
                   const fs::path& out,
                   ExperimentResult* result) {
  for (const auto& row : result->rows) result->failed_rows += row.status != "ok";

  // Goal classification of the methods that classify the reach (recognised goal classes),
  // against the obstacle holding each recorded goal.
  for (int ci = 0; ci < int(plan.conditions.size()); ++ci) {
    ClassificationAccuracy a;
    a.method = plan.conditions[size_t(ci)].method;
    a.prefix = plan.conditions[size_t(ci)].predictor->observed_fraction();
    bool classifies = false;
    for (const auto& t : plan.tasks) {
      if (t.condition != ci) continue;
      const int recognised = outputs[size_t(t.row)].recognised;
      classifies |= recognised >= 0;
      a.total++;
      a.correct +=
          recognised >= 0 && recognised == plan.reaches[size_t(t.motion)].request.goal_obstacle;
    }
    if (classifies && a.total > 0) result->accuracy.push_back(a);
  }

  // Recorded palm paths of every test motion (palm error) and the plots of the first ones.
  std::vector<Matrix> recorded_palms(plan.reaches.size());
  for (size_t m = 0; m < plan.reaches.size(); ++m) {
    Matrix points;
    forward_kinematics_batch(model, plan.reaches[m].recorded.positions, &points);
    recorded_palms[m] = points.middleRows<3>(3 * int(Point::palm));
  }
  for (int m = 0; m < std::min(int(input.test.size()), options.plot_motions); ++m) {
    const TestReach& reach = plan.reaches[size_t(m)];
    PathPlot plot;
    plot.motion = input.test[size_t(m)].name;
    plot.recorded = recorded_palms[size_t(m)];
    plot.recorded_times = reach.recorded.times;
    if (reach.has_partner) {
      forward_kinematics_batch(model, reach.raw_partner.positions, &plot.partner_points);
    }
    for (const auto& t : plan.tasks) {
      const Matrix& palm = outputs[size_t(t.row)].palm;
      if (t.motion != m || t.run != 0 || palm.cols() < 2) continue;
      const Condition& c = plan.conditions[size_t(t.condition)];
      plot.conditions.push_back(condition_name(c.method, c.replan));
      plot.methods.push_back(c.method);
      plot.predicted_dt.push_back(reach.request.duration / double(palm.cols() - 1));
      plot.predicted.push_back(palm);
    }
    result->paths.push_back(std::move(plot));
  }
  for (int ci = 0; ci < int(plan.conditions.size()); ++ci) {
    ErrorCurve curve;
    curve.method = plan.conditions[size_t(ci)].method;
    curve.replan = plan.conditions[size_t(ci)].replan;
    constexpr int kSteps = 50;
    curve.mean.assign(kSteps + 1, 0.0);
    for (int k = 0; k <= kSteps; ++k) curve.tau.push_back(double(k) / kSteps);
    for (const auto& t : plan.tasks) {
      const Matrix& palm = outputs[size_t(t.row)].palm;
      if (t.condition != ci || t.run != 0 || palm.cols() < 2) continue;
      const Vector& times = plan.reaches[size_t(t.motion)].recorded.times;
      const Matrix& rec = recorded_palms[size_t(t.motion)];
      const double duration = times[times.size() - 1];
      Index j = 0;
      for (int k = 0; k <= kSteps; ++k) {
        const double tau = curve.tau[size_t(k)];
        // The prediction on its uniform grid, the recording on its own times.
        const double u = tau * double(palm.cols() - 1);
        const Index i0 = std::min(Index(u), palm.cols() - 2);
        const Vector3 p = palm.col(i0) + (u - double(i0)) * (palm.col(i0 + 1) - palm.col(i0));
        const double at = tau * duration;
        while (j + 2 < times.size() && times[j + 1] < at) ++j;
        const double span = times[j + 1] - times[j];
        const double w = span > 0 ? std::clamp((at - times[j]) / span, 0.0, 1.0) : 0.0;
        const Vector3 r = rec.col(j) + w * (rec.col(j + 1) - rec.col(j));
        curve.mean[size_t(k)] += (p - r).norm();
      }
      curve.motions++;
    }
    for (double& v : curve.mean) v /= std::max(1, curve.motions);
    result->palm_error.push_back(std::move(curve));
  }

  write_file_atomically((out / "scores.csv").string(), scores_csv(result->rows));
  const std::vector<OptionLine> option_lines =
      ExperimentOptions::fields().lines(options, experiment_defaults());
  write_file_atomically((out / "options.json").string(), options_json(option_lines) + "\n");
  ReportContext report;
  report.protocol = input.protocol;
  report.methods = plan.methods;
  report.option_lines.push_back("all options: options.json");
  for (const auto& line : option_lines) {
    if (!line.is_default) report.option_lines.push_back(line.key + ": " + line.value);
  }
  if (report.option_lines.size() == 1) report.option_lines.push_back("every option at its default");
  report.data_lines = {
      "training: " + input.train_source + " (" + std::to_string(input.train.size()) + " pairs)",
      "test: " + input.test_source + " (" + std::to_string(input.test.size()) + " motions, " +
          std::to_string(plan.partner_free) + " without partner)",
      "scene: " + (input.scene_path.empty() ? std::string("none") : input.scene_path),
      "joint limits: " + plan.limits.source + " (every method)",
      "rows: " + std::to_string(result->rows.size()) +
          ", not ok: " + std::to_string(result->failed_rows),
      "wall time: " + clock_text(result->seconds) + " (learning and predictions)",
  };
  report.notes = input.notes;
  // Every figure as SVG and as CSV, with the script that redraws the CSVs.
  auto write_figure = [&](const Figure& figure) {
    if (figure.panels.empty()) return;
    const std::string file = "plots/" + figure.name;
    write_file_atomically((out / (file + ".svg")).string(), figure_svg(figure));
    write_file_atomically((out / (file + ".csv")).string(), figure_csv(figure));
    report.plots.push_back(file + ".svg");
  };
  const auto groups = identical_method_groups(result->rows, report.methods);
  write_figure(distribution_figure(result->rows, report.methods, 0));
  write_figure(distribution_figure(result->rows, report.methods, 1));
  write_figure(ioc_vs_min_jerk_figure(result->rows));
  write_figure(palm_error_figure(result->palm_error, groups));
  // The learned weights; the fixed ones (not learned, e.g. the penetration's) would dwarf them.
  std::vector<std::pair<std::string, std::map<std::string, double>>> weight_sets;
  for (const auto& [name, weights] : {std::pair{"single plan", plan.weights_single},
                                      std::pair{"re-planning", plan.weights_replan}}) {
    if (!weights) continue;
    std::map<std::string, double> learned = weights->weights;
    for (const auto& [fixed, w] : options.learn.ioc.fixed_weights) learned.erase(fixed);
    weight_sets.push_back({name, learned});
  }
  write_figure(weights_figure(weight_sets));
  for (const auto& plot : result->paths) {
    write_figure(palm_paths_figure(plot, groups));
    write_figure(speed_profiles_figure(plot, groups));
    if (!input.scene_path.empty() || plot.partner_points.cols() > 0) {
      write_figure(scene_top_view_figure(input.scene, plot));
    }
  }
  write_file_atomically((out / "plots" / "redraw.py").string(), redraw_script());
  const std::string viewer = write_experiment_viewer_pages(model, input, *result, out.string());
  write_file_atomically((out / "report.md").string(),
                        relative_paths(report_markdown(report, *result) + viewer, out.string()));
}

ExperimentResult run_plan(const ExperimentInput& input,
                          const HumanModel& model,
                          const ExperimentOptions& options,
                          const std::string& out_dir,
                          const std::vector<Part>* parts) {
  options.validate();
  check_experiment_output(out_dir, options.force);
  check_input(!input.train.empty(), input.protocol, ": no training pair in ", input.train_source,
              ", expected at least one");
  check_input(!input.test.empty(), input.protocol, ": no test motion in ", input.test_source,
              ", expected at least one");
  const ShardSpec shard = parse_shard(options.shard);
  check_option(shard.count == 1 || !input.spec.protocol.empty(), "shard: ", options.shard,
               ": only the experiment protocols can be sharded (this input has no protocol spec)");
  const auto started = Clock::now();
  auto say = [&](const std::string& line) {
    if (options.progress) options.progress(line);
  };
  const fs::path out(out_dir);

  const Plan plan = plan_experiment(input, model, options, out, say);
  ExperimentResult result;
  result.protocol = input.protocol;
  result.warnings = input.warnings;
  result.warnings.insert(result.warnings.end(), plan.warnings.begin(), plan.warnings.end());
  result.learning = plan.learning;
  result.rows.resize(plan.tasks.size());
  std::vector<TaskOutput> outputs(plan.tasks.size());

  if (parts) {
    load_rows(plan, *parts, model, out, &result, &outputs);
  } else {
    std::vector<int> rows;
    if (shard.count == 1) {
      for (size_t i = 0; i < plan.tasks.size(); ++i) rows.push_back(int(i));
    } else {
      rows = shard_rows(plan.tasks, shard);
    }
    run_rows(plan, rows, model, options, out, say, started, &result, &outputs);
    if (shard.count > 1) {
      write_part(input, options, plan, rows, result, outputs, out);
      // The result holds the rows this part computed, in the order of the whole run's rows.
      std::sort(rows.begin(), rows.end());
      std::vector<ScoreRow> computed;
      for (const int r : rows) computed.push_back(std::move(result.rows[size_t(r)]));
      result.rows = std::move(computed);
      for (const auto& row : result.rows) result.failed_rows += row.status != "ok";
      result.seconds = since(started);
      say("wrote part " + options.shard + " of the experiment to " + out_dir + " (" +
          std::to_string(rows.size()) + " of " + std::to_string(plan.tasks.size()) +
          " rows); join the parts with `reachcast experiment merge`");
      return result;
    }
  }
  result.seconds = since(started);
  write_outputs(input, model, options, plan, outputs, out, &result);
  say("wrote " + out_dir + " (" + std::to_string(result.rows.size()) + " rows, " +
      clock_text(result.seconds) + ")");
  return result;
}

}  // namespace

ShardSpec parse_shard(const std::string& text) {
  ShardSpec s;
  const auto slash = text.find('/');
  bool ok = slash != std::string::npos;
  try {
    std::size_t used = 0;
    if (ok) s.index = std::stoi(text.substr(0, slash), &used);
    ok = ok && used == slash;
    if (ok) s.count = std::stoi(text.substr(slash + 1), &used);
    ok = ok && used == text.size() - slash - 1;
  } catch (const std::exception&) {
    ok = false;
  }
  check_option(ok && s.count >= 1 && s.count <= 100000 && s.index >= 1 && s.index <= s.count,
               "shard: '", excerpt(text),
               "', expected K/N with 1 <= K <= N (the K-th of N parts, e.g. 2/4)");
  return s;
}

ExperimentResult run_experiment(const ExperimentInput& input,
                                const HumanModel& model,
                                const ExperimentOptions& options,
                                const std::string& out_dir) {
  return run_plan(input, model, options, out_dir, nullptr);
}

ExperimentResult merge_experiment(const std::vector<std::string>& part_dirs,
                                  const HumanModel& model,
                                  const std::string& out_dir,
                                  bool force,
                                  const std::function<void(const std::string&)>& progress) {
  check_input(!part_dirs.empty(), "merge: no part folder, expected the outputs of every shard");
  std::vector<Part> parts;
  for (const auto& d : part_dirs) parts.push_back(read_part(d));
  const Part& first = parts.front();
  std::vector<int> shards(size_t(first.shard.count), 0);
  for (const Part& p : parts) {
    check_input(p.json["spec"] == first.json["spec"] &&
                    p.json["options"] == first.json["options"] &&
                    p.json["rows"] == first.json["rows"] && p.shard.count == first.shard.count,
                p.folder.string(), " and ", first.folder.string(),
                ": parts of different experiments (spec, options or shard count differ)");
    check_input(shards[size_t(p.shard.index - 1)]++ == 0, p.folder.string(), ": shard ",
                p.shard.index, "/", p.shard.count, " is given twice");
  }
  for (size_t k = 0; k < shards.size(); ++k) {
    check_input(shards[k] == 1, "merge: shard ", k + 1, "/", shards.size(),
                " is missing, expected every part of the run");
  }

  ExperimentSpec spec;
  const auto& s = first.json["spec"];
  spec.protocol = s.at("protocol").get<std::string>();
  spec.train = s.at("train").get<std::string>();
  spec.test = s.at("test").get<std::string>();
  spec.data = s.at("data").get<std::string>();
  spec.scene = s.at("scene").get<std::string>();
  spec.region = s.at("region").get<std::string>();
  spec.threshold = s.at("threshold").get<double>();
  ExperimentOptions options;
  for (const auto& assignment : first.json["options"]) {
    set_option(&options, assignment.get<std::string>());
  }
  options.force = force;
  options.progress = progress;
  // The learned weights are the parts' (learned identically by every shard): no learning again.
  for (const auto& [file, field] : {std::pair{"weights-noreplan.json", &options.weights_noreplan},
                                    std::pair{"weights-replan.json", &options.weights_replan}}) {
    const fs::path w = first.folder / file;
    if (fs::exists(w)) *field = w.string();
  }
  const ExperimentInput input = experiment_input(spec, model);
  return run_plan(input, model, options, out_dir, &parts);
}

}  // namespace reachcast
