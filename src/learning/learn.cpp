#include "reachcast/learning/learn.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <set>

#include <nlohmann/json.hpp>

#include "reachcast/core/error.hpp"
#include "reachcast/core/parallel.hpp"

namespace reachcast {
namespace {

using Clock = std::chrono::steady_clock;

double since(Clock::time_point t0) {
  return std::chrono::duration<double>(Clock::now() - t0).count();
}

std::string parent_folder(const std::string& path) {
  return std::filesystem::path(path).parent_path().string();
}

/// Folders of the files, in first-seen order.
nlohmann::json folders(const std::vector<std::string>& paths) {
  nlohmann::json out = nlohmann::json::array();
  std::set<std::string> seen;
  for (const auto& p : paths) {
    const std::string f = parent_folder(p);
    if (seen.insert(f).second) out.push_back(f);
  }
  return out.size() == 1 ? out[0] : out;
}

std::string timings_json(const LearnTimings& seconds) {
  nlohmann::ordered_json t;
  t["load"] = seconds.load;
  t["sampling"] = seconds.sampling;
  t["cross_validation"] = seconds.cross_validation;
  t["learning"] = seconds.learning;
  t["total"] = seconds.total;
  return t.dump();
}

std::string short_number(double x) {
  char buffer[32];
  std::snprintf(buffer, sizeof buffer, "%g", x);
  return buffer;
}

}  // namespace

double parse_regularizer(const std::string& text) {
  if (text == "auto") return -1.0;
  std::size_t used = 0;
  double value = 0.0;
  try {
    value = std::stod(text, &used);
  } catch (const std::exception&) {
    used = 0;
  }
  check_option(used == text.size() && used > 0 && std::isfinite(value) && value >= 0,
               "regularizer: '", excerpt(text), "' (expected 'auto' or a number >= 0, e.g. 0.01)");
  return value;
}

LearnOptions LearnOptions::original_2016() {
  LearnOptions o;
  o.sampler = SamplerOptions::original_2016();
  return o;
}

const OptionTable<LearnOptions>& LearnOptions::fields() {
  static const OptionTable<LearnOptions> table = [] {
    using S = LearnOptions;
    OptionTable<S> t;
    t.nested("demos", &S::demos)
        .nested("sampler", &S::sampler, {"threads"})
        .nested("ioc", &S::ioc, {"regularizer"})
        .field("regularizer", &S::regularizer,
               "L1 regulariser: 'auto' (cross-validation) or a number >= 0")
        .nested("cross_validation", &S::cross_validation, {"ioc", "threads"})
        .field("threads", &S::threads, "threads of sampling and cross-validation (0 = all cores)")
        .flag("demos.cut", {"--cut", OptionFlag::Style::sets_true})
        .flag("sampler.samples", {"--samples"})
        .flag("sampler.sigma", {"--sampler-sigma"})
        .flag("sampler.seed", {"--seed"})
        .flag("ioc.objective", {"--objective"})
        .flag("regularizer", {"--regularizer"})
        .flag("threads", {"--threads"});
    return t;
  }();
  return table;
}

void LearnOptions::validate() const {
  demos.validate();
  sampler.validate();
  ioc.validate();
  cross_validation.validate();
  features.validate();
  check_option(threads >= 0 && threads <= kMaxThreads, "LearnOptions::threads = ", threads,
               ": must be in [0, ", kMaxThreads, "]");
  parse_regularizer(regularizer);
}

const char* to_string(LearnResult::Status status) {
  switch (status) {
    case LearnResult::Status::ok:
      return "ok";
    case LearnResult::Status::not_converged:
      return "not_converged";
    case LearnResult::Status::no_samples:
      return "no_samples";
  }
  return "unknown";
}

std::string LearnResult::brief_report() const {
  char buffer[400];
  std::snprintf(buffer, sizeof buffer,
                "learn %s: %d/%d demonstrations, samples %lld accepted, %lld rejected (%lld "
                "collision, %lld projection), regularizer %g (%s), %s objective %.6g (%s), %.1f s",
                to_string(status), num_used_demonstrations, num_demonstrations,
                static_cast<long long>(samples.accepted),
                static_cast<long long>(samples.rejected_collision + samples.rejected_projection),
                static_cast<long long>(samples.rejected_collision),
                static_cast<long long>(samples.rejected_projection), regularizer,
                regularizer_auto ? "cross-validated" : "given", to_string(objective).c_str(),
                ioc.objective, to_string(ioc.status), seconds.total);
  std::string report = buffer;
  if (!message.empty()) report += "; " + message;
  return report;
}

LearnResult learn_from_pairs(const std::vector<RecordingPair>& pairs,
                             const Scene* scene,
                             const JointLimits& limits,
                             const HumanModel& model,
                             const LearnOptions& options) {
  const auto t0 = Clock::now();
  options.validate();
  check_input(!pairs.empty(), "learn: no recording pair (expected at least one)");
  RecordingOptions reading;
  reading.model = &model;
  std::vector<LoadedPair> loaded;
  loaded.reserve(pairs.size());
  for (const auto& p : pairs) loaded.push_back(load_pair(p, reading));
  const double load = since(t0);
  LearnResult result = learn_from_loaded_pairs(loaded, scene, limits, model, options);
  result.seconds.load += load;
  result.seconds.total = since(t0);
  result.weights.info["timings"] = timings_json(result.seconds);
  return result;
}

LearnResult learn_from_loaded_pairs(const std::vector<LoadedPair>& pairs,
                                    const Scene* scene,
                                    const JointLimits& limits,
                                    const HumanModel& model,
                                    const LearnOptions& options) {
  const auto t0 = Clock::now();
  options.validate();
  check_input(!pairs.empty(), "learn: no recording pair (expected at least one)");
  const auto say = [&](const std::string& line) {
    if (options.progress) options.progress(line);
  };
  LearnResult result;
  result.num_pairs = int(pairs.size());
  result.objective = options.ioc.objective;

  // 1. Demonstrations, in the limits' lift.
  std::vector<Demonstration> demos;
  std::vector<std::string> active_paths, partner_paths;
  nlohmann::json pair_names = nlohmann::json::array();
  for (std::size_t p = 0; p < pairs.size(); ++p) {
    LoadedPair pair = pairs[p];
    pair.active = wrap_into_limits(pair.active, limits);
    auto d = make_demonstrations(pair, model, scene, options.demos, int(p));
    for (auto& x : d) demos.push_back(std::move(x));
    active_paths.push_back(pair.active.path);
    partner_paths.push_back(pair.partner.path);
    pair_names.push_back(pair.name);
  }
  result.num_demonstrations = int(demos.size());
  result.seconds.load = since(t0);
  say("learn: " + std::to_string(pairs.size()) + " pairs, " + std::to_string(demos.size()) +
      " demonstrations");

  // 2. Samples.
  const auto t1 = Clock::now();
  const FeatureSet features(options.features);
  SamplerOptions sampler = options.sampler;
  sampler.threads = options.threads;
  const SamplerResult sampled = sample_demonstrations(
      demos, model, scene, limits, features, sampler, [&](int done, int total) {
        say("sampling: " + std::to_string(done) + "/" + std::to_string(total) + " demonstrations");
      });
  result.seconds.sampling = since(t1);
  result.samples = sampled.total;
  result.spread = sampled.spread;
  result.sampling = sampled.demonstrations;
  result.num_used_demonstrations = sampled.data.num_demonstrations();
  result.sampling_rate =
      sampled.seconds > 0 ? double(sampled.total.attempts) / sampled.seconds : 0.0;
  for (const auto& d : sampled.demonstrations) {
    if (d.status == DemonstrationSamplingStatus::no_samples) {
      result.warnings.push_back(d.name + ": all " + std::to_string(d.counts.attempts) +
                                " attempts rejected (" +
                                std::to_string(d.counts.rejected_collision) + " in collision, " +
                                std::to_string(d.counts.rejected_projection) +
                                " projection failed); demonstration skipped");
    }
  }
  say(sampled.brief_report());
  say(sampled.spread.brief_report());

  // 3. Regulariser.
  IocOptions ioc = options.ioc;
  const double given = parse_regularizer(options.regularizer);
  result.regularizer_auto = given < 0;
  result.regularizer = result.regularizer_auto ? ioc.regularizer : given;
  if (sampled.usable() && result.regularizer_auto) {
    const auto t2 = Clock::now();
    CrossValidationOptions cv = options.cross_validation;
    cv.ioc = ioc;
    cv.threads = options.threads;
    say("cross-validation over " + std::to_string(cv.regularizers.size()) + " regularizers");
    result.cross_validation = cross_validate(sampled.data, cv);
    result.seconds.cross_validation = since(t2);
    if (result.cross_validation.status == CrossValidationResult::Status::ok) {
      result.regularizer = result.cross_validation.best_regularizer;
    } else {
      result.warnings.push_back("cross-validation not possible (" +
                                result.cross_validation.message + "); regularizer " +
                                std::to_string(ioc.regularizer) + " used");
    }
    say(result.cross_validation.brief_report());
  }
  ioc.regularizer = result.regularizer;

  // 4. Weights.
  const auto t3 = Clock::now();
  if (sampled.usable()) {
    result.ioc = learn_weights(sampled.data, ioc);
    if (!result.ioc.usable() && result.regularizer_auto &&
        result.cross_validation.status == CrossValidationResult::Status::ok) {
      // "auto" = the best regulariser whose learning converges: try the others by their
      // cross-validation loss.
      std::vector<const CrossValidationPoint*> order;
      for (const auto& point : result.cross_validation.curve) order.push_back(&point);
      std::stable_sort(order.begin(), order.end(),
                       [](const auto* a, const auto* b) { return a->mean_loss < b->mean_loss; });
      for (const CrossValidationPoint* point : order) {
        if (point->regularizer == ioc.regularizer) continue;
        IocOptions retry = ioc;
        retry.regularizer = point->regularizer;
        IocResult candidate = learn_weights(sampled.data, retry);
        if (!candidate.usable()) continue;
        result.warnings.push_back(
            "learning with the cross-validated regularizer " + short_number(ioc.regularizer) +
            " did not converge (" + to_string(result.ioc.status) + "); used " +
            short_number(point->regularizer) + ", the next best on the cross-validation curve");
        ioc.regularizer = result.regularizer = point->regularizer;
        result.ioc = std::move(candidate);
        break;
      }
    }
    result.weights = result.ioc.feature_weights();
    result.status =
        result.ioc.usable() ? LearnResult::Status::ok : LearnResult::Status::not_converged;
    if (!result.ioc.usable()) result.message = result.ioc.brief_report();
  } else {
    // Nothing to learn: every feature weight 0, so the file cannot pass for a learned cost.
    result.status = LearnResult::Status::no_samples;
    result.message = "no demonstration has an accepted sample (" + sampled.brief_report() + ")";
    for (const auto& name : features.names()) result.weights.weights[name] = 0.0;
    result.ioc.status = IocResult::Status::no_samples;
  }
  result.seconds.learning = since(t3);
  result.seconds.total = since(t0);
  say(result.ioc.brief_report());

  // Metadata.
  auto& info = result.weights.info;
  info["status"] = nlohmann::json(to_string(result.status)).dump();
  info["joint_limits"] = limits.to_json();
  info["objective"] = nlohmann::json(to_string(ioc.objective)).dump();
  {
    nlohmann::ordered_json r;
    r["value"] = result.regularizer;
    r["selection"] = result.regularizer_auto ? "cross_validation" : "given";
    if (result.regularizer_auto) {
      nlohmann::ordered_json cv;
      cv["status"] = to_string(result.cross_validation.status);
      cv["folds"] = result.cross_validation.folds;
      nlohmann::ordered_json curve = nlohmann::ordered_json::array();
      for (const auto& point : result.cross_validation.curve) {
        curve.push_back({{"regularizer", point.regularizer},
                         {"mean_loss", point.mean_loss},
                         {"unusable_folds", point.unusable_folds}});
      }
      cv["curve"] = curve;
      r["cross_validation"] = cv;
    }
    info["regularizer"] = r.dump();
  }
  {
    nlohmann::ordered_json d;
    d["recordings"] = folders(active_paths);
    d["partners"] = folders(partner_paths);
    d["pairs"] = pair_names;
    info["data"] = d.dump();
  }
  info["seed"] = nlohmann::json(options.sampler.seed).dump();
  {
    nlohmann::ordered_json s;
    s["per_demonstration"] = options.sampler.samples;
    s["sigma"] = options.sampler.sigma;
    s["order"] = to_string(options.sampler.order);
    s["accepted"] = sampled.total.accepted;
    s["attempts"] = sampled.total.attempts;
    s["rejected_collision"] = sampled.total.rejected_collision;
    s["rejected_projection"] = sampled.total.rejected_projection;
    s["empty_slots"] = sampled.total.empty_slots;
    info["samples"] = s.dump();
  }
  {
    nlohmann::ordered_json d;
    d["recorded"] = result.num_demonstrations;
    d["used"] = result.num_used_demonstrations;
    d["skipped"] = result.num_demonstrations - result.num_used_demonstrations;
    d["cut"] = options.demos.cut;
    d["waypoints"] = options.demos.num_waypoints;
    info["demonstrations"] = d.dump();
  }
  {
    nlohmann::ordered_json l;
    l["status"] = to_string(result.ioc.status);
    l["objective"] = std::isfinite(result.ioc.objective) ? result.ioc.objective : 0.0;
    l["loss"] = std::isfinite(result.ioc.loss) ? result.ioc.loss : 0.0;
    l["iterations"] = result.ioc.iterations;
    l["solver"] = result.ioc.solver;
    info["learning"] = l.dump();
  }
  static const LearnOptions defaults;
  info["options"] = options_json(LearnOptions::fields().lines(options, defaults));
  info["timings"] = timings_json(result.seconds);
  return result;
}

}  // namespace reachcast
