#include "reachcast/scene/partner.hpp"

#include "reachcast/core/error.hpp"
#include "reachcast/scene/scene.hpp"

namespace reachcast {

const std::array<Point, kNumDistancePoints>& distance_points() {
  static const std::array<Point, kNumDistancePoints> points = {Point::pelvis, Point::wrist,
                                                               Point::elbow, Point::shoulder};
  return points;
}

PartnerState extrapolate(const PartnerState& before, const PartnerState& now, double factor) {
  check_argument(before.capsules.size() == now.capsules.size(),
                 "extrapolate: the two states have different bodies");
  PartnerState out = now;
  for (std::size_t k = 0; k < out.points.size(); ++k) {
    out.points[k] += factor * (now.points[k] - before.points[k]);
  }
  for (std::size_t k = 0; k < out.capsules.size(); ++k) {
    out.capsules[k].a += factor * (now.capsules[k].a - before.capsules[k].a);
    out.capsules[k].b += factor * (now.capsules[k].b - before.capsules[k].b);
  }
  return out;
}

PartnerState human_partner_state(const HumanModel& model, const Configuration& q) {
  KinematicsData fk;
  forward_kinematics(model, q, &fk);
  PartnerState state;
  for (int k = 0; k < kNumDistancePoints; ++k) state.points[k] = fk.point(distance_points()[k]);
  const PartnerBody body = partner_body(model, fk);
  state.capsules.assign(body.begin(), body.end());
  return state;
}

Partner::~Partner() = default;

RecordedHumanPartner::RecordedHumanPartner(const HumanModel& model, Motion motion)
    : model_(&model), motion_(std::move(motion)) {
  check_input(motion_.num_frames() >= 1 && motion_.times.size() == motion_.num_frames() &&
                  motion_.positions.rows() == kNumDof,
              motion_.name.empty() ? std::string("partner motion") : motion_.name, ": ",
              motion_.num_frames(), " frame(s) of ", motion_.positions.rows(), " DoFs with ",
              motion_.times.size(), " times, expected at least 1 frame of ", kNumDof,
              " DoFs with one time each");
}

PartnerState RecordedHumanPartner::state_at(double t) const {
  return human_partner_state(*model_, sample_motion_at(motion_, t));
}

}  // namespace reachcast
