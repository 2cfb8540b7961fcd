#pragma once
/// Regulariser selection by k-fold cross-validation over demonstrations.
///
/// Folds: the distinct groups (recordings) are sorted and group number g (0-based rank) goes to
/// fold g mod k, so all sub-motions of one recording are held out together (they share a goal and
/// most of their path; splitting them would leak the held-out motion into training). With fewer
/// groups than k, k becomes the number of groups. Deterministic: no random shuffling.
///
/// Criterion: the mean held-out paper loss per demonstration,
///   CV(θ) = (1/|D_test|) Σ_{d ∈ held out} log(1 + Σ_s e^{−w_θ·ΔΦ_{d,s}}),
/// w_θ learned on the other folds (with their normalisation), whatever objective is learned. It
/// measures how well the learned cost ranks unseen demonstrations below their own samples, i.e.
/// the probability the model gives to what people did among the alternatives. It is independent
/// of the scale of the training objective (the original's Σ e^{−Δcost} grows with the number of
/// samples and explodes with the weights; θ itself changes the training objective), so values
/// for different θ compare. Smaller is better; ties (within 1e-9 relative) go to the larger θ,
/// the simpler model.

#include <string>
#include <vector>

#include "reachcast/core/options.hpp"
#include "reachcast/learning/ioc.hpp"
#include "reachcast/learning/objective.hpp"

namespace reachcast {

/// Cross-validation options.
struct CrossValidationOptions {
  /// Candidate regularisers θ (the original's sweep).
  std::vector<double> regularizers{0, 0.01, 0.05, 0.1, 0.5, 1, 5, 10, 50, 100};
  int folds = 5;
  IocOptions ioc;   ///< learning options; ioc.regularizer is replaced by each candidate
  int threads = 1;  ///< parallel (θ, fold) jobs; 0 = hardware. Results do not depend on it.

  static const OptionTable<CrossValidationOptions>& fields();
  /// @throws OptionError naming the field, its value and the constraint.
  void validate() const;
};

/// The criterion for one regulariser.
struct CrossValidationPoint {
  double regularizer = 0.0;
  double mean_loss = 0.0;           ///< mean held-out paper loss per held-out demonstration
  std::vector<double> fold_losses;  ///< mean held-out loss of each fold
  /// Status of the learning on each fold (a fold whose learning is not usable still contributes
  /// with its finite weights; counted here so the caller can judge).
  std::vector<IocResult::Status> fold_status;
  int unusable_folds = 0;
};

struct CrossValidationResult {
  enum class Status {
    ok,
    too_few_groups  ///< fewer than 2 groups with samples: nothing to hold out
  };
  Status status = Status::too_few_groups;
  std::string message;
  std::vector<CrossValidationPoint> curve;  ///< one point per candidate, in the options' order
  int best_index = -1;                      ///< index into curve (−1 if status is not ok)
  double best_regularizer = 0.0;
  int folds = 0;  ///< folds actually used

  /// One line: status, folds, chosen θ and the curve.
  std::string brief_report() const;
};

/// "ok", "too_few_groups".
const char* to_string(CrossValidationResult::Status status);

/// Fold (0 … k−1) of every demonstration, by sorted group rank mod k, k = min(folds, #groups).
std::vector<int> cross_validation_folds(const FeatureData& data, int folds);

/// Sweeps the regulariser and returns the curve and the minimiser.
/// @throws InputError for invalid data, std::invalid_argument for invalid options.
CrossValidationResult cross_validate(const FeatureData& data,
                                     const CrossValidationOptions& options = {});

}  // namespace reachcast
