#pragma once
/// Online prediction: the goal a person reaches for and the rest of the reach, updated as the
/// frames of the motion arrive.
///
/// Goal inference is cost-based (Dragan and Srinivasa 2013) with the learned cost C:
///   P(g | prefix) ∝ P(g) · exp(−β · [C*(now → g) − C*(start → g)]),
/// where C*(a → g) is the cost of the Goal Set STOMP plan from a to g (the cost of the prefix is
/// the same for every goal and cancels). The plan from now to g is also the predicted remainder
/// for g, so one plan per candidate goal and update gives both. Each plan starts at the last
/// observed configuration with the observed configurations before it as its smoothness history,
/// is warm-started from the previous update's plan for the same goal (its rest, re-timed to the
/// new remaining duration and blended onto the observed state), and faces the partner forecast
/// over its horizon (the last observed partner configuration moving on with its observed
/// velocity, decaying with a time constant).
///
/// The remaining duration of a reach to g is unknown online; DurationModel estimates it from the
/// palm's distance to g, its observed speed and the elapsed time, by a linear least-squares fit
/// on the training motions (docs/formats.md, "Online model").

#include <cstdint>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include <array>

#include "reachcast/core/options.hpp"
#include "reachcast/core/trajectory.hpp"
#include "reachcast/core/types.hpp"
#include "reachcast/features/weights.hpp"
#include "reachcast/io/recording.hpp"
#include "reachcast/model/human_model.hpp"
#include "reachcast/model/joint_limits.hpp"
#include "reachcast/planning/predictor.hpp"
#include "reachcast/planning/stomp.hpp"
#include "reachcast/scene/scene.hpp"

namespace reachcast {

/// Remaining duration of a reach: c0 + c1·distance + c2·speed + c3·elapsed, clamped to
/// [minimum, maximum] (s; distance from the palm to the goal in m, palm speed in m/s).
struct DurationModel {
  std::array<double, 4> coefficients{0.5, 1.5, 0.0, 0.0};
  double minimum = 0.1, maximum = 3.0;

  double remaining(double distance, double speed, double elapsed) const;
};

/// What online prediction needs besides the cost: the candidate goals (with their prior), the
/// duration model and the temperature β. Stored in a weights file as its `online` member.
struct OnlineModel {
  std::vector<NamedGoal> goals;
  Vector prior;  ///< one probability per goal (sums to 1); empty = uniform
  DurationModel duration;
  double beta = 1.0;

  /// The prior as given, or uniform.
  Vector prior_or_uniform() const;
  /// The `online` member's JSON text.
  std::string to_json() const;
  /// @throws InputError naming `source` and the field for malformed text.
  static OnlineModel from_json(const std::string& text, const std::string& source);
};

/// Palm position at the last frame of a recording.
Vector3 final_palm(const HumanModel& model, const Recording& recording);

/// Candidate goals from training reaches: with a non-empty scene, one per obstacle that holds
/// the end of at least one reach (Scene::nearest_obstacle of the final palm), at the mean final
/// palm position of those reaches, named after the obstacle; without, clusters of the final palm
/// positions (a reach joins the first cluster whose mean is within `radius`, else starts one),
/// named "goal-1", "goal-2", ... Goals are in obstacle (or cluster) order.
/// @throws InputError for no recording.
std::vector<NamedGoal> candidate_goals(const HumanModel& model,
                                       const std::vector<Recording>& actives,
                                       const Scene* scene,
                                       double radius = 0.15);

/// Index of the goal nearest to `point`.
int nearest_goal(const std::vector<NamedGoal>& goals, const Vector3& point);

/// Fits the duration model on training reaches: every 0.1 s of each reach, the remaining time
/// against the distance to its final palm, the palm speed (backward difference over 0.05 s) and
/// the elapsed time. @throws InputError for no recording.
DurationModel fit_duration_model(const HumanModel& model, const std::vector<Recording>& actives);

/// Reads a goals file {"goals": [{"name": ..., "position": [x, y, z]}, ...]}.
/// @throws InputError naming the file and field.
std::vector<NamedGoal> load_goals(const std::string& path);
/// The goals of the `goals` array of JSON text; `source` names it in messages.
std::vector<NamedGoal> parse_goals(const std::string& text, const std::string& source);

/// The `online` member of a weights file into `model`; false if it has none.
/// @throws InputError if the member is malformed.
bool online_model_from_weights(const FeatureWeights& weights, OnlineModel* model);

/// softmax(log prior − β·delta): non-finite deltas get probability 0; if no delta is finite the
/// prior is returned.
Vector goal_posterior(const Vector& prior, const Vector& delta, double beta);

/// β ≥ 0 minimising the mean log-loss −log P(true | delta) over the samples (uniform prior),
/// by golden-section search on log β (the log-loss is convex in β). 0 if no sample
/// discriminates.
double fit_beta(const std::vector<Vector>& deltas, const std::vector<int>& truth);

/// Options of OnlinePredictor.
struct OnlineOptions {
  double update_period = 0.1;  ///< s of recording time between updates (update_due)
  int num_waypoints = 60;      ///< waypoints of each plan
  /// STOMP iterations of a goal's plan from the start, whose cost is C*(start → g).
  int first_iterations = 40;
  /// Iterations that plan gets per update, from the first update on, until it has
  /// first_iterations (0: all of them at the first update). 10 spreads the start plans' cost
  /// over the first four updates, so that no update is the slowest by far, at a cost in goal
  /// accuracy early in the reach (docs/results.md, "Online rollouts").
  int start_iterations = 0;
  int iterations = 10;  ///< STOMP iterations of a warm-started plan
  int history = 7;      ///< observed configurations handed to each plan
  /// Goals whose probability is at least this get their remainder in the update (the most
  /// likely goal always does).
  double report_probability = 0.05;
  /// Time constant of the partner forecast's velocity decay (s).
  double partner_decay = 0.3;
  std::uint64_t seed = 1;
  int threads =
      1;  ///< plans of one update in parallel (0 = all cores); results do not depend on it
  /// The plans' options. Fewer rollouts than offline (10, 3 of them reused): online plans are
  /// warm-started at every update, and the screening in docs/results.md ("Online rollouts") found
  /// goal accuracy and remainder DTW level with 20 for half the latency.
  StompOptions stomp = [] {
    StompOptions o;
    o.num_threads = 1;
    o.num_rollouts = 10;
    o.num_reused_rollouts = 3;
    return o;
  }();

