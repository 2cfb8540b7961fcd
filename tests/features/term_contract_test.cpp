// The contract every feature term keeps, checked on every registered term: its per-waypoint
// weighted values sum to its weighted total, its results do not depend on the thread or on what
// the workspace evaluated before, it allocates nothing once its workspace is sized, and it is
// zero where its definition says. Deliberately broken terms show that the checks can fail.

#include <algorithm>
#include <atomic>
#include <cmath>
#include <map>
#include <string>
#include <thread>
#include <vector>

#include <gtest/gtest.h>

#include "feature_test_support.hpp"
#include "reachcast/core/random.hpp"
#include "reachcast/features/feature_set.hpp"
#include "support/allocation_counter.hpp"

namespace reachcast {
namespace {

using testing::box_at;
using testing::constant;
using testing::model;

// Relative tolerance of Σ_i c_i against w·Φ_term: both are sums of the same products.
constexpr double kSumTolerance = 1e-12;

Vector3 rest_point(Point p) {
  KinematicsData fk;
  forward_kinematics(model(), model().resting_posture(), &fk);
  return fk.point(p);
}

// The partner standing `offset` away from the model's resting posture, facing it.
PartnerState partner_at(const Vector3& offset) {
  Configuration q = model().resting_posture();
  q[dof::kPelvisTransX] += offset.x();
  q[dof::kPelvisTransY] += offset.y();
  q[dof::kPelvisTransZ] += offset.z();
  q[dof::kPelvisRotZ] = 3.14159265358979323846;
  return human_partner_state(model(), q);
}

// A trajectory and its context (the scenes and the forecast it points to live in world()).
struct Case {
  std::string name;
  Trajectory trajectory;
  FeatureContext context;
};

struct World {
  Scene near_scene{
      {box_at(rest_point(Point::palm) + Vector3(0.03, 0.0, -0.05), Vector3(0.2, 0.2, 0.05)),
       box_at(rest_point(Point::elbow) + Vector3(0.0, 0.4, 0.0), Vector3(0.1, 0.1, 0.1))}};
  Scene far_scene{
      {box_at(rest_point(Point::palm) + Vector3(5.0, 0.0, 0.0), Vector3(0.5, 0.5, 0.5))}};
  std::vector<PartnerState> forecast;
};

const World& world() {
  static const World w = [] {
    World out;
    for (int i = 0; i < 40; ++i) out.forecast.push_back(partner_at(Vector3(0.4 + 0.01 * i, 0, 0)));
    return out;
  }();
  return w;
}

// A random smooth reach of n waypoints around the resting posture.
Trajectory reach(std::uint64_t seed, Index n, double dt) {
  RandomStream rng(seed);
  Configuration a, b;
  for (int d = 0; d < kNumDof; ++d) {
    a[d] = d >= dof::kTorsoX ? 0.4 * rng.normal() : 0.0;
    b[d] = d >= dof::kTorsoX ? 0.2 * rng.normal() : 0.0;
  }
  Trajectory t = constant(model().resting_posture(), n, dt);
  for (Index i = 0; i < n; ++i) {
    const double x = n > 1 ? double(i) / double(n - 1) : 0.0;
    t.positions.col(i) += a * x + b * x * x;
  }
  return t;
}

// Cases on which every term is evaluated: alone at rest, a reach near a partner and obstacles
// (with history and the contact rule), the same facing a moving partner, and very short ones.
std::vector<Case> contract_cases() {
  std::vector<Case> cases;
  FeatureContext alone;
  alone.model = &model();
  cases.push_back({"alone_at_rest", constant(model().resting_posture(), 30, 0.02), alone});

  FeatureContext crowded = alone;
  crowded.scene = &world().near_scene;
  crowded.partner = partner_at(Vector3(0.5, 0.1, 0.0));
  crowded.goal_obstacle = 0;
  crowded.history = model().resting_posture().replicate(1, 7);
  for (std::uint64_t seed = 1; seed <= 4; ++seed) {
    cases.push_back({"crowded_reach_" + std::to_string(seed), reach(seed, 40, 0.025), crowded});
  }
  FeatureContext moving = crowded;
  moving.partner.reset();
  moving.partner_forecast = world().forecast;
  cases.push_back({"moving_partner", reach(7, 40, 0.025), moving});
  cases.push_back({"two_waypoints", reach(8, 2, 0.5), crowded});
  cases.push_back({"one_waypoint", reach(9, 1, 0.1), crowded});
  return cases;
}

struct Evaluation {
  Vector phi, per_waypoint;
  double total = 0.0;
  bool in_collision = false;
  std::vector<double> penetration;

