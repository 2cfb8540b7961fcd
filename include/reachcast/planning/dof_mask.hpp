#pragma once
/// Which DoFs an algorithm may move.

#include <array>

#include "reachcast/core/options.hpp"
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

/// A DoF mask as option text: "all", "none", "arm" (arm_dofs()) or comma-separated DoF names.
template <>
struct OptionValue<DofMask> {
  static constexpr OptionKind kind = OptionKind::text;
  static std::string format(const DofMask& mask) {
    if (mask == all_dofs()) return "all";
    if (mask == arm_dofs()) return "arm";
    std::string out;
    for (int d = 0; d < kNumDof; ++d) {
      if (mask[d]) out += (out.empty() ? "" : ",") + std::string(dof_names()[size_t(d)]);
    }
    return out.empty() ? "none" : out;
  }
  static DofMask parse(std::string_view text, std::string_view key) {
    if (text == "all") return all_dofs();
    if (text == "arm") return arm_dofs();
    DofMask mask{};
    if (text == "none") return mask;
    for (const auto& name : OptionValue<std::vector<std::string>>::parse(text, key)) {
      bool found = false;
      for (int d = 0; d < kNumDof; ++d) {
        if (dof_names()[size_t(d)] == name) mask[d] = found = true;
      }
      check_option(found, "option '", key, "': '", excerpt(name),
                   "' is not a DoF name, expected all, none, arm or names such as rElbowZ");
    }
    return mask;
  }
};

}  // namespace reachcast
