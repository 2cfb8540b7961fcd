#pragma once
/// Resting-posture terms (group "posture"): `posture/<DoF>` for the DoFs of posture_dofs(),
///   posture/k = Σ_i |wrap(q_k,i − q_rest,k)| dt,
/// q_rest the model's resting posture, the difference wrapped into (−π, π] for circular DoFs:
/// the paper's Σ‖q_i − q_rest‖_W dt with a learned diagonal W.

#include <array>

#include "reachcast/features/feature_set.hpp"

namespace reachcast {

/// The 12 DoFs of the resting-posture terms, in feature order: TorsoX, TorsoZ, TorsoY,
/// rShoulderY1, rShoulderX, rShoulderY2, rElbowZ, rElbowX, rElbowY, rWristZ, rWristX, rWristY.
inline constexpr int kNumPostureDofs = 12;
const std::array<int, kNumPostureDofs>& posture_dofs();

class PostureTerm : public FeatureTerm {
 public:
  explicit PostureTerm(const FeatureSetOptions& options = {});

  KinematicsNeeds needs() const override { return {}; }
  /// 1/(range_k · 70): the original divided each |Δq_k| by the sampling range and by 70, its
  /// number of DoFs (HRICS_natural.cpp); here the whole factor is in the scale.
  /// @throws InputError if the DoF's range is not finite and positive.
  double fixed_scale(int k, const Configuration& dof_range) const override;
  void evaluate(const FeatureContext& context,
                const TrajectoryKinematics& kinematics,
                const double* weights,
                TermWorkspace* workspace,
                const TermOutput& out) const override;
};

}  // namespace reachcast
