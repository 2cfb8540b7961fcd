// Weight learning: known optimum recovered, optimality conditions, L1 sparsity, degenerate data.

#include "reachcast/learning/ioc.hpp"

#include <cmath>
#include <iostream>
#include <random>

#include <gtest/gtest.h>

#include "reachcast/core/error.hpp"

namespace reachcast {
namespace {

/// Demonstrations that are optimal under w*: Φ_{d,s} = Φ_d + a·w*/‖w*‖ + orthogonal noise, a > 0,
/// so every sample costs more than its demonstration under w* (and under nothing orthogonal).
FeatureData synthetic_optimum(const Vector& w_star, int demos, int samples, unsigned seed) {
  std::mt19937 rng(seed);
  std::normal_distribution<double> normal(0.0, 1.0);
  std::uniform_real_distribution<double> uniform(0.05, 1.0);
  const Index f = w_star.size();
  const Vector u = w_star.normalized();
  FeatureData data;
  for (Index k = 0; k < f; ++k) data.names.push_back(std::string(1, char('a' + k)));
  for (int d = 0; d < demos; ++d) {
    Vector demo(f);
    for (auto& v : demo) v = 3.0 + normal(rng);
    Matrix s(f, samples);
    for (int j = 0; j < samples; ++j) {
      Vector noise(f);
      for (auto& v : noise) v = 0.5 * normal(rng);
      noise -= noise.dot(u) * u;
      s.col(j) = demo + uniform(rng) * u + noise;
    }
    data.add(demo, s, d);
  }
  return data;
}

double cosine(const Vector& a, const Vector& b) { return a.dot(b) / (a.norm() * b.norm()); }

/// Objective of a result, rebuilt from its normalisation (learned rows only).
IocObjective rebuild(const FeatureData& data, const IocResult& r, const IocOptions& o) {
  std::vector<int> learned;
  Vector scale(Index(r.learned.size()));
  for (const auto& name : r.learned) {
    const int k = int(std::find(data.names.begin(), data.names.end(), name) - data.names.begin());
    scale[Index(learned.size())] = r.normalization.scale[k];
    learned.push_back(k);
  }
  return IocObjective::from_data(o.objective, data, learned, scale, Vector(), o.regularizer);
}

TEST(IocTest, RecoversAKnownCostDirection) {
  const Vector w_star = (Vector(5) << 3.0, 1.0, 0.0, 2.0, 0.5).finished();
  const FeatureData data = synthetic_optimum(w_star, 30, 40, 11);
  for (Objective kind : {Objective::paper, Objective::original}) {
    for (bool nonnegative : {true, false}) {
      SCOPED_TRACE(std::string(to_string(kind)) + (nonnegative ? " w≥0" : " free"));
      IocOptions options;
      options.objective = kind;
      options.nonnegative = nonnegative;
      options.regularizer = 0.01;
      const IocResult r = learn_weights(data, options);
      ASSERT_TRUE(r.usable()) << r.brief_report();
      std::cout << "[ ioc      ] " << r.brief_report() << "; cosine "
                << cosine(r.effective_weights(), w_star) << "\n";
      EXPECT_TRUE(r.weights.allFinite());
      EXPECT_EQ(r.solver, nonnegative ? "lbfgsb" : "owlqn");
      // Compare on raw features: the effective weights are the learned cost.
      EXPECT_GT(cosine(r.effective_weights(), w_star), 0.9) << r.effective_weights().transpose();
    }
  }
}

TEST(IocTest, BoundedSolutionSatisfiesTheOptimalityConditions) {
  // A cost direction with a negative component: with w ≥ 0 that weight sits at its bound.
  const Vector w_star = (Vector(6) << 2.0, -1.0, 1.0, 0.0, 3.0, 0.5).finished();
  const FeatureData data = synthetic_optimum(w_star, 25, 30, 12);
  for (Objective kind : {Objective::paper, Objective::original}) {
    SCOPED_TRACE(to_string(kind));
    IocOptions options;
    options.objective = kind;
    options.regularizer = 0.05;
    options.upper_bound = 5.0;  // some weights may sit at the upper bound too
    const IocResult r = learn_weights(data, options);
    ASSERT_EQ(r.status, IocResult::Status::converged) << r.brief_report();
    std::cout << "[ ioc      ] " << r.brief_report() << "\n  w = " << r.weights.transpose() << "\n";
    const IocObjective objective = rebuild(data, r, options);
    Vector w(Index(r.learned.size()));
    for (Index i = 0; i < w.size(); ++i) {
      w[i] = r.weights[std::find(r.names.begin(), r.names.end(), r.learned[i]) - r.names.begin()];
    }
    Vector g;
    objective.loss(w, &g);
    g.array() += options.regularizer;  // θ·Σw for w ≥ 0
    // Gradient scale: the loss gradient at the start point w = 1.
    Vector g0;
    objective.loss(Vector::Ones(w.size()), &g0);
    const double scale = std::max(1.0, g0.lpNorm<Eigen::Infinity>());
    int at_lower = 0;
    for (Index k = 0; k < w.size(); ++k) {
      SCOPED_TRACE(k);
      ASSERT_GE(w[k], 0.0);
      ASSERT_LE(w[k], options.upper_bound);
      if (w[k] == 0.0) {
        ++at_lower;
        EXPECT_GE(g[k], -1e-5 * scale);
      } else if (w[k] == options.upper_bound) {
        EXPECT_LE(g[k], 1e-5 * scale);
      } else {
        EXPECT_NEAR(g[k], 0.0, 1e-5 * scale);
      }
    }
    EXPECT_GE(at_lower, 1);  // the negative direction of w*
    EXPECT_NEAR(r.objective, objective.value(w), 1e-12 * std::abs(r.objective));
  }
}

TEST(IocTest, OwlqnWithALargeRegulariserGivesExactZeros) {
  const Vector w_star = (Vector(5) << 3.0, 1.0, 0.0, 2.0, 0.5).finished();
  const FeatureData data = synthetic_optimum(w_star, 20, 30, 13);
  IocOptions options;
  options.nonnegative = false;
  options.regularizer = 1e4;  // far above any gradient of the loss at w = 0
  const IocResult r = learn_weights(data, options);
  EXPECT_TRUE(r.usable()) << r.brief_report();
  EXPECT_EQ(r.solver, "owlqn");
  for (const auto& name : r.learned) {
    const auto k = std::find(r.names.begin(), r.names.end(), name) - r.names.begin();
    EXPECT_EQ(r.weights[k], 0.0) << name;
  }
  // A moderate θ keeps the informative weights and is sparser than θ = 0.
  options.regularizer = 0.0;
  const IocResult free = learn_weights(data, options);
  EXPECT_EQ(free.solver, "lbfgsb");  // free signs without L1: bounded L-BFGS-B
  EXPECT_TRUE(free.weights.allFinite());
  EXPECT_LE(free.weights.cwiseAbs().maxCoeff(), options.upper_bound);
}

TEST(IocTest, DegenerateDataGiveAStatusAndFiniteWeights) {
  FeatureData zeros;
  zeros.names = {"a", "b", "obstacle/penetration"};
  for (int d = 0; d < 4; ++d) zeros.add(Vector::Zero(3), Matrix::Zero(3, 10), d);
  IocResult r = learn_weights(zeros);
  EXPECT_EQ(r.status, IocResult::Status::no_learnable_features) << r.brief_report();
  EXPECT_TRUE(r.weights.allFinite());
  EXPECT_EQ(r.weights[0], 0.0);
  EXPECT_EQ(r.weights[2], 1000.0);  // fixed weight kept
  EXPECT_EQ(r.normalization.zero_range.size(), 2u);
  EXPECT_FALSE(r.usable());

  // Samples equal to their demonstrations, demonstrations differing: ΔΦ = 0, nothing ranks.
  FeatureData equal;
  equal.names = {"a", "b"};
  for (int d = 0; d < 4; ++d) {
    const Vector demo = Vector::Constant(2, double(d));
    equal.add(demo, demo.replicate(1, 5), d);
  }
  for (bool nonnegative : {true, false}) {
    IocOptions options;
    options.nonnegative = nonnegative;
    r = learn_weights(equal, options);
    EXPECT_TRUE(r.weights.allFinite()) << r.brief_report();
    EXPECT_TRUE(std::isfinite(r.objective));
    EXPECT_FALSE(r.message.empty());
  }

  FeatureData none;
  none.names = {"a"};
  none.add(Vector::Ones(1), Matrix(1, 0), 0);
  r = learn_weights(none);
  EXPECT_EQ(r.status, IocResult::Status::no_samples);
  EXPECT_TRUE(r.weights.allFinite());
  EXPECT_NE(r.brief_report().find("no_samples"), std::string::npos);
}

TEST(IocTest, FixedFeaturesAreNotLearnedAndWeightsFileRoundTrips) {
  const Vector w_star = (Vector(4) << 1.0, 2.0, 0.5, 1.0).finished();
  FeatureData data = synthetic_optimum(w_star, 10, 20, 14);
  data.names[3] = "obstacle/penetration";
  IocOptions options;
  options.fixed_weights = {{"obstacle/penetration", 7.0}};
  const IocResult r = learn_weights(data, options);
  ASSERT_TRUE(r.usable()) << r.brief_report();
  EXPECT_EQ(r.fixed, std::vector<std::string>{"obstacle/penetration"});
  EXPECT_EQ(r.learned.size(), 3u);
  EXPECT_EQ(r.weights[3], 7.0);
  EXPECT_EQ(r.normalization.scale[3], 1.0);
  const FeatureWeights file = r.feature_weights();
  EXPECT_EQ(file.weights.at("obstacle/penetration"), 7.0);
  EXPECT_EQ(file.normalization.mode, FeatureNormalization::Mode::range);

  IocOptions bad;
  bad.tolerance = 0.0;
  EXPECT_THROW(learn_weights(data, bad), OptionError);
}

}  // namespace
}  // namespace reachcast

namespace reachcast {
namespace {

// A feature that varies between demonstrations but never between a demonstration and its samples
// carries no information about the cost: it must get weight 0, not keep its start value.
TEST(IocTest, FeatureConstantWithinEveryDemonstrationGetsNoWeight) {
  Vector w_star(3);
  w_star << 1.0, 2.0, 0.0;
  FeatureData data = synthetic_optimum(w_star, 12, 20, 21);
  for (int d = 0; d < data.num_demonstrations(); ++d) {
    const double value = 1.0 + d;  // differs between demonstrations: nonzero range
    data.phi.block(2, data.offsets[d], 1, data.num_samples(d) + 1).setConstant(value);
  }
  const IocResult r = learn_weights(data, IocOptions{});
  ASSERT_TRUE(r.usable()) << r.brief_report();
  EXPECT_EQ(r.weights[2], 0.0);
  EXPECT_GT(r.weights[0], 0.0);
  EXPECT_NE(std::find(r.normalization.zero_range.begin(), r.normalization.zero_range.end(), "c"),
            r.normalization.zero_range.end());
}

}  // namespace
}  // namespace reachcast
