#pragma once
/// The finite-difference metric R = KᵀK of trajectory space, the free-end covariance used to
/// sample correlated noise (STOMP rollouts, IOC samples), the STOMP smoothing matrix M and the
/// fixed-end metric of the joint-limit projection (reference §4.1).
///
/// Construction. K applies a finite-difference stencil (the original's DIFF_RULES, unit time step:
/// acceleration {−1, 16, −30, 16, −1}/12, jerk {1, −17, 46, −46, 17, −1}/12) to a sequence of
/// variables padded with held (zero-displacement) values on both sides, so R = KᵀK is the symmetric
/// Toeplitz band matrix of the stencil's autocorrelation. (For the plain second difference
/// {1, −2, 1} this is the paper's printed band (1 −4 6 −4 1): that matrix is R, not K.)
///
/// Free end. The free variables are waypoints 1 … N−1 followed by `free_offset` extra variables
/// after the last waypoint, so the end is not pinned by the padding; waypoint 0 (the start) is
/// held exactly. The noise covariance Σ is R_free⁻¹ restricted to the waypoints. Instead of a
/// dense Cholesky factor of Σ the metric stores the banded "UL" factor R_free = U Uᵀ (U upper):
/// the leading block U₁₁ of U gives Σ = (U₁₁U₁₁ᵀ)⁻¹ exactly, so L = U₁₁⁻ᵀ is the Cholesky factor of
/// Σ and ε = L z, Σ·v and the metric Σ⁻¹ = U₁₁U₁₁ᵀ all cost O(N·bandwidth) per DoF.

#include <string>

#include "reachcast/core/enum_names.hpp"
#include "reachcast/core/random.hpp"
#include "reachcast/core/types.hpp"
#include "reachcast/planning/band_matrix.hpp"

namespace reachcast {

/// Derivative whose squared finite differences define the metric.
enum class SmoothnessOrder { acceleration, jerk };
template <>
struct EnumNames<SmoothnessOrder> {
  static constexpr std::array<std::pair<SmoothnessOrder, std::string_view>, 2> values{
      {{SmoothnessOrder::acceleration, "acceleration"}, {SmoothnessOrder::jerk, "jerk"}}};
};

/// Whether the last waypoint is free (goal set) or held like the start (classic STOMP).
/// free_at_rest: free, and the trajectory rests after it (the values past the end equal the last
/// waypoint), so noise and updates reach the end with zero slope: the end moves on the goal set
/// while the motion still stops there, as people's reaches do (no free offset).
enum class EndCondition { free, fixed, free_at_rest };
template <>
struct EnumNames<EndCondition> {
  static constexpr std::array<std::pair<EndCondition, std::string_view>, 3> values{
      {{EndCondition::free, "free"},
       {EndCondition::fixed, "fixed"},
       {EndCondition::free_at_rest, "free-at-rest"}}};
};

/// How the stencil meets a held end (waypoint 0, and the last waypoint with EndCondition::fixed).
enum class HeldEnd {
  /// The original's: every placement of the stencil that touches a free variable, the held end
  /// padded with held values as if the trajectory rested before (after) it. Noise and the
  /// smoothing M then vanish with their velocity at the end (for N = 100 the noise s.d. at
  /// waypoint 1 is 1 % of the midpoint's), so STOMP keeps the seed's end velocities.
  at_rest,
  /// Acceleration only: one acceleration per waypoint strictly inside the trajectory, as a
  /// minimum-acceleration cost has. The placements that reach past the held waypoint are dropped
  /// and the waypoint next to it gets the three-point second difference (held, −2, 1), which needs
  /// no value beyond the end: the end's position is held, its velocity is free, and lines through
  /// the held value are as smooth to the metric as to the cost (no kink next to the end).
  free_velocity,
};
template <>
struct EnumNames<HeldEnd> {
  static constexpr std::array<std::pair<HeldEnd, std::string_view>, 2> values{
      {{HeldEnd::at_rest, "at-rest"}, {HeldEnd::free_velocity, "free-velocity"}}};
};

/// Stencil of the finite difference (unit time step), first tap first.
Vector finite_difference_stencil(SmoothnessOrder order);

/// K for `num_variables` variables padded with zeros on both sides: one row per placement of the
/// stencil that touches a variable, (num_variables + taps − 1) × num_variables.
Matrix finite_difference_matrix(int num_variables, SmoothnessOrder order);

/// R = KᵀK of finite_difference_matrix as a band matrix. With HeldEnd::free_velocity on a side
/// (acceleration only, num_variables ≥ 5) K's rows at that side are those HeldEnd describes.
BandMatrix finite_difference_precision(int num_variables,
                                       SmoothnessOrder order,
                                       HeldEnd first = HeldEnd::at_rest,
                                       HeldEnd last = HeldEnd::at_rest);

/// R for `num_variables` variables after a held, resting start whose values past the last one
/// equal the last one (the stencil's every placement that touches a variable before the last).
BandMatrix resting_end_precision(int num_variables, SmoothnessOrder order);

/// Free-end metric of trajectories of N waypoints, identical for every DoF. Immutable after
/// construction and shareable between threads.
class TrajectoryMetric {
 public:
  /// @param num_waypoints N ≥ 3.
  /// @param free_offset extra free variables after the last waypoint (EndCondition::free only;
  ///        0 keeps the end loosely held by the padding).
  /// @param held how the metric meets the held ends (the start; the end if fixed). A free end's
  ///        padding after the free offset is always the original's.
  /// @throws std::invalid_argument for N < 3, a negative offset, or an offset with a fixed end.
  TrajectoryMetric(int num_waypoints,
                   SmoothnessOrder order,
                   EndCondition end = EndCondition::free,
                   int free_offset = 0,
                   HeldEnd held = HeldEnd::at_rest);

