#pragma once
/// The instruction sets the batched arithmetic is built for (the walk's normals, engine/rng.hpp;
/// the recordings' column search, replays/format.hpp). Every build gives the same bits: lane by
/// lane the same IEEE 754 operations in the same order, none fused or contracted, so a recording
/// replays the same on any CPU and is written with the same bytes. Tests compare each build this
/// CPU has with the baseline.

namespace sh {

/// Baseline runs on every CPU (SSE2 on x86-64); Avx2 and Avx512 (its F, CD, DQ and VL parts,
/// what every AVX-512 CPU since Skylake-SP has) only where the CPU has them. Ordered: a CPU with a build has every
/// build before it.
enum class SimdBuild { Baseline, Avx2, Avx512 };

/// The widest build this CPU has (read from the CPU each call: callers keep it in a constant).
SimdBuild widest_simd_build() noexcept;

/// Whether this CPU can run build `b` (the CPU read once, at the first call).
bool has_simd_build(SimdBuild b) noexcept;

/// "baseline", "avx2" or "avx512".
const char* simd_build_name(SimdBuild b) noexcept;

}  // namespace sh
