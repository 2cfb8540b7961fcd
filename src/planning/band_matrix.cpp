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
  const Index stride = lower.rows();
  const double* data = lower.data();
  for (int i = 0; i < n; ++i) y[i] = data[Index(i) * stride] * x[i];
  for (int j = 0; j < n; ++j) {
    const double* col = data + Index(j) * stride;
    for (int k = 1; k <= bandwidth && j + k < n; ++k) {
      const double a = col[k];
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

bool band_cholesky(Eigen::Ref<Matrix> l) { return band_cholesky_from(l, 0); }

// The factorisation and the solves index the band storage through a raw column pointer (L(j + k,
// j) = col_j[k]): through Eigen::Ref each access recomputed the strided address, which made the
// solves several times slower than their arithmetic. The operations and their order are those of
// the textbook loops, so the results are unchanged.
bool band_cholesky_from(Eigen::Ref<Matrix> l, int first_column) {
  const int n = int(l.cols()), b = int(l.rows()) - 1;
  const Index stride = l.outerStride();
  double* data = l.data();
  auto at = [&](int k, int j) -> double& { return data[Index(j) * stride + k]; };
  for (int j = std::max(first_column, 0); j < n; ++j) {
    // Column j of L: subtract the contributions of the previous b columns.
    double* col_j = data + Index(j) * stride;
    double d = col_j[0];
    for (int k = std::max(0, j - b); k < j; ++k) d -= at(j - k, k) * at(j - k, k);
    if (!(d > 0.0)) return false;
    d = std::sqrt(d);
    col_j[0] = d;
    for (int i = j + 1; i <= std::min(n - 1, j + b); ++i) {
      double s = col_j[i - j];
      for (int k = std::max(0, i - b); k < j; ++k) {
        const double* col_k = data + Index(k) * stride;
        s -= col_k[i - k] * col_k[j - k];
      }
      col_j[i - j] = s / d;
    }
  }
  return true;
}

void band_cholesky_solve(const Eigen::Ref<const Matrix>& l, double* x) {
  const int n = int(l.cols()), b = int(l.rows()) - 1;
  const Index stride = l.outerStride();
  const double* data = l.data();
  for (int i = 0; i < n; ++i) {  // L y = x
    double s = x[i];
    for (int k = std::max(0, i - b); k < i; ++k) s -= data[Index(k) * stride + (i - k)] * x[k];
    x[i] = s / data[Index(i) * stride];
  }
  for (int i = n - 1; i >= 0; --i) {  // Lᵀ z = y
    const double* col_i = data + Index(i) * stride;
    double s = x[i];
    for (int k = i + 1; k <= std::min(n - 1, i + b); ++k) s -= col_i[k - i] * x[k];
    x[i] = s / col_i[0];
  }
}

}  // namespace reachcast
