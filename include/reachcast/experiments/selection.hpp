#pragma once
/// Which motions a protocol tests on: the goal region held out by leave-one-out, and the motions
/// in which the partner comes close to the active person's hand (interference).

#include <string>
#include <vector>

#include "reachcast/core/types.hpp"
#include "reachcast/io/recording.hpp"
#include "reachcast/model/human_model.hpp"

namespace reachcast {

/// The region leave-one-out holds out.
struct RegionChoice {
  int region = -1;   ///< label (scene obstacle index)
  std::string name;  ///< its obstacle name
  int count = 0;     ///< motions with this label
};

/// The held-out region for leave-one-out, from the goal region of every motion (`regions[i]`,
/// an index into `region_names`, −1 for none).
/// - `requested` non-empty: the region of that obstacle name; it must hold at least one motion.
/// - otherwise: the region with the fewest motions among those with at least 2 (ties: the
///   lowest index), so that the held-out set is a class of several reaches (the paper's seven)
///   while the training set keeps as much as possible.
/// Either way at least one motion must remain for training.
/// @throws InputError naming the region (and the valid names) when no region fits.
RegionChoice choose_held_out_region(const std::vector<int>& regions,
                                    const std::vector<std::string>& region_names,
                                    const std::string& requested);

/// Smallest distance between the partner's body points (pelvis, shoulder, elbow, wrist, palm)
/// and the active person's wrist and palm at the same frame (m). Inputs are joint centres as
/// forward_kinematics_batch gives them ((3·kNumPoints) × F, the same F for both: a pair shares
/// its frames). Same-frame distances, because interference is the partner being where the hand
/// is while it passes, not the two paths crossing at different times.
/// @throws InputError for mismatched sizes or no frame.
double partner_hand_distance(const Matrix& active_points, const Matrix& partner_points);

/// The same from the two recordings (forward kinematics of every frame).
/// @throws InputError naming both files if their frame counts differ.
double partner_hand_distance(const HumanModel& model,
                             const Recording& active,
                             const Recording& partner);

/// Indices i with distances[i] < threshold, ascending (NaN, i.e. no partner, never selected).
std::vector<int> select_interfering(const std::vector<double>& distances, double threshold);

}  // namespace reachcast
