#pragma once
// sin and cos of one angle together, with Cody–Waite reduction to [−π/4, π/4] and the Cephes
// minimax polynomials. Forward kinematics spends most of its time in trigonometry (17 revolute
// DoFs per configuration); this inlines to a few dozen flops, against ~15 ns per libm sincos.
// Accurate to a few 1e-16 for |angle| < 1e5 (tested against std::sin/std::cos).

#include <cmath>
#include <cstdint>

namespace reachcast::detail {

inline void fast_sincos(double x, double* sin_out, double* cos_out) {
  constexpr double kTwoOverPi = 0.63661977236758134308;
  constexpr double kPio2Hi = 1.57079632673412561417e+00;  // 33 bits: q·kPio2Hi is exact
  constexpr double kPio2Lo = 6.07710050650619224932e-11;
  // Round to nearest with the 1.5·2^52 trick (no libm call on baseline x86-64).
  constexpr double kRound = 6755399441055744.0;
  const double q = (x * kTwoOverPi + kRound) - kRound;
  const double r = (x - q * kPio2Hi) - q * kPio2Lo;
  const double z = r * r;
  const double s = r + r * z *
                           (((((1.58962301576546568060e-10 * z - 2.50507477628578072866e-8) * z +
                               2.75573136213857245213e-6) *
                                  z -
                              1.98412698295895385996e-4) *
                                 z +
                             8.33333333332211858878e-3) *
                                z -
                            1.66666666666666307295e-1);
  const double c = 1.0 - 0.5 * z +
                   z * z *
                       (((((-1.13585365213876817300e-11 * z + 2.08757008419747316778e-9) * z -
                           2.75573141792967388112e-7) *
                              z +
                          2.48015872888517045348e-5) *
                             z -
                         1.38888888888730564116e-3) *
                            z +
                        4.16666666666665929218e-2);
  switch (static_cast<std::int64_t>(q) & 3) {
    case 0:
      *sin_out = s;
      *cos_out = c;
      break;
    case 1:
      *sin_out = c;
      *cos_out = -s;
      break;
    case 2:
      *sin_out = -s;
      *cos_out = -c;
      break;
    default:
      *sin_out = -c;
      *cos_out = s;
      break;
  }
}

}  // namespace reachcast::detail
