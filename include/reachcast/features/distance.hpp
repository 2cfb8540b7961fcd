#pragma once
/// Partner distance terms (group "distance"): `distance/<a>-<b>` for a (the active person's point)
/// and b (the partner's point) in distance_points() order (pelvis, wrist, elbow, shoulder), a
/// major:
///   distance/a-b = Σ_i f(‖x_a(q_i) − x_b(partner at waypoint i)‖) dt,
/// f the distance map of the reference (distance_potential). Zero without a partner.

#include "reachcast/features/feature_set.hpp"

namespace reachcast {

/// Distance (m) from which the distance map is 0.
inline constexpr double kDistanceCutoff = 0.8;

/// Distance map of the reference: 5·6^(−d/0.16) for d < 0.8 m, else 0.
double distance_potential(double d);

class DistanceTerm : public FeatureTerm {
 public:
  explicit DistanceTerm(const FeatureSetOptions& options = {});

  KinematicsNeeds needs() const override { return {true, false}; }
  bool active(const FeatureContext& context) const override { return context.has_partner(); }
  void evaluate(const FeatureContext& context,
                const TrajectoryKinematics& kinematics,
                const double* weights,
                TermWorkspace* workspace,
                const TermOutput& out) const override;
};

}  // namespace reachcast
