#include "reachcast/core/assert.hpp"

#include <gtest/gtest.h>

namespace reachcast {
namespace {

int evaluations = 0;
bool counted(bool value) {
  ++evaluations;
  return value;
}

TEST(Assert, AHoldingInvariantPasses) {
  evaluations = 0;
  REACHCAST_ASSERT(counted(true), "holds");
  EXPECT_EQ(evaluations, REACHCAST_ASSERTIONS_ENABLED);
}

#if REACHCAST_ASSERTIONS_ENABLED
TEST(AssertDeathTest, ABrokenInvariantAbortsNamingTheConditionAndTheMessage) {
  GTEST_FLAG_SET(death_test_style, "threadsafe");
  EXPECT_DEATH(REACHCAST_ASSERT(1 + 1 == 3, "arithmetic broke"),
               "internal error at .*assert_test.cpp:[0-9]+: arithmetic broke \\(1 \\+ 1 == 3\\)");
}
#else
TEST(Assert, ReleaseBuildsDoNotEvaluateTheCondition) {
  evaluations = 0;
  REACHCAST_ASSERT(counted(false), "never evaluated");
  EXPECT_EQ(evaluations, 0);
}
#endif

}  // namespace
}  // namespace reachcast
