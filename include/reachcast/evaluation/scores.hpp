#pragma once
/// The paper's validation scores of one prediction against its recording (DESIGN.md,
/// "Conventions the evaluation must follow exactly").

#include "reachcast/core/motion.hpp"
#include "reachcast/core/trajectory.hpp"
#include "reachcast/evaluation/dtw.hpp"
#include "reachcast/evaluation/spectral.hpp"
#include "reachcast/evaluation/statistics.hpp"
#include "reachcast/model/human_model.hpp"

namespace reachcast {

/// Scores of one predicted motion.
struct MotionScores {
  double dtw_task = 0.0;    ///< DTW, task-space metric (palm frame)
  double dtw_joints = 0.0;  ///< DTW, joint-centre metric (torso, shoulder, elbow, wrist, palm)
  /// 100·(SAL_pred − SAL_rec)/|SAL_rec| of the task-space speed (%); > 0: prediction smoother.
  double sal_task = 0.0;
  /// The same for the joint-centre speed (%).
  double sal_joints = 0.0;
  /// 100·(SPARC_pred − SPARC_rec)/|SPARC_rec| of the task-space speed (%), SPARC (2015) with its
  /// reference defaults; > 0: prediction smoother. NaN if the recording's SPARC is 0.
  double sparc_task = 0.0;
  /// The same for the joint-centre speed (%).
  double sparc_joints = 0.0;
};

/// Relative SAL difference 100·(sal_predicted − sal_recorded)/|sal_recorded| in percent; positive
/// when the prediction is smoother (SAL closer to 0).
double sal_difference_percent(double sal_predicted, double sal_recorded);

/// Scores `predicted` (uniform waypoints, normally 0.01 s, over the recording's duration) against
/// `recorded`:
/// - DTW: the recording on its stored frames as they are (not resampled, not filtered), the
///   prediction on its waypoints; both metrics, unnormalised totals.
/// - SAL (2012, 1000 samples, 20 Hz): speed profiles of the same metrics with the true time steps,
///   both resampled to 0.01 s by linear interpolation (the identity for a prediction at 0.01 s),
///   then sal_difference_percent(SAL_pred, SAL_rec).
/// - SPARC (2015, SparcOptions defaults): the same uniform speed profiles, the same relative
///   difference.
/// @throws InputError for a motion with fewer than 2 frames or invalid values.
MotionScores score_prediction(const HumanModel& model,
                              const Motion& recorded,
                              const Trajectory& predicted);

}  // namespace reachcast
