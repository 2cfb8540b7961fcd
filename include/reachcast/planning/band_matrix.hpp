#pragma once
/// Symmetric band matrices and their Cholesky factors, for the finite-difference metrics of the
/// planner (bandwidth 4–5, a few hundred rows). Dense Eigen would cost O(n³) per factorisation
/// and O(n²) per solve; the band versions cost O(n b²) and O(n b).

#include <utility>

#include "reachcast/core/types.hpp"

namespace reachcast {

/// Symmetric n × n matrix with A(i, j) = 0 for |i − j| > bandwidth, stored as its lower band:
/// `lower(k, j) = A(j + k, j)` for k in [0, bandwidth] (entries past the end are unused).
struct BandMatrix {
  int bandwidth = 0;
  Matrix lower;  ///< (bandwidth + 1) × n

  BandMatrix() = default;
  BandMatrix(int size, int band) : bandwidth(band), lower(Matrix::Zero(band + 1, size)) {}

  int size() const { return int(lower.cols()); }
  /// Entry (i, j) of the full symmetric matrix.
  double operator()(int i, int j) const {
    if (i < j) std::swap(i, j);
    return i - j <= bandwidth ? lower(i - j, j) : 0.0;
  }
  /// The full matrix (tests, small problems).
  Matrix dense() const;
  /// y = A x.
  void multiply(const double* x, double* y) const;
  /// Symmetric Toeplitz band matrix with first column `first_column` (size bandwidth + 1).
  static BandMatrix toeplitz(int size, const Vector& first_column);
};

/// In-place Cholesky A = L Lᵀ of a symmetric positive definite band matrix: on return `lower(k, j)`
/// holds L(j + k, j). Returns false (matrix left partly overwritten) if a pivot is not positive.
bool band_cholesky(BandMatrix* a);

/// Solves L Lᵀ x = b in place (x = b on entry) with the factor from band_cholesky.
void band_cholesky_solve(const BandMatrix& factor, double* x);

/// The same on raw band storage (bandwidth = rows − 1, size = cols), e.g. the leading columns of
/// a preallocated workspace.
bool band_cholesky(Eigen::Ref<Matrix> lower);
/// band_cholesky resumed at `first_column`: columns before it must already hold the factor of
/// the same leading columns (a factor's column j depends only on columns 0 … j of the matrix),
/// so re-factorising a matrix whose first columns did not change gives bit-identical results.
bool band_cholesky_from(Eigen::Ref<Matrix> lower, int first_column);
void band_cholesky_solve(const Eigen::Ref<const Matrix>& lower, double* x);

}  // namespace reachcast
