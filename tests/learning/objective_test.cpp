// IOC objectives: gradients against central differences, independent formulas, stability.

#include "reachcast/learning/objective.hpp"

#include <cmath>
#include <random>

#include <gtest/gtest.h>

#include "reachcast/core/error.hpp"

namespace reachcast {
namespace {

/// Random data: demo d has sample_counts[d] samples.
FeatureData random_data(int num_features, const std::vector<int>& sample_counts, unsigned seed) {
  std::mt19937 rng(seed);
  std::normal_distribution<double> normal(0.0, 1.0);
  FeatureData data;
  for (int k = 0; k < num_features; ++k) data.names.push_back(std::string(1, char('a' + k)));
  for (std::size_t d = 0; d < sample_counts.size(); ++d) {
    Vector demo(num_features);
    for (auto& v : demo) v = normal(rng);
    Matrix samples(num_features, sample_counts[d]);
    for (Index c = 0; c < samples.size(); ++c)
      samples.data()[c] = demo[c % num_features] + 0.7 * normal(rng);
    data.add(demo, samples, int(d));
  }
  return data;
}

IocObjective plain_objective(Objective kind, const FeatureData& data, double theta) {
  std::vector<int> all(data.num_features());
  for (int k = 0; k < data.num_features(); ++k) all[k] = k;
  return IocObjective::from_data(kind, data, all, Vector::Ones(data.num_features()), Vector(),
                                 theta);
}

Vector central_difference(const IocObjective& objective, const Vector& w, double h) {
  Vector g(w.size());
  for (Index k = 0; k < w.size(); ++k) {
    Vector a = w, b = w;
    a[k] += h;
    b[k] -= h;
    g[k] = (objective.value(a) - objective.value(b)) / (2 * h);
  }
  return g;
}

TEST(ObjectiveTest, GradientsMatchCentralDifferences) {
  const FeatureData data = random_data(6, {5, 0, 8, 3}, 1);
  std::mt19937 rng(2);
  std::uniform_real_distribution<double> uniform(0.1, 1.5);
  for (Objective kind : {Objective::paper, Objective::original}) {
    for (double theta : {0.0, 0.3}) {
      SCOPED_TRACE(std::string(to_string(kind)) + " θ=" + std::to_string(theta));
      const IocObjective objective = plain_objective(kind, data, theta);
      for (int trial = 0; trial < 5; ++trial) {
        Vector w(6);
        for (auto& v : w) v = uniform(rng);  // w > 0: the L1 term is differentiable
        Vector g;
        objective.value(w, &g);
        const Vector fd = central_difference(objective, w, 1e-6);
        EXPECT_LT((g - fd).norm(), 1e-6 * std::max(1.0, g.norm())) << g.transpose() << "\n"
                                                                   << fd.transpose();
      }
    }
  }
}

TEST(ObjectiveTest, PaperLossAndGradientMatchTheLikelihoodDefinition) {
  const FeatureData data = random_data(5, {4, 6, 2}, 3);
  const IocObjective objective = plain_objective(Objective::paper, data, 0.0);
  const Vector w = Vector::LinSpaced(5, 0.2, 1.0);
  // −Σ_d log(e^{−w·Φ_d} / (e^{−w·Φ_d} + Σ_s e^{−w·Φ_s})) and Σ_d (Φ_d − E_p[Φ]), computed naively.
  long double loss = 0;
  Vector gradient = Vector::Zero(5);
  for (int d = 0; d < data.num_demonstrations(); ++d) {
    const Matrix all = data.phi.middleCols(data.offsets[d], data.num_samples(d) + 1);
    Vector p(all.cols());
    for (Index c = 0; c < all.cols(); ++c) p[c] = std::exp(-w.dot(all.col(c)));
    loss -= std::log((long double)(p[0] / p.sum()));
    p /= p.sum();
    gradient += data.demonstration(d) - all * p;
  }
  Vector g;
  EXPECT_NEAR(objective.value(w, &g), double(loss), 1e-12 * double(loss));
  EXPECT_LT((g - gradient).norm(), 1e-12 * std::max(1.0, gradient.norm()));
  EXPECT_GE(objective.value(w), 0.0);
}

TEST(ObjectiveTest, OriginalLossMatchesItsDefinition) {
  const FeatureData data = random_data(4, {3, 5}, 4);
  const IocObjective objective = plain_objective(Objective::original, data, 0.5);
  const Vector w = Vector::LinSpaced(4, 0.5, 2.0);
  double expected = 0.5 * w.sum();
  for (int d = 0; d < data.num_demonstrations(); ++d) {
    for (Index s = 0; s < data.num_samples(d); ++s) {
      expected += std::exp(-(w.dot(data.samples(d).col(s)) - w.dot(data.demonstration(d))));
    }
  }
  bool overflow = true;
  EXPECT_NEAR(objective.value(w, nullptr, &overflow), expected, 1e-12 * expected);
  EXPECT_FALSE(overflow);
}

TEST(ObjectiveTest, PaperLossIsStableForHugeWeights) {
  const FeatureData data = random_data(6, {50, 50, 50}, 5);
  const IocObjective objective = plain_objective(Objective::paper, data, 0.0);
  for (double magnitude : {1e4, -1e4, 1e6}) {
    const Vector w = Vector::Constant(6, magnitude);
    Vector g;
    const double value = objective.value(w, &g);
    EXPECT_TRUE(std::isfinite(value)) << magnitude;
    EXPECT_GE(value, 0.0);
    EXPECT_TRUE(g.allFinite());
    // For a large scale the log-sum-exp is its largest term: Σ_d max(0, max_s −w·ΔΦ_{d,s}).
    double largest = 0.0;
    for (int d = 0; d < data.num_demonstrations(); ++d) {
      double m = 0.0;
      for (Index s = 0; s < data.num_samples(d); ++s) {
        m = std::max(m, -w.dot(data.samples(d).col(s) - data.demonstration(d)));
      }
      largest += m;
    }
    EXPECT_NEAR(value, largest, 1e-6 * std::max(1.0, largest) + 3 * std::log(51.0));
  }
}

TEST(ObjectiveTest, OriginalLossReportsOverflowAndStaysFinite) {
  const FeatureData data = random_data(3, {20}, 6);
  const IocObjective objective = plain_objective(Objective::original, data, 0.0);
  bool overflow = false;
  Vector g;
  const double value = objective.value(Vector::Constant(3, -1e5), &g, &overflow);
  EXPECT_TRUE(overflow);
  EXPECT_TRUE(std::isfinite(value));
  EXPECT_TRUE(g.allFinite());
}

TEST(ObjectiveTest, PreparedObjectiveMatchesRawEffectiveWeights) {
  // Learned rows 0, 2, 3 scaled, row 1 fixed, row 4 neither (weight 0): the prepared objective at
  // w must equal the paper losses of the raw data under effective weights.
  const FeatureData data = random_data(5, {7, 3, 9}, 7);
  const std::vector<int> learned{0, 2, 3};
  const Vector scale = (Vector(3) << 0.5, 2.0, 0.25).finished();
  Vector fixed = Vector::Zero(5);
  fixed[1] = 1.7;
  const IocObjective objective =
      IocObjective::from_data(Objective::paper, data, learned, scale, fixed, 0.0);
  const Vector w = (Vector(3) << 0.3, 1.1, 2.0).finished();
  Vector effective = fixed;
  for (int i = 0; i < 3; ++i) effective[learned[i]] = w[i] * scale[i];
  const Vector expected = paper_demonstration_losses(data, effective);
  const Vector losses = objective.demonstration_losses(w);
  EXPECT_LT((losses - expected).norm(), 1e-12 * expected.norm());
  EXPECT_NEAR(objective.loss(w), expected.sum(), 1e-12 * expected.sum());
}

TEST(ObjectiveTest, FeatureDataSubsetAndValidation) {
  FeatureData data = random_data(3, {2, 0, 4}, 8);
  EXPECT_NO_THROW(data.validate());
  EXPECT_EQ(data.num_demonstrations(), 3);
  EXPECT_EQ(data.total_samples(), 6);
  const FeatureData sub = data.subset({2, 0});
  EXPECT_EQ(sub.num_demonstrations(), 2);
  EXPECT_EQ(sub.num_samples(0), 4);
  EXPECT_EQ(sub.groups, (std::vector<int>{2, 0}));
  EXPECT_EQ(sub.demonstration(1), data.demonstration(0));
  data.phi(1, data.offsets[2] + 2) = std::nan("");
  try {
    data.validate();
    FAIL() << "expected InputError";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("demonstration 2"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("feature b"), std::string::npos) << e.what();
  }
  EXPECT_THROW(data.add(Vector::Zero(2), Matrix(), 0), std::invalid_argument);
  EXPECT_EQ(parse_enum<Objective>("original", "objective"), Objective::original);
  EXPECT_THROW(parse_enum<Objective>("cmaes", "objective"), InputError);
}

}  // namespace
}  // namespace reachcast
