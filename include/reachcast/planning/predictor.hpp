#pragma once
/// The one interface every prediction method implements (the learned cost and the presets
/// through Goal Set STOMP, and the baselines), and the one request they all answer. It sits in
/// `planning` so that the baselines implement it without depending on the prediction module.

#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include "reachcast/core/motion.hpp"
#include "reachcast/core/trajectory.hpp"
#include "reachcast/core/types.hpp"
#include "reachcast/model/human_model.hpp"
#include "reachcast/model/joint_limits.hpp"
#include "reachcast/scene/partner.hpp"

namespace reachcast {

class Scene;

/// A goal the person may be reaching for.
struct NamedGoal {
  std::string name;
  Vector3 position = Vector3::Zero();
};

/// One reach to predict: the person's state at the start and what was seen before it, where the
/// palm ends, how long the reach takes, and what surrounds it.
struct PredictionRequest {
  std::string name;  ///< the motion's name, for messages and files
  /// Configuration at the start; the prediction's first waypoint. Circular DoFs in the 2π lift of
  /// `limits` (wrap_into_limits), as the joint-limit projections compare angles as they are.
  Configuration start = Configuration::Zero();
  /// Configurations before the start, oldest first, kNumDof × H; may be empty (a reach that
  /// starts at rest).
  Matrix history = Matrix(kNumDof, 0);
  /// Palm goal point, world frame (m).
  Vector3 goal = Vector3::Zero();
  /// Goals the person may be reaching for (goal inference); empty when the goal is given.
  std::vector<NamedGoal> candidates;
  /// Duration from the start to the end of the reach (s).
  double duration = 1.0;
  /// The partner (a recorded human, a robot), time 0 = the start; nullptr: no partner.
  std::shared_ptr<const Partner> partner;
  /// Static obstacles; nullptr for none. Not owned.
  const Scene* scene = nullptr;
  /// Obstacle of `scene` holding the goal (contact rule), −1 for none.
  int goal_obstacle = -1;
  /// Joint limits the prediction stays within (default: none bounded).
  JointLimits limits;
  /// Waypoints of the predicted trajectory, first = start, last = end (≥ 3).
  int num_waypoints = 100;
  /// Seed of a stochastic predictor.
  std::uint64_t seed = 0;
  /// What was observed of the active person (and of the partner), times from the reach's first
  /// frame. Predictors that classify a reach from what they have seen read it. A protocol may
  /// grant more than the start: the paper's GMM-GMR comparison classifies from the first P % of
  /// the recorded motion and then predicts it from its start (Predictor::observed_fraction).
  Motion observed, observed_partner;

  /// Time step of the prediction: duration / (num_waypoints − 1).
  double dt() const { return duration / double(num_waypoints - 1); }
};

/// Throws InputError naming the field unless the request is valid by itself: finite start, goal,
/// history (kNumDof rows) and partner, a positive finite duration, num_waypoints ≥ 3, bounded
/// limits with finite lower ≤ upper, and a goal within reach of the start (check_goal_reachable).
void validate_request(const HumanModel& model, const PredictionRequest& request);

/// A predicted reach and how it went.
struct Prediction {
  /// num_waypoints waypoints at dt = duration / (num_waypoints − 1); column 0 is the start.
  Trajectory trajectory;
  /// "ok" for a usable prediction, else the predictor's status (e.g. "goal_not_reached").
  std::string status = "ok";
  std::string message;      ///< what the predictor did or why it failed
  double goal_error = 0.0;  ///< palm distance from the goal at the last waypoint (m)
  /// Index into request.candidates (or a goal class) the predictor recognised; −1 if none.
  int recognised = -1;
  int plans = 0;         ///< plans made (Goal Set STOMP methods; 0 for the others)
  int iterations = 0;    ///< optimiser iterations over all plans
  double seconds = 0.0;  ///< wall time of the prediction

  bool usable() const { return status == "ok"; }
  std::string brief_report() const;
};

/// A prediction method. Implementations are immutable after construction; predict() is const and
/// thread-safe.
class Predictor {
 public:
  virtual ~Predictor();
  /// The method's name, as in scores.csv and on the command line (e.g. "ioc", "gmm-gmr-30").
  virtual const std::string& name() const = 0;
  /// True if the prediction depends on request.seed (run several times per motion).
  virtual bool stochastic() const = 0;
  /// True if it re-plans against the partner's motion while the reach executes.
  virtual bool replans() const = 0;
  /// Fraction of the recorded reach the method is granted as `observed` by the whole-motion
  /// protocols (GMM-GMR's early classification); 0 = only the start.
  virtual double observed_fraction() const { return 0.0; }
  /// True if it cannot predict without the partner's motion.
  virtual bool needs_partner() const { return false; }
  /// True if it predicts where the reach ends itself (from what it observed) rather than ending
  /// at request.goal; Prediction::goal_error still measures the distance to request.goal.
  virtual bool infers_goal() const { return false; }
  /// Predicts the reach. Invalid input throws InputError; a failure of the method is a status.
  virtual Prediction predict(const PredictionRequest& request) const = 0;
};

/// The palm goal error of the last waypoint of `trajectory`.
double final_goal_error(const HumanModel& model, const Trajectory& trajectory, const Vector3& goal);

}  // namespace reachcast
