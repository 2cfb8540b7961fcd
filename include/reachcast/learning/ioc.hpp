#pragma once
/// Weight learning of Goalset-PIIRL: minimises an IOC objective (objective.hpp) over the weights
/// of the normalised features.
///
/// Preparation:
///  - features named in IocOptions::fixed_weights are not learned: they keep their weight (on the
///    raw feature, scale 1) and enter the objective as a constant per-sample cost difference;
///  - the other features are normalised by their range over all demonstrations and samples
///    (normalization_from_range): scale_k = 1/(max_k − min_k). Zero-range features (e.g. all
///    samples equal the demonstration in that feature) carry no information: they are reported
///    (normalization.zero_range) and get weight 0;
///  - the learned weights act on normalised features; effective weights (on raw Φ) are w ⊙ scale.
///
/// Solvers:
///  - w ≥ 0 (default): L-BFGS-B (LBFGSpp) on [0, upper_bound], where θ‖w‖₁ = θ·Σw is smooth;
///  - free signs, θ > 0: OWL-QN (liblbfgs, orthant-wise L1 with backtracking line search), the
///    solver the paper names; no bounds;
///  - free signs, θ = 0: L-BFGS-B on [−upper_bound, upper_bound] (an unregularised loss on
///    separable data has no finite minimiser, so some bound is needed).
/// The bound is therefore always used by the bounded solver and, with free signs, only when
/// θ = 0. The original bounded w ∈ [0, 300] (reference §4.5).
///
/// Stopping: the optimality residual (‖projected gradient‖∞ for the bounded solver, ‖OWL-QN
/// pseudo-gradient‖ for OWL-QN) below tolerance × max(1, its value at the start), or a relative
/// decrease of the objective below tolerance over 5 iterations. After a failed line search away
/// from the optimum, L-BFGS-B restarts from its best iterate with a fresh curvature memory (at
/// most 3 times, while the objective still decreases, within max_iterations evaluations in all;
/// the message counts the restarts). A solver that stops on a failed line search or the iteration
/// limit where the residual is already below 1e-6 × max(1, initial residual) counts as converged
/// (at the optimum, rounding makes the line search fail).

#include <map>
#include <string>
#include <vector>

#include "reachcast/core/options.hpp"
#include "reachcast/core/types.hpp"
#include "reachcast/features/normalization.hpp"
#include "reachcast/features/weights.hpp"
#include "reachcast/learning/objective.hpp"

namespace reachcast {

/// Weight-learning options.
struct IocOptions {
  Objective objective = Objective::paper;
  double regularizer = 0.01;  ///< θ of θ‖w‖₁ (the paper selected 0.01 by cross-validation)
  bool nonnegative = true;    ///< w ≥ 0 (a cost cannot reward a feature)
  /// Upper bound of each weight: always with nonnegative, with free signs only when θ = 0.
  double upper_bound = 300.0;
  /// Start value of every learned weight (clamped into the bounds): 1 starts where the normalised
  /// loss is informative, not saturated as at the upper bound (docs/decisions.md).
  double initial_weight = 1.0;
  int max_iterations = 500;
  double tolerance = 1e-8;  ///< relative, see the header comment
  /// Features that are not learned, with their weight on the raw feature (scale 1). Names that
  /// are not in the data are ignored. Default: obstacle/penetration at the original's obstacle
  /// weight 1000 (trajOptimObstacWeight): sampling discards colliding samples, so the samples do
  /// not tell how much a penetration costs.
  std::map<std::string, double> fixed_weights{{"obstacle/penetration", 1000.0}};

  static const OptionTable<IocOptions>& fields();
  /// @throws OptionError naming the field, its value and the constraint.
  void validate() const;
};

/// Result of learn_weights.
struct IocResult {
  enum class Status {
    converged,              ///< optimality reached
    iteration_limit,        ///< max_iterations reached; weights are the last (best) iterate
    line_search_failed,     ///< no further decrease found away from the optimum; best iterate
    overflow,               ///< the original objective's exponent was clamped at the solution
    no_samples,             ///< no demonstration has a sample: nothing to learn, learned weights 0
    no_learnable_features,  ///< every learned feature has zero range: learned weights 0
    failed                  ///< the solver reported another error; best finite iterate
  };
  Status status = Status::failed;
  std::string message;

  std::vector<std::string> names;  ///< all features, as in the data
  /// Weight per feature (aligned with names): learned ones on normalised features, fixed ones on
  /// raw features, zero-range ones 0. Always finite.
  Vector weights;
  /// Scale per feature: 1/range for learned features, 1 for fixed ones, 0 for zero-range ones.
  FeatureNormalization normalization;
  std::vector<std::string> learned;  ///< names of the learned features (nonzero range)
  std::vector<std::string> fixed;    ///< names of the fixed features present in the data

  double objective = 0.0;   ///< final L(w) + θ‖w‖₁
  double loss = 0.0;        ///< final L(w)
  double optimality = 0.0;  ///< final optimality residual (see header)
  /// Solver iterations; when L-BFGS-B stops with a line-search exception LBFGSpp does not report
  /// its count, and this is the number of evaluations.
  int iterations = 0;
  int evaluations = 0;  ///< objective evaluations
  int num_demonstrations = 0;
  Index num_samples = 0;
  std::string solver;  ///< "lbfgsb" or "owlqn" (or "none")

  /// Converged or stopped at the iteration limit: the weights are a usable estimate.
  bool usable() const { return status == Status::converged || status == Status::iteration_limit; }
  /// Effective weights on raw Φ: weights ⊙ normalization.scale.
  Vector effective_weights() const;
  /// The weights file content (mode range, zero_range listed).
  FeatureWeights feature_weights() const;
  /// One line: status, objective, iterations, number of nonzero weights, demonstrations, samples.
  std::string brief_report() const;
};

/// "converged", "iteration_limit", "line_search_failed", "overflow", "no_samples",
/// "no_learnable_features", "failed".
const char* to_string(IocResult::Status status);

/// Learns the weights. Algorithmic failures are statuses; the weights are never NaN.
/// @throws InputError if the data are invalid (FeatureData::validate).
/// @throws std::invalid_argument if the options are invalid.
IocResult learn_weights(const FeatureData& data, const IocOptions& options = {});

}  // namespace reachcast
