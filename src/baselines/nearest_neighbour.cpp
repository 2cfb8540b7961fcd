#include "reachcast/baselines/nearest_neighbour.hpp"

#include <cmath>
#include <limits>
#include <numbers>

#include "reachcast/baselines/min_jerk.hpp"
#include "reachcast/core/error.hpp"
#include "reachcast/model/kinematics.hpp"
#include "reachcast/planning/joint_limit_projection.hpp"
#include "reachcast/planning/metric.hpp"

namespace reachcast {
namespace {

// The partner's wrist in PartnerState::points (distance_points() order).
constexpr int kPartnerWrist = 1;

constexpr double kTwoPi = 2.0 * std::numbers::pi;

Vector3 palm_of(const HumanModel& model, const Configuration& q) {
  KinematicsData fk;
  forward_kinematics(model, q, &fk);
  return fk.point(Point::palm);
}

}  // namespace

std::vector<TrainingMotion> training_motions(const std::vector<LoadedPair>& pairs) {
  std::vector<TrainingMotion> motions;
  motions.reserve(pairs.size());
  for (const LoadedPair& pair : pairs) {
    motions.push_back({pair.name, pair.active, pair.partner, pair.has_partner()});
  }
  return motions;
}

void NearestNeighbourOptions::validate() const {
  check_option(std::isfinite(partner_weight) && partner_weight >= 0,
               "NearestNeighbourOptions::partner_weight = ", partner_weight,
               ". Violated constraint: partner_weight >= 0");
  check_option(std::isfinite(goal_tolerance) && goal_tolerance >= goal_set.tolerance,
               "NearestNeighbourOptions::goal_tolerance = ", goal_tolerance,
               ". Violated constraint: goal_tolerance >= goal_set.tolerance (", goal_set.tolerance,
               ")");
  goal_set.validate();
}

NearestNeighbourPredictor::NearestNeighbourPredictor(const HumanModel& model,
                                                     std::vector<TrainingMotion> motions,
                                                     NearestNeighbourOptions options)
    : model_(model), motions_(std::move(motions)), options_(std::move(options)) {
  options_.validate();
  check_input(!motions_.empty(), "nearest neighbour: the training set has no motion");
  for (const TrainingMotion& m : motions_) {
    check_input(m.active.positions.rows() == kNumDof && m.active.num_frames() >= 2,
                "nearest neighbour: training motion '", m.name, "' has ", m.active.num_frames(),
                " frame(s) of ", m.active.positions.rows(), " DoFs, expected at least 2 frames of ",
                kNumDof);
    check_input(m.active.positions.allFinite(), "nearest neighbour: training motion '", m.name,
                "' has a non-finite value");
    start_palm_.push_back(palm_of(model_, m.active.positions.col(0)));
    end_palm_.push_back(palm_of(model_, m.active.positions.col(m.active.num_frames() - 1)));
    if (m.has_partner) {
      check_input(m.partner.num_frames() == m.active.num_frames() &&
                      m.partner.positions.rows() == kNumDof && m.partner.positions.allFinite(),
                  "nearest neighbour: partner of training motion '", m.name, "' has ",
                  m.partner.num_frames(), " frame(s), expected ", m.active.num_frames(),
                  " finite frames like its active recording");
      partner_wrist_.push_back(
          human_partner_state(model_, m.partner.positions.col(0)).points[kPartnerWrist]);
    } else {
      partner_wrist_.push_back(Vector3::Zero());
    }
  }
}

NeighbourMatch NearestNeighbourPredictor::nearest(const PredictionRequest& request,
                                                  std::string_view exclude) const {
  validate_request(model_, request);
  const Vector3 start = palm_of(model_, request.start);
  const bool use_partner = options_.partner_weight > 0 && request.partner != nullptr;
  const Vector3 partner =
      use_partner ? request.partner->state_at(0.0).points[kPartnerWrist] : Vector3::Zero();
  NeighbourMatch best;
  best.score = std::numeric_limits<double>::infinity();
  for (size_t k = 0; k < motions_.size(); ++k) {
    if (!exclude.empty() && motions_[k].name == exclude) continue;
    NeighbourMatch m;
    m.index = int(k);
    m.name = motions_[k].name;
    m.start_distance = (start_palm_[k] - start).norm();
    m.goal_distance = (end_palm_[k] - request.goal).norm();
    if (use_partner && motions_[k].has_partner) {
      m.partner_distance = (partner_wrist_[k] - partner).norm();
    }
    m.score = m.start_distance + m.goal_distance + options_.partner_weight * m.partner_distance;
    if (m.score < best.score) best = m;
  }
  check_input(best.index >= 0, "nearest neighbour: no training motion left after excluding '",
              exclude, "' (", motions_.size(), " motion(s) in the training set)");
  return best;
}

Prediction NearestNeighbourPredictor::retarget(int index, const PredictionRequest& request) const {
  check_argument(index >= 0 && size_t(index) < motions_.size(),
                 "NearestNeighbourPredictor::retarget(): index ", index, " is not in [0, ",
                 motions_.size(), ")");
  validate_request(model_, request);
  const int n = request.num_waypoints;
  const TrainingMotion& motion = motions_[size_t(index)];

  // 1. Uniform time scaling.
  Prediction result;
  result.trajectory = to_trajectory(motion.active, n);
  result.trajectory.dt = request.dt();
  Matrix& xi = result.trajectory.positions;

  // 2.–3. Same 2π lift as the request's start, then the start offset.
  const DofMask arm = options_.goal_set.movable;
  for (int d = 0; d < kNumDof; ++d) {
    double delta = request.start[d] - xi(d, 0);
    if (model_.is_circular(d)) {
      const double shift = kTwoPi * std::round(delta / kTwoPi);
      xi.row(d).array() += shift;
      delta -= shift;
    }
    if (delta == 0.0) continue;
    if (!arm[size_t(d)] && options_.keep_held_offsets) {
      xi.row(d).array() += delta;
    } else {
      for (int i = 0; i < n; ++i) {
        xi(d, i) += delta * (1.0 - min_jerk_timing(double(i) / double(n - 1)));
      }
    }
  }
  xi.col(0) = request.start;  // exact, whatever the rounding of the additions

  // 4. Goal-set projection of the end, within limits.
  const TrajectoryMetric metric = TrajectoryMetric::stomp(n);
  const GoalSetProjection projection(model_, metric, options_.goal_set);
  const JointLimitProjection limit_projection(metric.fixed_end_precision());
  GoalSetProjection::Workspace ws = projection.make_workspace();
  const GoalSetResult projected =
      projection.project(xi, request.goal, &request.limits, &limit_projection, &ws);
  result.goal_error = (palm_of(model_, xi.col(n - 1)) - request.goal).norm();
  result.status = result.goal_error <= options_.goal_tolerance ? "ok" : "goal_not_reached";
  result.message = "nearest neighbour '" + motion.name + "' retargeted; goal-set projection " +
                   projected.brief_report();
  return result;
}

Prediction NearestNeighbourPredictor::predict(const PredictionRequest& request) const {
  return predict_excluding(request, {});
}

Prediction NearestNeighbourPredictor::predict_excluding(const PredictionRequest& request,
                                                        std::string_view exclude) const {
  const NeighbourMatch match = nearest(request, exclude);
  return retarget(match.index, request);
}

PredictorEntry nearest_neighbour_entry() {
  PredictorEntry e;
  e.name = "nearest-neighbour";
  e.help = "the training reach closest at start and goal, retargeted";
  e.make = [](const std::string&, bool, const PredictorContext& context,
              std::string* why) -> std::unique_ptr<Predictor> {
    if (context.training == nullptr || context.training->empty()) {
      *why = "no training motions";
      return nullptr;
    }
    return std::make_unique<NearestNeighbourPredictor>(*context.model,
                                                       training_motions(*context.training));
  };
  return e;
}

}  // namespace reachcast
