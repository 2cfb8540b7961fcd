#include "reachcast/experiments/human_robot.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <filesystem>
#include <limits>
#include <mutex>

#include "detail/text.hpp"
#include "reachcast/core/atomic_file.hpp"
#include "reachcast/core/error.hpp"
#include "reachcast/core/parallel.hpp"
#include "reachcast/core/random.hpp"
#include "reachcast/experiments/report.hpp"
#include "reachcast/experiments/svg.hpp"
#include "reachcast/io/csv.hpp"
#include "reachcast/model/joint_limits.hpp"
#include "reachcast/model/kinematics.hpp"
#include "reachcast/pipeline.hpp"
#include "reachcast/scene/clearance.hpp"

namespace reachcast {
namespace {

namespace fs = std::filesystem;
using Clock = std::chrono::steady_clock;
using detail::fixed;

constexpr double kInf = std::numeric_limits<double>::infinity();

double since(Clock::time_point t0) {
  return std::chrono::duration<double>(Clock::now() - t0).count();
}

// One condition of the experiment: a method, with or without the robot, re-planning or not.
struct Condition {
  std::string method;  // the registered method
  bool robot = true;
  bool replan = false;
  std::string row_name() const { return robot ? method : method + "-no-robot"; }
  std::string folder() const { return condition_name(row_name(), replan); }
};

struct Reach {
  PredictionRequest request;
  Motion recorded;
};

}  // namespace

std::shared_ptr<const Partner> RobotSetup::partner() const {
  return std::make_shared<const RobotPartner>(robot, mapping, motion);
}

RobotSetup load_robot_setup(const std::string& urdf_path,
                            const std::string& map_path,
                            const std::string& trajectory_csv,
                            const std::string& scenario_path) {
  check_input(trajectory_csv.empty() || scenario_path.empty(), trajectory_csv, " and ",
              scenario_path, ": give either a robot joint trajectory or a scenario, not both");
  RobotSetup setup;
  const std::string urdf = urdf_path.empty() ? RobotModel::default_urdf_path() : urdf_path;
  setup.robot = std::make_shared<const RobotModel>(RobotModel::load(urdf, &setup.warnings));
  const std::string map = map_path.empty() ? RobotModel::default_map_path() : map_path;
  setup.mapping = PartnerMapping::load(map, *setup.robot);
  if (!trajectory_csv.empty()) {
    const CsvTable table = read_csv(trajectory_csv);
    setup.motion = robot_trajectory_from_table(*setup.robot, table.header, table.values,
                                               table.lines, trajectory_csv);
    setup.description = urdf + " with " + map + ", joint trajectory " + trajectory_csv;
  } else {
    const std::string scenario =
        scenario_path.empty() ? RobotModel::default_scenario_path() : scenario_path;
    setup.motion = generate_robot_motion(*setup.robot, RobotScenario::load(scenario, *setup.robot));
    setup.description = urdf + " with " + map + ", scenario " + scenario;
  }
  return setup;
}

double arm_partner_clearance(const HumanModel& model,
                             const Configuration& q,
                             const PartnerState& state) {
  static thread_local ClearanceWorkspace workspace;
  const ArmSphereLayout layout = arm_sphere_layout(model);
  KinematicsData fk;
  forward_kinematics(model, q, &fk);
  ColliderSet colliders;
  colliders.add(state);
  return arm_clearance(model, layout, fk.points[0].data(), colliders, -1, kInf, &workspace);
}

Vector clearance_over_time(const HumanModel& model,
                           const Trajectory& trajectory,
                           const Partner& partner) {
  Vector clearance(trajectory.num_waypoints());
  for (Index i = 0; i < trajectory.num_waypoints(); ++i) {
    clearance[i] = arm_partner_clearance(model, trajectory.positions.col(i),
                                         partner.state_at(double(i) * trajectory.dt));
  }
  return clearance;
}

double partner_distance_to_segment(const Partner& partner,
                                   const Vector3& a,
                                   const Vector3& b,
                                   double duration) {
  const int samples = std::max(2, int(std::ceil((b - a).norm() / 0.01)) + 1);
  double smallest = kInf;
  for (double t = 0.0; t <= duration + 1e-9; t += 0.01) {
    const PartnerState state = partner.state_at(t);
    for (int k = 0; k < samples; ++k) {
      const Vector3 p = a + (double(k) / (samples - 1)) * (b - a);
      for (const Obstacle& shape : state.shapes) {
        smallest = std::min(smallest, shape.signed_distance(p));
      }
      for (const Capsule& capsule : state.capsules) {
        smallest = std::min(smallest, signed_distance(capsule, p));
      }
    }
  }
  return smallest;
}

namespace {

std::string scores_csv(const std::vector<HumanRobotRow>& rows) {
  std::string out = std::string(kHumanRobotScoresHeader) + "\n";
  for (const auto& r : rows) {
    out += r.method + "," + (r.replan ? "yes" : "no") + "," + r.motion + "," +
           std::to_string(r.run) + "," + fixed(r.scores.dtw_task, 10) + "," +
           fixed(r.scores.dtw_joints, 10) + "," + fixed(r.min_clearance, 10) + "," + r.status +
           "\n";
  }
  return out;
}

// Clearance over time of run 0 of every condition, one panel line per condition and motion.
std::string clearance_svg(const std::vector<std::string>& conditions,
                          const std::vector<std::vector<Vector>>& series,
                          const std::vector<double>& dt) {
  double t1 = 0.1, c0 = 0.0, c1 = 0.1;
  for (std::size_t m = 0; m < series.size(); ++m) {
    for (const Vector& c : series[m]) {
      if (c.size() == 0) continue;
      t1 = std::max(t1, double(c.size() - 1) * dt[m]);
      c0 = std::min(c0, c.minCoeff());
      c1 = std::max(c1, std::min(c.maxCoeff(), 1.0));
    }
  }
  const double width = 720, height = 420, left = 70, top = 40, pw = 600, ph = 300;
  SvgDocument doc(width, height + 20 * double(conditions.size()));
  doc.text(width / 2, 22, "clearance between the predicted arm and the robot (run 0, every motion)",
           14, "middle");
  const SvgAxes axes(left, top, pw, ph, 0.0, t1, c0, c1);
  axes.draw(&doc, "time since the reach's start (s)", "clearance (m)");
  doc.line(axes.px(0.0), axes.py(0.0), axes.px(t1), axes.py(0.0), "#888", 1.0, "4 3");
  for (std::size_t c = 0; c < conditions.size(); ++c) {
    for (std::size_t m = 0; m < series.size(); ++m) {
      const Vector& v = series[m][c];
      std::vector<double> x, y;
      for (Index i = 0; i < v.size(); ++i) {
        x.push_back(axes.px(double(i) * dt[m]));
        y.push_back(axes.py(std::min(v[i], c1)));
      }
      doc.polyline(x, y, palette_colour(int(c)), 1.2, 0.6);
    }
    const double ly = top + ph + 50 + 20 * double(c);
    doc.line(left, ly - 4, left + 30, ly - 4, palette_colour(int(c)), 3.0);
    doc.text(left + 40, ly, conditions[c], 12);
  }
  return doc.str();
}

Matrix palm_path(const HumanModel& model, const Matrix& positions) {
  Matrix points;
  forward_kinematics_batch(model, positions, &points);
  return points.middleRows<3>(3 * int(Point::palm));
}

// The robot end effector (the scenario's, else the mapped wrist) over the reach.
Matrix robot_path(const RobotSetup& setup, double duration) {
  const LinkPoint& wrist = setup.mapping.points[1];
  std::vector<Isometry3> poses;
  const int n = std::max(2, int(std::ceil(duration / 0.01)) + 1);
  Matrix path(3, n);
  for (int i = 0; i < n; ++i) {
    setup.robot->link_poses(setup.motion.at(duration * i / (n - 1)), setup.motion.base, &poses);
    path.col(i) = poses[std::size_t(wrist.link)] * wrist.offset;
  }
  return path;
}

}  // namespace

HumanRobotResult run_human_robot(const std::string& train_dir,
                                 const std::string& test_dir,
                                 const std::string& scene_path,
                                 const RobotSetup& setup,
                                 const HumanModel& model,
                                 const ExperimentOptions& options,
                                 const std::string& out_dir) {
  options.validate();
  check_option(options.shard == "1/1", "shard: ", options.shard,
               ", the human-robot experiment runs whole (expected 1/1)");
  const auto started = Clock::now();
  auto say = [&](const std::string& line) {
    if (options.progress) options.progress(line);
  };
  const fs::path out(out_dir);
  HumanRobotResult result;
  result.warnings = setup.warnings;

  Scene scene;
  if (!scene_path.empty()) scene = Scene::load(scene_path);
  const Scene* scene_ptr = scene_path.empty() ? nullptr : &scene;
  const std::vector<LoadedPair> train = load_training_pairs(train_dir, model);
  check_input(!train.empty(), train_dir, ": no training pair");
  const std::vector<TestMotion> test = load_test_motions(test_dir, model, &result.warnings);
  std::vector<Recording> train_active;
  for (const auto& p : train) train_active.push_back(p.active);
  JointLimits limits = derive_joint_limits(train_active, model);
  limits.source = "derived from the active recordings of " + train_dir;

  const std::shared_ptr<const Partner> robot = setup.partner();
  std::vector<Reach> reaches;
  for (const TestMotion& t : test) {
    RecordedReach r = recorded_reach(model, t.active, nullptr, scene_ptr, limits);
    r.request.name = t.name;
    validate_request(model, r.request);
    reaches.push_back({std::move(r.request), std::move(r.recorded)});
  }
  prepare_experiment_output(out_dir, options.force);

  // Occlusion by the robot: its primitives' distance to the palm's straight start → goal line.
  int occluded = 0;
  for (const Reach& r : reaches) {
    const Vector3 start = palm_point(model, r.request.start);
    const double d = partner_distance_to_segment(*robot, start, r.request.goal, r.request.duration);
    result.motions.push_back(r.request.name);
    result.occlusion_distance.push_back(d);
    occluded += d <= kOcclusionDistance;
  }
  result.occlusion_fraction = reaches.empty() ? 0.0 : double(occluded) / double(reaches.size());
  say("the robot comes within " + fixed(kOcclusionDistance, 2) +
      " m of the palm's straight start-goal line on " + std::to_string(occluded) + " of " +
      std::to_string(reaches.size()) + " test motions");

  // Methods: ioc unless the options name others.
  std::vector<std::string> methods = options.methods;
  if (methods == default_methods()) methods = {"ioc"};
  bool learned = false;
  for (const auto& m : methods) learned |= predictors().find(m).learns;
  std::shared_ptr<const FeatureWeights> single, replan;
  auto weights = [&](bool cut, const std::string& file) {
    const std::string& given = cut ? options.weights_replan : options.weights_noreplan;
    FeatureWeights w;
    if (!given.empty()) {
      w = load_weights(given);
      result.learning.push_back(std::string(cut ? "re-planning" : "single-plan") +
                                " weights read from " + given);
    } else {
      LearnOptions lo = options.learn;
      lo.demos.cut = cut;
      lo.threads = options.threads;
      const std::string tag = cut ? "learn (cut, for re-planning): " : "learn (whole motions): ";
      lo.progress = [&](const std::string& line) { say(tag + line); };
      LearnResult learned_weights = learn_from_loaded_pairs(train, scene_ptr, limits, model, lo);
      for (const auto& warning : learned_weights.warnings) result.warnings.push_back(tag + warning);
      result.learning.push_back(tag + learned_weights.brief_report());
      w = learned_weights.weights;
    }
    w.info["command"] = "\"experiment human-robot\"";
    save_weights(w, (out / file).string());
    say(result.learning.back());
    return std::make_shared<const FeatureWeights>(std::move(w));
  };
  if (learned) {
    single = weights(false, "weights-noreplan.json");
    if (options.replan_rows) replan = weights(true, "weights-replan.json");
  }

  std::vector<Condition> conditions;
  for (const auto& m : methods) {
    conditions.push_back({m, true, false});
    if (options.replan_rows && predictors().find(m).can_replan)
      conditions.push_back({m, true, true});
    conditions.push_back({m, false, false});
  }
  for (const auto& c : conditions) fs::create_directories(out / "predictions" / c.folder());

  struct Task {
    int condition, motion, run;
  };
  std::vector<Task> tasks;
  for (int c = 0; c < int(conditions.size()); ++c) {
    for (int m = 0; m < int(reaches.size()); ++m) {
      for (int k = 0; k < options.runs; ++k) tasks.push_back({c, m, k});
    }
  }
  result.rows.resize(tasks.size());
  // Run 0 of every condition: clearance series and palm paths for the plots.
  std::vector<std::vector<Vector>> clearance(reaches.size(),
                                             std::vector<Vector>(conditions.size()));
  std::vector<std::vector<Matrix>> palms(reaches.size(), std::vector<Matrix>(conditions.size()));
  std::mutex mutex;
  int done = 0;
  say("predicting " + std::to_string(tasks.size()) + " rows (" + std::to_string(reaches.size()) +
      " test motions, " + std::to_string(conditions.size()) + " conditions, " +
      std::to_string(options.runs) + " run(s))");
  parallel_for(int(tasks.size()), options.threads, [&](int item, int) {
    const Task& task = tasks[std::size_t(item)];
    const Condition& condition = conditions[std::size_t(task.condition)];
    const Reach& reach = reaches[std::size_t(task.motion)];
    PredictionRequest request = reach.request;
    if (condition.robot) request.partner = robot;
    PredictOptions po;
    po.method = condition.method;
    po.replan = condition.replan;
    po.seed =
        RandomStream(options.seed, std::uint64_t(task.motion), std::uint64_t(task.run)).next_u64();
    po.stomp = options.stomp;
    po.replan_options = options.replan;
    PredictInputs inputs;
    inputs.weights = single;
    inputs.replan_weights = replan;
    inputs.training = &train;
    const Prediction prediction = predict(model, request, po, inputs);
    HumanRobotRow& row = result.rows[std::size_t(item)];
    row.method = condition.row_name();
    row.replan = condition.replan;
    row.motion = reach.request.name;
    row.run = task.run;
    row.status = prediction.status;
    const Trajectory& predicted = prediction.trajectory;
    Vector series;
    if (predicted.positions.allFinite() && predicted.num_waypoints() >= 2) {
      row.scores = score_prediction(model, reach.recorded, predicted);
      series = clearance_over_time(model, predicted, *robot);
      row.min_clearance = series.minCoeff();
      write_configuration_csv((out / "predictions" / condition.folder() /
                               (file_safe(row.motion) + "-run" + std::to_string(row.run) + ".csv"))
                                  .string(),
                              predicted);
    } else {
      const double nan = std::numeric_limits<double>::quiet_NaN();
      row.scores = {nan, nan, nan, nan, nan, nan};
      row.min_clearance = nan;
      row.status = "non_finite_prediction";
    }
    std::lock_guard<std::mutex> lock(mutex);
    if (task.run == 0 && series.size() > 0) {
      clearance[std::size_t(task.motion)][std::size_t(task.condition)] = series;
      palms[std::size_t(task.motion)][std::size_t(task.condition)] =
          palm_path(model, predicted.positions);
    }
    ++done;
    say("[" + std::to_string(done) + "/" + std::to_string(tasks.size()) + "] " +
        condition.folder() + " " + row.motion + " run " + std::to_string(row.run) + ": " +
        row.status + ", DTW task " + fixed(row.scores.dtw_task, 2) + ", min clearance " +
        fixed(row.min_clearance * 100, 1) + " cm");
  });
  for (const auto& r : result.rows) result.failed_rows += r.status != "ok";

  // Outputs: scores, plots, report.
  write_file_atomically((out / "scores.csv").string(), scores_csv(result.rows));
  fs::create_directories(out / "plots");
  std::vector<std::string> names;
  for (const auto& c : conditions) names.push_back(c.folder());
  std::vector<double> dt;
  for (const Reach& r : reaches) dt.push_back(r.request.dt());
  write_file_atomically((out / "plots" / "clearance.svg").string(),
                        clearance_svg(names, clearance, dt));
  std::vector<std::string> plots = {"plots/clearance.svg"};
  for (int m = 0; m < std::min(int(reaches.size()), options.plot_motions); ++m) {
    PathPlot plot;
    plot.motion = reaches[std::size_t(m)].request.name;
    plot.recorded = palm_path(model, reaches[std::size_t(m)].recorded.positions);
    for (std::size_t c = 0; c < conditions.size(); ++c) {
      if (palms[std::size_t(m)][c].cols() == 0) continue;
      plot.conditions.push_back(names[c]);
      plot.predicted.push_back(palms[std::size_t(m)][c]);
    }
    plot.conditions.push_back("robot wrist");
    plot.predicted.push_back(robot_path(setup, reaches[std::size_t(m)].request.duration));
    const std::string file = "plots/palm-paths-" + file_safe(plot.motion) + ".svg";
    write_file_atomically((out / file).string(), palm_paths_svg(plot));
    plots.push_back(file);
  }

  std::string md = "# Human–robot workspace sharing\n\n";
  md += "Robot: " + setup.description + ".\n\n";
  md += "Training: " + train_dir + " (" + std::to_string(train.size()) +
        " pairs); test: " + test_dir + " (" + std::to_string(reaches.size()) +
        " motions, the robot as the partner " +
        "instead of the recorded human); scene: " + (scene_path.empty() ? "none" : scene_path) +
        "; " + std::to_string(options.runs) + " run(s), seed " + std::to_string(options.seed) +
        ".\n\n";
  for (const auto& l : result.learning) md += "- " + l + "\n";
  md += "\n## Occlusion\n\nThe robot comes within " + fixed(kOcclusionDistance, 2) +
        " m of the palm's straight start → goal line during the reach on " +
        std::to_string(occluded) + " of " + std::to_string(reaches.size()) + " test motions (" +
        fixed(100.0 * result.occlusion_fraction, 0) +
        " %).\n\n| motion | distance (m) |\n|---|---|\n";
  for (std::size_t m = 0; m < result.motions.size(); ++m) {
    md += "| " + result.motions[m] + " | " + fixed(result.occlusion_distance[m], 3) + " |\n";
  }
  md +=
      "\n## Scores\n\nDTW against the recorded motion; clearance between the predicted arm "
      "(its spheres) and the robot's primitives over the motion.\n\n"
      "| condition | rows | ok | DTW task μ | DTW joints μ | min clearance (m), min over rows | "
      "rows with clearance ≤ 0 |\n|---|---|---|---|---|---|---|\n";
  for (const auto& c : conditions) {
    int count = 0, ok = 0, touching = 0;
    double task = 0, joints = 0, smallest = kInf;
    for (const auto& r : result.rows) {
      if (r.method != c.row_name() || r.replan != c.replan) continue;
      ++count;
      ok += r.status == "ok";
      task += r.scores.dtw_task;
      joints += r.scores.dtw_joints;
      smallest = std::min(smallest, r.min_clearance);
      touching += !(r.min_clearance > 0.0);
    }
    md += "| " + c.folder() + " | " + std::to_string(count) + " | " + std::to_string(ok) + " | " +
          fixed(task / std::max(count, 1), 2) + " | " + fixed(joints / std::max(count, 1), 2) +
          " | " + fixed(smallest, 3) + " | " + std::to_string(touching) + " |\n";
  }
  md +=
      "\n`-no-robot` rows predict without any partner; their clearance is measured against "
      "the robot all the same.\n\n## Plots\n\n";
  for (const auto& p : plots) md += "![" + p + "](" + p + ")\n\n";
  if (!result.warnings.empty()) {
    md += "## Warnings\n\n";
    for (const auto& w : result.warnings) md += "- " + w + "\n";
  }
  write_file_atomically((out / "report.md").string(), relative_paths(md, out.string()));
  result.seconds = since(started);
  return result;
}

}  // namespace reachcast
