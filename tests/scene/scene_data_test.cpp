// Data check of the scene: the recorded reaches of the T-RO training set end on the table's
// boxes, so scene.json and the kinematic model share one world frame.
#include <algorithm>
#include <iostream>

#include <gtest/gtest.h>

#include "reachcast/scene/scene.hpp"
#include "support/data.hpp"

namespace reachcast {
namespace {

TEST(SceneData, FinalPalmsOfTrainingReachesLieOnTheBoxes) {
  REACHCAST_REQUIRE_DATA();
  const HumanModel model = HumanModel::load_default();
  const Scene scene = Scene::load((testing::shared_data() / "tro2016" / "scene.json").string());
  const auto files = testing::csv_files(testing::tro_training() / "human_one");
  ASSERT_EQ(files.size(), 73u);
  std::vector<double> distances;
  int within = 0, inside = 0;
  for (const auto& file : files) {
    const auto rows = testing::read_numbers(file);
    ASSERT_FALSE(rows.empty()) << file;
    Configuration q;
    for (int i = 0; i < kNumDof; ++i) q[i] = rows.back().at(dof_csv_columns()[i]);
    KinematicsData fk;
    forward_kinematics(model, q, &fk);
    const double d = scene.signed_distance(fk.point(Point::palm));
    distances.push_back(d);
    within += d < 0.10;
    inside += d < 0.0;
    EXPECT_LT(d, 0.10) << file.filename() << ": final palm " << fk.point(Point::palm).transpose()
                       << " is " << d << " m from the nearest box";
  }
  std::sort(distances.begin(), distances.end());
  const size_t n = distances.size();
  const double median = n % 2 ? distances[n / 2] : 0.5 * (distances[n / 2 - 1] + distances[n / 2]);
  const double fraction = double(within) / double(distances.size());
  std::cout << "final palms within 10 cm of a box: " << within << "/" << distances.size() << " ("
            << fraction << "), median distance " << median << " m, inside a box: " << inside
            << ", range [" << distances.front() << ", " << distances.back() << "] m\n";
  RecordProperty("fraction_within_10cm", std::to_string(fraction));
  RecordProperty("median_distance_m", std::to_string(median));
  RecordProperty("inside_count", std::to_string(inside));
  // Reaches end touching the boxes: some slightly inside (marker offsets), none deep inside.
  EXPECT_GT(inside, 0);
  EXPECT_GT(distances.front(), -0.05);
}

}  // namespace
}  // namespace reachcast