  /// STOMP's metric: acceleration (or `order`), free_offset = round(N / free_end_ratio) (37 for
  /// N = 100).
  static TrajectoryMetric stomp(int num_waypoints,
                                double free_end_ratio = 2.7,
                                HeldEnd held = HeldEnd::at_rest,
                                SmoothnessOrder order = SmoothnessOrder::acceleration);
  /// The IOC goal-set sampler's metric: jerk, free_offset = N.
  static TrajectoryMetric ioc(int num_waypoints);

  int num_waypoints() const { return num_waypoints_; }
  SmoothnessOrder order() const { return order_; }
  EndCondition end() const { return end_; }
  HeldEnd held_end() const { return held_; }
  int free_offset() const { return free_offset_; }
  /// Free waypoints are 1 … num_free(): N − 1 with a free end, N − 2 with a fixed end.
  int num_free() const { return num_free_; }
  int bandwidth() const { return bandwidth_; }

  /// Σ as an N × N matrix (zero rows and columns for held waypoints). Dense; O(N²) memory.
  Matrix covariance() const;
  /// The metric Σ⁻¹ = U₁₁U₁₁ᵀ on the free waypoints (num_free() square, band).
  const BandMatrix& precision() const { return precision_; }
  /// Σ·e_{N−1}: how the trajectory moves per unit move of the last waypoint in the metric (the
  /// goal-set projection's column). Zero with a fixed end.
  const Vector& last_column() const { return last_column_; }
  /// The smoothing matrix M = Σ·D of STOMP, D scaling each column so its largest entry is 1/N
  /// (Kalakrishnan et al. 2011). Dense N × N (tests); use smooth() in loops.
  Matrix smoothing_matrix() const;
  /// Fixed-end metric of the free waypoints (the num_free() × num_free() block of R without the
  /// free offset): the joint-limit projection's metric.
  const BandMatrix& fixed_end_precision() const { return fixed_end_; }

  /// Correlated noise ε = σ_d · L z, z ~ N(0, I) drawn from `rng` waypoint by waypoint (the rows
  /// with σ_d ≠ 0 of a waypoint, then the next waypoint). Rows with σ_d = 0 and held waypoints
  /// get exactly 0. Allocates nothing.
  /// @param sigma per-row scale (rows of `noise`).
  /// @param noise rows × N, overwritten.
  void sample(RandomStream& rng,
              const Eigen::Ref<const Vector>& sigma,
              Eigen::Ref<Matrix> noise) const;
  /// Rows of `update` (rows × N) ← M·row: STOMP's smoothing of a noisy update. Allocates nothing.
  void smooth(Eigen::Ref<Matrix> update) const;
  /// Rows of `values` (rows × N) ← Σ·row. Allocates nothing.
  void apply_covariance(Eigen::Ref<Matrix> values) const;

 private:
  // On all rows at once (column by column, so the inner loops run over contiguous rows):
  // columns 1 … num_free() of `v` ← U₁₁⁻¹ (rows of v) and ← U₁₁⁻ᵀ (rows of v).
  void solve_upper(Eigen::Ref<Matrix> v) const;
  void solve_upper_transposed(Eigen::Ref<Matrix> v) const;

  int num_waypoints_;
  SmoothnessOrder order_;
  EndCondition end_;
  HeldEnd held_;
  int free_offset_;
  int num_free_;
  int bandwidth_;
  Matrix upper_;             // upper_(k, i) = U(i, i + k), leading num_free_ columns of U₁₁
  Vector inverse_diagonal_;  // 1 / U(i, i)
  BandMatrix precision_;
  BandMatrix fixed_end_;
  Vector last_column_;
  Vector column_scale_;  // D of the smoothing matrix, per waypoint
};

}  // namespace reachcast
