#pragma once
// exp(x) for x ≤ 0 without a libm call and without a branch, so that a loop over lanes
// vectorises: Cody–Waite reduction x = n·ln 2 + r, |r| ≤ ln 2 / 2, the Taylor series of e^r − 1
// to degree 13 (truncation below 1e-17), then 2^n put into the exponent bits. Within 1 ulp of
// std::exp on [−708, 0] (tested); the same value on every machine (no FMA, no table).

#include <bit>
#include <cstdint>

namespace reachcast::detail {

/// e^x for −708 ≤ x ≤ 0 (normal results). exp_nonpositive(0) = 1 exactly.
inline double exp_nonpositive(double x) {
  constexpr double kLog2e = 1.44269504088896338700;
  constexpr double kLn2Hi = 6.93147180369123816490e-01;  // low 32 bits zero: n·kLn2Hi is exact
  constexpr double kLn2Lo = 1.90821492927058770002e-10;
  constexpr double kRound = 6755399441055744.0;  // 1.5·2^52: adding it rounds to an integer
  const double y = x * kLog2e + kRound;
  const double n = y - kRound;
  const double r = (x - n * kLn2Hi) - n * kLn2Lo;
  // e^r − 1 = r + r²·(1/2! + r/3! + … + r^11/13!), kept apart from the 1 until the end.
  double p = 1.6059043836821613e-10;
  p = p * r + 2.08767569878681e-09;
  p = p * r + 2.505210838544172e-08;
  p = p * r + 2.755731922398589e-07;
  p = p * r + 2.7557319223985893e-06;
  p = p * r + 2.48015873015873e-05;
  p = p * r + 0.0001984126984126984;
  p = p * r + 0.001388888888888889;
  p = p * r + 0.008333333333333333;
  p = p * r + 0.041666666666666664;
  p = p * r + 0.16666666666666666;
  p = p * r + 0.5;
  const double em1 = r + (r * r) * p;
  // n is the low bits of y (two's complement about kRound): 2^n from its exponent field.
  const std::int64_t k = std::bit_cast<std::int64_t>(y) - std::bit_cast<std::int64_t>(kRound);
  const double scale = std::bit_cast<double>(std::uint64_t(k + 1023) << 52);
  return (1.0 + em1) * scale;
}

}  // namespace reachcast::detail
