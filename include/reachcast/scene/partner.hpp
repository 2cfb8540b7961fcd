#pragma once
/// The partner seam: what the features and the collision checks need of the other agent in the
/// workspace at one instant, and an interface that supplies it over time. A recorded human is one
/// implementation; a robot brings its own points and primitives through the same state.

#include <array>
#include <vector>

#include "reachcast/core/motion.hpp"
#include "reachcast/model/kinematics.hpp"
#include "reachcast/scene/geometry.hpp"

namespace reachcast {

/// The body points of the distance features, in their order: pelvis, wrist, elbow, shoulder.
/// The active person's points are these joint centres; a partner supplies the same four.
inline constexpr int kNumDistancePoints = 4;
const std::array<Point, kNumDistancePoints>& distance_points();

/// The partner at one instant. A plain value: build it once (forward kinematics and body
/// primitives are computed here, not in every feature evaluation) and share it between threads.
struct PartnerState {
  /// World positions of the partner's points in distance_points() order.
  std::array<Vector3, kNumDistancePoints> points{Vector3::Zero(), Vector3::Zero(), Vector3::Zero(),
                                                 Vector3::Zero()};
  /// Collision primitives: capsules (a human body), then any other shapes (boxes, cylinders,
  /// spheres of a robot's links). The arm is checked against all of them.
  std::vector<Capsule> capsules;
  std::vector<Obstacle> shapes;
};

/// The state of a human partner at configuration q: its joint centres and the capsules of
/// partner_body().
PartnerState human_partner_state(const HumanModel& model, const Configuration& q);

/// `now` moved on by `factor` times its displacement since `before` (points and capsule ends;
/// other shapes and the radii as in `now`): constant-velocity extrapolation.
PartnerState extrapolate(const PartnerState& before, const PartnerState& now, double factor);

/// A partner whose state is known at any time. Implementations are immutable and thread-safe.
class Partner {
 public:
  virtual ~Partner();
  /// The state at time t (s from the start of the prediction; clamped to what is known).
  virtual PartnerState state_at(double t) const = 0;
  /// Whether state_at(t) beyond the present is what the partner will do, known in advance (a
  /// robot following its own trajectory), so that a plan may use it over its horizon. A recorded
  /// human's future is not known to a predictor: false.
  virtual bool future_known() const { return false; }
};

/// A recorded human: its motion interpolated at t (sample_motion_at), forward kinematics and
/// partner_body(). Holds a copy of the motion and a reference to the model (which must outlive
/// it).
class RecordedHumanPartner : public Partner {
 public:
  /// @param motion kNumDof × F configurations with its times from the prediction's start.
  /// @throws InputError if the motion has no frame.
  RecordedHumanPartner(const HumanModel& model, Motion motion);

  PartnerState state_at(double t) const override;
  const Motion& motion() const { return motion_; }

 private:
  const HumanModel* model_;
  Motion motion_;
};

}  // namespace reachcast
