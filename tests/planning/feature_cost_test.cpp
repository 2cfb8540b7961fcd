// The feature cost of a plan: a partner whose future is known is forecast at every waypoint of
// the plan (and its cost is the feature set's with that forecast), a partner whose future is not
// known is held at the plan's start; the start-collision probe faces the partner at the start.

#include "reachcast/planning/feature_cost.hpp"

#include <cmath>
#include <limits>

#include <gtest/gtest.h>

#include "reachcast/io/recording.hpp"
#include "support/pairs.hpp"

namespace reachcast {
namespace {

const HumanModel& model() {
  static const HumanModel m = HumanModel::load_default();
  return m;
}

const LoadedPair& pair() {
  static const LoadedPair p = testing::tro_training_pair(7, model());
  return p;
}

// The recorded partner, declaring its future known (as a robot following its own plan does).
class KnownFuturePartner : public RecordedHumanPartner {
 public:
  using RecordedHumanPartner::RecordedHumanPartner;
  bool future_known() const override { return true; }
};

// The active person's recorded reach on n evenly spaced waypoints over [t0, t0 + duration].
Trajectory active_reach(double t0, double duration, int n) {
  const Motion active = to_motion(pair().active);
  Trajectory t;
  t.dt = duration / double(n - 1);
  t.positions.resize(kNumDof, n);
  for (int i = 0; i < n; ++i) t.positions.col(i) = sample_motion_at(active, t0 + t.dt * i);
  return t;
}

struct PlanCost {
  std::shared_ptr<const FeatureSet> features = std::make_shared<FeatureSet>();
  // Effective weights as given (no obstacle override), so the independent sum below needs no
  // knowledge of FeatureCostOptions.
  FeatureCostFactory factory{features, Vector::Ones(features->size()),
                             FeatureCostOptions{std::numeric_limits<double>::quiet_NaN(), 0.0}};
  PlanContext plan;
  PlanCost(std::shared_ptr<const Partner> partner, double t0, double duration, int n) {
    plan.model = &model();
    plan.partner = std::move(partner);
    plan.time = t0;
    plan.duration = duration;
    plan.num_waypoints = n;
  }
  double cost(const Trajectory& t) const {
    const auto c = factory.make(plan);
    auto ws = c->make_workspace(int(t.num_waypoints()));
    Vector per_waypoint(t.num_waypoints());
    return c->evaluate(t, ws.get(), per_waypoint);
  }
  // The feature set's weighted total with the partner given per waypoint (or held if one state).
  double direct(const Trajectory& t, const std::vector<PartnerState>& states) const {
    FeatureContext context;
    context.model = &model();
    if (states.size() == 1) {
      context.partner = states.front();
    } else {
      context.partner_forecast = states;
    }
    FeatureWorkspace ws = features->make_workspace(t.num_waypoints());
    Vector per_waypoint(t.num_waypoints()), phi(features->size());
    return features->evaluate_weighted(t, context, factory.weights(), &ws, per_waypoint, phi);
  }
};

TEST(FeatureCostFactory, AKnownFutureIsForecastAtEveryWaypointAnUnknownOneIsHeld) {
  REACHCAST_REQUIRE_DATA();
  const Motion partner_motion = to_motion(pair().partner);
  // A plan over the middle of the recording: the partner's future is recorded throughout.
  const double t0 = 0.2 * partner_motion.duration(), duration = 0.7 * partner_motion.duration();
  const int n = 31;
  const auto held = std::make_shared<RecordedHumanPartner>(model(), partner_motion);
  const auto known = std::make_shared<KnownFuturePartner>(model(), partner_motion);
  ASSERT_FALSE(held->future_known());
  const Trajectory reach = active_reach(t0, duration, n);

  std::vector<PartnerState> forecast;
  for (int i = 0; i < n; ++i) forecast.push_back(held->state_at(t0 + reach.dt * i));
  const double with_forecast = PlanCost(known, t0, duration, n).cost(reach);
  const double with_held = PlanCost(held, t0, duration, n).cost(reach);
  const PlanCost reference(nullptr, t0, duration, n);
  EXPECT_EQ(with_forecast, reference.direct(reach, forecast));
  EXPECT_EQ(with_held, reference.direct(reach, {held->state_at(t0)}));
  EXPECT_NE(with_forecast, with_held) << "the partner does not move over the plan";

  // Without the number of waypoints there is nothing to forecast at: the partner is held.
  PlanCost unknown_count(known, t0, duration, n);
  unknown_count.plan.num_waypoints = 0;
  EXPECT_EQ(unknown_count.cost(reach), with_held);
}

// A partner translated at constant velocity (the pelvis DoFs) moves every point and capsule
// linearly: extrapolating from two past states gives its true later state, and the factory's
// forecast of a partner of unknown future is that extrapolation, capped at the horizon.
TEST(FeatureCostFactory, AnUnknownFutureIsExtrapolatedAtTheCurrentVelocityUpToTheHorizon) {
  Motion walk;
  walk.times = Vector::LinSpaced(41, 0.0, 2.0);
  walk.positions = model().resting_posture().replicate(1, 41);
  const Vector3 velocity(0.3, -0.2, 0.1);
  for (int f = 0; f < 41; ++f) {
    for (int d = 0; d < 3; ++d) {
      walk.positions(dof::kPelvisTransX + d, f) += velocity[d] * walk.times[f];
    }
  }
  const auto partner = std::make_shared<RecordedHumanPartner>(model(), walk);
  const PartnerState a = partner->state_at(0.4), b = partner->state_at(0.5);
  const PartnerState later = partner->state_at(0.9);
  const PartnerState out = extrapolate(a, b, 4.0);  // 0.4 s ahead of b at b − a per 0.1 s
  for (int k = 0; k < kNumDistancePoints; ++k) {
    EXPECT_LT((out.points[k] - later.points[k]).norm(), 1e-12) << k;
  }
  ASSERT_EQ(out.capsules.size(), later.capsules.size());
  for (std::size_t k = 0; k < out.capsules.size(); ++k) {
    EXPECT_LT((out.capsules[k].a - later.capsules[k].a).norm(), 1e-12) << k;
    EXPECT_LT((out.capsules[k].b - later.capsules[k].b).norm(), 1e-12) << k;
    EXPECT_EQ(out.capsules[k].radius, later.capsules[k].radius);
  }

  // The factory: at t0 = 0.5 with a 0.3 s horizon, waypoint i sees the partner min(0.3, τ_i)
  // ahead of its state at t0, extrapolated from the window [0.4, 0.5].
  const double t0 = 0.5, duration = 1.0;
  const int n = 11;
  PlanCost extrapolated(partner, t0, duration, n), held(partner, t0, duration, n);
  extrapolated.plan.partner_velocity_horizon = 0.3;
  extrapolated.plan.velocity_window = 0.1;
  std::vector<PartnerState> expected;
  for (int i = 0; i < n; ++i) {
    expected.push_back(extrapolate(a, b, std::min(0.3, duration * i / double(n - 1)) / 0.1));
  }
  Trajectory reach;
  reach.dt = duration / double(n - 1);
  reach.positions = model().resting_posture().replicate(1, n);
  for (int i = 0; i < n; ++i) reach.positions(dof::kPelvisTransY, i) += 0.8 + 0.01 * i;
  const double cost = extrapolated.cost(reach);
  EXPECT_EQ(cost, extrapolated.direct(reach, expected));
  EXPECT_NE(cost, held.cost(reach));
  // At the prediction's start there is no past to take a velocity from: held.
  PlanCost at_start(partner, 0.0, duration, n);
  at_start.plan.partner_velocity_horizon = 0.3;
  EXPECT_EQ(at_start.cost(reach), PlanCost(partner, 0.0, duration, n).cost(reach));
}

TEST(FeatureCost, TheStartCollisionProbeFacesThePartnerAtThePlansStart) {
  REACHCAST_REQUIRE_DATA();
  // The partner's own configuration puts the arm inside the partner's body at the plan's start;
  // the active person's recorded configuration of that instant is clear of it.
  const int n = 21;
  const Motion partner_motion = to_motion(pair().partner);
  const double t0 = 0.2 * partner_motion.duration(), duration = 0.7 * partner_motion.duration();
  const auto known = std::make_shared<KnownFuturePartner>(model(), partner_motion);
  PlanCost setup(known, t0, duration, n);
  const auto cost = setup.factory.make(setup.plan);
  auto ws = cost->make_workspace(n);
  const Configuration on_partner = sample_motion_at(partner_motion, t0);
  EXPECT_TRUE(cost->in_collision(on_partner, ws.get()));
  const Configuration own = sample_motion_at(to_motion(pair().active), t0);
  EXPECT_FALSE(cost->in_collision(own, ws.get()));
}

}  // namespace
}  // namespace reachcast