  /// The 2016 code's planner choices where ours differ (StompOptions::original_2016()'s seed
  /// timing and limit metric; the 2016 code had no online predictor).
  static OnlineOptions original_2016();
  /// The fields for --set (`reachcast options stream`); stomp.num_waypoints,
  /// stomp.max_iterations and stomp.num_threads are set by num_waypoints, the iteration counts
  /// and threads.
  static const OptionTable<OnlineOptions>& fields();
  /// @throws OptionError naming the field, its value and the constraint.
  void validate() const;
};

/// The prediction for one candidate goal.
struct GoalForecast {
  std::string name;
  Vector3 position = Vector3::Zero();
  double probability = 0.0;
  double delta = 0.0;         ///< C*(now → g) − C*(start → g)
  double arrival_time = 0.0;  ///< s, predicted time the reach ends (recording time)
  std::string status = "ok";  ///< the plan's status, or why there is none
  bool reported = false;      ///< the remainder is filled (likely goal)
  /// The remainder from the last observed frame: num_waypoints waypoints, dt = remaining / (N − 1).
  Trajectory remainder;
  Matrix palm;  ///< 3 × N palm positions of the remainder
};

/// One update of the online predictor.
struct OnlineUpdate {
  double time = 0.0;  ///< recording time of the last observed frame (s)
  int frames = 0;     ///< frames observed
  std::vector<GoalForecast> goals;
  int most_likely = -1;       ///< index into goals
  std::string status = "ok";  ///< ok, no_frames, or no_plan (no goal could be planned)
  double latency_seconds = 0.0;

  std::string brief_report() const;
};

/// Online prediction of one reach (see the file comment). Not thread-safe: one instance per
/// stream; it runs its plans in parallel itself (options.threads).
class OnlinePredictor {
 public:
  /// @param weights the learned cost (effective weights of every feature group).
  /// @param scene static obstacles, may be null; not owned.
  /// @throws InputError for no goal or invalid weights; OptionError for invalid options.
  OnlinePredictor(const HumanModel& model,
                  const FeatureWeights& weights,
                  const Scene* scene,
                  OnlineModel online,
                  JointLimits limits,
                  OnlineOptions options = {});
  ~OnlinePredictor();

  /// Forgets every observation and plan (a new reach).
  void reset();
  /// Adds a frame at recording time `time` (s, increasing). Circular DoFs are unwrapped onto
  /// the previous frame's. @throws InputError for a non-finite value or a time not after the
  /// previous frame's.
  void observe(double time, const Configuration& active, const Configuration* partner = nullptr);
  /// True at the first frame and whenever update_period has passed since the last scheduled
  /// update.
  bool update_due() const;
  /// Updates the posterior and the plans from the frames seen so far. `remaining` replaces the
  /// duration model's estimate (oracle rows).
  OnlineUpdate update(std::optional<double> remaining = std::nullopt);

  const OnlineModel& online() const { return online_; }
  const OnlineOptions& options() const { return options_; }
  int frames() const { return int(times_.size()); }

 private:
  struct Impl;
  const HumanModel* model_;
  OnlineModel online_;
  OnlineOptions options_;
  std::unique_ptr<Impl> impl_;
  std::vector<double> times_;
  std::vector<Configuration> active_, partner_;
  double next_update_ = 0.0;
};

/// Feeds every frame of `active` (with the partner's frame, if given) to `predictor` in order and
/// returns the update of every frame at which one was due, as a stream of the recording would.
/// @throws InputError if the partner has another number of frames.
std::vector<OnlineUpdate> replay_recording(OnlinePredictor* predictor,
                                           const Recording& active,
                                           const Recording* partner = nullptr);

/// Computes the online model of a set of training pairs: the candidate goals (candidate_goals),
/// the duration model (fit_duration_model) and β fitted (fit_beta) on the goal costs of every
/// update of every training reach replayed through an OnlinePredictor with `options`.
OnlineModel fit_online_model(const HumanModel& model,
                             const std::vector<LoadedPair>& training,
                             const Scene* scene,
                             const FeatureWeights& weights,
                             const JointLimits& limits,
                             const OnlineOptions& options = {});

/// Stores `online` as the `online` member of a weights file.
void store_online_model(const OnlineModel& online, FeatureWeights* weights);

/// The remainder of a minimum-jerk reach from an observed palm state: the quintic from
/// (position, velocity, acceleration) to `goal` at rest over `duration` (3 × N palm points, or
/// any dimension: `from`, `velocity`, `acceleration` and `to` have the same size).
Matrix quintic_to_rest(const Vector& from,
                       const Vector& velocity,
                       const Vector& acceleration,
                       const Vector& to,
                       double duration,
                       int num_waypoints);

}  // namespace reachcast
