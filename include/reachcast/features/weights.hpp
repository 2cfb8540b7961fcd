#pragma once
/// The weights file: learned or preset feature weights with their normalisation, as JSON.
///
/// Format (a JSON object):
/// ```
/// { "weights": { "<feature name>": <number>, ... },
///   "normalization": { "mode": "none" | "range" | "fixed",
///                      "scale": { "<feature name>": <number>, ... },
///                      "offset": { "<feature name>": <number>, ... },   (optional)
///                      "zero_range": [ "<feature name>", ... ] },       (optional)
///   ...any other member (joint_limits, objective, regulariser, seed, ...) }
/// ```
/// Other members are kept verbatim as metadata (`info`: member name → its JSON text), so that the
/// planner's joint limits and the learner's records survive a read/write round trip.

#include <map>
#include <string>
#include <vector>

#include "reachcast/core/types.hpp"
#include "reachcast/features/normalization.hpp"

namespace reachcast {

class FeatureSet;

/// What effective_weights matched.
struct WeightMatch {
  std::vector<std::string> missing;  ///< features of the set absent from the file (weight 0)
  std::vector<std::string> ignored;  ///< known features of the file that the set disables
};

/// Weights per feature name, their normalisation and free-form metadata.
struct FeatureWeights {
  std::map<std::string, double> weights;  ///< w_k, acting on normalised features
  FeatureNormalization normalization;
  /// Other top-level members of the file: name → JSON text (e.g. "joint_limits" → "{...}").
  std::map<std::string, std::string> info;
  std::string source;  ///< file it was read from (for messages); empty if built in code

  /// Effective weights for `set`, aligned with set.names(): w_k · scale_k (scale 1 in mode none).
  /// A feature of the set missing from `weights` gets 0 (listed in report->missing).
  /// @throws InputError naming the source and the name, for a weight whose name is not a
  /// feature, or a nonzero weight without a scale when the mode is not none.
  Vector effective_weights(const FeatureSet& set, WeightMatch* report = nullptr) const;

  /// Weights of `set` from a vector aligned with set.names().
  static FeatureWeights from_vector(const FeatureSet& set,
                                    const Eigen::Ref<const Vector>& values,
                                    FeatureNormalization normalization = {});
};

/// Reads a weights file. @throws InputError naming the file, the field, what was found and what
/// is expected (not JSON, no `weights` object, a non-numeric or non-finite number, bad mode).
/// The file is bounded as core/input.hpp says (size, nesting).
FeatureWeights load_weights(const std::string& path);
/// Reads weights JSON text as load_weights does; `source` names it in messages.
FeatureWeights parse_weights(const std::string& text, const std::string& source);

/// Writes a weights file atomically (temporary file in the same folder, then rename).
/// @throws InputError if the file cannot be written or a metadata text is not valid JSON.
void save_weights(const FeatureWeights& weights, const std::string& path);

}  // namespace reachcast
