#pragma once
/// Exact powers of two for scaling by products: x · power_of_two(e) is std::ldexp(x, e) (exact, or
/// rounded once as ldexp rounds it, overflow included), without the call.
#include <bit>
#include <cstdint>

namespace sh {

/// 2^e for e in [-1022, 1023], built from its bits.
constexpr double power_of_two(int e) noexcept {
  return std::bit_cast<double>(static_cast<std::uint64_t>(1023 + e) << 52);
}

static_assert(power_of_two(0) == 1.0 && power_of_two(10) == 1024.0 && power_of_two(-1) == 0.5);

}  // namespace sh
