#pragma once
/// Human–robot workspace sharing: every test motion predicted with a robot as the partner instead
/// of the recorded human (the paper's last experiment), with and without re-planning, and without
/// the robot for comparison. Scores against the recording (DTW) and the smallest clearance between
/// the predicted arm and the robot.

#include <memory>
#include <string>
#include <vector>

#include "reachcast/experiments/experiment.hpp"
#include "reachcast/scene/robot_partner.hpp"

namespace reachcast {

/// The robot of an experiment or a prediction: its model, the mapping of the distance points,
/// and its motion (a joint trajectory or a generated scenario).
struct RobotSetup {
  std::shared_ptr<const RobotModel> robot;
  PartnerMapping mapping;
  RobotTrajectory motion;
  std::string description;            ///< e.g. "models/pr2_like.urdf, scenario S.json"
  std::vector<std::string> warnings;  ///< from reading the URDF (meshes as boxes)

  std::shared_ptr<const Partner> partner() const;
};

/// Reads a robot: the URDF, the mapping JSON, and either a joint-trajectory CSV or a scenario JSON
/// (exactly one of them non-empty). Empty paths for urdf/map take the shipped robot's files.
/// @throws InputError naming the file and what is wrong.
RobotSetup load_robot_setup(const std::string& urdf_path,
                            const std::string& map_path,
                            const std::string& trajectory_csv,
                            const std::string& scenario_path);

/// The smallest clearance (m) between the arm of configuration q and the partner state's
/// primitives: arm spheres against the partner's capsules and shapes (negative: penetration).
double arm_partner_clearance(const HumanModel& model,
                             const Configuration& q,
                             const PartnerState& s);

/// The clearance of every waypoint of a trajectory to the partner at the waypoint's time.
Vector clearance_over_time(const HumanModel& model,
                           const Trajectory& trajectory,
                           const Partner& partner);

/// Smallest distance between the partner's primitives and the segment a–b over the times
/// [0, duration] (sampled every 0.01 s and 0.01 m).
double partner_distance_to_segment(const Partner& partner,
                                   const Vector3& a,
                                   const Vector3& b,
                                   double duration);

/// One line of the human–robot scores.csv.
struct HumanRobotRow {
  std::string method;  ///< "ioc" (robot as partner) or "ioc-no-robot"
  bool replan = false;
  std::string motion;
  int run = 0;
  MotionScores scores;
  double min_clearance = 0.0;  ///< m, predicted arm vs the robot over the motion
  std::string status;
};

/// Header of the human–robot scores.csv.
inline constexpr const char* kHumanRobotScoresHeader =
    "method,replan,motion,run,dtw_task,dtw_joints,min_clearance_m,status";

struct HumanRobotResult {
  std::vector<HumanRobotRow> rows;
  /// Per test motion: the robot's smallest distance to the palm's start→goal line during the reach.
  std::vector<std::string> motions;
  std::vector<double> occlusion_distance;
  double occlusion_fraction = 0.0;  ///< motions within 0.15 m
  std::vector<std::string> warnings, learning;
  int failed_rows = 0;
  double seconds = 0.0;
};

/// Distance (m) within which the robot occludes a reach (the default scenario's requirement).
inline constexpr double kOcclusionDistance = 0.15;

/// Runs the experiment: learns the two weight sets on `train_dir` (or reads options.weights_*),
/// predicts every motion of `test_dir` with the robot of `setup`, writes OUT/scores.csv,
/// OUT/report.md, OUT/plots/*.svg, OUT/predictions/<condition>/<motion>-run<k>.csv and the
/// weights. Methods: options.methods if set to other than the defaults, else ioc.
/// @throws InputError for unreadable input, an existing output folder without options.force.
HumanRobotResult run_human_robot(const std::string& train_dir,
                                 const std::string& test_dir,
                                 const std::string& scene_path,
                                 const RobotSetup& setup,
                                 const HumanModel& model,
                                 const ExperimentOptions& options,
                                 const std::string& out_dir);

}  // namespace reachcast
