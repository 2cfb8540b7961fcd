#include "reachcast/planning/metric.hpp"

#include <algorithm>
#include <cmath>

#include "reachcast/core/error.hpp"

namespace reachcast {

Vector finite_difference_stencil(SmoothnessOrder order) {
  Vector s;
  if (order == SmoothnessOrder::acceleration) {
    s.resize(5);
    s << -1, 16, -30, 16, -1;
  } else {
    s.resize(6);
    s << 1, -17, 46, -46, 17, -1;
  }
  return s / 12.0;
}

Matrix finite_difference_matrix(int num_variables, SmoothnessOrder order) {
  check_argument(num_variables > 0, "finite_difference_matrix(): num_variables = ", num_variables,
                 ", expected > 0");
  const Vector s = finite_difference_stencil(order);
  const int taps = int(s.size());
  Matrix k = Matrix::Zero(num_variables + taps - 1, num_variables);
  for (int r = 0; r < k.rows(); ++r) {
    for (int j = 0; j < taps; ++j) {
      const int c = r - (taps - 1) + j;
      if (c >= 0 && c < num_variables) k(r, c) = s[j];
    }
  }
  return k;
}

BandMatrix finite_difference_precision(int num_variables,
                                       SmoothnessOrder order,
                                       HeldEnd first,
                                       HeldEnd last) {
  check_argument(num_variables > 0,
                 "finite_difference_precision(): num_variables = ", num_variables,
                 ", expected > 0");
  const Vector s = finite_difference_stencil(order);
  const int taps = int(s.size());
  Vector autocorrelation = Vector::Zero(taps);
  for (int k = 0; k < taps; ++k) {
    for (int j = 0; j + k < taps; ++j) autocorrelation[k] += s[j] * s[j + k];
  }
  // Band narrower than the matrix: keep only the diagonals that exist.
  BandMatrix r = BandMatrix::toeplitz(num_variables,
                                      autocorrelation.head(std::min(taps, num_variables)).eval());
  // Free velocity (acceleration only): remove the rows k_r of K that reach past the held value,
  // R −= k_r k_rᵀ (row r covers variables r − taps + 1 … r; the first taps − 2 rows, and the last
  // as many), and add the three-point second difference at the waypoint next to the held one,
  // (held, −2, 1), which needs no value beyond the end.
  const bool free_first = first == HeldEnd::free_velocity,
             free_last = last == HeldEnd::free_velocity;
  if (!free_first && !free_last) return r;
  check_argument(order == SmoothnessOrder::acceleration && num_variables >= taps,
                 "finite_difference_precision(): a free-velocity end needs the acceleration order "
                 "and at least ",
                 taps, " variables; got ", to_string(order), " and ", num_variables);
  const int dropped = taps - 2, rows = num_variables + taps - 1;
  auto drop_row = [&](int row) {
    for (int j = 0; j < taps; ++j) {
      const int cj = row - (taps - 1) + j;
      if (cj < 0 || cj >= num_variables) continue;
      for (int i = j; i < taps; ++i) {
        const int ci = row - (taps - 1) + i;
        if (ci < num_variables) r.lower(ci - cj, cj) -= s[i] * s[j];
      }
    }
  };
  const int last_variable = num_variables - 1;
  if (free_first) {
    for (int row = 0; row < dropped; ++row) drop_row(row);
    r.lower(0, 0) += 4.0, r.lower(1, 0) -= 2.0, r.lower(0, 1) += 1.0;
  }
  if (free_last) {
    for (int row = rows - dropped; row < rows; ++row) drop_row(row);
    r.lower(0, last_variable) += 4.0, r.lower(1, last_variable - 1) -= 2.0;
    r.lower(0, last_variable - 1) += 1.0;
  }
  return r;
}

BandMatrix resting_end_precision(int num_variables, SmoothnessOrder order) {
  check_argument(num_variables > 0, "resting_end_precision(): num_variables = ", num_variables,
                 ", expected > 0");
  const Vector s = finite_difference_stencil(order);
  const int taps = int(s.size()), n = num_variables;
  // Rows of K: placements starting at st (positions st … st + taps − 1); a position < 0 is the
  // held start (0), one ≥ n − 1 is the last variable. Placements with every position ≥ n − 1 are
  // constant and vanish, since the stencil sums to 0.
  Matrix r = Matrix::Zero(n, n);
  Vector row(n);
  for (int st = -(taps - 1); st < n - 1; ++st) {
    row.setZero();
    for (int j = 0; j < taps; ++j) {
      const int pos = st + j;
      if (pos >= 0) row[std::min(pos, n - 1)] += s[j];
    }
    r.noalias() += row * row.transpose();
  }
  BandMatrix band(n, std::min(taps - 1, n - 1));
  for (int j = 0; j < n; ++j) {
    for (int k = 0; k <= band.bandwidth && j + k < n; ++k) band.lower(k, j) = r(j + k, j);
  }
  return band;
}

TrajectoryMetric::TrajectoryMetric(
    int num_waypoints, SmoothnessOrder order, EndCondition end, int free_offset, HeldEnd held)
    : num_waypoints_(num_waypoints),
      order_(order),
      end_(end),
      held_(held),
      free_offset_(free_offset) {
  check_argument(num_waypoints >= 3, "TrajectoryMetric: num_waypoints = ", num_waypoints,
                 ", expected >= 3");
  check_argument(free_offset >= 0, "TrajectoryMetric: free_offset = ", free_offset,
                 ", expected >= 0");
  check_argument(end == EndCondition::free || free_offset == 0,
                 "TrajectoryMetric: free_offset = ", free_offset, " with a ", to_string(end),
                 " end; only a free end takes a free offset");
  const bool resting = end == EndCondition::free_at_rest;
  check_argument(!resting || held == HeldEnd::at_rest,
                 "TrajectoryMetric: a free end at rest needs a start at rest (HeldEnd::at_rest)");
  num_free_ = end == EndCondition::fixed ? num_waypoints - 2 : num_waypoints - 1;
  const int n = num_free_ + free_offset_;
  const HeldEnd last = end == EndCondition::fixed ? held : HeldEnd::at_rest;
  const BandMatrix r =
      resting ? resting_end_precision(n, order) : finite_difference_precision(n, order, held, last);
  bandwidth_ = r.bandwidth;
  const int b = bandwidth_;

  // UL factor through the Cholesky factor of the reversed matrix: P R P = L Lᵀ ⇒ R = U Uᵀ with
  // U = P L P upper triangular, U(i, i + k) = L(n−1−i, n−1−i−k).
  BandMatrix reversed(n, b);
  for (int j = 0; j < n; ++j) {
    for (int k = 0; k <= b && j + k < n; ++k) reversed.lower(k, j) = r.lower(k, n - 1 - j - k);
  }
  const bool ok = band_cholesky(&reversed);
  check_argument(ok, "TrajectoryMetric: finite-difference metric is not positive definite");
  upper_ = Matrix::Zero(b + 1, num_free_);
  for (int i = 0; i < num_free_; ++i) {
    for (int k = 0; k <= b && i + k < num_free_; ++k) {
      upper_(k, i) = reversed.lower(k, n - 1 - i - k);
    }
  }

  inverse_diagonal_ = upper_.row(0).transpose().cwiseInverse();

  precision_ = BandMatrix(num_free_, b);
  for (int j = 0; j < num_free_; ++j) {
    for (int i = j; i <= std::min(num_free_ - 1, j + b); ++i) {
      double s = 0;
      for (int m = i; m <= std::min(j + b, num_free_ - 1); ++m)
        s += upper_(m - i, i) * upper_(m - j, j);
      precision_.lower(i - j, j) = s;
    }
  }
  fixed_end_ = resting ? r : finite_difference_precision(num_free_, order, held, last);

  last_column_ = Vector::Zero(num_waypoints_);
  if (end_ != EndCondition::fixed) {
    Matrix unit = Matrix::Zero(1, num_waypoints_);
    unit(0, num_waypoints_ - 1) = 1.0;
    apply_covariance(unit);
    last_column_ = unit.row(0).transpose();
  }

  column_scale_ = Vector::Zero(num_waypoints_);
  const Matrix sigma = covariance();
  for (int p = 1; p <= num_free_; ++p) {
    const double peak = sigma.col(p).cwiseAbs().maxCoeff();
    column_scale_[p] = 1.0 / (double(num_waypoints_) * peak);
  }
}

TrajectoryMetric TrajectoryMetric::stomp(int num_waypoints,
                                         double free_end_ratio,
                                         HeldEnd held,
                                         SmoothnessOrder order) {
  check_argument(free_end_ratio > 0, "TrajectoryMetric::stomp(): free_end_ratio = ", free_end_ratio,
                 ", expected > 0");
  return TrajectoryMetric(num_waypoints, order, EndCondition::free,
                          int(std::lround(num_waypoints / free_end_ratio)), held);
}

TrajectoryMetric TrajectoryMetric::ioc(int num_waypoints) {
  return TrajectoryMetric(num_waypoints, SmoothnessOrder::jerk, EndCondition::free, num_waypoints);
}

// The triangular solves run over raw column pointers, one row at a time per column: the same
// operations in the same order as the column expressions (col −= u · other; col *= 1 / u_mm), so
// the results are unchanged, without Eigen::Ref's per-expression overhead on 23-row columns.
void TrajectoryMetric::solve_upper(Eigen::Ref<Matrix> v) const {
  const int b = bandwidth_;
  const Index rows = v.rows(), stride = v.outerStride();
  double* data = v.data();
  for (int m = num_free_ - 1; m >= 0; --m) {
    double* col = data + Index(m + 1) * stride;
    for (int k = 1; k <= b && m + k < num_free_; ++k) {
      const double u = upper_(k, m);
      const double* other = data + Index(m + 1 + k) * stride;
      for (Index r = 0; r < rows; ++r) col[r] -= u * other[r];
    }
    const double scale = inverse_diagonal_[m];
    for (Index r = 0; r < rows; ++r) col[r] *= scale;
  }
}

namespace {

// Uᵀ x = v in place, column m + 1 of `data` holding row m of the free block; rows are
// independent, so the row loops vectorise. Compiled for baseline x86-64 and AVX-512 (no FMA
// contraction, so both round alike).
__attribute__((target_clones("avx512f", "default"))) void solve_upper_transposed_columns(
    double* data,
    Index rows,
    Index stride,
    int num_free,
    int b,
    const Matrix& upper,
    const Vector& inverse_diagonal) {
  for (int m = 0; m < num_free; ++m) {
    double* col = data + Index(m + 1) * stride;
    const double scale = inverse_diagonal[m];
    if (b == 4 && m >= 4) {  // the common case, fused: one pass over the column
      const double u1 = upper(1, m - 1), u2 = upper(2, m - 2), u3 = upper(3, m - 3),
                   u4 = upper(4, m - 4);
      const double *o1 = col - stride, *o2 = o1 - stride, *o3 = o2 - stride, *o4 = o3 - stride;
      for (Index r = 0; r < rows; ++r) {
        double x = col[r];
        x -= u1 * o1[r];
        x -= u2 * o2[r];
        x -= u3 * o3[r];
        x -= u4 * o4[r];
        col[r] = x * scale;
      }
      continue;
    }
    for (int k = 1; k <= b && m - k >= 0; ++k) {
      const double u = upper(k, m - k);
      const double* other = data + Index(m + 1 - k) * stride;
      for (Index r = 0; r < rows; ++r) col[r] -= u * other[r];
    }
    for (Index r = 0; r < rows; ++r) col[r] *= scale;
  }
}

}  // namespace

void TrajectoryMetric::solve_upper_transposed(Eigen::Ref<Matrix> v) const {
  solve_upper_transposed_columns(v.data(), v.rows(), v.outerStride(), num_free_, bandwidth_, upper_,
                                 inverse_diagonal_);
}

void TrajectoryMetric::sample(RandomStream& rng,
                              const Eigen::Ref<const Vector>& sigma,
                              Eigen::Ref<Matrix> noise) const {
  check_argument(noise.cols() == num_waypoints_ && sigma.size() == noise.rows(),
                 "TrajectoryMetric::sample(): noise is ", noise.rows(), " x ", noise.cols(),
                 " and sigma has ", sigma.size(), " entries; expected rows x ", num_waypoints_,
                 " and one sigma per row");
  // Rows with σ = 0 are zero without a draw: the k drawn rows are packed into the top k rows,
  // drawn and solved there (the solve is row by row), then moved down to their rows.
  const Index rows = noise.rows();
  Index k = 0;
  for (Index r = 0; r < rows; ++r) k += sigma[r] != 0.0;
  noise.setZero();
  auto packed = noise.topRows(k);
  for (int m = 0; m < num_free_; ++m) rng.normals(packed.col(m + 1).data(), k);
  solve_upper_transposed(packed);
  // Packed row j goes to the j-th row with σ ≠ 0, which is row j or below: moving from the
  // bottom up never overwrites a packed row still to be moved, and each row left is zeroed.
  for (Index r = rows - 1, j = k - 1; j >= 0; --r) {
    if (sigma[r] == 0.0) continue;
    if (j != r) {
      noise.row(r) = noise.row(j);
      noise.row(j).setZero();
    }
    --j;
  }
  for (int m = 1; m <= num_free_; ++m) noise.col(m).array() *= sigma.array();
}

void TrajectoryMetric::apply_covariance(Eigen::Ref<Matrix> values) const {
  check_argument(values.cols() == num_waypoints_,
                 "TrajectoryMetric::apply_covariance(): ", values.cols(), " columns, expected ",
                 num_waypoints_);
  solve_upper(values);
  solve_upper_transposed(values);
  values.col(0).setZero();
  for (int j = num_free_ + 1; j < num_waypoints_; ++j) values.col(j).setZero();
}

void TrajectoryMetric::smooth(Eigen::Ref<Matrix> update) const {
  check_argument(update.cols() == num_waypoints_, "TrajectoryMetric::smooth(): ", update.cols(),
                 " columns, expected ", num_waypoints_);
  for (int p = 0; p < num_waypoints_; ++p) update.col(p) *= column_scale_[p];
  apply_covariance(update);
}

Matrix TrajectoryMetric::covariance() const {
  Matrix sigma = Matrix::Identity(num_waypoints_, num_waypoints_);
  apply_covariance(sigma);  // rows of the identity are columns of Σ (Σ is symmetric)
  return sigma;
}

Matrix TrajectoryMetric::smoothing_matrix() const {
  Matrix m = covariance();
  for (int p = 0; p < num_waypoints_; ++p) m.col(p) *= column_scale_[p];
  return m;
}

}  // namespace reachcast
