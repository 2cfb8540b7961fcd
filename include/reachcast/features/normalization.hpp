#pragma once
/// Feature normalisation: a per-feature scale that is folded into the weights (effective weight
/// = w_k · scale_k), so that the weights learned or set by hand act on features of comparable
/// magnitude while evaluation keeps returning raw Φ.

#include <string>
#include <vector>

#include "reachcast/core/types.hpp"

namespace reachcast {

/// A scale (and, for reporting, an offset) per named feature.
struct FeatureNormalization {
  enum class Mode {
    none,   ///< scale 1
    range,  ///< scale 1/(max − min) over a set of feature vectors (e.g. IOC samples)
    fixed   ///< the reference's constants (fixed_normalization)
  };
  Mode mode = Mode::none;
  std::vector<std::string> names;  ///< feature names, aligned with scale and offset
  Vector scale;                    ///< multiplies the raw feature
  /// Subtracted before scaling by normalized(); the minimum in range mode, 0 otherwise. An offset
  /// adds a constant to a cost, which changes no comparison between trajectories, so it is not
  /// part of the effective weights.
  Vector offset;
  /// Features of constant value on the range set: reported and given scale 0 (no weight).
  std::vector<std::string> zero_range;

  /// Index of a name in `names`, or −1.
  int find(const std::string& name) const;
  /// (phi − offset) ⊙ scale, phi aligned with `names`.
  Vector normalized(const Eigen::Ref<const Vector>& phi) const;
};

/// "none", "range", "fixed".
const char* to_string(FeatureNormalization::Mode mode);
/// Inverse of to_string. @throws InputError naming `field`, the value and the valid modes.
FeatureNormalization::Mode parse_normalization_mode(const std::string& text,
                                                    const std::string& field);

/// Range normalisation over the columns of `phis` (F × samples, rows aligned with `names`):
/// scale_k = 1/(max_k − min_k), offset_k = min_k. A feature whose range is zero (at most
/// 1e-12·max(1, max|φ_k|)) gets scale 0 and is listed in zero_range.
/// @throws InputError if phis is empty, the sizes differ or a value is not finite.
FeatureNormalization normalization_from_range(const Eigen::Ref<const Matrix>& phis,
                                              const std::vector<std::string>& names);

/// The reference's fixed constants (reference §2.1): each term's FeatureTerm::fixed_scale (the
/// smoothness constants, 1/(range_k · 70) for the posture terms, 1 for the others).
/// @param dof_range per-DoF range (rad), e.g. joint-limit max − min.
/// @throws InputError for an unknown name or a posture range that is not finite and positive.
FeatureNormalization fixed_normalization(const std::vector<std::string>& names,
                                         const Configuration& dof_range);

}  // namespace reachcast
