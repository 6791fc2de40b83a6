#pragma once
/// CRC32C (Castagnoli, reflected polynomial 0x82F63B78), the checksum of replay files.
#include <cstdint>
#include <string_view>

namespace sh {

/// Continues a CRC32C over `bytes`: crc32c(b, crc32c(a)) == crc32c(a + b). Start with 0.
/// crc32c("123456789") == 0xE3069283. noexcept, no allocation.
std::uint32_t crc32c(std::string_view bytes, std::uint32_t crc = 0) noexcept;

}  // namespace sh
