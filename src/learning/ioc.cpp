#include "reachcast/learning/ioc.hpp"

#include <lbfgs.h>

#include <LBFGSB.h>
#include <algorithm>
#include <cmath>
#include <limits>
#include <sstream>

#include "reachcast/core/error.hpp"

namespace reachcast {

namespace {

// Relative residual under which a failed line search is taken as convergence (rounding at the
// optimum makes the last line search fail).
constexpr double kLineSearchAtOptimum = 1e-6;
// Iterations over which the relative decrease of the objective is measured.
constexpr int kPast = 5;
// Restarts of L-BFGS-B from its best iterate after a failed line search.
constexpr int kLineSearchRestarts = 3;

/// Evaluates the objective for a solver and remembers the best finite point seen, so a failing
/// solver still returns a finite iterate.
struct Tracker {
  const IocObjective* objective = nullptr;
  /// Add θ·Σw with gradient θ (w ≥ 0: the L1 term is linear). Otherwise no L1 term here (OWL-QN
  /// adds it itself; the free-sign bounded solver is only used with θ = 0).
  bool linear_l1 = false;
  double best_value = std::numeric_limits<double>::infinity();
  Vector best_w;
  int evaluations = 0;

  double smooth(const Vector& w, Vector* g) const {
    double f = objective->loss(w, g);
    if (linear_l1) {
      f += objective->regularizer() * w.sum();
      g->array() += objective->regularizer();
    }
    return f;
  }
  /// Records `w` with its full objective (L1 included).
  void record(const Vector& w, double full, const Vector& g) {
    ++evaluations;
    if (std::isfinite(full) && g.allFinite() && full < best_value) {
      best_value = full;
      best_w = w;
    }
  }
  double operator()(const Vector& w, Vector& g) {
    const double f = smooth(w, &g);
    record(w, linear_l1 ? f : f + objective->regularizer() * w.lpNorm<1>(), g);
    return f;
  }
};

/// ‖P(w − g) − w‖∞ on the box [lower, upper].
double projected_gradient_norm(const Vector& w,
                               const Vector& g,
                               const Vector& lower,
                               const Vector& upper) {
  return ((w - g).cwiseMax(lower).cwiseMin(upper) - w).lpNorm<Eigen::Infinity>();
}

/// ‖pseudo-gradient‖₂ of f + θ‖w‖₁ (OWL-QN's optimality measure).
double pseudo_gradient_norm(const Vector& w, const Vector& g, double theta) {
  double sum = 0.0;
  for (Index k = 0; k < w.size(); ++k) {
    double p = 0.0;
    if (w[k] > 0) {
      p = g[k] + theta;
    } else if (w[k] < 0) {
      p = g[k] - theta;
    } else if (g[k] + theta < 0) {
      p = g[k] + theta;
    } else if (g[k] - theta > 0) {
      p = g[k] - theta;
    }
    sum += p * p;
  }
  return std::sqrt(sum);
}

struct OwlqnInstance {
  Tracker* tracker = nullptr;
  double theta = 0.0;
  int iterations = 0;
};

lbfgsfloatval_t owlqn_evaluate(void* instance,
                               const lbfgsfloatval_t* x,
                               lbfgsfloatval_t* g,
                               const int n,
                               const lbfgsfloatval_t /*step*/) {
  auto* self = static_cast<OwlqnInstance*>(instance);
  const Vector w = Eigen::Map<const Vector>(x, n);
  Vector grad(n);
  const double f = self->tracker->smooth(w, &grad);
  self->tracker->record(w, f + self->theta * w.lpNorm<1>(), grad);
  Eigen::Map<Vector>(g, n) = grad;
  return f;
}

int owlqn_progress(void* instance,
                   const lbfgsfloatval_t*,
                   const lbfgsfloatval_t*,
                   const lbfgsfloatval_t,
                   const lbfgsfloatval_t,
                   const lbfgsfloatval_t,
                   const lbfgsfloatval_t,
                   int,
                   int k,
                   int) {
  static_cast<OwlqnInstance*>(instance)->iterations = k;
  return 0;
}

IocResult::Status owlqn_status(int code) {
  if (code >= 0) return IocResult::Status::converged;  // success, stop, already minimised
  switch (code) {
    case LBFGSERR_MAXIMUMITERATION:
      return IocResult::Status::iteration_limit;
    case LBFGSERR_ROUNDING_ERROR:
    case LBFGSERR_MINIMUMSTEP:
    case LBFGSERR_MAXIMUMSTEP:
    case LBFGSERR_MAXIMUMLINESEARCH:
    case LBFGSERR_WIDTHTOOSMALL:
    case LBFGSERR_INCREASEGRADIENT:
      return IocResult::Status::line_search_failed;
    default:
      return IocResult::Status::failed;
  }
}

std::string owlqn_message(int code) {
  switch (code) {
    case LBFGS_SUCCESS:
      return "OWL-QN: gradient criterion met";
    case LBFGS_STOP:
      return "OWL-QN: objective decrease below tolerance";
    case LBFGS_ALREADY_MINIMIZED:
      return "OWL-QN: start point already optimal";
    case LBFGSERR_MAXIMUMITERATION:
      return "OWL-QN: iteration limit reached";
    case LBFGSERR_ROUNDING_ERROR:
      return "OWL-QN: line search stopped by rounding errors";
    case LBFGSERR_MINIMUMSTEP:
      return "OWL-QN: line-search step below the minimum";
    case LBFGSERR_MAXIMUMSTEP:
      return "OWL-QN: line-search step above the maximum";
    case LBFGSERR_MAXIMUMLINESEARCH:
      return "OWL-QN: line search reached its evaluation limit";
    default:
      return "OWL-QN: liblbfgs error code " + std::to_string(code);
  }
}

}  // namespace

const OptionTable<IocOptions>& IocOptions::fields() {
  static const OptionTable<IocOptions> table = [] {
    using S = IocOptions;
    OptionTable<S> t;
    t.field("objective", &S::objective, "IOC loss: " + enum_choices<Objective>())
        .field("regularizer", &S::regularizer, "L1 regulariser theta")
        .field("nonnegative", &S::nonnegative, "weights >= 0")
        .field("upper_bound", &S::upper_bound, "upper bound of each weight")
        .field("initial_weight", &S::initial_weight, "start value of every learned weight")
        .field("max_iterations", &S::max_iterations, "solver iteration cap")
        .field("tolerance", &S::tolerance, "relative convergence tolerance")
        .field("fixed_weights", &S::fixed_weights,
               "features not learned, with their raw weight (name=value,...)");
    return t;
  }();
  return table;
}

void IocOptions::validate() const {
  check_option(std::isfinite(regularizer) && regularizer >= 0,
               "IocOptions::regularizer = ", regularizer, ": must be finite and ≥ 0");
  check_option(std::isfinite(upper_bound) && upper_bound > 0,
               "IocOptions::upper_bound = ", upper_bound, ": must be finite and > 0");
  check_option(std::isfinite(initial_weight), "IocOptions::initial_weight = ", initial_weight,
               ": must be finite");
  check_option(max_iterations >= 1, "IocOptions::max_iterations = ", max_iterations,
               ": must be ≥ 1");
  check_option(std::isfinite(tolerance) && tolerance > 0 && tolerance < 1,
               "IocOptions::tolerance = ", tolerance, ": must be in (0, 1)");
  for (const auto& [name, value] : fixed_weights) {
    check_option(std::isfinite(value), "IocOptions::fixed_weights[", name, "] = ", value,
                 ": must be finite");
  }
}

const char* to_string(IocResult::Status status) {
  switch (status) {
    case IocResult::Status::converged:
      return "converged";
    case IocResult::Status::iteration_limit:
      return "iteration_limit";
    case IocResult::Status::line_search_failed:
      return "line_search_failed";
    case IocResult::Status::overflow:
      return "overflow";
    case IocResult::Status::no_samples:
      return "no_samples";
    case IocResult::Status::no_learnable_features:
      return "no_learnable_features";
    case IocResult::Status::failed:
      return "failed";
  }
  return "unknown";
}

Vector IocResult::effective_weights() const { return weights.cwiseProduct(normalization.scale); }

FeatureWeights IocResult::feature_weights() const {
  FeatureWeights out;
  for (std::size_t k = 0; k < names.size(); ++k) out.weights[names[k]] = weights[Index(k)];
  out.normalization = normalization;
  return out;
}

std::string IocResult::brief_report() const {
  std::ostringstream out;
  out.precision(6);
  int nonzero = 0;
  for (const auto& name : learned) {
    const auto it = std::find(names.begin(), names.end(), name);
    if (weights[Index(it - names.begin())] != 0.0) ++nonzero;
  }
  out << "ioc: " << to_string(status) << " (" << solver << "): objective " << objective << ", loss "
      << loss << ", optimality " << optimality << ", " << iterations << " iterations, " << nonzero
      << "/" << learned.size() << " learned weights nonzero, " << fixed.size() << " fixed, "
      << normalization.zero_range.size() << " zero-range; " << num_demonstrations
      << " demonstrations, " << num_samples << " samples";
  if (!message.empty()) out << " — " << message;
  return out.str();
}

IocResult learn_weights(const FeatureData& data, const IocOptions& options) {
  options.validate();
  data.validate();
  const int num_features = data.num_features();
  IocResult result;
  result.names = data.names;
  result.weights = Vector::Zero(num_features);
  result.num_demonstrations = data.num_demonstrations();
  result.num_samples = data.total_samples();
  result.solver = "none";

  // Fixed and candidate features.
  Vector fixed = Vector::Zero(num_features);
  bool any_fixed = false;
  std::vector<int> candidates;
  for (int k = 0; k < num_features; ++k) {
    const auto it = options.fixed_weights.find(data.names[k]);
    if (it != options.fixed_weights.end()) {
      fixed[k] = it->second;
      result.weights[k] = it->second;
      result.fixed.push_back(data.names[k]);
      any_fixed = true;
    } else {
      candidates.push_back(k);
    }
  }

  // Range normalisation of the candidates over demonstrations and samples.
  FeatureNormalization& norm = result.normalization;
  norm.mode = FeatureNormalization::Mode::range;
  norm.names = data.names;
  norm.scale = Vector::Ones(num_features);
  norm.offset = Vector::Zero(num_features);
  std::vector<int> learned;
  if (!candidates.empty() && data.phi.cols() > 0) {
    Matrix rows(Index(candidates.size()), data.phi.cols());
    std::vector<std::string> names;
    for (std::size_t i = 0; i < candidates.size(); ++i) {
      rows.row(Index(i)) = data.phi.row(candidates[i]);
      names.push_back(data.names[candidates[i]]);
    }
    const FeatureNormalization range = normalization_from_range(rows, names);
    for (std::size_t i = 0; i < candidates.size(); ++i) {
      const int k = candidates[i];
      norm.scale[k] = range.scale[Index(i)];
      norm.offset[k] = range.offset[Index(i)];
      // A feature every sample shares with its demonstration (e.g. pelvis distances when the
      // sampler holds the pelvis) has zero gradient: its weight would stay at the start value and
      // still act in the planner, so it is treated like a zero-range feature (weight 0).
      double within = 0;
      for (int d = 0; d < data.num_demonstrations(); ++d) {
        if (data.num_samples(d) == 0) continue;
        within = std::max(
            within, (data.samples(d).row(k).array() - data.demonstration(d)[k]).abs().maxCoeff());
      }
      if (norm.scale[k] > 0 && within * norm.scale[k] > 1e-9) {
        learned.push_back(k);
        result.learned.push_back(data.names[k]);
      } else {
        norm.zero_range.push_back(data.names[k]);
      }
    }
  }

  if (data.total_samples() == 0) {
    result.status = IocResult::Status::no_samples;
    result.message = "no demonstration has a sample; learned weights are 0";
    return result;
  }
  if (learned.empty()) {
    result.status = IocResult::Status::no_learnable_features;
    result.message =
        "every learned feature has zero range over demonstrations and samples; "
        "learned weights are 0";
    return result;
  }

  Vector scale(Index(learned.size()));
  for (std::size_t i = 0; i < learned.size(); ++i) scale[Index(i)] = norm.scale[learned[i]];
  const double theta = options.regularizer;
  const IocObjective objective = IocObjective::from_data(options.objective, data, learned, scale,
                                                         any_fixed ? fixed : Vector(), theta);
  const Index n = objective.dimension();

  const bool owlqn = !options.nonnegative && theta > 0;
  const double lower_bound = options.nonnegative ? 0.0 : -options.upper_bound;
  const Vector lower = Vector::Constant(n, lower_bound);
  const Vector upper = Vector::Constant(n, options.upper_bound);
  Vector w =
      Vector::Constant(n, std::clamp(options.initial_weight, lower_bound, options.upper_bound));

  Tracker tracker;
  tracker.objective = &objective;
  tracker.linear_l1 = options.nonnegative;
  auto residual = [&](const Vector& x) {
    Vector g(n);
    tracker.smooth(x, &g);
    return owlqn ? pseudo_gradient_norm(x, g, theta) : projected_gradient_norm(x, g, lower, upper);
  };
  const double initial_residual = residual(w);
  const double epsilon = options.tolerance * std::max(1.0, initial_residual);

  IocResult::Status status = IocResult::Status::failed;
  Vector solution = w;
  if (!owlqn) {
    result.solver = "lbfgsb";
    LBFGSpp::LBFGSBParam<double> param;
    param.epsilon = epsilon;
    param.epsilon_rel = 0.0;
    param.past = kPast;
    param.delta = options.tolerance;
    param.max_iterations = options.max_iterations;
    double fx = 0.0;
    // A failed line search away from the optimum often comes from a stale curvature memory:
    // restart from the best iterate with a fresh memory while that still lowers the objective.
    int restarts = 0;
    for (double previous = std::numeric_limits<double>::infinity();; ++restarts) {
      LBFGSpp::LBFGSBSolver<double> solver(param);
      try {
        result.iterations = solver.minimize(tracker, solution, fx, lower, upper);
        status = result.iterations >= param.max_iterations ? IocResult::Status::iteration_limit
                                                           : IocResult::Status::converged;
        result.message = "L-BFGS-B: " + std::string(status == IocResult::Status::converged
                                                        ? "converged"
                                                        : "iteration limit reached");
        break;
      } catch (const std::exception& e) {
        status = IocResult::Status::line_search_failed;
        result.message = std::string("L-BFGS-B: ") + e.what();
        result.iterations = tracker.evaluations;  // the solver does not report its count
      }
      if (restarts == kLineSearchRestarts || tracker.best_w.size() != n ||
          !(tracker.best_value < previous) || tracker.evaluations >= options.max_iterations ||
          residual(tracker.best_w) <= kLineSearchAtOptimum * std::max(1.0, initial_residual)) {
        break;
      }
      previous = tracker.best_value;
      solution = tracker.best_w;
      param.max_iterations = options.max_iterations - tracker.evaluations;
    }
    if (restarts > 0) result.message += detail::concat(" (", restarts, " restart(s))");
  } else {
    result.solver = "owlqn";
    lbfgs_parameter_t param;
    lbfgs_parameter_init(&param);
    param.epsilon = epsilon;
    param.past = kPast;
    param.delta = options.tolerance;
    param.max_iterations = options.max_iterations;
    param.linesearch = LBFGS_LINESEARCH_BACKTRACKING;  // OWL-QN requires it
    param.orthantwise_c = theta;
    param.orthantwise_start = 0;
    param.orthantwise_end = int(n);
    OwlqnInstance instance;
    instance.tracker = &tracker;
    instance.theta = theta;
    lbfgsfloatval_t* x = lbfgs_malloc(int(n));
    if (x == nullptr) throw std::bad_alloc();
    Eigen::Map<Vector>(x, n) = w;
    lbfgsfloatval_t fx = 0.0;
    const int code = lbfgs(int(n), x, &fx, owlqn_evaluate, owlqn_progress, &instance, &param);
    solution = Eigen::Map<const Vector>(x, n);
    lbfgs_free(x);
    status = owlqn_status(code);
    result.message = owlqn_message(code);
    result.iterations = instance.iterations;
  }
  result.evaluations = tracker.evaluations;

  // The solver's point if finite and no worse than the best seen, else the best finite iterate.
  auto full_value = [&](const Vector& x, bool* overflow) {
    return objective.value(x, nullptr, overflow);
  };
  bool overflow = false;
  if (!solution.allFinite() || !std::isfinite(full_value(solution, nullptr)) ||
      (tracker.best_w.size() == n && tracker.best_value < full_value(solution, nullptr))) {
    if (tracker.best_w.size() == n) {
      solution = tracker.best_w;
    } else {
      solution = w;  // nothing finite was evaluated: keep the start (finite by construction)
    }
  }
  result.optimality = residual(solution);
  if ((status == IocResult::Status::line_search_failed ||
       status == IocResult::Status::iteration_limit) &&
      result.optimality <= kLineSearchAtOptimum * std::max(1.0, initial_residual)) {
    result.message += detail::concat(" (at the optimum: residual ", result.optimality, ")");
    status = IocResult::Status::converged;
  }
  result.objective = full_value(solution, &overflow);
  result.loss = objective.loss(solution);
  if (overflow && status != IocResult::Status::failed) {
    status = IocResult::Status::overflow;
    result.message +=
        "; the original objective's exponent was clamped at the solution (weights "
        "or feature differences too large)";
  }
  result.status = status;
  for (std::size_t i = 0; i < learned.size(); ++i) result.weights[learned[i]] = solution[Index(i)];
  return result;
}

}  // namespace reachcast
