#pragma once
// Shared helpers of the feature tests: the model, constant trajectories, boxes, partners.

#include <string>

#include "reachcast/features/feature_set.hpp"

namespace reachcast::testing {

inline const HumanModel& model() {
  static const HumanModel m = HumanModel::load_default();
  return m;
}

inline FeatureContext base_context() {
  FeatureContext c;
  c.model = &model();
  return c;
}

inline Trajectory constant(const Configuration& q, Index n, double dt) {
  Trajectory t;
  t.positions = q.replicate(1, n);
  t.dt = dt;
  return t;
}

inline Vector evaluate(const FeatureSet& set, const Trajectory& t, const FeatureContext& c) {
  FeatureWorkspace ws = set.make_workspace(t.num_waypoints());
  Vector phi(set.size());
  set.evaluate(t, c, &ws, phi);
  return phi;
}

inline double feature(const FeatureSet& set, const Vector& phi, const char* name) {
  return phi[set.index(name)];
}

/// The set of one registered group.
inline FeatureSet group_set(const char* group) {
  FeatureSetOptions o;
  o.groups = {group};
  return FeatureSet(o);
}

inline Obstacle box_at(const Vector3& centre,
                       const Vector3& size,
                       const std::string& name = "box") {
  Obstacle o;
  o.name = name;
  o.shape = ShapeType::box;
  o.size = size;
  o.position = centre;
  return o;
}

/// A human partner at configuration q.
inline PartnerState partner(const Configuration& q) { return human_partner_state(model(), q); }

}  // namespace reachcast::testing
