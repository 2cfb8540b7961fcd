// features: the registered feature terms and the named, unweighted feature values of recorded
// reaches.
#include "bindings.hpp"
#include "reachcast/features/feature_set.hpp"
#include "reachcast/pipeline.hpp"

namespace reachcast::python {
namespace {

/// The set of the registered terms of `groups` (None: every registered term).
FeatureSet feature_set(const py::object& groups) {
  FeatureSetOptions options;
  if (!groups.is_none()) options.groups = groups.cast<std::vector<std::string>>();
  return FeatureSet(options);
}

}  // namespace

void bind_features(py::module_& m) {
  m.def(
      "feature_groups", [] { return FeatureSet().groups(); },
      "Groups of the registered feature terms, in Φ order.");
  m.def(
      "feature_names", [](const py::object& groups) { return feature_set(groups).names(); },
      py::arg("groups") = py::none(),
      "Names of the features of the terms of `groups` (default: every registered term), in Φ "
      "order.");
  m.def(
      "features",
      [](const py::object& recording, const py::object& partner, const py::object& scene,
         int waypoints, const py::object& groups, const HumanModel* model) {
        check_input(waypoints >= 2, "waypoints ", waypoints, ": expected at least 2");
        const FeatureSet set = feature_set(groups);
        const Recording active = recording_from(recording);
        Recording other;
        if (!partner.is_none()) other = recording_from(partner);
        const Scene s = scene_from(scene);
        const Vector phi = recorded_features(model_or_default(model), set, active,
                                             partner.is_none() ? nullptr : &other, &s, waypoints);
        py::dict out;
        for (int k = 0; k < set.size(); ++k) out[py::str(set.names()[size_t(k)])] = phi[k];
        return out;
      },
      py::arg("recording"), py::arg("partner") = py::none(), py::arg("scene") = py::none(),
      py::arg("waypoints") = 100, py::arg("groups") = py::none(), py::arg("model") = nullptr,
      "Feature name -> value of a recorded reach (as `reachcast features`): the recording "
      "resampled to `waypoints`, the partner at its first frame, the terms of `groups` (default: "
      "every registered term). Recordings and the scene are objects or paths.");
}

}  // namespace reachcast::python
