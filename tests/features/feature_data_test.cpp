// Features of the real T-RO recordings: the predicted person (human_one) against the partner
// (human_two) held at its first frame, in the recorded scene.

#include <algorithm>
#include <cmath>

#include <gtest/gtest.h>

#include "reachcast/features/feature_set.hpp"
#include "reachcast/features/normalization.hpp"
#include "support/data.hpp"

namespace reachcast {
namespace {

constexpr double kPi = 3.14159265358979323846;

const HumanModel& model() {
  static const HumanModel m = HumanModel::load_default();
  return m;
}

struct Recording {
  std::vector<double> time;
  Matrix positions;  // kNumDof × frames, circular DoFs unwrapped
};

Recording read_recording(const std::filesystem::path& file) {
  const auto rows = testing::read_numbers(file);
  Recording r;
  r.positions.resize(kNumDof, Index(rows.size()));
  double t = 0;
  for (size_t f = 0; f < rows.size(); ++f) {
    t += rows[f].at(0);  // column 0: time step since the previous frame
    r.time.push_back(t);
    for (int d = 0; d < kNumDof; ++d) r.positions(d, Index(f)) = rows[f].at(dof_csv_columns()[d]);
  }
  for (int d = 0; d < kNumDof; ++d) {
    if (!model().is_circular(d)) continue;
    for (Index f = 1; f < r.positions.cols(); ++f) {
      double& x = r.positions(d, f);
      const double prev = r.positions(d, f - 1);
      while (x - prev > kPi) x -= 2 * kPi;
      while (x - prev < -kPi) x += 2 * kPi;
    }
  }
  return r;
}

// Linear interpolation at n uniform times over the recording's duration.
Trajectory resample(const Recording& r, Index n) {
  Trajectory t;
  const double duration = r.time.back() - r.time.front();
  t.dt = duration / double(n - 1);
  t.positions.resize(kNumDof, n);
  size_t f = 0;
  for (Index i = 0; i < n; ++i) {
    const double at = std::min(r.time.front() + double(i) * t.dt, r.time.back());
    while (f + 2 < r.time.size() && r.time[f + 1] < at) ++f;
    const double span = r.time[f + 1] - r.time[f];
    const double a = span > 0 ? std::clamp((at - r.time[f]) / span, 0.0, 1.0) : 0.0;
    t.positions.col(i) = (1 - a) * r.positions.col(Index(f)) + a * r.positions.col(Index(f) + 1);
  }
  return t;
}

struct Pair {
  Trajectory active;
  Configuration partner;
};

const std::vector<Pair>& pairs() {
  static const std::vector<Pair> all = [] {
    std::vector<Pair> out;
    for (const auto& one : testing::csv_files(testing::tro_training() / "human_one")) {
      std::string name = one.filename().string();
      name.replace(name.find("human1"), 6, "human2");
      const Recording a = read_recording(one);
      const Recording b = read_recording(testing::tro_training() / "human_two" / name);
      out.push_back({resample(a, 100), b.positions.col(0)});
    }
    return out;
  }();
  return all;
}

const Scene& scene() {
  static const Scene s = Scene::load((testing::shared_data() / "tro2016" / "scene.json").string());
  return s;
}

FeatureContext context_for(const Pair& p, bool partner) {
  FeatureContext c;
  c.model = &model();
  c.scene = &scene();
  if (partner) c.partner = human_partner_state(model(), p.partner);
  KinematicsData fk;
  forward_kinematics(model(), p.active.positions.rightCols<1>(), &fk);
  c.goal_obstacle = scene().nearest_obstacle(fk.point(Point::palm));
  return c;
}

// First feature and number of features of a group in the set.
std::pair<int, int> group_range(const FeatureSet& set, const char* group) {
  const int t = set.find_group(group);
  return {set.offset(t), set.terms()[std::size_t(t)]->size()};
}

TEST(FeatureData, RecordedReachesGiveFiniteNonNegativeFeatures) {
  REACHCAST_REQUIRE_DATA();
  ASSERT_EQ(pairs().size(), 73u);
  const FeatureSet set;
  FeatureWorkspace ws = set.make_workspace(100);
  Vector phi(set.size()), per(100);
  const Vector w = Vector::Ones(set.size());
  double distance_total = 0;
  for (const Pair& p : pairs()) {
    const FeatureContext c = context_for(p, true);
    const double total = set.evaluate_weighted(p.active, c, w, &ws, per, phi);
    ASSERT_TRUE(phi.allFinite());
    EXPECT_GE(phi.minCoeff(), 0.0);
    EXPECT_NEAR(per.sum(), total, 1e-9 * total);
    EXPECT_NEAR(total, phi.sum(), 1e-9 * total);
    // The wrist travels a reach: tens of centimetres, not millimetres or metres.
    const double length = phi[set.index("smoothness/task_length")];
    EXPECT_GT(length, 0.2);
    EXPECT_LT(length, 2.0);
    // Independent polyline of the wrist.
    KinematicsData fk;
    double polyline = 0;
    Vector3 prev = Vector3::Zero();
    for (Index i = 0; i < 100; ++i) {
      forward_kinematics(model(), p.active.positions.col(i), &fk);
      if (i > 0) polyline += (fk.point(Point::wrist) - prev).norm();
      prev = fk.point(Point::wrist);
    }
    EXPECT_NEAR(length, polyline, 1e-9);
    const auto [smooth_first, smooth_count] = group_range(set, "smoothness");
    for (int k = smooth_first; k < smooth_first + smooth_count; ++k) {
      EXPECT_GT(phi[k], 0.0) << set.names()[std::size_t(k)];
    }
    const auto [distance_first, distance_count] = group_range(set, "distance");
    distance_total += phi.segment(distance_first, distance_count).sum();
  }
  // Two people reaching into a shared workspace come within 0.8 m of each other.
  EXPECT_GT(distance_total, 0.0);
}

TEST(FeatureData, RangeNormalisationMapsTheSetIntoUnitInterval) {
  REACHCAST_REQUIRE_DATA();
  const FeatureSet set;
  FeatureWorkspace ws = set.make_workspace(100);
  Matrix phis(set.size(), Index(pairs().size()));
  for (size_t s = 0; s < pairs().size(); ++s) {
    // Without partner: the 16 distance features are identically zero.
    auto column = phis.col(Index(s));
    set.evaluate(pairs()[s].active, context_for(pairs()[s], false), &ws, column);
  }
  const FeatureNormalization n = normalization_from_range(phis, set.names());
  for (Index s = 0; s < phis.cols(); ++s) {
    const Vector x = n.normalized(phis.col(s));
    EXPECT_GE(x.minCoeff(), 0.0);
    EXPECT_LE(x.maxCoeff(), 1.0 + 1e-12);
  }
  const auto [distance_first, distance_count] = group_range(set, "distance");
  for (int k = distance_first; k < distance_first + distance_count; ++k) {
    const std::string& name = set.names()[std::size_t(k)];
    EXPECT_NE(std::find(n.zero_range.begin(), n.zero_range.end(), name), n.zero_range.end())
        << name;
    EXPECT_EQ(n.scale[k], 0.0);
  }
  const auto [smooth_first, smooth_count] = group_range(set, "smoothness");
  for (int k = smooth_first; k < smooth_first + smooth_count; ++k) EXPECT_GT(n.scale[k], 0.0);
}

}  // namespace
}  // namespace reachcast
