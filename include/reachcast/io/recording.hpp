#pragma once
/// Recordings of the human model in the 50-column configuration CSV (T-RO 2016
/// / ICRA 2015 data): strict reading, unwrapping and Euler-branch repair,
/// resampling, writing, pairing of the active and partner folders, and joint
/// limits derived from training recordings.

#include <array>
#include <string>
#include <string_view>
#include <vector>

#include "reachcast/core/motion.hpp"
#include "reachcast/core/trajectory.hpp"
#include "reachcast/core/types.hpp"
#include "reachcast/model/human_model.hpp"
#include "reachcast/model/joint_limits.hpp"

namespace reachcast {

/// Number of columns of the configuration CSV: the time step and 49
/// configuration values.
inline constexpr int kRecordingColumns = 50;

/// Euler triples whose two equivalent branches the reader repairs.
enum class EulerGroup : int { shoulder = 0, elbow, wrist };
inline constexpr int kNumEulerGroups = 3;

/// The DoFs of an Euler group, in chain order (shoulder Y1-X-Y2, elbow Z-X-Y,
/// wrist Z-X-Y).
const std::array<int, 3>& euler_group_dofs(EulerGroup group);

/// The other representation of the same rotation: (a+π, −b, c−π) for a proper
/// triple (first and last axes equal, e.g. Y-X-Y), (a+π, π−b, c+π) for a
/// Tait–Bryan triple (e.g. Z-X-Y).
std::array<double, 3> other_euler_branch(const std::array<double, 3>& angles, bool proper);

/// A DoF that still changes by more than the jump threshold between two frames.
struct AngleJump {
  int dof = 0;      ///< DoF index
  Index frame = 0;  ///< the jump is from frame − 1 to frame
  double size = 0;  ///< |q[frame] − q[frame − 1]| in rad
};

/// A joint centre that moves more than the threshold in one frame (a marker
/// glitch).
struct PointJump {
  Index frame = 0;  ///< the jump is from frame − 1 to frame
  double size = 0;  ///< metres
};

/// Residual of a joint-centre fit (fit_configurations); all zero for
/// configuration recordings.
struct FitResidual {
  bool fitted = false;                  ///< true if the configurations come from a fit
  double elbow_rms = 0, elbow_max = 0;  ///< metres
  double wrist_rms = 0, wrist_max = 0;  ///< metres
  double direction_rms = 0,
         direction_max = 0;    ///< hand-direction angle error, rad
  int unconverged_frames = 0;  ///< frames whose Gauss–Newton stopped at the iteration limit
};

/// Problems found in a recording and repairs done while reading it.
struct RecordingReport {
  /// Per DoF: frames at which unwrapping changed the multiple of 2π added to
  /// the file's value.
  std::array<int, kNumDof> unwrapped_wraps{};
  /// Per Euler group: frames represented on the other branch than in the file.
  std::array<int, kNumEulerGroups> branch_switched_frames{};
  /// Rotational jumps larger than RecordingOptions::jump_threshold that remain
  /// after repair (singularities, marker glitches), ordered by frame then DoF.
  std::vector<AngleJump> remaining_jumps;
  /// Wrist-centre jumps larger than RecordingOptions::wrist_jump_threshold.
  std::vector<PointJump> wrist_jumps;
  /// Time steps after the first row (0 if the recording has a single frame).
  double dt_min = 0, dt_median = 0, dt_max = 0;
  FitResidual fit;

  /// Number of repaired frames (wraps plus branch switches).
  int repairs() const;
  /// One-line human-readable summary.
  std::string summary() const;
};

/// A recording: configurations at (not exactly uniform) times.
struct Recording {
  std::string path;
  std::vector<double> time;  ///< seconds, time[0] = 0, strictly increasing
  Matrix positions;          ///< kNumDof × F, column f at time[f]
  RecordingReport report;

  Index num_frames() const { return positions.cols(); }
  double duration() const { return time.empty() ? 0.0 : time.back(); }
};

/// How a configuration CSV is read.
struct RecordingOptions {
  bool unwrap = true;           ///< unwrap circular DoFs along time (differences into (−π, π])
  bool repair_euler = true;     ///< per frame, the Euler branch and 2π shifts
                                ///< closest to the last frame
  double jump_threshold = 0.5;  ///< rad per frame, reported as a remaining jump
  double wrist_jump_threshold = 0.03;  ///< m per frame, reported as a wrist jump
  /// Model for the circular DoFs and the wrist check; nullptr:
  /// HumanModel::load_default(), once.
  const HumanModel* model = nullptr;
  /// Frames per second of a 12-column joint-centre file (read_recording), whose
  /// rows carry no time.
  double joint_centre_rate = 100;

