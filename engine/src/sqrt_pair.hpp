#pragma once
// Two square roots in one SSE2 instruction where there is one, each correctly rounded, so the bits
// std::sqrt gives them one by one. Private to the engine: the walk's finishes and the arc-length
// sum share it.
#include <array>
#include <cmath>

#if defined(__SSE2__)
#include <emmintrin.h>
#endif

namespace sh::detail {

/// {√a, √b}.
inline std::array<double, 2> sqrt_pair(double a, double b) noexcept {
#if defined(__SSE2__)
  const __m128d r = _mm_sqrt_pd(_mm_set_pd(b, a));
  return {_mm_cvtsd_f64(r), _mm_cvtsd_f64(_mm_unpackhi_pd(r, r))};
#else
  return {std::sqrt(a), std::sqrt(b)};
#endif
}

}  // namespace sh::detail
