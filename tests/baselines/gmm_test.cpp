// Gaussian mixture: density against the explicit formula, EM certificates (one component = sample
// mean and population covariance, monotone objective, determinism), GMR against the conditional
// Gaussian.

#include "reachcast/baselines/gmm.hpp"

#include <cmath>
#include <numbers>

#include <gtest/gtest.h>
#include <Eigen/Dense>

#include "reachcast/core/error.hpp"
#include "reachcast/core/random.hpp"

namespace reachcast {
namespace {

Matrix random_matrix(Index rows, Index cols, RandomStream* rng) {
  Matrix m(rows, cols);
  for (Index j = 0; j < cols; ++j)
    for (Index i = 0; i < rows; ++i) m(i, j) = rng->normal();
  return m;
}

Matrix random_spd(Index d, RandomStream* rng) {
  const Matrix a = random_matrix(d, d, rng);
  return a * a.transpose() + 0.5 * Matrix::Identity(d, d);
}

// Points from well-separated clusters with correlated noise.
Matrix clustered(const Matrix& centres, Index per_cluster, double spread, RandomStream* rng) {
  const Index d = centres.rows(), k = centres.cols();
  Matrix x(d, k * per_cluster);
  for (Index c = 0; c < k; ++c) {
    const Matrix l = random_spd(d, rng).llt().matrixL();
    for (Index i = 0; i < per_cluster; ++i)
      x.col(c * per_cluster + i) = centres.col(c) + spread * l * random_matrix(d, 1, rng);
  }
  return x;
}

// log Σ π_k 𝒩(x|μ_k, Σ_k) with explicit inverse and determinant, max-shifted in log space.
double explicit_log_density(const GaussianMixture& g, const Vector& x) {
  const double d = double(g.dim());
  Vector terms(g.num_components());
  for (Index k = 0; k < g.num_components(); ++k) {
    const Matrix& s = g.covariances()[size_t(k)];
    const Vector dx = x - g.means().col(k);
    terms[k] = std::log(g.weights()[k]) - 0.5 * d * std::log(2 * std::numbers::pi) -
               0.5 * std::log(s.determinant()) - 0.5 * dx.dot(s.inverse() * dx);
  }
  const double m = terms.maxCoeff();
  return m + std::log((terms.array() - m).exp().sum());
}

GaussianMixture three_component_mixture(Index d, RandomStream* rng) {
  Vector w(3);
  w << 0.2, 0.5, 0.3;
  return GaussianMixture(w, 2.0 * random_matrix(d, 3, rng),
                         {random_spd(d, rng), random_spd(d, rng), random_spd(d, rng)});
}

TEST(GaussianMixture, LogDensityMatchesExplicitFormula) {
  RandomStream rng(3);
  const GaussianMixture g = three_component_mixture(4, &rng);
  for (int trial = 0; trial < 20; ++trial) {
    const Vector x = 3.0 * random_matrix(4, 1, &rng);
    EXPECT_NEAR(g.log_density(x), explicit_log_density(g, x), 1e-10);
  }
  // Far from every mean each density underflows; log-sum-exp keeps the value finite and exact.
  const Vector far = Vector::Constant(4, 300.0);
  const double lp = g.log_density(far);
  ASSERT_TRUE(std::isfinite(lp));
  EXPECT_NEAR(lp, explicit_log_density(g, far), 1e-9 * std::abs(lp));
  // Batch and single-point evaluations agree.
  const Matrix pts = random_matrix(4, 7, &rng);
  const Vector batch = g.log_densities(pts);
  for (Index n = 0; n < pts.cols(); ++n) EXPECT_DOUBLE_EQ(batch[n], g.log_density(pts.col(n)));
}

TEST(GaussianMixture, RejectsInvalidParameters) {
  Vector w(1);
  w << 1.0;
  Matrix not_spd = Matrix::Identity(2, 2);
  not_spd(1, 1) = -1.0;
  EXPECT_THROW(GaussianMixture(w, Matrix::Zero(2, 1), {not_spd}), InputError);
  EXPECT_THROW(GaussianMixture(w, Matrix::Zero(2, 2), {Matrix::Identity(2, 2)}), InputError);
  Vector w2(1);
  w2 << 0.5;
  EXPECT_THROW(GaussianMixture(w2, Matrix::Zero(2, 1), {Matrix::Identity(2, 2)}), InputError);
}

TEST(GaussianMixture, MarginalMatchesBlocks) {
  RandomStream rng(5);
  const GaussianMixture g = three_component_mixture(5, &rng);
  const GaussianMixture m = g.marginal(1, 3);
  ASSERT_EQ(m.dim(), 3);
  for (Index k = 0; k < 3; ++k) {
    EXPECT_EQ(m.means().col(k), g.means().col(k).segment(1, 3));
    EXPECT_EQ(m.covariances()[size_t(k)], g.covariances()[size_t(k)].block(1, 1, 3, 3));
  }
}

TEST(GmmFit, OneComponentIsSampleMeanAndPopulationCovariance) {
  RandomStream rng(11);
  const Matrix l = random_spd(3, &rng).llt().matrixL();
  Matrix x = l * random_matrix(3, 400, &rng);
  x.colwise() += Vector::LinSpaced(3, -1.0, 2.0);
  GmmFitOptions o;
  o.num_components = 1;
  o.relative_ridge = 0.0;
  o.absolute_ridge = 1e-12;
  const GmmFitResult r = fit_gaussian_mixture(x, o);
  ASSERT_EQ(r.status, GmmFitResult::Status::converged) << r.message;
  const Vector mean = x.rowwise().mean();
  const Matrix centred = x.colwise() - mean;
  const Matrix cov = centred * centred.transpose() / double(x.cols());
  EXPECT_LT((r.mixture.means().col(0) - mean).norm(), 1e-12);
  EXPECT_LT((r.mixture.covariances()[0] - cov).norm(), 1e-9 * cov.norm());
  EXPECT_NEAR(r.mixture.weights()[0], 1.0, 1e-15);
  EXPECT_NEAR(r.log_likelihood, r.mixture.log_densities(x).sum(),
              1e-9 * std::abs(r.log_likelihood));
}

TEST(GmmFit, EmNeverDecreasesTheObjective) {
  RandomStream rng(21);
  Matrix centres(3, 4);
  centres << 0, 4, 0, 4,  //
      0, 0, 4, 4,         //
      0, 1, 2, 3;
  const Matrix x = clustered(centres, 60, 0.8, &rng);
  for (int k : {2, 5, 8}) {
    GmmFitOptions o;
    o.num_components = k;
    o.tolerance = 0.0;  // run all iterations
    o.max_iterations = 60;
    o.relative_ridge = 1e-3;
    const GmmFitResult r = fit_gaussian_mixture(x, o);
    ASSERT_TRUE(r.usable()) << r.message;
    ASSERT_EQ(r.objective_history.size(), size_t(r.iterations + 1));
    for (size_t i = 1; i < r.objective_history.size(); ++i) {
      if (std::find(r.reseed_iterations.begin(), r.reseed_iterations.end(), int(i)) !=
          r.reseed_iterations.end())
        continue;
      EXPECT_GE(r.objective_history[i],
                r.objective_history[i - 1] - 1e-10 * std::abs(r.objective_history[i - 1]))
          << "K = " << k << ", iteration " << i;
    }
  }
}

TEST(GmmFit, RecoversSeparatedClusters) {
  RandomStream rng(31);
  Matrix centres(2, 3);
  centres << 0, 20, -20,  //
      0, 20, 20;
  const Matrix x = clustered(centres, 100, 0.5, &rng);
  GmmFitOptions o;
  o.num_components = 3;
  const GmmFitResult r = fit_gaussian_mixture(x, o);
  ASSERT_EQ(r.status, GmmFitResult::Status::converged) << r.message;
  for (Index c = 0; c < 3; ++c) {
    double nearest = 1e9;
    for (Index k = 0; k < 3; ++k)
      nearest = std::min(nearest, (r.mixture.means().col(k) - centres.col(c)).norm());
    EXPECT_LT(nearest, 0.5);  // 5 standard errors of a 100-point mean at spread 0.5·‖L‖
    EXPECT_NEAR(r.mixture.weights()[c], 1.0 / 3.0, 1e-6);
  }
}

TEST(GmmFit, DeterministicForASeed) {
  RandomStream rng(41);
  const Matrix x = random_matrix(3, 300, &rng);
  GmmFitOptions o;
  o.num_components = 6;
  o.seed = 7;
  const GmmFitResult a = fit_gaussian_mixture(x, o), b = fit_gaussian_mixture(x, o);
  EXPECT_EQ(a.mixture.means(), b.mixture.means());
  EXPECT_EQ(a.mixture.weights(), b.mixture.weights());
  EXPECT_EQ(a.objective_history, b.objective_history);
}

TEST(GmmFit, DuplicatedPointsAndMoreComponentsThanDistinctPoints) {
  // 5 distinct points repeated: components beyond 5 have nothing to explain and are re-seeded;
  // the fit must stay usable and finite.
  RandomStream rng(51);
  const Matrix base = random_matrix(2, 5, &rng);
  Matrix x(2, 50);
  for (Index i = 0; i < 50; ++i) x.col(i) = base.col(i % 5);
  GmmFitOptions o;
  o.num_components = 8;
  o.max_iterations = 30;
  o.absolute_ridge = 1e-6;
  const GmmFitResult r = fit_gaussian_mixture(x, o);
  ASSERT_TRUE(r.usable()) << r.message;
  EXPECT_TRUE(r.mixture.means().allFinite());
  EXPECT_TRUE(std::isfinite(r.log_likelihood));
  EXPECT_EQ(r.mixture.num_components(), 8);
}

TEST(GmmFit, RejectsInvalidInput) {
  Matrix x = Matrix::Zero(2, 10);
  x(1, 3) = std::nan("");
  GmmFitOptions o;
  EXPECT_THROW(fit_gaussian_mixture(x, o), InputError);
  EXPECT_THROW(fit_gaussian_mixture(Matrix(2, 0), o), InputError);
  o.num_components = 0;
  EXPECT_THROW(fit_gaussian_mixture(Matrix::Zero(2, 10), o), OptionError);
}

TEST(Gmr, OneComponentEqualsTheConditionalGaussian) {
  RandomStream rng(61);
  const Index d = 5;
  const Matrix s = random_spd(d, &rng);
  const Vector mu = random_matrix(d, 1, &rng);
  Vector w(1);
  w << 1.0;
  const GaussianMixture g(w, mu, {s});
  for (Index in : {1, 2}) {
    const Index out = d - in;
    const Matrix inputs = random_matrix(in, 4, &rng);
    const GmrResult r = gaussian_mixture_regression(g, inputs);
    const Matrix sxx_inv = s.topLeftCorner(in, in).inverse();
    const Matrix syx = s.block(in, 0, out, in);
    const Matrix cond = s.bottomRightCorner(out, out) - syx * sxx_inv * syx.transpose();
    for (Index t = 0; t < inputs.cols(); ++t) {
      const Vector expected = mu.tail(out) + syx * sxx_inv * (inputs.col(t) - mu.head(in));
      EXPECT_LT((r.means.col(t) - expected).norm(), 1e-10);
      EXPECT_LT((r.covariances[size_t(t)] - cond).norm(), 1e-10);
    }
  }
}

TEST(Gmr, MixtureEqualsTheWeightedConditionals) {
  RandomStream rng(71);
  const GaussianMixture g = three_component_mixture(3, &rng);
  const Matrix inputs = random_matrix(1, 5, &rng);
  const GmrResult r = gaussian_mixture_regression(g, inputs);
  for (Index t = 0; t < inputs.cols(); ++t) {
    const double x = inputs(0, t);
    Vector h(3);
    std::vector<Vector> m(3);
    std::vector<Matrix> c(3);
    for (Index k = 0; k < 3; ++k) {
      const Matrix& s = g.covariances()[size_t(k)];
      const Vector& mu = g.means().col(k);
      h[k] = g.weights()[k] * std::exp(-0.5 * (x - mu[0]) * (x - mu[0]) / s(0, 0)) /
             std::sqrt(2 * std::numbers::pi * s(0, 0));
      m[size_t(k)] = mu.tail(2) + s.block(1, 0, 2, 1) / s(0, 0) * (x - mu[0]);
      c[size_t(k)] =
          s.bottomRightCorner(2, 2) - s.block(1, 0, 2, 1) * s.block(0, 1, 1, 2) / s(0, 0);
    }
    h /= h.sum();
    Vector mean = Vector::Zero(2);
    for (Index k = 0; k < 3; ++k) mean += h[k] * m[size_t(k)];
    Matrix cov = -mean * mean.transpose();
    for (Index k = 0; k < 3; ++k)
      cov += h[k] * (c[size_t(k)] + m[size_t(k)] * m[size_t(k)].transpose());
    EXPECT_LT((r.means.col(t) - mean).norm(), 1e-10);
    EXPECT_LT((r.covariances[size_t(t)] - cov).norm(), 1e-10);
    // A covariance of a mixture is positive semi-definite.
    EXPECT_GT(Eigen::SelfAdjointEigenSolver<Matrix>(r.covariances[size_t(t)]).eigenvalues()[0], 0);
  }
}

TEST(Gmr, RejectsInvalidInputs) {
  RandomStream rng(81);
  const GaussianMixture g = three_component_mixture(3, &rng);
  EXPECT_THROW(gaussian_mixture_regression(g, Matrix::Zero(3, 2)), InputError);
  EXPECT_THROW(gaussian_mixture_regression(g, Matrix::Zero(0, 2)), InputError);
}

}  // namespace
}  // namespace reachcast
