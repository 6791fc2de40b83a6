#pragma once
/// A 64-bit digest of simulation state, built from the bit patterns of its numbers in a fixed
/// order with our own mixing (never std::hash): equal states give equal hashes on every machine.
#include "steadyhand/constraints/types.hpp"

#include <bit>
#include <cstdint>

namespace sh {

class StateHasher {
 public:
  explicit StateHasher(std::uint64_t seed = 0x5ee5'd1a7'0000'0001ULL) noexcept : h_(seed) {}

  /// One SplitMix64-style round folding a word into the digest.
  StateHasher& add(std::uint64_t v) noexcept {
    std::uint64_t z = h_ ^ (v + 0x9e3779b97f4a7c15ULL + (h_ << 6) + (h_ >> 2));
    z = (z ^ (z >> 30)) * 0xbf58476d1ce4e5b9ULL;
    z = (z ^ (z >> 27)) * 0x94d049bb133111ebULL;
    h_ = z ^ (z >> 31);
    return *this;
  }
  StateHasher& add(double v) noexcept { return add(std::bit_cast<std::uint64_t>(v)); }
  StateHasher& add(bool v) noexcept { return add(static_cast<std::uint64_t>(v)); }
  StateHasher& add(int v) noexcept { return add(static_cast<std::uint64_t>(static_cast<std::int64_t>(v))); }
  StateHasher& add(const Vec3& v) noexcept { return add(v.x()).add(v.y()).add(v.z()); }
  StateHasher& add(const Quat& q) noexcept { return add(q.w()).add(q.x()).add(q.y()).add(q.z()); }

  std::uint64_t value() const noexcept { return h_; }

 private:
  std::uint64_t h_;
};

}  // namespace sh
