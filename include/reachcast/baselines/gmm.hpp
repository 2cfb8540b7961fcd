#pragma once
/// Gaussian mixture models: density, EM fitting with k-means++ initialisation, and Gaussian
/// mixture regression (GMR), for the GMM-GMR prediction baseline of the T-RO 2016 comparison.

#include <cstdint>
#include <string>
#include <vector>

#include "reachcast/core/types.hpp"

namespace reachcast {

/// p(x) = Σ_k π_k 𝒩(x | μ_k, Σ_k) over ℝᴰ. Immutable; the Cholesky factors Σ_k = L_k L_kᵀ and the
/// log normalisers log π_k − ½ D log 2π − Σ_i log (L_k)_ii are computed once at construction.
class GaussianMixture {
 public:
  GaussianMixture() = default;
  /// `weights` (K, non-negative, summing to 1 within 1e-9, renormalised), `means` (D × K),
  /// `covariances` (K matrices D × D, symmetric positive definite).
  /// @throws InputError naming the field for a size mismatch, a non-finite value, a negative
  /// weight, weights not summing to 1, or a covariance that is not symmetric positive definite.
  GaussianMixture(Vector weights, Matrix means, std::vector<Matrix> covariances);

  Index num_components() const { return weights_.size(); }
  Index dim() const { return means_.rows(); }
  const Vector& weights() const { return weights_; }
  const Matrix& means() const { return means_; }
  const std::vector<Matrix>& covariances() const { return covariances_; }
  /// Lower Cholesky factor L_k of Σ_k.
  const Matrix& cholesky(Index k) const { return cholesky_[size_t(k)]; }

  /// log p(x), by log-sum-exp over the components.
  double log_density(const Eigen::Ref<const Vector>& x) const;
  /// log p of each column of `points` (D × N).
  Vector log_densities(const Eigen::Ref<const Matrix>& points) const;
  /// (K × N) log(π_k 𝒩(x_n | μ_k, Σ_k)): whitened by one triangular solve per component on the
  /// whole block, so nothing is allocated per point.
  void weighted_component_log_densities(const Eigen::Ref<const Matrix>& points, Matrix* out) const;
  /// The marginal over dimensions [first, first + count): weights kept, blocks of μ and Σ.
  GaussianMixture marginal(Index first, Index count) const;

 private:
  Vector weights_;
  Matrix means_;
  std::vector<Matrix> covariances_;
  std::vector<Matrix> cholesky_;
  Vector log_norm_;  // log π_k − ½ D log 2π − ½ log det Σ_k
};

/// EM for a Gaussian mixture.
struct GmmFitOptions {
  int num_components = 1;
  /// EM iterations at most (one iteration = E step + M step).
  int max_iterations = 100;
  /// Stop when |J_i − J_{i−1}| ≤ tolerance · |J_i| for the objective J (GmmFitResult).
  double tolerance = 1e-6;
  /// Lloyd iterations after the k-means++ seeding.
  int kmeans_iterations = 10;
  /// Covariance ridge λ = relative_ridge · tr(C)/D + absolute_ridge, C the data covariance: the
  /// M step uses Σ_k = (S_k + λ I)/N_k, the maximum a posteriori estimate under the prior
  /// exp(−½ λ tr Σ_k⁻¹), so EM is monotone in J and no Σ_k becomes singular.
  double relative_ridge = 1e-6;
  double absolute_ridge = 1e-9;
  /// A component whose responsibility total N_k = Σ_n γ_nk falls below this is re-seeded on the
  /// point with the lowest mixture density (deterministic).
  double min_component_points = 0.1;
  std::uint64_t seed = 1;

  /// @throws OptionError naming the field, its value and the constraint.
  void validate() const;
};

struct GmmFitResult {
  enum class Status {
    converged,        ///< relative change of J below the tolerance
    iteration_limit,  ///< max_iterations reached; the mixture is usable
    failed,           ///< a covariance could not be factorised (see message)
  };
  Status status = Status::failed;
  std::string message;
  GaussianMixture mixture;
  int iterations = 0;
  /// Components re-seeded over the whole run.
  int reseeded = 0;
  /// Objective J = Σ_n log p(x_n) − ½ λ Σ_k tr Σ_k⁻¹ (the penalised log-likelihood EM maximises)
  /// for the initial mixture and after each iteration; non-decreasing except right after a
  /// re-seeding (iterations listed in `reseed_iterations`, 1-based as the history index).
  std::vector<double> objective_history;
  std::vector<int> reseed_iterations;
  /// Σ_n log p(x_n) of the final mixture.
  double log_likelihood = 0.0;
  /// λ actually used.
  double ridge = 0.0;

  bool usable() const { return status != Status::failed; }
};

const char* to_string(GmmFitResult::Status status);

/// Fits a mixture to the columns of `points` (D × N). The number of components is
/// min(num_components, N). Deterministic for a seed.
/// @throws InputError for no point, a non-finite value, or D = 0; std::invalid_argument for
/// invalid options.
GmmFitResult fit_gaussian_mixture(const Eigen::Ref<const Matrix>& points,
                                  const GmmFitOptions& options);

/// Result of Gaussian mixture regression at T query inputs.
struct GmrResult {
  Matrix means;                     ///< O × T: E[y | x_t]
  std::vector<Matrix> covariances;  ///< T matrices O × O: Cov[y | x_t]
};

/// Conditions a mixture over (x, y), x the first `inputs.rows()` = I dimensions, on x:
///   h_k(x) = π_k 𝒩(x | μ_x,k, Σ_xx,k) / Σ_j π_j 𝒩(x | μ_x,j, Σ_xx,j),
///   m_k(x) = μ_y,k + Σ_yx,k Σ_xx,k⁻¹ (x − μ_x,k),   E[y|x] = Σ_k h_k m_k,
///   Cov[y|x] = Σ_k h_k (Σ_yy,k − Σ_yx,k Σ_xx,k⁻¹ Σ_xy,k + m_k m_kᵀ) − E[y|x] E[y|x]ᵀ.
/// The responsibilities are computed in log space, so far inputs do not underflow to 0/0.
/// @throws InputError if I = 0, I ≥ D, or an input is not finite.
GmrResult gaussian_mixture_regression(const GaussianMixture& mixture,
                                      const Eigen::Ref<const Matrix>& inputs);

}  // namespace reachcast
