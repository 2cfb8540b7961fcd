// Resting-posture terms: an offset on one DoF costs N·dt·|offset| on its term only, modulo 2π.
#include "reachcast/features/posture.hpp"

#include <cmath>

#include <gtest/gtest.h>

#include "feature_test_support.hpp"
#include "reachcast/core/error.hpp"

namespace reachcast {
namespace {

using testing::base_context;
using testing::constant;
using testing::evaluate;
using testing::group_set;
using testing::model;

constexpr double kPi = 3.14159265358979323846;

TEST(Posture, OneTermPerPostureDofNamedAfterIt) {
  const PostureTerm term;
  ASSERT_EQ(term.size(), int(posture_dofs().size()));
  for (std::size_t m = 0; m < posture_dofs().size(); ++m) {
    EXPECT_EQ(term.names()[m],
              "posture/" + std::string(dof_names()[std::size_t(posture_dofs()[m])]));
  }
}

TEST(Posture, OffsetOnOneDofGivesNdtDelta) {
  const FeatureSet set = group_set("posture");
  const int n = 17;
  const double dt = 0.03, delta = -0.37;
  for (int m = 0; m < set.size(); ++m) {
    const int d = posture_dofs()[std::size_t(m)];
    Configuration q = model().resting_posture();
    q[d] += delta;
    Vector phi = evaluate(set, constant(q, n, dt), base_context());
    for (int k = 0; k < set.size(); ++k) {
      EXPECT_NEAR(phi[k], k == m ? n * dt * std::abs(delta) : 0.0, 1e-12);
    }
    // Circular DoFs: a full turn changes nothing.
    ASSERT_TRUE(model().is_circular(d));
    q[d] += 2 * kPi;
    phi = evaluate(set, constant(q, n, dt), base_context());
    EXPECT_NEAR(phi[m], n * dt * std::abs(delta), 1e-12);
    q[d] -= 6 * kPi;
    phi = evaluate(set, constant(q, n, dt), base_context());
    EXPECT_NEAR(phi[m], n * dt * std::abs(delta), 1e-12);
  }
}

TEST(Posture, FixedScaleIsOneOverSeventyRanges) {
  const PostureTerm term;
  Configuration range = Configuration::Constant(2.0);
  range[dof::kElbowZ] = 0.5;
  const int elbow = int(std::find(posture_dofs().begin(), posture_dofs().end(), dof::kElbowZ) -
                        posture_dofs().begin());
  EXPECT_DOUBLE_EQ(term.fixed_scale(elbow, range), 1.0 / (0.5 * 70));
  EXPECT_DOUBLE_EQ(term.fixed_scale(0, range), 1.0 / (2.0 * 70));
  range[dof::kElbowZ] = 0.0;
  EXPECT_THROW(term.fixed_scale(elbow, range), InputError);
}

}  // namespace
}  // namespace reachcast
