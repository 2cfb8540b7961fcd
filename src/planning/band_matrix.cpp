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

namespace {

// The kernels below are templates on the bandwidth: B > 0 is a compile-time bandwidth (the
// planner's metrics have 4 and 5), so the interior columns run fixed-length loops the compiler
// unrolls; B = 0 takes the bandwidth at run time. Every variant performs the same operations in
// the same order as the textbook loops, so the results do not depend on the variant.

// y = A x, row by row: y_i = A_ii x_i + Σ_{k=b…1} A_{i,i−k} x_{i−k} + Σ_{k=1…b} A_{i,i+k} x_{i+k},
// summed in that order (the order of the column-oriented loop it replaces).
template <int B>
void band_multiply(
    const double* data, Index stride, int n, int b_runtime, const double* x, double* y) {
  const int b = B > 0 ? B : b_runtime;
  for (int i = 0; i < n; ++i) {
    double s = data[Index(i) * stride] * x[i];
    const double* col_i = data + Index(i) * stride;
    if (i >= b && i + b < n) {
      for (int k = b; k >= 1; --k) s += data[Index(i - k) * stride + k] * x[i - k];
      for (int k = 1; k <= b; ++k) s += col_i[k] * x[i + k];
    } else {
      for (int k = std::min(b, i); k >= 1; --k) s += data[Index(i - k) * stride + k] * x[i - k];
      for (int k = 1; k <= b && i + k < n; ++k) s += col_i[k] * x[i + k];
    }
    y[i] = s;
  }
}

template <int B>
bool band_cholesky_kernel(double* data, Index stride, int n, int b_runtime, int first_column) {
  const int b = B > 0 ? B : b_runtime;
  auto at = [&](int k, int j) -> double& { return data[Index(j) * stride + k]; };
  for (int j = std::max(first_column, 0); j < n; ++j) {
    // Column j of L: subtract the contributions of the previous b columns.
    double* col_j = data + Index(j) * stride;
    double d = col_j[0];
    if (j >= b && j + b < n) {
      for (int k = j - b; k < j; ++k) d -= at(j - k, k) * at(j - k, k);
      if (!(d > 0.0)) return false;
      d = std::sqrt(d);
      col_j[0] = d;
      for (int r = 1; r <= b; ++r) {
        const int i = j + r;
        double s = col_j[r];
        for (int k = i - b; k < j; ++k) {
          const double* col_k = data + Index(k) * stride;
          s -= col_k[i - k] * col_k[j - k];
        }
        col_j[r] = s / d;
      }
      continue;
    }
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

// Each x[i] depends on the one before, so the solves are a chain of latencies. Both passes
// subtract the newest value last, so only one subtraction per row waits for it, and the
// reciprocal of the diagonal does not depend on x, so a multiplication replaces the division on
// the chain (the results may differ from the textbook order's in the last bits).
template <int B>
void band_solve_kernel(const double* data, Index stride, int n, int b_runtime, double* x) {
  const int b = B > 0 ? B : b_runtime;
  for (int i = 0; i < n; ++i) {  // L y = x
    const double inverse = 1.0 / data[Index(i) * stride];
    double s = x[i];
    if (i >= b) {
      for (int k = i - b; k < i; ++k) s -= data[Index(k) * stride + (i - k)] * x[k];
    } else {
      for (int k = 0; k < i; ++k) s -= data[Index(k) * stride + (i - k)] * x[k];
    }
    x[i] = s * inverse;
  }
  for (int i = n - 1; i >= 0; --i) {  // Lᵀ z = y
    const double* col_i = data + Index(i) * stride;
    const double inverse = 1.0 / col_i[0];
    double s = x[i];
    if (i + b <= n - 1) {
      for (int k = i + b; k > i; --k) s -= col_i[k - i] * x[k];
    } else {
      for (int k = n - 1; k > i; --k) s -= col_i[k - i] * x[k];
    }
    x[i] = s * inverse;
  }
}

}  // namespace

void BandMatrix::multiply(const double* x, double* y) const {
  const int n = size();
  const Index stride = lower.rows();
  const double* data = lower.data();
  switch (bandwidth) {
    case 2:
      return band_multiply<2>(data, stride, n, 2, x, y);
    case 3:
      return band_multiply<3>(data, stride, n, 3, x, y);
    case 4:
      return band_multiply<4>(data, stride, n, 4, x, y);
    case 5:
      return band_multiply<5>(data, stride, n, 5, x, y);
    default:
      return band_multiply<0>(data, stride, n, bandwidth, x, y);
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
  switch (b) {
    case 2:
      return band_cholesky_kernel<2>(data, stride, n, 2, first_column);
    case 3:
      return band_cholesky_kernel<3>(data, stride, n, 3, first_column);
    case 4:
      return band_cholesky_kernel<4>(data, stride, n, 4, first_column);
    case 5:
      return band_cholesky_kernel<5>(data, stride, n, 5, first_column);
    default:
      return band_cholesky_kernel<0>(data, stride, n, b, first_column);
  }
}

void band_cholesky_solve(const Eigen::Ref<const Matrix>& l, double* x) {
  const int n = int(l.cols()), b = int(l.rows()) - 1;
  const Index stride = l.outerStride();
  const double* data = l.data();
  switch (b) {
    case 2:
      return band_solve_kernel<2>(data, stride, n, 2, x);
    case 3:
      return band_solve_kernel<3>(data, stride, n, 3, x);
    case 4:
      return band_solve_kernel<4>(data, stride, n, 4, x);
    case 5:
      return band_solve_kernel<5>(data, stride, n, 5, x);
    default:
      return band_solve_kernel<0>(data, stride, n, b, x);
  }
}

}  // namespace reachcast
