#pragma once
/// The instruction sets the batched arithmetic is built for, and the one choice of build every
/// kernel reads. Kernels with builds: the walk's normals (engine/rng.hpp), the centreline's
/// closest-point ranking (engine/centreline.hpp), the collider's chord bounds
/// (engine/collision.hpp) and the recordings' column search (replays/format.hpp). Every build
/// gives the same bits: lane by lane the same IEEE 754 operations in the same order, none fused
/// or contracted, so a recording replays the same on any CPU and is written with the same bytes.
/// Tests compare each build this CPU has with the kernel's scalar build.
#include <atomic>

namespace sh {

/// Scalar: plain C++ without intrinsics, each kernel's reference, on every CPU and compiler.
/// Baseline: what every x86-64 CPU has (SSE2), for the kernels written for it; the others run as
/// Scalar. Avx2 and Avx512 (its F, CD, DQ and VL parts, what every AVX-512 CPU since Skylake-SP
/// has) only where the CPU has them; a kernel without such a build runs the one below it.
/// Ordered: a CPU with a build has every build before it. Built with STEADYHAND_SCALAR_ONLY (a
/// CMake option; scripts/test-scalar.sh), no intrinsics are compiled and the CPU "has" only
/// Scalar, so that every kernel runs its scalar code.
enum class SimdBuild { Scalar, Baseline, Avx2, Avx512 };

/// The widest build this CPU has (read from the CPU each call: callers keep it in a constant).
SimdBuild widest_simd_build() noexcept;

/// Whether this CPU can run build `b` (the CPU read once, at the first call).
bool has_simd_build(SimdBuild b) noexcept;

/// "scalar", "baseline", "avx2" or "avx512".
const char* simd_build_name(SimdBuild b) noexcept;

namespace detail {
// The chosen build as an int, -1 until chosen. Constant-initialised, so ready before any static
// initialiser of any library runs; an atomic, so that threads asking at once agree.
extern constinit std::atomic<int> g_simd_build;
SimdBuild choose_simd_build() noexcept;
}  // namespace detail

/// The build every kernel takes: the widest this CPU has, chosen at the first call (from any
/// thread, or a static initialiser of any library), unless a test chose another
/// (SimdBuildOverride). Inline: on the 1 kHz path it is one load and a branch.
inline SimdBuild chosen_simd_build() noexcept {
  const int b = detail::g_simd_build.load(std::memory_order_relaxed);
  return b >= 0 ? static_cast<SimdBuild>(b) : detail::choose_simd_build();
}

/// For tests: every kernel takes build `b` while this lives, then the build chosen before. `b`
/// must be one this CPU has (has_simd_build; a test skips the others); one it lacks is taken as
/// Scalar. Not for use while another thread runs a kernel.
class SimdBuildOverride {
 public:
  explicit SimdBuildOverride(SimdBuild b) noexcept;
  ~SimdBuildOverride();
  SimdBuildOverride(const SimdBuildOverride&) = delete;
  SimdBuildOverride& operator=(const SimdBuildOverride&) = delete;

 private:
  SimdBuild before_;
};

}  // namespace sh
