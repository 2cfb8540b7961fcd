#pragma once
/// Nearest-neighbour retrieval: the training reach that starts and ends closest to the request,
/// replayed at the request's duration and retargeted to its start and goal.
///
/// Selection. Score of a training motion = ‖p_start − p̂_start‖ + ‖p_end − ĝ‖: palm position at
/// its first frame against the request's start palm, plus palm position at its last frame against
/// the request's goal (m; the two distances are summed so neither end dominates, both being in the
/// same unit and of similar size). With partner_weight > 0 and a partner in both, the distance
/// between the partners' start wrists is added, weighted (the wrist is one of the points every
/// partner supplies, PartnerState).
///
/// Retargeting, in order:
/// 1. Uniform time scaling: the neighbour resampled to N waypoints over its own duration
///    (to_trajectory), then played at dt = request duration / (N − 1).
/// 2. Circular DoFs are shifted by one 2πk for the whole motion into the lift of the request's
///    start (start difference wrapped into (−π, π]).
/// 3. Start offset δ = q_start(request) − q_start(neighbour): arm DoFs (those the goal-set
///    projection moves) get δ·(1 − s(τ)), s the minimum-jerk timing, so the start matches exactly
///    and the correction fades with zero slope at both ends; held DoFs (pelvis pose, shoulder
///    offsets, segment lengths) get δ over the whole motion (option keep_held_offsets), because
///    they say where the person stands and how long the arm is, which the reach does not change.
/// 4. Goal-set projection (Algorithm 1, planning/goal_set_projection.hpp) of the whole trajectory
///    onto the goal in the STOMP metric, within the request's limits: it moves the last waypoint
///    onto the goal and spreads the correction smoothly backwards over the trajectory (the metric's
///    column Σ·e_N), leaving the start in place.
/// A motion identical to the query therefore comes back unchanged (δ = 0, its end already on the
/// goal, its waypoints within limits derived from it).

#include <string>
#include <string_view>
#include <vector>

#include "reachcast/io/recording.hpp"
#include "reachcast/model/human_model.hpp"
#include "reachcast/planning/goal_set_projection.hpp"
#include "reachcast/planning/predictor.hpp"
#include "reachcast/planning/predictor_registry.hpp"

namespace reachcast {

/// One training reach: the active person's recording and, optionally, the partner's.
struct TrainingMotion {
  std::string name;  ///< e.g. "[0235-0413]_human1_" (RecordingPair::name); leave-one-out key
  Recording active;
  Recording partner;  ///< valid if has_partner (same frames as active)
  bool has_partner = false;
};

/// Training motions from recording pairs (name, active and partner recordings).
std::vector<TrainingMotion> training_motions(const std::vector<LoadedPair>& pairs);

/// Options of NearestNeighbourPredictor.
struct NearestNeighbourOptions {
  /// Weight of the partners' start wrist distance in the score (0: ignore the partner).
  double partner_weight = 0.0;
  /// Held DoFs carry the start offset over the whole motion (see the file comment); false: they
  /// fade like the arm DoFs.
  bool keep_held_offsets = true;
  /// Goal-set projection of the end onto the goal (its tolerance is the landing tolerance).
  GoalSetOptions goal_set;
  /// Palm error at the last waypoint above which the status is goal_not_reached (m).
  double goal_tolerance = 1e-2;

  /// @throws OptionError naming the field, its value and the constraint.
  void validate() const;
};

/// The training motion chosen for a request.
struct NeighbourMatch {
  int index = -1;                 ///< into NearestNeighbourPredictor::motions()
  std::string name;               ///< its name
  double start_distance = 0.0;    ///< start palm distance (m)
  double goal_distance = 0.0;     ///< end palm to request goal (m)
  double partner_distance = 0.0;  ///< partner start wrist distance (m; 0 if not used)
  double score = 0.0;             ///< start + goal + partner_weight · partner distance
};

/// Retrieval over a fixed training set ("nearest-neighbour": deterministic, no re-planning).
/// Immutable after construction; predict() is const and thread-safe.
class NearestNeighbourPredictor : public Predictor {
 public:
  /// @throws InputError if there is no motion, a motion has fewer than 2 frames or non-finite
  ///         values, or a partner's frame count differs from its active recording.
  NearestNeighbourPredictor(const HumanModel& model,
                            std::vector<TrainingMotion> motions,
                            NearestNeighbourOptions options = {});

  const std::vector<TrainingMotion>& motions() const { return motions_; }
  const NearestNeighbourOptions& options() const { return options_; }

  /// The best-scoring motion, skipping the one named `exclude` (exact name; empty: none).
  /// @throws InputError if every motion is excluded, or for an invalid request.
  NeighbourMatch nearest(const PredictionRequest& request, std::string_view exclude = {}) const;

  const std::string& name() const override { return name_; }
  bool stochastic() const override { return false; }
  bool replans() const override { return false; }
  /// The retargeted neighbour (see the file comment). The message names the neighbour and the
  /// projection's outcome.
  /// @throws InputError as nearest().
  Prediction predict(const PredictionRequest& request) const override;
  /// The same, skipping the motion named `exclude` (leave-one-out).
  Prediction predict_excluding(const PredictionRequest& request, std::string_view exclude) const;

  /// Steps 1–4 of the retargeting for a given motion (tests, diagnostics).
  Prediction retarget(int index, const PredictionRequest& request) const;

 private:
  HumanModel model_;
  std::vector<TrainingMotion> motions_;
  NearestNeighbourOptions options_;
  std::vector<Vector3> start_palm_, end_palm_, partner_wrist_;
  std::string name_ = "nearest-neighbour";
};

/// The registry entry of "nearest-neighbour" (needs PredictorContext::training).
PredictorEntry nearest_neighbour_entry();

}  // namespace reachcast
