#pragma once
/// Projection of a trajectory into the joint limits in a trajectory metric: per DoF,
///   min (ξ' − ξ)ᵀ A (ξ' − ξ)  s.t.  lower ≤ ξ' ≤ upper,
/// over the waypoints after the first (which stays fixed), A a positive definite band matrix
/// (the fixed-end acceleration or jerk metric, reference §4.2 step 2). The original solved this
/// with a dense dual QP (eiquadprog); here a dual active set on the few held variables (with the
/// metric's inverse, computed once) solves it exactly, band factorisations taking over when many
/// are held, and a trajectory already within limits is returned as it is without any solve.

#include <string>
#include <vector>

#include "reachcast/core/options.hpp"
#include "reachcast/core/types.hpp"
#include "reachcast/model/joint_limits.hpp"
#include "reachcast/planning/band_matrix.hpp"

namespace reachcast {

/// Outcome of one box-constrained QP.
enum class BoxQpStatus {
  optimal,                ///< KKT conditions hold (also when the target was feasible: x = target)
  infeasible,             ///< some lower bound above its upper bound, or a NaN bound
  iteration_limit,        ///< stopped with a feasible, not optimal, iterate
  not_positive_definite,  ///< the metric is not positive definite
};
std::string to_string(BoxQpStatus status);

/// Scratch of solve_box_qp for problems of up to `size` variables; reused, it allocates nothing.
struct BoxQpWorkspace {
  explicit BoxQpWorkspace(int size = 0, int bandwidth = 0);
  void reserve(int size, int bandwidth);

  Vector gradient, step, difference;
  std::vector<int> state;  // 0 free, 1 at lower, 2 at upper, 3 fixed (lower == upper)
  std::vector<int> free_index;
  Matrix reduced;                                // band of A restricted to the free variables
  std::vector<int> held;                         // the dense dual phase's held variables
  std::vector<double> multipliers, held_system;  // their multipliers and the factor of G_HH
};

/// Result of solve_box_qp.
struct BoxQpResult {
  BoxQpStatus status = BoxQpStatus::optimal;
  int iterations = 0;  ///< factorisations (band, or of the held variables' system)
  int num_active = 0;  ///< variables at a bound at the solution
};

/// min ½ (x − target)ᵀ A (x − target) s.t. lower ≤ x ≤ upper, A symmetric positive definite band.
/// Dual-style active set from the unconstrained minimiser (hold the most violated variable, release
/// wrong-sign multipliers; about one band factorisation per held variable), with a primal
/// active-set fallback (feasible iterates, finite termination) after 2n + 10 factorisations.
/// @param max_iterations cap on factorisations (0 = 10·n + 20).
/// @param factor optional: full_band_factor(a). The first factorisation, with every variable free
/// (when none is fixed), is then copied from it instead of computed; the results are the same.
/// @param inverse optional: box_qp_inverse(a). When no variable is fixed, the dual phase then
/// works on the held variables alone: with G = A⁻¹, holding H gives x = t + G_{:,H} λ with
/// G_HH λ = b_H − t_H and multipliers λ, a small system per step instead of band solves. It takes
/// the same steps as the band path, so the solution is the same up to rounding; when more than
/// 24 variables are held, it gives way to the band path.
BoxQpResult solve_box_qp(const BandMatrix& a,
                         const Eigen::Ref<const Vector>& target,
                         const Eigen::Ref<const Vector>& lower,
                         const Eigen::Ref<const Vector>& upper,
                         Eigen::Ref<Vector> x,
                         BoxQpWorkspace* workspace,
                         int max_iterations = 0,
                         const Matrix* factor = nullptr,
                         const Matrix* inverse = nullptr);

/// The dense inverse of `a` (n × n), for solve_box_qp; empty if `a` is not positive definite.
Matrix box_qp_inverse(const BandMatrix& a);

/// The band Cholesky factor of `a` as solve_box_qp computes it with every variable free
/// ((bandwidth + 1) × n, zero past the end); empty if `a` is not positive definite.
Matrix full_band_factor(const BandMatrix& a);

/// Options of JointLimitProjection.
struct JointLimitProjectionOptions {
  /// Project into [lower + margin, upper − margin] (rad or m), so that a projected trajectory
  /// passes a `contains` test despite rounding (the original used 1e−5).
  double margin = 1e-9;
  /// Cap on band factorisations per DoF (0 = 10·n + 20).
  int max_iterations = 0;

  static const OptionTable<JointLimitProjectionOptions>& fields();
  /// @throws OptionError naming the field, its value and the constraint.
  void validate() const;
};

/// Outcome of a joint-limit projection of a trajectory.
enum class JointLimitStatus {
  within_limits,  ///< nothing to do: the trajectory was returned unchanged
  projected,      ///< some DoFs were projected; all waypoints are within limits
  not_converged,  ///< a QP hit its iteration cap; the trajectory is within limits, not optimal
  infeasible,     ///< limits narrower than twice the margin, or a QP failed
};
std::string to_string(JointLimitStatus status);

/// Result of JointLimitProjection::project.
struct JointLimitResult {
  JointLimitStatus status = JointLimitStatus::within_limits;
  std::string message;     ///< empty unless something went wrong
  int dofs_projected = 0;  ///< DoFs whose QP was solved
  int iterations = 0;      ///< band factorisations over all DoFs

  /// Every waypoint is within limits (within_limits, projected or not_converged).
  bool usable() const { return status != JointLimitStatus::infeasible; }
  std::string brief_report() const;
};

/// Joint-limit projection of trajectories whose waypoints 1 … n are free (n = metric size) and
/// waypoint 0 is fixed. Immutable; one Workspace per thread.
class JointLimitProjection {
 public:
  /// @param metric A on waypoints 1 … n (e.g. TrajectoryMetric::fixed_end_precision()).
  /// @throws std::invalid_argument if the metric is empty or the options are invalid.
  explicit JointLimitProjection(BandMatrix metric, JointLimitProjectionOptions options = {});

  /// Per-thread scratch; allocates once.
  struct Workspace {
    BoxQpWorkspace qp;
    Vector target, lower, upper, solution;
  };
  Workspace make_workspace() const;

  const BandMatrix& metric() const { return metric_; }
  const JointLimitProjectionOptions& options() const { return options_; }

  /// Projects every bounded DoF of waypoints 1 … n in place; other waypoints are not touched.
  /// @param positions kNumDof × N with N ≥ n + 1.
  JointLimitResult project(Eigen::Ref<Matrix> positions,
                           const JointLimits& limits,
                           Workspace* workspace) const;

  /// True if waypoints 1 … n of every bounded DoF lie within [lower, upper] (margin not applied).
  bool within_limits(const Eigen::Ref<const Matrix>& positions, const JointLimits& limits) const;

 private:
  BandMatrix metric_;
  Matrix factor_;   // full_band_factor(metric_): every QP's first factorisation
  Matrix inverse_;  // box_qp_inverse(metric_): the QPs' dual phase on the held variables
  JointLimitProjectionOptions options_;
};

}  // namespace reachcast
