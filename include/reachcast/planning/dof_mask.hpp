#pragma once
/// Which DoFs an algorithm may move.

#include <array>

#include "reachcast/core/types.hpp"
#include "reachcast/model/human_model.hpp"

namespace reachcast {

/// mask[d] = true if DoF d may move.
using DofMask = std::array<bool, kNumDof>;

/// Every DoF.
inline DofMask all_dofs() {
  DofMask mask;
  mask.fill(true);
  return mask;
}

/// The DoFs IK and the goal-set projection move (DESIGN.md "Which DoFs move"): torso, shoulder
/// rotations, elbow and wrist. Pelvis pose, shoulder offsets and segment lengths are held.
inline DofMask arm_dofs() {
  DofMask mask;
  mask.fill(false);
  for (int d : {dof::kTorsoX, dof::kTorsoZ, dof::kTorsoY, dof::kShoulderY1, dof::kShoulderX,
                dof::kShoulderY2, dof::kElbowZ, dof::kElbowX, dof::kElbowY, dof::kWristZ,
                dof::kWristX, dof::kWristY}) {
    mask[d] = true;
  }
  return mask;
}

/// arm_dofs() plus the three pelvis translations: with the pelvis held, 5 of the 73 training goals
/// of human_one cannot be reached within the training limits (people step or lean in); with the
/// pelvis translations free all 73 are.
inline DofMask arm_and_pelvis_translation_dofs() {
  DofMask mask = arm_dofs();
  mask[dof::kPelvisTransX] = mask[dof::kPelvisTransY] = mask[dof::kPelvisTransZ] = true;
  return mask;
}

}  // namespace reachcast
