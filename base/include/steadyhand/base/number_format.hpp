#pragma once
/// Numbers in text files: shortest round-trip formatting and strict parsing.
#include <cstdint>
#include <optional>
#include <string>
#include <string_view>

namespace sh {

/// The shortest text that reads back to exactly the same double (std::to_chars).
std::string format_double(double v);
/// Appends format_double(v) to out, without allocating beyond out's growth.
void append_double(std::string& out, double v);

/// Parses the whole of `s` as a double (no spaces, no leading '+'); nullopt otherwise.
/// "nan" and "inf" parse: callers check finiteness and say so.
std::optional<double> parse_double(std::string_view s) noexcept;

/// A 64-bit value as 16 lower-case hex digits (state hashes, seeds).
std::string hex64(std::uint64_t v);

}  // namespace sh