  bool operator==(const Evaluation& o) const {
    return phi.size() == o.phi.size() && (phi.array() == o.phi.array()).all() &&
           per_waypoint.size() == o.per_waypoint.size() &&
           (per_waypoint.array() == o.per_waypoint.array()).all() && total == o.total &&
           in_collision == o.in_collision && penetration == o.penetration;
  }
};

Vector weights_for(const FeatureSet& set) {
  RandomStream rng(17);
  Vector w(set.size());
  for (int k = 0; k < set.size(); ++k) w[k] = 0.5 + rng.uniform();
  return w;
}

Evaluation evaluate(const FeatureSet& set, const Case& c, FeatureWorkspace* ws) {
  Evaluation e;
  e.phi.resize(set.size());
  e.per_waypoint.resize(c.trajectory.num_waypoints());
  e.total =
      set.evaluate_weighted(c.trajectory, c.context, weights_for(set), ws, e.per_waypoint, e.phi);
  e.in_collision = ws->in_collision;
  e.penetration = ws->penetration;
  return e;
}

/// The checks that do not depend on the term's definition, as failure lines (empty: it holds).
std::vector<std::string> generic_failures(const std::shared_ptr<const FeatureTerm>& term) {
  std::vector<std::string> failures;
  const auto fail = [&](const std::string& line) {
    failures.push_back(term->group() + ": " + line);
  };
  const FeatureSet set({term});
  const std::vector<Case> cases = contract_cases();
  const Vector w = weights_for(set);
  Index longest = 0;
  for (const auto& c : cases) longest = std::max(longest, c.trajectory.num_waypoints());

  std::vector<Evaluation> reference;
  for (const auto& c : cases) {
    FeatureWorkspace fresh = set.make_workspace(c.trajectory.num_waypoints());
    reference.push_back(evaluate(set, c, &fresh));
    const Evaluation& e = reference.back();
    if (!e.phi.allFinite() || !e.per_waypoint.allFinite()) fail(c.name + ": non-finite values");
    // The per-waypoint split sums to the weighted total w·Φ_term.
    double dot = 0.0, magnitude = 0.0;
    for (int k = 0; k < set.size(); ++k) {
      dot += w[k] * e.phi[k];
      magnitude += std::abs(w[k] * e.phi[k]);
    }
    const double sum = e.per_waypoint.sum();
    if (std::abs(sum - dot) > kSumTolerance * magnitude ||
        std::abs(e.total - dot) > kSumTolerance * magnitude) {
      fail(c.name + ": per-waypoint sum " + std::to_string(sum) + " and total " +
           std::to_string(e.total) + " differ from w·Φ = " + std::to_string(dot));
    }
    // Unweighted evaluation gives the same Φ.
    Vector phi(set.size());
    set.evaluate(c.trajectory, c.context, &fresh, phi);
    if (!(phi.array() == e.phi.array()).all())
      fail(c.name + ": evaluate and evaluate_weighted differ");
  }

  // One workspace reused across cases, in another order: no state carries over.
  FeatureWorkspace shared = set.make_workspace(longest);
  for (std::size_t r = cases.size(); r-- > 0;) {
    if (!(evaluate(set, cases[r], &shared) == reference[r])) {
      fail(cases[r].name + ": result depends on what the workspace evaluated before");
    }
  }

  // Once sized, evaluations allocate nothing.
  std::vector<Vector> phis, costs;
  for (const auto& c : cases) {
    phis.emplace_back(set.size());
    costs.emplace_back(c.trajectory.num_waypoints());
  }
  const long term_allocations = testing::allocations_of([&] {
    for (std::size_t r = 0; r < cases.size(); ++r) {
      set.evaluate_weighted(cases[r].trajectory, cases[r].context, w, &shared, costs[r], phis[r]);
    }
  });
  if (term_allocations > 0) fail(std::to_string(term_allocations) + " allocations after warm-up");

  // Several threads, each with its own workspace, evaluating every case: the same bits.
  constexpr int kThreads = 3;
  std::vector<std::vector<Evaluation>> threaded(kThreads);
  std::vector<std::thread> pool;
  for (int t = 0; t < kThreads; ++t) {
    pool.emplace_back([&, t] {
      FeatureWorkspace ws = set.make_workspace(longest);
      for (int round = 0; round < 3; ++round) {
        threaded[std::size_t(t)].clear();
        for (const auto& c : cases) threaded[std::size_t(t)].push_back(evaluate(set, c, &ws));
      }
    });
  }
  for (auto& thread : pool) thread.join();
  for (int t = 0; t < kThreads; ++t) {
    for (std::size_t r = 0; r < cases.size(); ++r) {
      if (!(threaded[std::size_t(t)][r] == reference[r])) {
        fail(cases[r].name + ": thread " + std::to_string(t) + " gives other bits");
      }
    }
  }
  return failures;
}

// ---------------------------------------------------------------------------------------------
// Where each registered term is zero by its definition: every group needs an entry.

using ZeroCases = std::vector<Case>;

std::map<std::string, ZeroCases> zero_cases() {
  FeatureContext alone;
  alone.model = &model();
  const Trajectory moving = reach(3, 30, 0.02);
  Configuration away_from_rest = model().resting_posture();
  away_from_rest[dof::kElbowZ] += 0.7;
  away_from_rest[dof::kTorsoX] -= 0.2;
  std::map<std::string, ZeroCases> zero;

  FeatureContext with_history = alone;
  with_history.history = away_from_rest.replicate(1, 5);
  zero["smoothness"] = {
      {"constant_without_history", constant(away_from_rest, 25, 0.03), alone},
      {"constant_with_history", constant(away_from_rest, 25, 0.03), with_history}};

  FeatureContext far_partner = alone;
  far_partner.partner = partner_at(Vector3(3.0, 0.0, 0.0));
  zero["distance"] = {{"no_partner", moving, alone},
                      {"partner_beyond_cutoff", moving, far_partner}};

  // Posture terms see only their DoFs: the others may move.
  Trajectory rest_pose = constant(model().resting_posture(), 20, 0.05);
  rest_pose.positions.row(dof::kPelvisTransX).setLinSpaced(0.0, 0.5);
  rest_pose.positions.row(dof::kArmTrans).array() += 0.02;
  zero["posture"] = {{"resting_posture", rest_pose, far_partner}};

  FeatureContext far_everything = far_partner;
  far_everything.scene = &world().far_scene;
  zero["obstacle"] = {{"nothing_to_collide_with", moving, alone},
                      {"far_from_everything", moving, far_everything}};
  return zero;
}

std::vector<std::string> zero_failures(const std::shared_ptr<const FeatureTerm>& term) {
  static const std::map<std::string, ZeroCases> zero = zero_cases();
  const auto it = zero.find(term->group());
  if (it == zero.end()) {
    return {term->group() + ": no zero case; add where the term is zero to zero_cases()"};
  }
  std::vector<std::string> failures;
  const FeatureSet set({term});
  for (const Case& c : it->second) {
    FeatureWorkspace ws = set.make_workspace(c.trajectory.num_waypoints());
    const Evaluation e = evaluate(set, c, &ws);
    for (int k = 0; k < set.size(); ++k) {
      if (e.phi[k] != 0.0) {
        failures.push_back(set.names()[std::size_t(k)] + ": " + std::to_string(e.phi[k]) + " on " +
                           c.name + ", expected 0");
      }
    }
    if (!e.per_waypoint.isZero(0.0)) failures.push_back(term->group() + ": cost on " + c.name);
  }
  return failures;
}

// ---------------------------------------------------------------------------------------------
// Every registered term

class RegisteredTerm : public ::testing::TestWithParam<int> {
 protected:
  std::shared_ptr<const FeatureTerm> term() const {
    return registered_terms()[std::size_t(GetParam())](FeatureSetOptions{});
  }
};

TEST_P(RegisteredTerm, KeepsTheGenericContract) {
  const auto failures = generic_failures(term());
  for (const auto& f : failures) ADD_FAILURE() << f;
}

TEST_P(RegisteredTerm, IsZeroWhereItsDefinitionSays) {
  const auto failures = zero_failures(term());
  for (const auto& f : failures) ADD_FAILURE() << f;
}

// Not trivially zero: somewhere among the contract cases the term has a nonzero feature.
TEST_P(RegisteredTerm, IsNonzeroSomewhere) {
  const FeatureSet set({term()});
  bool nonzero = false;
  for (const Case& c : contract_cases()) {
    FeatureWorkspace ws = set.make_workspace(c.trajectory.num_waypoints());
    nonzero = nonzero || !evaluate(set, c, &ws).phi.isZero(0.0);
  }
  EXPECT_TRUE(nonzero) << term()->group();
}

INSTANTIATE_TEST_SUITE_P(
    Registry,
    RegisteredTerm,
    ::testing::Range(0, int(registered_terms().size())),
    [](const ::testing::TestParamInfo<int>& param) {
      return registered_terms()[std::size_t(param.param)](FeatureSetOptions{})->group();
    });

// ---------------------------------------------------------------------------------------------
// Broken terms: the checks above fail for them.

// |q_elbow − rest| dt per waypoint, but the per-waypoint split counts each value twice.
class DoubleCountingTerm : public FeatureTerm {
 public:
  DoubleCountingTerm() : FeatureTerm("double_counting", {"elbow"}, Split::per_waypoint) {}
  KinematicsNeeds needs() const override { return {}; }
  void evaluate(const FeatureContext& context,
                const TrajectoryKinematics& kinematics,
                const double* weights,
                TermWorkspace*,
                const TermOutput& out) const override {
    const double rest = context.model->resting_posture()[dof::kElbowZ];
    for (Index i = 0; i < kinematics.num_waypoints; ++i) {
      const double value = std::abs(kinematics.q(dof::kElbowZ, i) - rest) * kinematics.dt;
      out.phi[0] += value;
      if (weights) out.per_waypoint[i] += 2.0 * weights[0] * value;
    }
  }
};

// Counts its evaluations in a member: results depend on what was evaluated before.
class StatefulTerm : public FeatureTerm {
 public:
  StatefulTerm() : FeatureTerm("stateful", {"calls"}, Split::uniform) {}
  KinematicsNeeds needs() const override { return {}; }
  void evaluate(const FeatureContext&,
                const TrajectoryKinematics&,
                const double*,
                TermWorkspace*,
                const TermOutput& out) const override {
    out.phi[0] = double(++calls_);
  }

