#pragma once
// Two square roots in one SSE2 instruction where there is one, each correctly rounded, so the bits
// std::sqrt gives them one by one. Private to the engine: the walk's finishes and the arc-length
// sum share it. Not a build of its own but an instruction inside the Baseline and wider builds
// (simd_build.hpp); its std::sqrt branch is what STEADYHAND_SCALAR_ONLY compiles, and the walk's
// finishes, compared with their scalar build (polar_normal's std::sqrt) in
// tests/engine/test_rng.cpp, compare the two.
#include "steadyhand/base/simd_intrinsics.hpp"

#include <array>
#include <cmath>

namespace sh::detail {

/// {√a, √b}.
inline std::array<double, 2> sqrt_pair(double a, double b) noexcept {
#if SH_HAVE_SSE2
  const __m128d r = _mm_sqrt_pd(_mm_set_pd(b, a));
  return {_mm_cvtsd_f64(r), _mm_cvtsd_f64(_mm_unpackhi_pd(r, r))};
#else
  return {std::sqrt(a), std::sqrt(b)};
#endif
}

}  // namespace sh::detail
