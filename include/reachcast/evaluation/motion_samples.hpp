#pragma once
/// The quantities the evaluation compares: five joint centres and the palm pose of every frame of a
/// motion, with the frame times, and the two distances between frames used by DTW and by the
/// speed profiles of the spectral arc length.

#include <cmath>
#include <vector>

#include "reachcast/core/motion.hpp"
#include "reachcast/core/trajectory.hpp"
#include "reachcast/core/types.hpp"
#include "reachcast/model/human_model.hpp"

namespace reachcast {

/// Number of joint centres compared by the joint-centre metric: torso, shoulder, elbow, wrist and
/// palm (the original code's choice, which produced the paper's tables; the paper's text lists the
/// pelvis instead of the palm).
inline constexpr int kNumEvaluatedPoints = 5;

/// Frames of a motion as the evaluation sees them.
struct MotionSamples {
  /// 15 × T: rows 3k..3k+2 are torso, shoulder, elbow, wrist, palm (k = 0..4), metres.
  Matrix points;
  /// 7 × T: palm position x y z (m) and orientation as a unit quaternion qw qx qy qz.
  Matrix palm_pose;
  /// T frame times (s), strictly increasing.
  std::vector<double> time;

  Index num_frames() const { return points.cols(); }
};

/// The two distances between frames used in the paper's evaluation.
enum class MotionMetric {
  /// c = Σ over the 5 evaluated points of ‖p₁ − p₂‖ (Euclidean, not squared).
  joint_centres,
  /// c = ‖p₁ − p₂‖ + 0.1·acos(min(1, |⟨q₁, q₂⟩|)) on the palm frame; for unit quaternions the
  /// second term is 0.05·θ, θ being the angle of the relative rotation. No threshold.
  task_space,
};

/// Weight of the rotation term of the task-space metric (the original's 0.05·2).
inline constexpr double kTaskRotationWeight = 0.1;

/// Joint centres and palm pose of each column of `positions` (kNumDof × T) by forward kinematics,
/// with the given frame times.
/// @throws InputError for a wrong row count, no frame, a time count different from the frame
/// count, non-finite values or times that do not strictly increase.
MotionSamples sample_motion(const HumanModel& model,
                            const Matrix& positions,
                            std::vector<double> time);
/// A motion (e.g. an io Recording) on its stored frames and times, as given (not resampled).
MotionSamples sample_motion(const HumanModel& model, const Motion& motion);
/// A trajectory on its waypoints, at times k·dt.
MotionSamples sample_motion(const HumanModel& model, const Trajectory& trajectory);

/// Joint-centre distance between frame i of `a` and frame j of `b`:
/// Σ_{k<5} ‖a.points(3k..3k+2, i) − b.points(3k..3k+2, j)‖. No bounds checks.
inline double joint_centre_distance(const MotionSamples& a,
                                    Index i,
                                    const MotionSamples& b,
                                    Index j) {
  const double* pa = a.points.col(i).data();
  const double* pb = b.points.col(j).data();
  double sum = 0.0;
  for (int k = 0; k < 3 * kNumEvaluatedPoints; k += 3) {
    const double dx = pa[k] - pb[k], dy = pa[k + 1] - pb[k + 1], dz = pa[k + 2] - pb[k + 2];
    sum += std::sqrt(dx * dx + dy * dy + dz * dz);
  }
  return sum;
}

/// Task-space distance between frame i of `a` and frame j of `b`:
/// ‖Δp‖ + 0.1·acos(min(1, |⟨q₁, q₂⟩|)), the acos evaluated in its numerically stable atan2 form
/// (equal for unit quaternions). No bounds checks.
inline double task_space_distance(const MotionSamples& a,
                                  Index i,
                                  const MotionSamples& b,
                                  Index j) {
  const double* pa = a.palm_pose.col(i).data();
  const double* pb = b.palm_pose.col(j).data();
  const double dx = pa[0] - pb[0], dy = pa[1] - pb[1], dz = pa[2] - pb[2];
  const double dot = pa[3] * pb[3] + pa[4] * pb[4] + pa[5] * pb[5] + pa[6] * pb[6];
  // acos(|⟨q₁,q₂⟩|) is the angle between q₁ and ±q₂; 2·atan2(‖q₁ − s q₂‖, ‖q₁ + s q₂‖) is the same
  // angle without acos's loss of half the digits near 1 (identical poses cost 0, not ~1e-9).
  const double s = dot < 0 ? -1.0 : 1.0;
  double minus = 0, plus = 0;
  for (int k = 3; k < 7; ++k) {
    const double m = pa[k] - s * pb[k], p = pa[k] + s * pb[k];
    minus += m * m;
    plus += p * p;
  }
  return std::sqrt(dx * dx + dy * dy + dz * dz) +
         kTaskRotationWeight * 2.0 * std::atan2(std::sqrt(minus), std::sqrt(plus));
}

/// Distance of the given metric between frame i of `a` and frame j of `b`.
inline double frame_distance(
    MotionMetric metric, const MotionSamples& a, Index i, const MotionSamples& b, Index j) {
  return metric == MotionMetric::joint_centres ? joint_centre_distance(a, i, b, j)
                                               : task_space_distance(a, i, b, j);
}

}  // namespace reachcast
