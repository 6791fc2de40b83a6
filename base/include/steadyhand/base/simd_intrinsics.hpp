#pragma once
// Which builds of the kernels (simd_build.hpp) this compiler builds, for the libraries' sources
// that hold them, never for a public header:
// - SH_HAVE_SIMD_BUILDS: the AVX2 and AVX-512 builds beside the others (x86-64, GCC or Clang: the
//   target attribute, the intrinsics and __builtin_cpu_supports);
// - SH_HAVE_SSE2: the Baseline builds' SSE2 (every x86-64 CPU has it);
// - SH_SCALAR_ONLY: neither, only the Scalar builds (the STEADYHAND_SCALAR_ONLY CMake option), so
//   that the scalar code compiles and the tests run it.
#if defined(STEADYHAND_SCALAR_ONLY)
#define SH_SCALAR_ONLY 1
#else
#define SH_SCALAR_ONLY 0
#endif

#if !SH_SCALAR_ONLY && defined(__x86_64__) && (defined(__GNUC__) || defined(__clang__))
#define SH_HAVE_SIMD_BUILDS 1
#include <immintrin.h>
#else
#define SH_HAVE_SIMD_BUILDS 0
#endif

#if !SH_SCALAR_ONLY && defined(__SSE2__)
#define SH_HAVE_SSE2 1
#include <emmintrin.h>
#else
#define SH_HAVE_SSE2 0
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
