#pragma once
// Whether this compiler builds the AVX2 and AVX-512 variants beside the baseline one (x86-64, GCC
// or Clang: the target attribute, the intrinsics and __builtin_cpu_supports). For the libraries'
// sources that hold such variants (simd_build.hpp names them), never for a public header.
#if defined(__x86_64__) && (defined(__GNUC__) || defined(__clang__))
#define SH_HAVE_SIMD_BUILDS 1
#include <immintrin.h>
#else
#define SH_HAVE_SIMD_BUILDS 0
#endif

// GCC 12's AVX-512 intrinsics start their results from _mm512_undefined_*, which -O2 reports as
// (maybe) uninitialised once inlined (GCC bug 105593, fixed in 13): not a fault of the callers.
// SH_AVX512_BEGIN / SH_AVX512_END bracket the code that uses them.
#if defined(__clang__)
#define SH_AVX512_BEGIN
#define SH_AVX512_END
#else
#define SH_AVX512_BEGIN                                                                      \
  _Pragma("GCC diagnostic push") _Pragma("GCC diagnostic ignored \"-Wmaybe-uninitialized\"") \
      _Pragma("GCC diagnostic ignored \"-Wuninitialized\"")
#define SH_AVX512_END _Pragma("GCC diagnostic pop")
#endif
