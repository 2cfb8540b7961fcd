#include "reachcast/features/normalization.hpp"

#include <algorithm>
#include <cmath>

#include "reachcast/core/error.hpp"
#include "reachcast/features/feature_set.hpp"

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
  const FeatureSet all;
  FeatureNormalization n;
  n.mode = FeatureNormalization::Mode::fixed;
  n.names = names;
  n.scale.resize(Index(names.size()));
  n.offset = Vector::Zero(Index(names.size()));
  for (size_t k = 0; k < names.size(); ++k) {
    const int index = all.find(names[k]);
    check_input(index >= 0, "fixed_normalization: feature '", names[k],
                "' is unknown, expected names from all_feature_names()");
    const int t = all.term_of(index);
    n.scale[Index(k)] = all.terms()[size_t(t)]->fixed_scale(index - all.offset(t), dof_range);
  }
  return n;
}

}  // namespace reachcast
