#include "reachcast/features/normalization.hpp"

#include <algorithm>
#include <cmath>

#include "reachcast/core/error.hpp"
#include "reachcast/features/feature_set.hpp"
#include "reachcast/model/human_model.hpp"

namespace reachcast {

int FeatureNormalization::find(const std::string& name) const {
  const auto it = std::find(names.begin(), names.end(), name);
  return it == names.end() ? -1 : int(it - names.begin());
}

Vector FeatureNormalization::normalized(const Eigen::Ref<const Vector>& phi) const {
  check_argument(phi.size() == scale.size(), "FeatureNormalization::normalized: phi has ",
                 phi.size(), " entries, expected ", scale.size());
  Vector out = phi;
  if (offset.size() == scale.size()) out -= offset;
  return out.cwiseProduct(scale);
}

const char* to_string(FeatureNormalization::Mode mode) {
  switch (mode) {
    case FeatureNormalization::Mode::none:
      return "none";
    case FeatureNormalization::Mode::range:
      return "range";
    case FeatureNormalization::Mode::fixed:
      return "fixed";
  }
  return "none";
}

FeatureNormalization::Mode parse_normalization_mode(const std::string& text,
                                                    const std::string& field) {
  for (auto mode : {FeatureNormalization::Mode::none, FeatureNormalization::Mode::range,
                    FeatureNormalization::Mode::fixed}) {
    if (text == to_string(mode)) return mode;
  }
  throw InputError(
      detail::concat(field, ": found '", text, "', expected one of none, range, fixed"));
}

FeatureNormalization normalization_from_range(const Eigen::Ref<const Matrix>& phis,
                                              const std::vector<std::string>& names) {
  check_input(phis.rows() == Index(names.size()), "normalization_from_range: phis has ",
              phis.rows(), " rows, expected one per feature name (", names.size(), ")");
  check_input(phis.cols() > 0, "normalization_from_range: phis has 0 samples, expected >= 1");
  check_input(phis.allFinite(),
              "normalization_from_range: phis has a non-finite value, "
              "expected finite feature values");
  FeatureNormalization n;
  n.mode = FeatureNormalization::Mode::range;
  n.names = names;
  n.scale.resize(phis.rows());
  n.offset.resize(phis.rows());
  for (Index k = 0; k < phis.rows(); ++k) {
    const double lo = phis.row(k).minCoeff(), hi = phis.row(k).maxCoeff();
    const double magnitude = std::max(1.0, phis.row(k).cwiseAbs().maxCoeff());
    n.offset[k] = lo;
    if (hi - lo <= 1e-12 * magnitude) {
      n.scale[k] = 0.0;
      n.zero_range.push_back(names[k]);
    } else {
      n.scale[k] = 1.0 / (hi - lo);
    }
  }
  return n;
}

FeatureNormalization fixed_normalization(const std::vector<std::string>& names,
                                         const Configuration& dof_range) {
  // smoothness.cpp, "NEW FETURES July" block of the original.
  static const double kSmoothness[kNumSmoothnessFeatures] = {
      0.1519, 0.0033, 8.17e-07, 8.65e-11, 32.9508 / 100.0, 0.3675, 8.43e-04, 9.62e-08};
  constexpr double kNumOriginalDofs = 70.0;  // HRICS_natural.cpp divides by all Move3D DoFs
  const auto& all = all_feature_names();
  FeatureNormalization n;
  n.mode = FeatureNormalization::Mode::fixed;
  n.names = names;
  n.scale.resize(Index(names.size()));
  n.offset = Vector::Zero(Index(names.size()));
  for (size_t k = 0; k < names.size(); ++k) {
    const auto it = std::find(all.begin(), all.end(), names[k]);
    check_input(it != all.end(), "fixed_normalization: feature '", names[k],
                "' is unknown, expected names from all_feature_names()");
    const int g = int(it - all.begin());
    double scale = 1.0;
    if (g < kNumSmoothnessFeatures) {
      scale = kSmoothness[g];
    } else if (g >= kNumSmoothnessFeatures + kNumDistanceFeatures && g < kNumFeatures - 1) {
      const int d = posture_dofs()[g - kNumSmoothnessFeatures - kNumDistanceFeatures];
      check_input(std::isfinite(dof_range[d]) && dof_range[d] > 0, "fixed_normalization: range of ",
                  dof_names()[d], " is ", dof_range[d], ", expected a finite range > 0 (rad)");
      scale = 1.0 / (dof_range[d] * kNumOriginalDofs);
    }
    n.scale[Index(k)] = scale;
  }
  return n;
}

}  // namespace reachcast
