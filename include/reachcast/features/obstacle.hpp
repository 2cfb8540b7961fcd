#pragma once
/// The obstacle term (group "obstacle"): `obstacle/penetration`
///   = Σ_i Σ_j c(d_ij) dt over the arm spheres j (upper arm, forearm, hand; arm_spheres),
/// d_ij the clearance of sphere j at waypoint i to the scene's obstacles and the partner's
/// primitives (arm_clearance), c the CHOMP potential with clearance ε (obstacle_potential). The
/// hand's spheres skip the goal obstacle during the last contact.window seconds (contact rule).
/// The original multiplied c by the sphere's speed ‖ẋ_j‖, accumulated a running sum over the
/// spheres (reference §2.2, §8.10) and used −10d + ε/2 inside obstacles; this term does neither,
/// so that a static arm in collision costs and every sphere counts the same.
/// It also reports collisions (FeatureWorkspace::in_collision, penetration).

#include "reachcast/features/feature_set.hpp"

namespace reachcast {

/// CHOMP obstacle potential of a clearance d (m) with clearance ε: 0 if d ≥ ε,
/// (d − ε)²/(2ε) if 0 ≤ d < ε, −d + ε/2 if d < 0.
inline double obstacle_potential(double d, double clearance) {
  if (d >= clearance) return 0.0;
  if (d >= 0.0) {
    const double e = d - clearance;
    return e * e / (2.0 * clearance);
  }
  return -d + 0.5 * clearance;
}

class ObstacleTerm : public FeatureTerm {
 public:
  /// Uses options.obstacle_clearance as ε.
  explicit ObstacleTerm(const FeatureSetOptions& options = {});

  double clearance() const { return clearance_; }
  KinematicsNeeds needs() const override { return {true, false}; }
  /// Needs something to collide with: a non-empty scene or a partner.
  bool active(const FeatureContext& context) const override;
  bool checks_collisions() const override { return true; }
  std::unique_ptr<TermWorkspace> make_workspace(Index num_waypoints) const override;
  void evaluate(const FeatureContext& context,
                const TrajectoryKinematics& kinematics,
                const double* weights,
                TermWorkspace* workspace,
                const TermOutput& out) const override;
  /// Clearances listed below 0 instead of ε, from the last waypoint back, stopping at the first
  /// too deep.
  bool exceeds_penetration(const FeatureContext& context,
                           const TrajectoryKinematics& kinematics,
                           TermWorkspace* workspace,
                           const double* allowed_depth,
                           const TermOutput& out) const override;

 private:
  double clearance_;
};

}  // namespace reachcast
