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

#include "detail/text.hpp"
#include "reachcast/baselines/gmm_gmr.hpp"
#include "reachcast/core/atomic_file.hpp"
#include "reachcast/core/error.hpp"
#include "reachcast/core/parallel.hpp"
#include "reachcast/core/random.hpp"
#include "reachcast/experiments/report.hpp"
#include "reachcast/experiments/selection.hpp"
#include "reachcast/experiments/viewer_page.hpp"
#include "reachcast/io/read_recording.hpp"
#include "reachcast/learning/learn.hpp"
#include "reachcast/model/kinematics.hpp"
#include "reachcast/pipeline.hpp"
#include "reachcast/prediction/online.hpp"
#include "reachcast/prediction/registry.hpp"
#include "reachcast/prediction/stream_format.hpp"

namespace reachcast {
namespace {

namespace fs = std::filesystem;
using detail::fixed;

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

}  // namespace

void check_experiment_output(const std::string& out_dir, bool force) {
  check_input(!out_dir.empty(), "-o: empty output folder, expected a folder name");
  check_output_folder(out_dir);
  const fs::path out(out_dir);
  std::error_code ec;
  if (!fs::exists(out, ec)) return;
  check_input(force, out_dir,
              ": exists, expected a new output folder (or --force to overwrite it)");
  // --force replaces files by files and folders by folders, never one by the other.
  for (const char* folder : {"predictions", "plots", "viewer"}) {
    check_output_folder((out / folder).string());
  }
  for (const char* file : {"scores.csv", "report.md", "options.json", "part.json",
                           "weights-noreplan.json", "weights-replan.json"}) {
    check_output_file((out / file).string());
  }
}

void prepare_experiment_output(const std::string& out_dir, bool force) {
  check_experiment_output(out_dir, force);
  const fs::path out(out_dir);
  if (fs::exists(out)) {
    // Stale outputs of another method list or shard would be mistaken for results of this run.
    fs::remove_all(out / "predictions");
    fs::remove_all(out / "plots");
    fs::remove_all(out / "viewer");
    fs::remove(out / "part.json");
  }
  std::error_code ec;
  fs::create_directories(out, ec);
  check_input(!ec, out_dir, ": cannot create the folder (", ec.message(), ")");
}

std::vector<LoadedPair> load_training_pairs(const std::string& dir, const HumanModel& model) {
  const fs::path root(dir);
  std::error_code ec;
  const auto pairs =
      fs::exists(root / "human_two", ec)
          ? pair_folders((root / "human_one").string(), (root / "human_two").string())
          : single_recordings((root / "human_one").string());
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
    TestMotion m;
    m.name = a.stem().string();
    // Without a partner folder, any name: single-person recordings.
    const auto it = partners.empty() ? partners.end() : partners.find(frame_prefix(a));
    if (it != partners.end()) {
      RecordingPair pair{m.name, a.string(), it->second.string()};
      LoadedPair loaded = load_pair(pair, reading);
      m.active = std::move(loaded.active);
      m.partner = std::move(loaded.partner);
      m.has_partner = true;
    } else {
      m.active = read_recording(a.string(), reading);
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
  o.replan = ReplanOptions::original_2016();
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
        .field("shard", &S::shard,
               "compute only part K of N of the rows (K/N) and write a part to merge")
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
        .flag("shard", {"--shard"})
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
  parse_shard(shard);
  for (const auto* file : {&weights_noreplan, &weights_replan}) {
    check_option(file->empty() || fs::is_regular_file(*file), "weights file '", excerpt(*file),
                 "' is not a readable file, expected a weights JSON");
  }
  stomp.validate();
  replan.validate();
  learn.validate();
}

namespace {

ExperimentInput generalization_input(const ExperimentSpec& spec, const HumanModel& model) {
  ExperimentInput input;
  input.protocol = "generalization";
  input.train = load_training_pairs(spec.train, model);
  input.test = load_test_motions(spec.test, model, &input.warnings);
  input.train_source = spec.train;
  input.test_source = spec.test;
  input.scene_path = spec.scene;
  if (!spec.scene.empty()) input.scene = Scene::load(spec.scene);
  input.notes.push_back("Every motion of the test folder is predicted.");
  return input;
}

ExperimentInput leave_one_out_input(const ExperimentSpec& spec, const HumanModel& model) {
  check_input(!spec.scene.empty(),
              "leave-one-out: no --scene, expected the scene whose boxes define the goal regions");
  ExperimentInput input;
  input.protocol = "leave-one-out";
  input.scene_path = spec.scene;
  input.scene = Scene::load(spec.scene);
  std::vector<LoadedPair> all = load_training_pairs(spec.data, model);
  std::vector<int> regions;
  std::vector<std::string> names;
  for (const auto& o : input.scene.obstacles()) names.push_back(o.name);
  for (const auto& p : all) regions.push_back(goal_class(model, input.scene, p.active));
  const RegionChoice choice = choose_held_out_region(regions, names, spec.region);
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
  input.train_source = spec.data + " without region " + choice.name;
  input.test_source = spec.data + " region " + choice.name;
  input.notes.push_back(
      "Goal region of a motion: the scene obstacle nearest to its final palm position. Held out: " +
      choice.name + " (" + std::to_string(choice.count) + " motions; " +
      (spec.region.empty() ? "the region with the fewest motions among those with at least 2"
                           : "requested with --region") +
      "); the other " + std::to_string(input.train.size()) + " motions are the training set.");
  return input;
}

ExperimentInput interference_input(const ExperimentSpec& spec, const HumanModel& model) {
  const double threshold = spec.threshold;
  check_input(std::isfinite(threshold) && threshold > 0, "--threshold: ", threshold,
              ", expected a positive distance in metres");
  ExperimentInput input;
  input.protocol = "interference";
  input.train = load_training_pairs(spec.train, model);
  std::vector<TestMotion> all = load_test_motions(spec.test, model, &input.warnings);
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
  check_input(!selected.empty(), "interference: no test motion of ", spec.test,
              " has the partner within ", threshold,
              " m of the active hand, expected at least one (raise --threshold)");
  for (int i : selected) input.test.push_back(std::move(all[size_t(i)]));
  input.train_source = spec.train;
  input.test_source = spec.test + " (" + std::to_string(selected.size()) + " of " +
                      std::to_string(all.size()) + " selected)";
  input.scene_path = spec.scene;
  if (!spec.scene.empty()) input.scene = Scene::load(spec.scene);
  input.notes.push_back(
      "Selection: test motions in which some partner body point (pelvis, shoulder, elbow, wrist, "
      "palm) comes within " +
      fixed(threshold, 3) +
      " m of the active wrist or palm at the same frame (forward kinematics of the recordings; "
      "motions without a partner are never selected): " +
      list + ".");
  return input;
}

}  // namespace

ExperimentInput experiment_input(const ExperimentSpec& spec, const HumanModel& model) {
  ExperimentInput input;
  if (spec.protocol == "generalization") {
    input = generalization_input(spec, model);
  } else if (spec.protocol == "leave-one-out") {
    input = leave_one_out_input(spec, model);
  } else {
    check_input(spec.protocol == "interference", "experiment: protocol '", excerpt(spec.protocol),
                "' is not known, expected generalization, leave-one-out or interference");
    input = interference_input(spec, model);
  }
  input.spec = spec;
  return input;
}

ExperimentResult run_protocol(const ExperimentSpec& spec,
                              const HumanModel& model,
                              const ExperimentOptions& options,
                              const std::string& out_dir) {
  options.validate();
  check_experiment_output(out_dir, options.force);
  return run_experiment(experiment_input(spec, model), model, options, out_dir);
}

ExperimentResult run_generalization(const std::string& train_dir,
                                    const std::string& test_dir,
                                    const std::string& scene_path,
                                    const HumanModel& model,
                                    const ExperimentOptions& options,
                                    const std::string& out_dir) {
  ExperimentSpec spec;
  spec.protocol = "generalization";
  spec.train = train_dir;
  spec.test = test_dir;
  spec.scene = scene_path;
  return run_protocol(spec, model, options, out_dir);
}

ExperimentResult run_leave_one_out(const std::string& data_dir,
                                   const std::string& scene_path,
                                   const std::string& region,
                                   const HumanModel& model,
                                   const ExperimentOptions& options,
                                   const std::string& out_dir) {
  ExperimentSpec spec;
  spec.protocol = "leave-one-out";
  spec.data = data_dir;
  spec.scene = scene_path;
  spec.region = region;
  return run_protocol(spec, model, options, out_dir);
}

ExperimentResult run_interference(const std::string& train_dir,
                                  const std::string& test_dir,
                                  const std::string& scene_path,
                                  double threshold,
                                  const HumanModel& model,
                                  const ExperimentOptions& options,
                                  const std::string& out_dir) {
  ExperimentSpec spec;
  spec.protocol = "interference";
  spec.train = train_dir;
  spec.test = test_dir;
  spec.scene = scene_path;
  spec.threshold = threshold;
  return run_protocol(spec, model, options, out_dir);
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
  o.force = true;
  o.progress = options.progress;
  if (announce) {
    announce("reachcast demo: " + std::to_string(input.train.size()) + " training and " +
             std::to_string(input.test.size()) + " test reaches from " + root.string() +
             "; learning, predicting with ioc and the baselines, scoring (progress on stderr)");
  }
  ExperimentResult result = run_experiment(input, model, o, out_dir);

  // Online prediction of each test reach, frame by frame as `reachcast stream` would see it, with
  // the re-planning weights (learned from demonstrations cut every 0.1 s, as the remainders are
  // planned) and an online model fitted on the training reaches: the stream's lines in
  // OUT/online/<motion>.jsonl, also shown in the viewer.
  const FeatureWeights weights = load_weights((fs::path(out_dir) / "weights-replan.json").string());
  const JointLimits limits =
      resolve_limits("", &weights);  // the limits the weights were learned in
  OnlineOptions online_options;
  online_options.seed = options.seed;
  online_options.threads = options.threads;
  const OnlineModel online =
      fit_online_model(model, input.train, &input.scene, weights, limits, online_options);
  fs::remove_all(fs::path(out_dir) / "online");
  std::vector<std::vector<ViewerUpdate>> online_updates;
  std::vector<double> latencies;
  int right_at_half = 0;
  OnlineOptions stream_options = online_options;
  stream_options.threads = 1;  // the latency of one core, as the budget's
  for (const auto& test : input.test) {
    OnlinePredictor predictor(model, weights, &input.scene, online,
                              limits_including(limits, test.active.positions.col(0), 0.01),
                              stream_options);
    const int truth = nearest_goal(online.goals, final_palm(model, test.active));
    const double half = 0.5 * (test.active.time.back() + test.active.time.front());
    std::string lines;
    int at_half = -1;
    online_updates.emplace_back();
    for (const OnlineUpdate& u : replay_recording(&predictor, test.active, &test.partner)) {
      lines += update_json(u) + "\n";
      latencies.push_back(u.latency_seconds * 1e3);
      if (u.time <= half) at_half = u.most_likely;
      online_updates.back().push_back(viewer_update(u));
    }
    right_at_half += at_half == truth;
    write_file_atomically(
        (fs::path(out_dir) / "online" / (file_safe(test.name) + ".jsonl")).string(), lines);
  }
  if (announce && !latencies.empty()) {
    std::sort(latencies.begin(), latencies.end());
    char line[320];
    std::snprintf(
        line, sizeof line,
        "online: %zu updates of the %zu test reaches, frame by frame, in %s/online/ "
        "(one JSON line per 0.1 s, as reachcast stream); at half of each reach the most "
        "likely goal is the reached one for %d of them; update median %.0f ms on one core",
        latencies.size(), input.test.size(), out_dir.c_str(), right_at_half,
        latencies[latencies.size() / 2]);
    announce(line);
  }

  if (viewer_available()) {
    const std::string page = (fs::path(out_dir) / "viewer.html").string();
    auto episodes = experiment_episodes(model, input, result, out_dir,
                                        {"ioc-noreplan", "ioc-replan", "min-jerk-noreplan"});
    for (size_t m = 0; m < episodes.size(); ++m) episodes[m].online = online_updates[m];
    write_file_atomically(page, viewer_page("reachcast demo", input.scene, episodes));
    result.viewer = page;
  }
  return result;
}

}  // namespace reachcast
