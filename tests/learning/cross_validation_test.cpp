// Regulariser selection: folds by group, determinism, the criterion's known values, ties.

#include "reachcast/learning/cross_validation.hpp"

#include <cmath>
#include <map>
#include <random>
#include <set>

#include <gtest/gtest.h>

#include "reachcast/core/error.hpp"

namespace reachcast {
namespace {

/// `groups` recordings with `per_group` sub-motions each; samples cost more than their
/// demonstration under w* (plus noise), so the data carry information.
FeatureData grouped_data(int groups, int per_group, int samples, unsigned seed) {
  std::mt19937 rng(seed);
  std::normal_distribution<double> normal(0.0, 1.0);
  std::uniform_real_distribution<double> uniform(0.0, 1.0);
  const Vector w_star = (Vector(4) << 2.0, 1.0, 0.0, 0.5).finished().normalized();
  FeatureData data;
  data.names = {"a", "b", "c", "d"};
  for (int g = 0; g < groups; ++g) {
    for (int j = 0; j < per_group; ++j) {
      Vector demo(4);
      for (auto& v : demo) v = normal(rng);
      Matrix s(4, samples);
      for (int k = 0; k < samples; ++k) {
        Vector noise(4);
        for (auto& v : noise) v = 0.6 * normal(rng);
        s.col(k) = demo + (uniform(rng) - 0.1) * w_star + noise;
      }
      data.add(demo, s, 100 + 7 * g);  // arbitrary group ids
    }
  }
  return data;
}

TEST(CrossValidationTest, FoldsKeepGroupsTogetherAndAreDeterministic) {
  const FeatureData data = grouped_data(12, 3, 5, 1);
  const std::vector<int> folds = cross_validation_folds(data, 5);
  std::map<int, std::set<int>> folds_of_group;
  std::set<int> used;
  for (int d = 0; d < data.num_demonstrations(); ++d) {
    folds_of_group[data.group(d)].insert(folds[d]);
    used.insert(folds[d]);
  }
  for (const auto& [group, f] : folds_of_group) EXPECT_EQ(f.size(), 1u) << group;
  EXPECT_EQ(used, (std::set<int>{0, 1, 2, 3, 4}));
  EXPECT_EQ(cross_validation_folds(data, 5), folds);
  // More folds than groups: one group per fold.
  const FeatureData few = grouped_data(3, 2, 5, 2);
  const auto f3 = cross_validation_folds(few, 5);
  EXPECT_EQ(*std::max_element(f3.begin(), f3.end()), 2);
}

TEST(CrossValidationTest, PicksAListedRegulariserDeterministicallyForAnyThreadCount) {
  const FeatureData data = grouped_data(10, 3, 20, 3);
  CrossValidationOptions options;
  options.regularizers = {0.0, 0.1, 1.0, 10.0, 1e6};
  options.threads = 1;
  const CrossValidationResult a = cross_validate(data, options);
  ASSERT_EQ(a.status, CrossValidationResult::Status::ok) << a.brief_report();
  EXPECT_EQ(a.folds, 5);
  ASSERT_GE(a.best_index, 0);
  EXPECT_EQ(a.best_regularizer, options.regularizers[a.best_index]);
  ASSERT_EQ(a.curve.size(), options.regularizers.size());
  for (const auto& p : a.curve) {
    EXPECT_TRUE(std::isfinite(p.mean_loss));
    EXPECT_GE(a.curve[a.best_index].mean_loss, 0.0);
    EXPECT_LE(a.curve[a.best_index].mean_loss, p.mean_loss);
    EXPECT_EQ(p.fold_losses.size(), 5u);
  }
  // θ = 1e6 forces w = 0: every sample then has the demonstration's probability, so the held-out
  // loss is exactly log(1 + S) per demonstration; informative data do better.
  EXPECT_NEAR(a.curve.back().mean_loss, std::log(21.0), 1e-12);
  EXPECT_LT(a.curve[a.best_index].mean_loss, std::log(21.0));
  EXPECT_NE(a.best_regularizer, 1e6);

  options.threads = 2;
  const CrossValidationResult b = cross_validate(data, options);
  ASSERT_EQ(b.curve.size(), a.curve.size());
  for (std::size_t r = 0; r < a.curve.size(); ++r) {
    EXPECT_EQ(a.curve[r].mean_loss, b.curve[r].mean_loss);  // bit-identical
    EXPECT_EQ(a.curve[r].fold_losses, b.curve[r].fold_losses);
  }
  EXPECT_EQ(a.best_index, b.best_index);
  EXPECT_NE(a.brief_report().find("best regulariser"), std::string::npos);
}

TEST(CrossValidationTest, TiesGoToTheLargerRegulariser) {
  // Samples equal to their demonstrations: nothing to learn, every θ gives the same criterion.
  FeatureData data;
  data.names = {"a", "b"};
  for (int g = 0; g < 6; ++g) {
    const Vector demo = Vector::Constant(2, double(g));
    data.add(demo, demo.replicate(1, 4), g);
  }
  CrossValidationOptions options;
  const CrossValidationResult r = cross_validate(data, options);
  ASSERT_EQ(r.status, CrossValidationResult::Status::ok);
  EXPECT_EQ(r.best_regularizer, 100.0);
  for (const auto& p : r.curve) EXPECT_NEAR(p.mean_loss, std::log(5.0), 1e-12);
}

TEST(CrossValidationTest, OneGroupIsAStatus) {
  FeatureData data = grouped_data(1, 4, 5, 4);
  const CrossValidationResult r = cross_validate(data, {});
  EXPECT_EQ(r.status, CrossValidationResult::Status::too_few_groups);
  EXPECT_EQ(r.best_index, -1);
  CrossValidationOptions bad;
  bad.regularizers = {-1.0};
  EXPECT_THROW(cross_validate(data, bad), OptionError);
}

}  // namespace
}  // namespace reachcast
