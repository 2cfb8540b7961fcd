#include "reachcast/planning/band_matrix.hpp"

#include <algorithm>
#include <cmath>

namespace reachcast {

Matrix BandMatrix::dense() const {
  const int n = size();
  Matrix a = Matrix::Zero(n, n);
  for (int j = 0; j < n; ++j) {
    for (int k = 0; k <= bandwidth && j + k < n; ++k) {
      a(j + k, j) = lower(k, j);
      a(j, j + k) = lower(k, j);
    }
  }
  return a;
}

void BandMatrix::multiply(const double* x, double* y) const {
  const int n = size();
  for (int i = 0; i < n; ++i) y[i] = lower(0, i) * x[i];
  for (int j = 0; j < n; ++j) {
    for (int k = 1; k <= bandwidth && j + k < n; ++k) {
      const double a = lower(k, j);
      y[j + k] += a * x[j];
      y[j] += a * x[j + k];
    }
  }
}

BandMatrix BandMatrix::toeplitz(int size, const Vector& first_column) {
  BandMatrix a(size, int(first_column.size()) - 1);
  for (int j = 0; j < size; ++j) {
    for (int k = 0; k <= a.bandwidth && j + k < size; ++k) a.lower(k, j) = first_column[k];
  }
  return a;
}

bool band_cholesky(BandMatrix* a) { return band_cholesky(Eigen::Ref<Matrix>(a->lower)); }

void band_cholesky_solve(const BandMatrix& factor, double* x) {
  band_cholesky_solve(Eigen::Ref<const Matrix>(factor.lower), x);
}

bool band_cholesky(Eigen::Ref<Matrix> l) {
  const int n = int(l.cols()), b = int(l.rows()) - 1;
  for (int j = 0; j < n; ++j) {
    // Column j of L: subtract the contributions of the previous b columns.
    double d = l(0, j);
    for (int k = std::max(0, j - b); k < j; ++k) d -= l(j - k, k) * l(j - k, k);
    if (!(d > 0.0)) return false;
    d = std::sqrt(d);
    l(0, j) = d;
    for (int i = j + 1; i <= std::min(n - 1, j + b); ++i) {
      double s = l(i - j, j);
      for (int k = std::max(0, i - b); k < j; ++k) s -= l(i - k, k) * l(j - k, k);
      l(i - j, j) = s / d;
    }
  }
  return true;
}

void band_cholesky_solve(const Eigen::Ref<const Matrix>& l, double* x) {
  const int n = int(l.cols()), b = int(l.rows()) - 1;
  for (int i = 0; i < n; ++i) {  // L y = x
    double s = x[i];
    for (int k = std::max(0, i - b); k < i; ++k) s -= l(i - k, k) * x[k];
    x[i] = s / l(0, i);
  }
  for (int i = n - 1; i >= 0; --i) {  // Lᵀ z = y
    double s = x[i];
    for (int k = i + 1; k <= std::min(n - 1, i + b); ++k) s -= l(k - i, i) * x[k];
    x[i] = s / l(0, i);
  }
}

}  // namespace reachcast
