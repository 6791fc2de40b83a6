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
#if SH_SCALAR_ONLY
  return SimdBuild::Scalar;
#else
  return SimdBuild::Baseline;
#endif
}

bool has_simd_build(SimdBuild b) noexcept {
  // Asked once: a function-local constant, ready whichever library's load-time constants ask first.
  static const SimdBuild widest = widest_simd_build();
  return static_cast<int>(b) <= static_cast<int>(widest);
}

const char* simd_build_name(SimdBuild b) noexcept {
  switch (b) {
    case SimdBuild::Scalar:
      return "scalar";
    case SimdBuild::Baseline:
      return "baseline";
    case SimdBuild::Avx2:
      return "avx2";
    case SimdBuild::Avx512:
      return "avx512";
  }
  return "?";
}

namespace detail {

constinit std::atomic<int> g_simd_build{-1};

// The first caller's choice stands: a thread that loses the race (or finds a test's override)
// takes the value already stored.
SimdBuild choose_simd_build() noexcept {
  int expected = -1;
  const int widest = static_cast<int>(widest_simd_build());
  if (g_simd_build.compare_exchange_strong(expected, widest, std::memory_order_relaxed))
    return static_cast<SimdBuild>(widest);
  return static_cast<SimdBuild>(expected);
}

}  // namespace detail

SimdBuildOverride::SimdBuildOverride(SimdBuild b) noexcept : before_(chosen_simd_build()) {
  detail::g_simd_build.store(static_cast<int>(has_simd_build(b) ? b : SimdBuild::Scalar), std::memory_order_relaxed);
}

SimdBuildOverride::~SimdBuildOverride() {
  detail::g_simd_build.store(static_cast<int>(before_), std::memory_order_relaxed);
}

}  // namespace sh