 private:
  mutable std::atomic<long> calls_{0};  // atomic: stateful, but without a data race
};

TEST(AllocationCounter, CountsAnAllocation) {
  static void* volatile sink = nullptr;
  const long counted = testing::allocations_of([] { sink = std::malloc(32); });
  std::free(sink);
  if (counted < 0) GTEST_SKIP() << "malloc cannot be interposed in this build";
  EXPECT_EQ(counted, 1);
}

bool mentions(const std::vector<std::string>& failures, const std::string& text) {
  return std::any_of(failures.begin(), failures.end(),
                     [&](const std::string& f) { return f.find(text) != std::string::npos; });
}

TEST(BrokenTerm, WrongPerWaypointSplitFailsTheContract) {
  const auto failures = generic_failures(std::make_shared<const DoubleCountingTerm>());
  EXPECT_TRUE(mentions(failures, "per-waypoint sum")) << failures.size();
}

TEST(BrokenTerm, StateBetweenEvaluationsFailsTheContract) {
  const auto failures = generic_failures(std::make_shared<const StatefulTerm>());
  EXPECT_TRUE(mentions(failures, "depends on what the workspace evaluated before"));
}

// A posture-like term that costs a constant: not zero at the resting posture.
class ConstantPostureTerm : public FeatureTerm {
 public:
  ConstantPostureTerm() : FeatureTerm("posture", {"constant"}, Split::uniform) {}
  KinematicsNeeds needs() const override { return {}; }
  void evaluate(const FeatureContext&,
                const TrajectoryKinematics&,
                const double*,
                TermWorkspace*,
                const TermOutput& out) const override {
    out.phi[0] = 1.0;
  }
};

TEST(BrokenTerm, NonzeroWhereTheDefinitionSaysZeroFailsTheContract) {
  EXPECT_TRUE(mentions(zero_failures(std::make_shared<const ConstantPostureTerm>()), "expected 0"));
}

TEST(BrokenTerm, TermWithoutZeroCaseFailsTheContract) {
  EXPECT_TRUE(mentions(zero_failures(std::make_shared<const StatefulTerm>()), "no zero case"));
}

}  // namespace
}  // namespace reachcast
