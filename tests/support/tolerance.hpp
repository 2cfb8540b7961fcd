#pragma once
// Named tolerances of the tests: what a bound of that size certifies.

namespace reachcast::testing {

/// A few units in the last place of values of order 1: the same arithmetic in another order.
inline constexpr double kUlps = 1e-15;
/// Round-off of a short computation on values of order 1 (kinematics, a sum over waypoints):
/// results that are equal in exact arithmetic.
inline constexpr double kRoundoff = 1e-12;

}  // namespace reachcast::testing
