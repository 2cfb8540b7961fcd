#include "reachcast/experiments/selection.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <map>

#include "reachcast/core/error.hpp"
#include "reachcast/model/kinematics.hpp"

namespace reachcast {

RegionChoice choose_held_out_region(const std::vector<int>& regions,
                                    const std::vector<std::string>& region_names,
                                    const std::string& requested) {
  std::map<int, int> counts;
  for (int r : regions) {
    if (r >= 0) counts[r]++;
  }
  auto names = [&] {
    std::string list;
    for (const auto& [r, c] : counts) {
      if (!list.empty()) list += ", ";
      list += (r < int(region_names.size()) ? region_names[size_t(r)] : std::to_string(r)) + " (" +
              std::to_string(c) + ")";
    }
    return list.empty() ? std::string("none") : list;
  };
  RegionChoice choice;
  if (!requested.empty()) {
    const auto it = std::find(region_names.begin(), region_names.end(), requested);
    check_input(it != region_names.end(), "--region: no obstacle named '", requested,
                "' in the scene, expected a goal region with motions: ", names());
    choice.region = int(it - region_names.begin());
    choice.count = counts.count(choice.region) ? counts[choice.region] : 0;
    check_input(choice.count > 0, "--region: no motion ends at '", requested,
                "', expected a goal region with motions: ", names());
  } else {
    for (const auto& [r, c] : counts) {
      if (c >= 2 && (choice.region < 0 || c < choice.count)) {
        choice.region = r;
        choice.count = c;
      }
    }
    check_input(choice.region >= 0,
                "leave-one-out: no goal region holds at least 2 motions (regions: ", names(),
                "), expected a data folder with repeated reaches to one region");
  }
  choice.name = choice.region < int(region_names.size()) ? region_names[size_t(choice.region)]
                                                         : std::to_string(choice.region);
  check_input(choice.count < int(regions.size()), "leave-one-out: every motion ends at '",
              choice.name, "', expected motions of other regions to train on");
  return choice;
}

double partner_hand_distance(const Matrix& active_points, const Matrix& partner_points) {
  check_input(active_points.rows() == 3 * kNumPoints && partner_points.rows() == 3 * kNumPoints,
              "partner_hand_distance: ", active_points.rows(), " and ", partner_points.rows(),
              " rows, expected ", 3 * kNumPoints, " (joint centres)");
  check_input(active_points.cols() == partner_points.cols() && active_points.cols() > 0,
              "partner_hand_distance: ", active_points.cols(), " and ", partner_points.cols(),
              " frames, expected the same number (at least 1)");
  constexpr Point kHand[] = {Point::wrist, Point::palm};
  constexpr Point kBody[] = {Point::pelvis, Point::shoulder, Point::elbow, Point::wrist,
                             Point::palm};
  double best = std::numeric_limits<double>::infinity();
  for (Index f = 0; f < active_points.cols(); ++f) {
    for (Point h : kHand) {
      const Vector3 a = active_points.block<3, 1>(3 * int(h), f);
      for (Point b : kBody) {
        best = std::min(best, (a - partner_points.block<3, 1>(3 * int(b), f)).norm());
      }
    }
  }
  return best;
}

double partner_hand_distance(const HumanModel& model,
                             const Recording& active,
                             const Recording& partner) {
  check_input(active.num_frames() == partner.num_frames(), active.path, " and ", partner.path, ": ",
              active.num_frames(), " and ", partner.num_frames(),
              " frames, expected the same time window");
  Matrix a, p;
  forward_kinematics_batch(model, active.positions, &a);
  forward_kinematics_batch(model, partner.positions, &p);
  return partner_hand_distance(a, p);
}

std::vector<int> select_interfering(const std::vector<double>& distances, double threshold) {
  std::vector<int> selected;
  for (size_t i = 0; i < distances.size(); ++i) {
    if (distances[i] < threshold) selected.push_back(int(i));  // false for NaN
  }
  return selected;
}

}  // namespace reachcast
