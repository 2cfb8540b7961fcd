#pragma once
// sin and cos of one angle together, with Cody–Waite reduction to [−π/4, π/4] and the Cephes
// minimax polynomials. Forward kinematics spends most of its time in trigonometry (17 revolute
// DoFs per configuration); this inlines to a few dozen flops, against ~15 ns per libm sincos.
// Accurate to a few 1e-16 for |angle| < 1e5 (tested against std::sin/std::cos).

#include <bit>
#include <cmath>
#include <cstdint>

namespace reachcast::detail {

// The shared body of fast_sincos and fast_sincos_lanes: the polynomials on the reduced angle,
// and y = x·2/π rounded, offset by 1.5·2^52 so that its low mantissa bits hold the quadrant.
struct SincosParts {
  double s, c, y;
};

inline SincosParts sincos_parts(double x) {
  constexpr double kTwoOverPi = 0.63661977236758134308;
  constexpr double kPio2Hi = 1.57079632673412561417e+00;  // 33 bits: q·kPio2Hi is exact
  constexpr double kPio2Lo = 6.07710050650619224932e-11;
  // Round to nearest with the 1.5·2^52 trick (no libm call on baseline x86-64).
  constexpr double kRound = 6755399441055744.0;
  const double y = x * kTwoOverPi + kRound;
  const double q = y - kRound;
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
  return {s, c, y};
}

inline void fast_sincos(double x, double* sin_out, double* cos_out) {
  const SincosParts f = sincos_parts(x);
  constexpr double kRound = 6755399441055744.0;
  switch (static_cast<std::int64_t>(f.y - kRound) & 3) {
    case 0:
      *sin_out = f.s;
      *cos_out = f.c;
      break;
    case 1:
      *sin_out = f.c;
      *cos_out = -f.s;
      break;
    case 2:
      *sin_out = -f.s;
      *cos_out = -f.c;
      break;
    default:
      *sin_out = -f.c;
      *cos_out = f.s;
      break;
  }
}

// fast_sincos of `Lanes` angles, with the same results: the quadrant is read from the low bits
// of y (exact while |x·2/π| < 2^51) and applied by selects and sign flips, without a branch, so
// the loop vectorises.
template <int Lanes>
inline void fast_sincos_lanes(const double* x, double* sin_out, double* cos_out) {
  for (int b = 0; b < Lanes; ++b) {
    const SincosParts f = sincos_parts(x[b]);
    const std::uint64_t quadrant = std::bit_cast<std::uint64_t>(f.y);
    const std::uint64_t odd = 0 - (quadrant & 1), flip = (quadrant & 2) << 62;
    const std::uint64_t s = std::bit_cast<std::uint64_t>(f.s),
                        c = std::bit_cast<std::uint64_t>(f.c);
    const std::uint64_t sin_bits = (c & odd) | (s & ~odd);
    const std::uint64_t cos_bits = ((s ^ (std::uint64_t(1) << 63)) & odd) | (c & ~odd);
    sin_out[b] = std::bit_cast<double>(sin_bits ^ flip);
    cos_out[b] = std::bit_cast<double>(cos_bits ^ flip);
  }
}

}  // namespace reachcast::detail
