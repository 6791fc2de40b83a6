#pragma once
// The pose columns of a chunk payload (replays/FORMAT.md, "Chunks"): version 1 and 2's integer
// bit-pattern extrapolation, version 3's per-column choice of width (float32 or double) and
// predictor (value-domain extrapolation of order 1 … 9, or the unit norm for qw), and version 4's
// grid columns (integer multiples of a power of two, extrapolated as integers). Private to the
// replays library: format.cpp frames the payload, these functions fill and read its first part.
#include "steadyhand/base/simd_build.hpp"

#include <array>
#include <cstddef>
#include <cstdint>
#include <string>
#include <vector>

namespace sh::pose_codec {

/// One tick's pose as 7 bit patterns, in TickInput order (x, y, z, qw, qx, qy, qz).
using PoseBits = std::array<std::uint64_t, 7>;

/// Bounds-checked reading of a decompressed payload: `ok` turns false (and stays) at the first
/// read beyond `end`.
struct Cursor {
  const char* p;
  const char* end;
  bool ok = true;
  std::uint8_t u8() noexcept;
  std::uint64_t u64() noexcept;
  std::uint64_t varint() noexcept;
};

/// Version 1 and 2: appends the 7 columns of `bits` to `raw`.
void encode_v2(const std::vector<PoseBits>& bits, std::string& raw);
/// Version 1 and 2: reads the columns into `bits` (sized to the chunk's ticks). False (and
/// c.ok false) when the payload ends early or names an unknown predictor.
bool decode_v2(Cursor& c, std::vector<PoseBits>& bits);

/// Version 3 and 4: appends the 7 columns of `bits` to `raw`, each with the width and predictor
/// that make its residuals smallest; with `grid_allowed` (version 4), a column whose values are
/// all multiples of one power of two may be stored as those integer multiples. The search for
/// them runs in `build` (Avx512, or else the scalar search), which the caller has checked the CPU
/// has: every build writes the same bytes.
void encode_v3(const std::vector<PoseBits>& bits, std::string& raw, bool grid_allowed, SimdBuild build);
/// Version 3 and 4: reads the columns into `bits`. False (and c.ok false) when the payload ends
/// early or a column's code byte is not one the version (grid codes: `grid_allowed`) defines.
bool decode_v3(Cursor& c, std::vector<PoseBits>& bits, bool grid_allowed);

/// Version 3: a double stored relative to a reference double (a keyframe's tool position to the
/// tick's input position): the zigzagged difference of their order-preserving keys, 0 when equal.
/// Bijective for any pair of bit patterns: absolute_bits(relative_bits(u, ref), ref) == u.
std::uint64_t relative_bits(std::uint64_t u, std::uint64_t ref) noexcept;
std::uint64_t absolute_bits(std::uint64_t r, std::uint64_t ref) noexcept;

}  // namespace sh::pose_codec
