#pragma once
/// Numbers in text: shortest round-trip formatting and strict parsing for files, printf-style
/// formatting for people.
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

/// One number through a printf conversion, for text people read (HUD, results, reports):
/// fmt("%.2f mm", 1.234) is "1.23 mm". `format` holds exactly one conversion, for a double.
std::string fmt(const char* format, double v);

/// A 64-bit value as 16 lower-case hex digits (state hashes, seeds).
std::string hex64(std::uint64_t v);

}  // namespace sh
