#include "steadyhand/base/simd_build.hpp"

#include "steadyhand/base/simd_intrinsics.hpp"

namespace sh {

SimdBuild widest_simd_build() noexcept {
#if SH_HAVE_SIMD_BUILDS
  __builtin_cpu_init();
  if (__builtin_cpu_supports("avx512f") && __builtin_cpu_supports("avx512cd") && __builtin_cpu_supports("avx512dq") &&
      __builtin_cpu_supports("avx512vl"))
    return SimdBuild::Avx512;
  if (__builtin_cpu_supports("avx2")) return SimdBuild::Avx2;
#endif
  return SimdBuild::Baseline;
}

bool has_simd_build(SimdBuild b) noexcept {
  // Asked once: a function-local constant, ready whichever library's load-time constants ask first.
  static const SimdBuild widest = widest_simd_build();
  return static_cast<int>(b) <= static_cast<int>(widest);
}

const char* simd_build_name(SimdBuild b) noexcept {
  switch (b) {
    case SimdBuild::Baseline:
      return "baseline";
    case SimdBuild::Avx2:
      return "avx2";
    case SimdBuild::Avx512:
      return "avx512";
  }
  return "?";
}

}  // namespace sh
