#pragma once
// The instruction sets the hot kernels (joint centres, arm clearance) are compiled for, each
// picked once at run time. The project compiles without FMA contraction, so every variant rounds
// as baseline x86-64 does and all give the same values: tests run each one this CPU supports.

namespace reachcast::detail {

enum class SimdKernel { best, baseline, avx, avx512 };

#if defined(__x86_64__) && (defined(__GNUC__) || defined(__clang__))
#define REACHCAST_SIMD_CLONES 1
#endif

/// Whether this build and CPU run `kernel` (best and baseline always).
inline bool simd_supported(SimdKernel kernel) {
  switch (kernel) {
    case SimdKernel::best:
    case SimdKernel::baseline:
      return true;
#ifdef REACHCAST_SIMD_CLONES
    case SimdKernel::avx:
      return __builtin_cpu_supports("avx");
    case SimdKernel::avx512:
      return __builtin_cpu_supports("avx512f");
#endif
    default:
      return false;
  }
}

/// The widest kernel this CPU runs.
inline SimdKernel best_simd_kernel() {
  for (const SimdKernel k : {SimdKernel::avx512, SimdKernel::avx}) {
    if (simd_supported(k)) return k;
  }
  return SimdKernel::baseline;
}

/// The variant of a kernel with clones `baseline`, `avx` and `avx512` for `kernel` (best: the
/// widest); nullptr if this CPU does not run it.
template <class F>
F simd_variant(SimdKernel kernel, F baseline, F avx, F avx512) {
  if (kernel == SimdKernel::best) kernel = best_simd_kernel();
  if (!simd_supported(kernel)) return nullptr;
  switch (kernel) {
    case SimdKernel::avx:
      return avx;
    case SimdKernel::avx512:
      return avx512;
    default:
      return baseline;
  }
}

}  // namespace reachcast::detail
