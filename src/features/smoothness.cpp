#include "reachcast/features/smoothness.hpp"

namespace reachcast {
namespace {

constexpr int kPad = TrajectoryKinematics::kPadding;

// Smoothness sums of a Rows × (n + 2·kPad) column-major block p (column stride `stride`,
// column kPad + i = waypoint i), unscaled: out[0] = Σ_{i<N−1} ‖p[i+1] − p[i]‖², then
// Σ_i ‖v_i‖², Σ_i ‖a_i‖², Σ_i ‖j_i‖² of the stencils without their dt factors. One pass over
// the columns; the sums are kept per row (vectorisable) and added up over the rows at the end,
// a fixed order, so results are deterministic (they differ from a plain Eigen squaredNorm by
// reassociation only).
template <int Rows>
[[gnu::always_inline]] inline void stencil_sums(const double* p,
                                                Index stride,
                                                Index n,
                                                double out[4]) {
  double len[Rows] = {}, vel[Rows] = {}, acc[Rows] = {}, jerk[Rows] = {};
  for (Index i = 0; i < n; ++i) {
    const double* c = p + i * stride;  // columns i .. i + 6: p[i−3] .. p[i+3]
    for (int r = 0; r < Rows; ++r) {
      const double m3 = c[r], m2 = c[stride + r], m1 = c[2 * stride + r], z = c[3 * stride + r],
                   p1 = c[4 * stride + r], p2 = c[5 * stride + r], p3 = c[6 * stride + r];
      // For i = N − 1, p1 is the padding copy of z: the increment is exactly 0.
      const double d = p1 - z, v = p1 - m1, a = m2 - m1 - p1 + p2, j = m1 + m2 - m3 - p1 - p2 + p3;
      len[r] += d * d;
      vel[r] += v * v;
      acc[r] += a * a;
      jerk[r] += j * j;
    }
  }
  out[0] = out[1] = out[2] = out[3] = 0.0;
  for (int r = 0; r < Rows; ++r) {
    out[0] += len[r];
    out[1] += vel[r];
    out[2] += acc[r];
    out[3] += jerk[r];
  }
}

// Compact one-sided differences of a 3 × (n + 2·kPad) block (the palm), unscaled:
// out = {Σ‖p[i+1] − p[i]‖², Σ‖p[i+1] − 2p[i] + p[i−1]‖², Σ‖p[i+2] − 3p[i+1] + 3p[i] − p[i−1]‖²}
// over i = −1 … n − 1: every placement that reaches a waypoint after the (held) start, and with
// the padding copies they hold both ends at rest. Unlike the wide central stencils above (whose
// velocity and jerk vanish on an alternating sequence), these see every frequency, so their
// minimiser converges to the continuous one.
[[gnu::always_inline]] inline void compact_sums(const double* p,
                                                Index stride,
                                                Index n,
                                                double out[3]) {
  double vel[3] = {}, acc[3] = {}, jerk[3] = {};
  for (Index i = -1; i < n; ++i) {
    const double* c = p + (kPad - 1 + i) * stride;  // columns of p[i−1] … p[i+2]
    for (int r = 0; r < 3; ++r) {
      const double m1 = c[r], z = c[stride + r], p1 = c[2 * stride + r], p2 = c[3 * stride + r];
      // From first differences, so a resting path gives exact zeros.
      const double d0 = z - m1, d1 = p1 - z, d2 = p2 - p1;
      const double v = d1, a = d1 - d0, j = (d2 - d1) - (d1 - d0);
      vel[r] += v * v;
      acc[r] += a * a;
      jerk[r] += j * j;
    }
  }
  out[0] = vel[0] + vel[1] + vel[2];
  out[1] = acc[0] + acc[1] + acc[2];
  out[2] = jerk[0] + jerk[1] + jerk[2];
}

// The three sums of a trajectory, compiled for baseline x86-64 and AVX-512 (the row loops
// vectorise; no FMA contraction, so both round alike).
__attribute__((target_clones("avx512f", "default"))) void smoothness_sums(
    const TrajectoryKinematics& kinematics, double cfg[4], double wrist[4], double palm[3]) {
  const Index n = kinematics.num_waypoints;
  const Matrix& points = kinematics.joint_centres;
  stencil_sums<kNumDof>(kinematics.configurations.data(), kinematics.configurations.rows(), n, cfg);
  stencil_sums<3>(points.data() + 3 * int(Point::wrist), points.rows(), n, wrist);
  compact_sums(points.data() + 3 * int(Point::palm), points.rows(), n, palm);
}

}  // namespace

SmoothnessTerm::SmoothnessTerm(const FeatureSetOptions&)
    : FeatureTerm("smoothness",
                  {"config_length", "config_velocity", "config_acceleration", "config_jerk",
                   "task_length", "task_velocity", "task_acceleration", "task_jerk",
                   "palm_velocity", "palm_acceleration", "palm_jerk"},
                  Split::uniform) {}

double SmoothnessTerm::fixed_scale(int k, const Configuration&) const {
  // The reference's fixed scales of its eight smoothness features (reference §2.1); the palm
  // terms, which the reference does not have, take the wrist's.
  static const double kScale[11] = {0.1519,   0.0033,   8.17e-07, 8.65e-11, 32.9508 / 100.0, 0.3675,
                                    8.43e-04, 9.62e-08, 0.3675,   8.43e-04, 9.62e-08};
  return kScale[k];
}

void SmoothnessTerm::evaluate(const FeatureContext&,
                              const TrajectoryKinematics& kinematics,
                              const double*,
                              TermWorkspace*,
                              const TermOutput& out) const {
  const Index n = kinematics.num_waypoints;
  const double dt = kinematics.dt;
  const double inv_dt = 1.0 / dt;
  const double c_vel = inv_dt / 4.0;                    // dt / (2dt)²
  const double c_acc = inv_dt * inv_dt * inv_dt / 9.0;  // dt / (3dt²)²
  const double c_jerk = c_acc * inv_dt * inv_dt / 4.0;  // dt / (6dt³)²
  const Matrix& points = kinematics.joint_centres;
  double cfg_sums[4], wrist_sums[4], palm_sums[3];
  smoothness_sums(kinematics, cfg_sums, wrist_sums, palm_sums);
  double* s = out.phi;
  s[0] = cfg_sums[0];
  s[1] = cfg_sums[1] * c_vel;
  s[2] = cfg_sums[2] * c_acc;
  s[3] = cfg_sums[3] * c_jerk;
  if (n > 1) {
    const auto wrist = points.block(3 * int(Point::wrist), 0, 3, n + 2 * kPad);
    s[4] =
        (wrist.middleCols(kPad + 1, n - 1) - wrist.middleCols(kPad, n - 1)).colwise().norm().sum();
  }
  s[5] = wrist_sums[1] * c_vel;
  s[6] = wrist_sums[2] * c_acc;
  s[7] = wrist_sums[3] * c_jerk;
  // Σ‖Δp/dt‖² dt, Σ‖Δ²p/dt²‖² dt, Σ‖Δ³p/dt³‖² dt.
  s[8] = palm_sums[0] * inv_dt;
  s[9] = palm_sums[1] * inv_dt * inv_dt * inv_dt;
  s[10] = palm_sums[2] * inv_dt * inv_dt * inv_dt * inv_dt * inv_dt;
}

}  // namespace reachcast