  /// @throws OptionError naming the field, its value and the
  /// constraint.
  void validate() const;
};

/// Reads the 50-column configuration CSV: column 0 is the time step since the
/// previous frame (its value on the first row is ignored, even if not 0:
/// time[0] = 0), the 23 DoFs are at dof_csv_columns(), the other columns are
/// ignored. No header; blank lines are skipped. Then unwraps and repairs as the
/// options say (clean_recording) and fills the report.
/// @throws InputError "file:line:field: ..." (fields 1-based) for a missing or
/// empty file, a file or line beyond the limits of core/input.hpp, a wrong
/// column count, a truncated last line, text or a non-finite number in a field,
/// a value beyond ±kMaxCoordinate (m or rad), a time step outside
/// [kMinTimeStep, kMaxTimeStep] after the first row, or fewer than 2 frames.
Recording read_configuration_csv(const std::string& path, const RecordingOptions& options = {});

/// Reads configuration CSV text as read_configuration_csv does; `source` names
/// it in messages.
Recording parse_configuration_csv(std::string_view text,
                                  const std::string& source,
                                  const RecordingOptions& options = {});

/// Unwraps and repairs `recording->positions` in place as the options say and
/// refills its report (keeping report.fit): the step read_configuration_csv
/// applies after parsing.
void clean_recording(Recording* recording, const RecordingOptions& options = {});

/// The recording as a Motion (file name, times, positions): the view the
/// evaluation scores.
Motion to_motion(const Recording& recording);

/// Linear interpolation at times 0, dt, 2dt, … below the duration, then the
/// last frame's time: the final step is shorter than dt unless the duration is
/// a multiple of dt (within 1e-9 s), so the duration and the final
/// configuration are kept. The report is copied, dt statistics recomputed.
Recording resample(const Recording& recording, double dt);

/// The motion's configurations at the ascending `times` by linear interpolation between its
/// frames (clamped to its span). @throws InputError for a motion without frames.
Matrix interpolate(const Motion& motion, const std::vector<double>& times);
/// `num_waypoints` (≥ 2) waypoints uniformly over the duration, dt = duration /
/// (N − 1), by linear interpolation; the last waypoint is the last frame.
/// @throws InputError for fewer than 2 frames.
Trajectory to_trajectory(const Recording& recording, int num_waypoints);

/// Writes the 50-column format: dt column (0 on the first row), the 23 DoFs in
/// their columns, all other columns 0; numbers with %.17g so that doubles read
/// back exactly. Written atomically.
/// @throws InputError if a value is not finite or the file cannot be written.
void write_configuration_csv(const std::string& path, const Trajectory& trajectory);

/// An active recording and the partner's recording of the same time window.
struct RecordingPair {
  std::string name;  ///< active file name without .csv, e.g. "[0235-0413]_human1_"
  std::string active_path, partner_path;  ///< partner_path empty: a single-person recording
};

/// Matches the .csv files of two folders by their frame-range prefix
/// "[BBBB-EEEE]" (other files are ignored), sorted by name.
/// @throws InputError naming the folder or file for a missing folder, a folder
/// without .csv file, a .csv file without the prefix, two files with the same
/// prefix, or a file without a partner.
std::vector<RecordingPair> pair_folders(const std::string& active_dir,
                                        const std::string& partner_dir);

/// Both recordings of a pair.
/// The .csv files of a folder of single-person recordings (any names), sorted by name, as pairs
/// without a partner. @throws InputError naming the folder if it is missing or has no .csv file.
std::vector<RecordingPair> single_recordings(const std::string& dir);

struct LoadedPair {
  std::string name;
  Recording active, partner;  ///< partner without frames: no partner

  bool has_partner() const { return partner.num_frames() > 0; }
};

/// Reads both files of a pair (read_recording: either format), or only the active one when
/// pair.partner_path is empty. @throws InputError naming both files if their frame counts differ.
LoadedPair load_pair(const RecordingPair& pair, const RecordingOptions& options = {});

/// Limits covering every frame of `recordings`: per DoF [min − m, max + m] with
/// m = max(margin, relative_margin · (max − min)). Circular DoFs use the
/// shortest arc of the circle covering each recording's whole range [min, max]
/// of its unwrapped values (so a recording whose frames jump over part of the
/// circle still fits in one 2π lift), lower shifted into (−π, π]; one whose arc
/// plus both margins reaches 2π is unbounded. DoFs constant in the data
/// (PelvisRotX/Y) get ±margin.
/// @throws InputError if there is no frame; std::invalid_argument for a
/// negative margin.
JointLimits derive_joint_limits(const std::vector<Recording>& recordings,
                                const HumanModel& model,
                                double margin = 0.02,
                                double relative_margin = 0.05);

/// The recording with each circular DoF shifted by one 2πk for all frames so
/// that its first frame lies in [c − π, c + π), c the middle of its limits: for
/// a first frame inside the limits this is the lift in [lower, lower + 2π), and
/// one just outside stays next to them.
Recording wrap_into_limits(const Recording& recording, const JointLimits& limits);

}  // namespace reachcast
