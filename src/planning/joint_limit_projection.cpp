#include "reachcast/planning/joint_limit_projection.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>

#include "reachcast/core/error.hpp"

namespace reachcast {
namespace {

enum : int { kFree = 0, kAtLower = 1, kAtUpper = 2, kFixed = 3 };

// Held variables up to which the dense dual phase runs (its step solves an h × h system); more
// go to the band path.
constexpr int kMaxDenseHeld = 24;

// g = A (x − t).
void gradient(const BandMatrix& a, const double* x, const double* t, double* diff, double* g) {
  const int n = a.size();
  for (int i = 0; i < n; ++i) diff[i] = x[i] - t[i];
  a.multiply(diff, g);
}

// Marks in `outside` the bounded DoFs with a value outside [lower + margin, upper − margin] (or
// NaN) at waypoints 1 … n. Scans column by column, all DoFs at once: the rows of a column are
// contiguous, so the comparisons vectorise.
__attribute__((target_clones("avx512f", "default"))) void mark_outside(
    const Eigen::Ref<const Matrix>& positions,
    int n,
    const JointLimits& limits,
    double margin,
    std::array<unsigned char, kNumDof>* outside) {
  double lo[kNumDof], hi[kNumDof];
  for (int d = 0; d < kNumDof; ++d) {
    const bool bounded = limits.bounded[std::size_t(d)];
    constexpr double kInf = std::numeric_limits<double>::infinity();
    lo[d] = bounded ? limits.lower[d] + margin : -kInf;
    hi[d] = bounded ? limits.upper[d] - margin : kInf;
  }
  double count[kNumDof] = {};  // values outside, per DoF (doubles like the data: vectorises)
  for (int i = 1; i <= n; ++i) {
    const double* column = positions.col(i).data();
    for (int d = 0; d < kNumDof; ++d) {
      count[d] += column[d] >= lo[d] && column[d] <= hi[d] ? 0.0 : 1.0;
    }
  }
  for (int d = 0; d < kNumDof; ++d) {
    (*outside)[std::size_t(d)] = limits.bounded[std::size_t(d)] && count[d] > 0.0;
  }
}

}  // namespace

std::string to_string(BoxQpStatus status) {
  switch (status) {
    case BoxQpStatus::optimal:
      return "optimal";
    case BoxQpStatus::infeasible:
      return "infeasible";
    case BoxQpStatus::iteration_limit:
      return "iteration_limit";
    case BoxQpStatus::not_positive_definite:
      return "not_positive_definite";
  }
  return "unknown";
}

std::string to_string(JointLimitStatus status) {
  switch (status) {
    case JointLimitStatus::within_limits:
      return "within_limits";
    case JointLimitStatus::projected:
      return "projected";
    case JointLimitStatus::not_converged:
      return "not_converged";
    case JointLimitStatus::infeasible:
      return "infeasible";
  }
  return "unknown";
}

BoxQpWorkspace::BoxQpWorkspace(int size, int bandwidth) { reserve(size, bandwidth); }

void BoxQpWorkspace::reserve(int size, int bandwidth) {
  if (gradient.size() < size) {
    gradient.resize(size);
    step.resize(size);
    difference.resize(size);
    state.resize(size);
    free_index.resize(size);
    held.resize(size);
    multipliers.resize(size);
  }
  if (held_system.size() < kMaxDenseHeld * kMaxDenseHeld) {
    held_system.resize(kMaxDenseHeld * kMaxDenseHeld);
  }
  if (reduced.cols() < size || reduced.rows() != bandwidth + 1) reduced.resize(bandwidth + 1, size);
}

namespace {

// The free variable farthest outside its bounds, −1 if none is outside: the variable both dual
// phases hold next.
int most_violated_free(
    int n, const int* state, const double* x, const double* lower, const double* upper) {
  double violation = 0.0;
  int hold = -1;
  for (int i = 0; i < n; ++i) {
    if (state[i] != kFree) continue;
    const double v = std::max(lower[i] - x[i], x[i] - upper[i]);
    if (v > violation) violation = v, hold = i;
  }
  return hold;
}

// The dual phase of solve_box_qp on the held variables, with G = A⁻¹ dense: with the held set H
// at its bounds b_H, the minimiser over the free variables is x = t + G_{:,H} λ with
// G_HH λ = b_H − t_H, and A (x − t) = E_H λ, so λ are the held variables' multipliers (the
// gradient is 0 on the free ones). Each step is an h × h Cholesky and an O(n h) update, with no
// band solve. The same rules as the band path: release the most negative multiplier, else hold
// the most violated free variable. Returns false, leaving x and state to be reset, if it
// cannot finish: more than kMaxDenseHeld held, G_HH not positive definite (rounding), or
// `cap` steps.
bool dense_dual(const Matrix& inverse,
                const double* t,
                const double* lower,
                const double* upper,
                double* x,
                int* state,
                BoxQpWorkspace* ws,
                int cap,
                double multiplier_tol,
                BoxQpResult* result) {
  const int n = int(inverse.rows());
  int* held = ws->held.data();
  double* lambda = ws->multipliers.data();
  double* system = ws->held_system.data();
  int h = 0;
  for (int i = 0; i < n; ++i) state[i] = kFree, x[i] = t[i];
  ++result->iterations;  // every variable free: x = t, no solve
  auto solve_held = [&]() {
    if (++result->iterations > cap || h > kMaxDenseHeld) return false;
    // Cholesky of G_HH (row-major h × h, lower triangle) and the solve for λ.
    for (int r = 0; r < h; ++r) {
      for (int c = 0; c <= r; ++c) {
        double v = inverse(held[r], held[c]);
        for (int k = 0; k < c; ++k) v -= system[r * h + k] * system[c * h + k];
        if (r == c) {
          if (!(v > 0.0)) return false;
          system[r * h + r] = std::sqrt(v);
        } else {
          system[r * h + c] = v / system[c * h + c];
        }
      }
    }
    for (int r = 0; r < h; ++r) {
      const int i = held[r];
      double v = (state[i] == kAtLower ? lower[i] : upper[i]) - t[i];
      for (int k = 0; k < r; ++k) v -= system[r * h + k] * lambda[k];
      lambda[r] = v / system[r * h + r];
    }
    for (int r = h - 1; r >= 0; --r) {
      double v = lambda[r];
      for (int k = r + 1; k < h; ++k) v -= system[k * h + r] * lambda[k];
      lambda[r] = v / system[r * h + r];
    }
    for (int i = 0; i < n; ++i) x[i] = t[i];
    for (int r = 0; r < h; ++r) {
      const double* column = inverse.col(held[r]).data();
      const double l = lambda[r];
      for (int i = 0; i < n; ++i) x[i] += l * column[i];
    }
    for (int r = 0; r < h; ++r) {
      const int i = held[r];
      x[i] = state[i] == kAtLower ? lower[i] : upper[i];
    }
    return true;
  };
  while (true) {
    double worst = -multiplier_tol;
    int release = -1;
    for (int r = 0; r < h; ++r) {
      const double mu = state[held[r]] == kAtLower ? lambda[r] : -lambda[r];
      if (mu < worst) worst = mu, release = r;
    }
    if (release >= 0) {
      state[held[release]] = kFree;
      for (int r = release; r + 1 < h; ++r) held[r] = held[r + 1];
      --h;
      if (!solve_held()) return false;
      continue;
    }
    const int hold = most_violated_free(n, state, x, lower, upper);
    if (hold < 0) break;
    state[hold] = x[hold] < lower[hold] ? kAtLower : kAtUpper;
    held[h++] = hold;
    if (!solve_held()) return false;
  }
  result->num_active = h;
  return true;
}

}  // namespace

BoxQpResult solve_box_qp(const BandMatrix& a,
                         const Eigen::Ref<const Vector>& target,
                         const Eigen::Ref<const Vector>& lower,
                         const Eigen::Ref<const Vector>& upper,
                         Eigen::Ref<Vector> x,
                         BoxQpWorkspace* ws,
                         int max_iterations,
                         const Matrix* factor,
                         const Matrix* inverse) {
  const int n = a.size(), b = a.bandwidth;
  check_argument(target.size() == n && lower.size() == n && upper.size() == n && x.size() == n,
                 "solve_box_qp(): vectors must have the metric's size ", n);
  ws->reserve(n, b);
  BoxQpResult result;
  if (max_iterations <= 0) max_iterations = 10 * n + 20;
  const double* t = target.data();
  double* g = ws->gradient.data();
  double* p = ws->step.data();
  double* diff = ws->difference.data();
  int* state = ws->state.data();

  bool clamped = false, any_fixed = false, finite = true;
  for (int i = 0; i < n; ++i) {
    finite = finite && std::isfinite(t[i]);
    if (!(lower[i] <= upper[i])) {
      result.status = BoxQpStatus::infeasible;
      return result;
    }
    if (lower[i] == upper[i]) {
      any_fixed = true;
      state[i] = kFixed;
      x[i] = lower[i];
      clamped = clamped || t[i] != lower[i];
    } else if (t[i] < lower[i]) {
      state[i] = kAtLower;
      x[i] = lower[i];
      clamped = true;
    } else if (t[i] > upper[i]) {
      state[i] = kAtUpper;
      x[i] = upper[i];
      clamped = true;
    } else {
      state[i] = kFree;
      x[i] = t[i];
    }
  }
  if (!clamped) return result;

  // Multiplier tolerance relative to the size of the gradient the clamping created.
  double a_max = 0, shift = 0;
  for (int i = 0; i < n; ++i) {
    a_max = std::max(a_max, std::abs(a.lower(0, i)));
    shift = std::max(shift, std::abs(x[i] - t[i]));
  }
  const double multiplier_tol = 1e-11 * a_max * std::max(shift, 1e-300);
  const int dual_cap = std::min(max_iterations, 2 * n + 10);

  if (inverse != nullptr && !any_fixed && finite && inverse->rows() == n && inverse->cols() == n) {
    BoxQpResult dense;
    if (dense_dual(*inverse, t, lower.data(), upper.data(), x.data(), state, ws, dual_cap,
                   multiplier_tol, &dense)) {
      return dense;
    }
    result.iterations = dense.iterations;  // the band path below starts over
  }

  // Newton step on the free variables with the others held: A_FF p_F = −g_F. Returns the number
  // of free variables (p in ws->step, compact), or −1 if A_FF is not positive definite.
  //
  // Successive steps change the free set by one variable, and column c of A_FF depends only on
  // the free variables c … c + b: the factor's columns before the first changed free position
  // minus b are those of the previous step (band_cholesky_from), so only the rest is rebuilt.
  // `factored` is the free-variable count of the factor in ws->reduced (−1: none).
  int factored = -1;
  // The gradient is recomputed only when x changed since the last evaluation.
  bool gradient_current = false;
  auto update_gradient = [&]() {
    if (!gradient_current) gradient(a, x.data(), t, diff, g);
    gradient_current = true;
  };
  auto subspace_step = [&]() {
    ++result.iterations;
    update_gradient();
    int nf = 0, first_changed = -1;
    int* f = ws->free_index.data();
    for (int i = 0; i < n; ++i) {
      if (state[i] != kFree) continue;
      if (first_changed < 0 && (nf >= factored || f[nf] != i)) first_changed = nf;
      f[nf++] = i;
    }
    if (first_changed < 0) first_changed = nf;  // same free set, or a prefix of the old one
    if (nf == 0) {
      factored = -1;
      return 0;
    }
    auto reduced = ws->reduced.leftCols(nf);
    const int first = factored < 0 ? 0 : std::max(0, first_changed - b);
    for (int c = first; c < nf; ++c) {
      for (int k = 0; k <= b; ++k) {
        reduced(k, c) = (c + k < nf && f[c + k] - f[c] <= b) ? a(f[c + k], f[c]) : 0.0;
      }
    }
    for (int c = 0; c < nf; ++c) p[c] = -g[f[c]];
    factored = -1;
    if (!band_cholesky_from(reduced, first)) return -1;
    factored = nf;
    band_cholesky_solve(reduced, p);
    return nf;
  };

  // Phase 1 (dual, like the original's Goldfarb–Idnani QP): from the unconstrained minimiser
  // x = target, hold the most violated variable at its bound, re-solve, release held variables
  // whose multiplier has the wrong sign, and repeat. The trajectory metric is smooth, so the
  // optimum usually holds far fewer variables than violate the bounds at first (a 2 cm excess
  // over 4 waypoints is best absorbed by a smooth shift touching the bound once); this finds it
  // in about as many factorisations as there are held variables.
  for (int i = 0; i < n; ++i) {
    if (state[i] != kFixed) state[i] = kFree, x[i] = t[i];
  }
  const int band_cap = std::min(max_iterations, result.iterations + dual_cap);
  bool solved = false;
  // With every variable free at x = target the gradient is 0, so the first step is 0 and holds
  // nothing: take its factor from `factor` and go on to the first hold.
  bool first_step_known = factor != nullptr && !any_fixed && finite && factor->cols() == n &&
                          factor->rows() == b + 1 && band_cap > result.iterations;
  while (result.iterations < band_cap) {
    if (first_step_known) {
      first_step_known = false;
      ++result.iterations;
      ws->reduced.leftCols(n) = *factor;
      for (int i = 0; i < n; ++i) ws->free_index[i] = i;
      factored = n;
    } else {
      const int nf = subspace_step();
      if (nf < 0) {
        result.status = BoxQpStatus::not_positive_definite;
        return result;
      }
      for (int c = 0; c < nf; ++c) x[ws->free_index[c]] += p[c];
      gradient_current = false;
      update_gradient();
    }
    // Release the held variable with the most negative multiplier, if any.
    double worst = -multiplier_tol;
    int release = -1;
    for (int i = 0; i < n; ++i) {
      const double mu = state[i] == kAtLower ? g[i] : (state[i] == kAtUpper ? -g[i] : 0.0);
      if (mu < worst) worst = mu, release = i;
    }
    if (release >= 0) {
      state[release] = kFree;
      continue;
    }
    // Hold the most violated free variable, if any.
    const int hold = most_violated_free(n, state, x.data(), lower.data(), upper.data());
    if (hold < 0) {
      solved = true;
      break;
    }
    state[hold] = x[hold] < lower[hold] ? kAtLower : kAtUpper;
    x[hold] = state[hold] == kAtLower ? lower[hold] : upper[hold];
    gradient_current = false;
  }

  // Phase 2 (fallback, finite): primal active set from the clamped iterate, every iterate
  // feasible: step to the subspace minimiser or to the first bound in the way; at a subspace
  // minimiser release the bound with the most negative multiplier.
  if (!solved) {
    gradient_current = false;
    for (int i = 0; i < n; ++i) {
      if (state[i] != kFree) continue;
      if (x[i] <= lower[i])
        state[i] = kAtLower, x[i] = lower[i];
      else if (x[i] >= upper[i])
        state[i] = kAtUpper, x[i] = upper[i];
    }
  }
  while (!solved) {
    if (result.iterations >= max_iterations) {
      result.status = BoxQpStatus::iteration_limit;
      break;
    }
    const int nf = subspace_step();
    if (nf < 0) {
      result.status = BoxQpStatus::not_positive_definite;
      break;
    }
    if (nf > 0) {
      const int* f = ws->free_index.data();
      double alpha = 1.0;
      int blocking = -1, blocking_state = kFree;
      for (int c = 0; c < nf; ++c) {
        const int i = f[c];
        if (p[c] > 0 && x[i] + p[c] > upper[i]) {
          const double step = (upper[i] - x[i]) / p[c];
          if (step < alpha) alpha = step, blocking = i, blocking_state = kAtUpper;
        } else if (p[c] < 0 && x[i] + p[c] < lower[i]) {
          const double step = (lower[i] - x[i]) / p[c];
          if (step < alpha) alpha = step, blocking = i, blocking_state = kAtLower;
        }
      }
      alpha = std::max(alpha, 0.0);
      gradient_current = false;
      for (int c = 0; c < nf; ++c) {
        const int i = f[c];
        x[i] = std::clamp(x[i] + alpha * p[c], lower[i], upper[i]);
      }
      if (blocking >= 0) {
        x[blocking] = blocking_state == kAtUpper ? upper[blocking] : lower[blocking];
        state[blocking] = blocking_state;
        continue;
      }
    }
    update_gradient();
    double worst = -multiplier_tol;
    int release = -1;
    for (int i = 0; i < n; ++i) {
      const double mu = state[i] == kAtLower ? g[i] : (state[i] == kAtUpper ? -g[i] : 0.0);
      if (mu < worst) worst = mu, release = i;
    }
    if (release < 0) break;
    state[release] = kFree;
  }
  for (int i = 0; i < n; ++i) result.num_active += state[i] != kFree;
  return result;
}

Matrix box_qp_inverse(const BandMatrix& a) {
  const Matrix factor = full_band_factor(a);
  if (factor.size() == 0) return Matrix();
  const int n = a.size();
  Matrix inverse = Matrix::Identity(n, n);
  for (int c = 0; c < n; ++c) band_cholesky_solve(factor, inverse.col(c).data());
  return inverse;
}

Matrix full_band_factor(const BandMatrix& a) {
  const int n = a.size(), b = a.bandwidth;
  Matrix factor(b + 1, n);
  for (int c = 0; c < n; ++c) {
    for (int k = 0; k <= b; ++k) factor(k, c) = c + k < n ? a(c + k, c) : 0.0;
  }
  if (!band_cholesky_from(factor, 0)) return Matrix();
  return factor;
}

const OptionTable<JointLimitProjectionOptions>& JointLimitProjectionOptions::fields() {
  static const OptionTable<JointLimitProjectionOptions> table = [] {
    using S = JointLimitProjectionOptions;
    OptionTable<S> t;
    t.field("margin", &S::margin, "distance kept inside the limits (rad or m)")
        .field("max_iterations", &S::max_iterations,
               "cap on band factorisations per DoF (0 = 10 n + 20)");
    return t;
  }();
  return table;
}

void JointLimitProjectionOptions::validate() const {
  check_option(std::isfinite(margin) && margin >= 0,
               "JointLimitProjectionOptions::margin = ", margin,
               ". Violated constraint: margin >= 0 and finite");
  check_option(max_iterations >= 0,
               "JointLimitProjectionOptions::max_iterations = ", max_iterations,
               ". Violated constraint: max_iterations >= 0");
}

std::string JointLimitResult::brief_report() const {
  std::string report = "joint limits: " + to_string(status) + ", " +
                       std::to_string(dofs_projected) + " DoF(s) projected, " +
                       std::to_string(iterations) + " factorisation(s)";
  if (!message.empty()) report += "; " + message;
  return report;
}

JointLimitProjection::JointLimitProjection(BandMatrix metric, JointLimitProjectionOptions options)
    : metric_(std::move(metric)), options_(options) {
  check_argument(metric_.size() > 0, "JointLimitProjection: empty metric");
  options_.validate();
  factor_ = full_band_factor(metric_);
  inverse_ = box_qp_inverse(metric_);
}

bool JointLimitProjection::within_limits(const Eigen::Ref<const Matrix>& positions,
                                         const JointLimits& limits) const {
  std::array<unsigned char, kNumDof> outside;
  mark_outside(positions, metric_.size(), limits, 0.0, &outside);
  return std::none_of(outside.begin(), outside.end(), [](unsigned char o) { return o != 0; });
}

JointLimitResult JointLimitProjection::project(Eigen::Ref<Matrix> positions,
                                               const JointLimits& limits,
                                               Workspace* ws) const {
  const int n = metric_.size();
  check_argument(positions.rows() == kNumDof && positions.cols() >= n + 1,
                 "JointLimitProjection::project(): positions is ", positions.rows(), " x ",
                 positions.cols(), ", expected ", kNumDof, " x (>= ", n + 1, ")");
  if (ws->target.size() != n) *ws = make_workspace();
  JointLimitResult result;
  const double margin = options_.margin;
  std::array<unsigned char, kNumDof> outside;
  mark_outside(positions, n, limits, margin, &outside);
  for (int d = 0; d < kNumDof; ++d) {
    if (!outside[std::size_t(d)]) continue;
    const double lo = limits.lower[d] + margin, hi = limits.upper[d] - margin;
    if (!(lo <= hi)) {
      result.status = JointLimitStatus::infeasible;
      result.message = "DoF " + std::to_string(d) + ": limits narrower than twice the margin";
      return result;
    }
    ++result.dofs_projected;
    for (int i = 0; i < n; ++i) ws->target[i] = positions(d, i + 1);
    ws->lower.setConstant(lo);
    ws->upper.setConstant(hi);
    const BoxQpResult qp = solve_box_qp(
        metric_, ws->target, ws->lower, ws->upper, ws->solution, &ws->qp, options_.max_iterations,
        factor_.size() > 0 ? &factor_ : nullptr, inverse_.size() > 0 ? &inverse_ : nullptr);
    result.iterations += qp.iterations;
    if (qp.status == BoxQpStatus::infeasible || qp.status == BoxQpStatus::not_positive_definite) {
      result.status = JointLimitStatus::infeasible;
      result.message = "DoF " + std::to_string(d) + ": QP " + to_string(qp.status);
      return result;
    }
    for (int i = 0; i < n; ++i) positions(d, i + 1) = ws->solution[i];
    if (qp.status == BoxQpStatus::iteration_limit) {
      result.status = JointLimitStatus::not_converged;
    } else if (result.status == JointLimitStatus::within_limits) {
      result.status = JointLimitStatus::projected;
    }
  }
  return result;
}

JointLimitProjection::Workspace JointLimitProjection::make_workspace() const {
  const int n = metric_.size();
  Workspace ws;
  ws.qp.reserve(n, metric_.bandwidth);
  ws.target.resize(n);
  ws.lower.resize(n);
  ws.upper.resize(n);
  ws.solution.resize(n);
  return ws;
}

}  // namespace reachcast
