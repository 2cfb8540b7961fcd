#include "reachcast/baselines/gmm.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <utility>

#include <Eigen/Cholesky>

#include "reachcast/core/error.hpp"
#include "reachcast/core/random.hpp"

namespace reachcast {

namespace {

constexpr double kLog2Pi = 1.8378770664093454836;  // log(2π)

// log Σ_i exp(v_i), stable for any magnitudes; −∞ for an all −∞ input.
double log_sum_exp(const Eigen::Ref<const Vector>& v) {
  const double m = v.maxCoeff();
  if (!std::isfinite(m)) return m;
  return m + std::log((v.array() - m).exp().sum());
}

}  // namespace

// ---------------------------------------------------------------------------------------------
// GaussianMixture

GaussianMixture::GaussianMixture(Vector weights, Matrix means, std::vector<Matrix> covariances)
    : weights_(std::move(weights)), means_(std::move(means)), covariances_(std::move(covariances)) {
  const Index k = weights_.size(), d = means_.rows();
  check_input(k > 0, "GaussianMixture: weights: found 0 components, expected at least 1");
  check_input(d > 0, "GaussianMixture: means: found 0 rows, expected the dimension D >= 1");
  check_input(means_.cols() == k, "GaussianMixture: means: found ", means_.cols(),
              " columns, expected one per weight (", k, ")");
  check_input(Index(covariances_.size()) == k, "GaussianMixture: covariances: found ",
              covariances_.size(), " matrices, expected one per weight (", k, ")");
  check_input(weights_.allFinite() && weights_.minCoeff() >= 0.0,
              "GaussianMixture: weights: found a negative or non-finite weight, expected >= 0");
  const double total = weights_.sum();
  check_input(std::abs(total - 1.0) <= 1e-9, "GaussianMixture: weights: found sum ", total,
              ", expected 1");
  weights_ /= total;
  check_input(means_.allFinite(), "GaussianMixture: means: found a non-finite value");
  cholesky_.resize(size_t(k));
  log_norm_.resize(k);
  for (Index c = 0; c < k; ++c) {
    Matrix& s = covariances_[size_t(c)];
    check_input(s.rows() == d && s.cols() == d, "GaussianMixture: covariances[", c, "]: found ",
                s.rows(), "x", s.cols(), ", expected ", d, "x", d);
    check_input(s.allFinite(), "GaussianMixture: covariances[", c, "]: found a non-finite value");
    const double scale = std::max(s.cwiseAbs().maxCoeff(), std::numeric_limits<double>::min());
    check_input((s - s.transpose()).cwiseAbs().maxCoeff() <= 1e-9 * scale,
                "GaussianMixture: covariances[", c,
                "]: found an asymmetric matrix, expected "
                "a symmetric one");
    s = 0.5 * (s + s.transpose());
    Eigen::LLT<Matrix> llt(s);
    if (llt.info() == Eigen::Success) cholesky_[size_t(c)] = llt.matrixL();
    check_input(llt.info() == Eigen::Success && cholesky_[size_t(c)].diagonal().minCoeff() > 0,
                "GaussianMixture: covariances[", c,
                "]: found a matrix that is not positive definite, expected an SPD matrix");
    const double half_log_det = cholesky_[size_t(c)].diagonal().array().log().sum();
    log_norm_[c] = std::log(weights_[c]) - 0.5 * double(d) * kLog2Pi - half_log_det;
  }
}

void GaussianMixture::weighted_component_log_densities(const Eigen::Ref<const Matrix>& points,
                                                       Matrix* out) const {
  check_input(points.rows() == dim(), "GaussianMixture: points: found ", points.rows(),
              " rows, expected the dimension ", dim());
  out->resize(num_components(), points.cols());
  Matrix y(points.rows(), points.cols());
  for (Index c = 0; c < num_components(); ++c) {
    y = points.colwise() - means_.col(c);
    cholesky_[size_t(c)].triangularView<Eigen::Lower>().solveInPlace(y);
    out->row(c) = (log_norm_[c] - 0.5 * y.colwise().squaredNorm().array()).matrix();
  }
}

Vector GaussianMixture::log_densities(const Eigen::Ref<const Matrix>& points) const {
  Matrix r;
  weighted_component_log_densities(points, &r);
  Vector out(points.cols());
  for (Index n = 0; n < points.cols(); ++n) out[n] = log_sum_exp(r.col(n));
  return out;
}

double GaussianMixture::log_density(const Eigen::Ref<const Vector>& x) const {
  return log_densities(x)[0];
}

GaussianMixture GaussianMixture::marginal(Index first, Index count) const {
  check_argument(first >= 0 && count > 0 && first + count <= dim(),
                 "GaussianMixture::marginal: "
                 "dimensions [",
                 first, ", ", first + count, ") outside [0, ", dim(), ")");
  std::vector<Matrix> cov;
  cov.reserve(covariances_.size());
  for (const Matrix& s : covariances_) cov.push_back(s.block(first, first, count, count));
  return GaussianMixture(weights_, means_.middleRows(first, count), std::move(cov));
}

// ---------------------------------------------------------------------------------------------
// EM

void GmmFitOptions::validate() const {
  auto check = [](bool ok, const char* field, double value, const char* constraint) {
    check_option(ok, "GmmFitOptions::", field, " = ", value, ". Violated constraint: ", constraint);
  };
  check(num_components >= 1, "num_components", num_components, "num_components >= 1");
  check(max_iterations >= 0, "max_iterations", max_iterations, "max_iterations >= 0");
  check(std::isfinite(tolerance) && tolerance >= 0, "tolerance", tolerance, "tolerance >= 0");
  check(kmeans_iterations >= 0, "kmeans_iterations", kmeans_iterations, "kmeans_iterations >= 0");
  check(std::isfinite(relative_ridge) && relative_ridge >= 0, "relative_ridge", relative_ridge,
        "relative_ridge >= 0");
  check(std::isfinite(absolute_ridge) && absolute_ridge >= 0, "absolute_ridge", absolute_ridge,
        "absolute_ridge >= 0");
  check(std::isfinite(min_component_points) && min_component_points >= 0, "min_component_points",
        min_component_points, "min_component_points >= 0");
}

const char* to_string(GmmFitResult::Status status) {
  switch (status) {
    case GmmFitResult::Status::converged:
      return "converged";
    case GmmFitResult::Status::iteration_limit:
      return "iteration_limit";
    case GmmFitResult::Status::failed:
      return "failed";
  }
  return "unknown";
}

namespace {

// Squared distances (K × N) between centres (D × K) and points (D × N).
void squared_distances(const Matrix& centres,
                       const Eigen::Ref<const Matrix>& x,
                       const Vector& x_norms,
                       Matrix* out) {
  out->noalias() = -2.0 * centres.transpose() * x;
  out->colwise() += centres.colwise().squaredNorm().transpose();
  out->rowwise() += x_norms.transpose();
  *out = out->cwiseMax(0.0);
}

// k-means++ seeding (Arthur & Vassilvitskii 2007) then Lloyd iterations. Returns the centres and
// the assignment; every cluster keeps at least one point (an emptied cluster takes the point
// farthest from its centre among clusters with more than one point).
void kmeans(const Eigen::Ref<const Matrix>& x,
            int k,
            int iterations,
            RandomStream* rng,
            Matrix* centres,
            std::vector<int>* assignment) {
  const Index n = x.cols();
  const Vector x_norms = x.colwise().squaredNorm().transpose();
  centres->resize(x.rows(), k);
  Vector d2 = Vector::Constant(n, std::numeric_limits<double>::infinity());
  std::vector<char> chosen(size_t(n), 0);
  Index pick = std::min<Index>(n - 1, Index(rng->uniform() * double(n)));
  for (int c = 0; c < k; ++c) {
    if (c > 0) {
      const double total = d2.sum();
      pick = -1;
      if (total > 0) {
        double u = rng->uniform() * total;
        for (Index i = 0; i < n; ++i) {
          if (d2[i] <= 0) continue;
          pick = i;
          u -= d2[i];
          if (u < 0) break;
        }
      }
      if (pick < 0) {  // all remaining points coincide with centres: first unused index
        for (Index i = 0; i < n && pick < 0; ++i)
          if (!chosen[size_t(i)]) pick = i;
      }
    }
    chosen[size_t(pick)] = 1;
    centres->col(c) = x.col(pick);
    d2 = d2.cwiseMin((x.colwise() - x.col(pick)).colwise().squaredNorm().transpose());
  }

  Matrix dist;
  assignment->assign(size_t(n), 0);
  std::vector<Index> counts(static_cast<size_t>(k));
  for (int it = 0; it <= iterations; ++it) {
    squared_distances(*centres, x, x_norms, &dist);
    std::fill(counts.begin(), counts.end(), 0);
    for (Index i = 0; i < n; ++i) {
      Index best;
      dist.col(i).minCoeff(&best);
      (*assignment)[size_t(i)] = int(best);
      ++counts[size_t(best)];
    }
    for (int c = 0; c < k; ++c) {
      if (counts[size_t(c)] > 0) continue;
      Index far = -1;
      double far_d = -1;
      for (Index i = 0; i < n; ++i) {
        const int a = (*assignment)[size_t(i)];
        if (counts[size_t(a)] > 1 && dist(a, i) > far_d) far_d = dist(a, i), far = i;
      }
      if (far < 0) continue;  // fewer distinct assignments possible than clusters
      --counts[size_t((*assignment)[size_t(far)])];
      (*assignment)[size_t(far)] = c;
      counts[size_t(c)] = 1;
    }
    centres->setZero();
    for (Index i = 0; i < n; ++i) centres->col((*assignment)[size_t(i)]) += x.col(i);
    for (int c = 0; c < k; ++c)
      if (counts[size_t(c)] > 0) centres->col(c) /= double(counts[size_t(c)]);
  }
}

// Σ = (S + λI)/N_k with S = Σ_n γ_n (x_n − μ)(x_n − μ)ᵀ. Points with γ_n ≤ 1e-12 are skipped:
// with many components the responsibilities are sparse, and their share of S is below rounding.
// `buffer` is reused between calls.
Matrix weighted_covariance(const Eigen::Ref<const Matrix>& x,
                           const Vector& mean,
                           const Eigen::Ref<const Eigen::RowVectorXd>& gamma,
                           double total,
                           double ridge,
                           Matrix* buffer) {
  constexpr double kNegligible = 1e-12;
  const Index d = x.rows();
  Index m = 0;
  for (Index i = 0; i < x.cols(); ++i) m += gamma[i] > kNegligible;
  buffer->resize(d, m);
  for (Index i = 0, j = 0; i < x.cols(); ++i) {
    if (gamma[i] > kNegligible) buffer->col(j++) = (x.col(i) - mean) * std::sqrt(gamma[i]);
  }
  Matrix s = Matrix::Zero(d, d);
  s.selfadjointView<Eigen::Lower>().rankUpdate(*buffer);
  Matrix full = s.selfadjointView<Eigen::Lower>();
  full.diagonal().array() += ridge;
  return full / total;
}

// −½ λ Σ_k tr Σ_k⁻¹, with tr Σ⁻¹ = ‖L⁻¹‖²_F.
double log_prior(const GaussianMixture& g, double ridge) {
  if (ridge == 0) return 0;
  double sum = 0;
  for (Index c = 0; c < g.num_components(); ++c) {
    Matrix inv = Matrix::Identity(g.dim(), g.dim());
    g.cholesky(c).triangularView<Eigen::Lower>().solveInPlace(inv);
    sum += inv.squaredNorm();
  }
  return -0.5 * ridge * sum;
}

}  // namespace

GmmFitResult fit_gaussian_mixture(const Eigen::Ref<const Matrix>& points,
                                  const GmmFitOptions& options) {
  options.validate();
  const Index d = points.rows(), n = points.cols();
  check_input(d > 0, "fit_gaussian_mixture: points: found 0 rows, expected the dimension D >= 1");
  check_input(n > 0, "fit_gaussian_mixture: points: found 0 columns, expected at least 1 point");
  check_input(points.allFinite(), "fit_gaussian_mixture: points: found a non-finite value");
  const int k = int(std::min<Index>(options.num_components, n));

  GmmFitResult result;
  const Vector data_mean = points.rowwise().mean();
  const double data_trace = (points.colwise() - data_mean).squaredNorm() / double(n);
  const double ridge = options.relative_ridge * data_trace / double(d) + options.absolute_ridge;
  result.ridge = ridge;

  RandomStream rng(options.seed, 0x676d6d);  // "gmm"
  Matrix centres;
  std::vector<int> assignment;
  kmeans(points, k, options.kmeans_iterations, &rng, &centres, &assignment);

  // Initial mixture from the hard clusters.
  Matrix buffer;
  Vector weights = Vector::Zero(k);
  std::vector<Matrix> cov(static_cast<size_t>(k));
  {
    Matrix hard = Matrix::Zero(k, n);
    for (Index i = 0; i < n; ++i) hard(assignment[size_t(i)], i) = 1.0;
    for (int c = 0; c < k; ++c) {
      const double count = hard.row(c).sum();
      weights[c] = count / double(n);
      cov[size_t(c)] = weighted_covariance(points, centres.col(c), hard.row(c),
                                           std::max(count, 1.0), ridge, &buffer);
    }
  }
  // Clusters left without point (only with duplicated points) get a tiny weight.
  weights = weights.cwiseMax(1e-12);
  weights /= weights.sum();

  auto build = [&](Vector w, Matrix m, std::vector<Matrix> s) -> bool {
    try {
      result.mixture = GaussianMixture(std::move(w), std::move(m), std::move(s));
      return true;
    } catch (const InputError& e) {
      result.status = GmmFitResult::Status::failed;
      result.message = std::string("covariance not positive definite: ") + e.what() +
                       "; increase relative_ridge or absolute_ridge";
      return false;
    }
  };
  if (!build(weights, centres, cov)) return result;

  Matrix log_r;
  Vector log_p(n);
  Matrix gamma(k, n);
  bool reseeded_last = false;
  for (int it = 0;; ++it) {
    // E step on the current mixture.
    result.mixture.weighted_component_log_densities(points, &log_r);
    for (Index i = 0; i < n; ++i) log_p[i] = log_sum_exp(log_r.col(i));
    result.log_likelihood = log_p.sum();
    const double objective = result.log_likelihood + log_prior(result.mixture, ridge);
    result.objective_history.push_back(objective);
    result.iterations = it;
    if (it > 0 && !reseeded_last) {
      const double previous = result.objective_history[size_t(it - 1)];
      if (std::abs(objective - previous) <= options.tolerance * std::abs(objective)) {
        result.status = GmmFitResult::Status::converged;
        break;
      }
    }
    if (it == options.max_iterations) {
      result.status = GmmFitResult::Status::iteration_limit;
      break;
    }
    gamma = (log_r.rowwise() - log_p.transpose()).array().exp();

    // M step.
    const Vector nk = gamma.rowwise().sum();
    Matrix means(d, k);
    std::vector<Matrix> covs(static_cast<size_t>(k));
    std::vector<int> empty;
    for (int c = 0; c < k; ++c) {
      if (nk[c] < options.min_component_points || nk[c] <= 0) {
        empty.push_back(c);
        continue;
      }
      means.col(c) = points * gamma.row(c).transpose() / nk[c];
      covs[size_t(c)] =
          weighted_covariance(points, means.col(c), gamma.row(c), nk[c], ridge, &buffer);
    }
    Vector w = nk / double(n);
    reseeded_last = !empty.empty();
    if (reseeded_last) {
      // Deterministic re-seeding: the worst-explained points become the new means, with the
      // covariance of the heaviest component and an average weight.
      Index heaviest;
      nk.maxCoeff(&heaviest);
      std::vector<Index> order(static_cast<size_t>(n));
      for (Index i = 0; i < n; ++i) order[size_t(i)] = i;
      std::partial_sort(order.begin(),
                        order.begin() + Index(std::min<size_t>(empty.size(), size_t(n))),
                        order.end(), [&](Index a, Index b) { return log_p[a] < log_p[b]; });
      for (size_t e = 0; e < empty.size(); ++e) {
        const int c = empty[e];
        means.col(c) = points.col(order[std::min(e, size_t(n - 1))]);
        covs[size_t(c)] = covs[size_t(heaviest)];
        w[c] = 1.0 / double(k);
      }
      w /= w.sum();
      result.reseeded += int(empty.size());
      result.reseed_iterations.push_back(it + 1);
    }
    if (!build(std::move(w), std::move(means), std::move(covs))) {
      result.iterations = it + 1;
      return result;
    }
  }
  result.message = std::string(to_string(result.status)) + " after " +
                   std::to_string(result.iterations) + " iterations, " + std::to_string(k) +
                   " components, log-likelihood " + std::to_string(result.log_likelihood);
  return result;
}

// ---------------------------------------------------------------------------------------------
// GMR

GmrResult gaussian_mixture_regression(const GaussianMixture& mixture,
                                      const Eigen::Ref<const Matrix>& inputs) {
  const Index in = inputs.rows(), d = mixture.dim(), out = d - in, k = mixture.num_components();
  check_input(in > 0 && in < d, "gaussian_mixture_regression: inputs: found ", in,
              " rows, expected between 1 and ", d - 1, " (the mixture has ", d, " dimensions)");
  check_input(inputs.allFinite(), "gaussian_mixture_regression: inputs: found a non-finite value");

  // Per component: A_k = Σ_yx Σ_xx⁻¹ and Σ_yy|x = Σ_yy − A_k Σ_xy. The Cholesky factor of Σ_xx
  // is the leading block of L_k since x comes first.
  std::vector<Matrix> gain(static_cast<size_t>(k)), cond(static_cast<size_t>(k));
  Vector log_norm(k);
  for (Index c = 0; c < k; ++c) {
    const Matrix& s = mixture.covariances()[size_t(c)];
    const auto lxx = mixture.cholesky(c).topLeftCorner(in, in);
    Matrix a_t = s.block(0, in, in, out);  // Σ_xy; A_kᵀ = Σ_xx⁻¹ Σ_xy
    lxx.triangularView<Eigen::Lower>().solveInPlace(a_t);
    lxx.transpose().triangularView<Eigen::Upper>().solveInPlace(a_t);
    gain[size_t(c)] = a_t.transpose();
    cond[size_t(c)] = s.block(in, in, out, out) - gain[size_t(c)] * s.block(0, in, in, out);
    cond[size_t(c)] = 0.5 * (cond[size_t(c)] + cond[size_t(c)].transpose());
    log_norm[c] = std::log(mixture.weights()[c]) - 0.5 * double(in) * kLog2Pi -
                  lxx.diagonal().array().log().sum();
  }

  const Index t_count = inputs.cols();
  GmrResult result;
  result.means.resize(out, t_count);
  result.covariances.resize(static_cast<size_t>(t_count));
  Vector log_h(k), h(k);
  Matrix m(out, k);
  Vector dx(in);
  for (Index t = 0; t < t_count; ++t) {
    for (Index c = 0; c < k; ++c) {
      dx = inputs.col(t) - mixture.means().col(c).head(in);
      m.col(c) = mixture.means().col(c).tail(out) + gain[size_t(c)] * dx;
      mixture.cholesky(c).topLeftCorner(in, in).triangularView<Eigen::Lower>().solveInPlace(dx);
      log_h[c] = log_norm[c] - 0.5 * dx.squaredNorm();
    }
    h = (log_h.array() - log_sum_exp(log_h)).exp();
    const Vector mean = m * h;
    Matrix cv = Matrix::Zero(out, out);
    for (Index c = 0; c < k; ++c) {
      const Vector dm = m.col(c) - mean;  // Σ h_k m_k m_kᵀ − m̄ m̄ᵀ = Σ h_k (m_k − m̄)(m_k − m̄)ᵀ
      cv.noalias() += h[c] * (cond[size_t(c)] + dm * dm.transpose());
    }
    result.means.col(t) = mean;
    result.covariances[size_t(t)] = cv;
  }
  return result;
}

}  // namespace reachcast
