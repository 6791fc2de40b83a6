#pragma once
/// FNV-1a (Fowler–Noll–Vo), the 32- and 64-bit hashes of a byte string: for names, tags and the
/// seeds of streams, never for security.
#include <cstdint>
#include <string_view>

namespace sh {

/// The 64-bit FNV-1a offset basis: the hash of no bytes.
inline constexpr std::uint64_t kFnv1a64Offset = 0xcbf29ce484222325ULL;

/// 64-bit FNV-1a of `bytes`, continuing from `h` (the offset basis starts a fresh hash), so that
/// several strings hash as their concatenation.
constexpr std::uint64_t fnv1a64(std::string_view bytes, std::uint64_t h = kFnv1a64Offset) noexcept {
  for (const char c : bytes) {
    h ^= static_cast<unsigned char>(c);
    h *= 0x100000001b3ULL;
  }
  return h;
}

/// 32-bit FNV-1a of `bytes`.
constexpr std::uint32_t fnv1a32(std::string_view bytes) noexcept {
  std::uint32_t h = 2166136261U;
  for (const char c : bytes) h = (h ^ static_cast<unsigned char>(c)) * 16777619U;
  return h;
}

}  // namespace sh
