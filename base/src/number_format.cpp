#include "steadyhand/base/number_format.hpp"

#include <cstdio>

#include <charconv>

namespace sh {

void append_double(std::string& out, double v) {
  char buf[32];
  const auto r = std::to_chars(buf, buf + sizeof(buf), v);
  out.append(buf, r.ptr);
}

std::string format_double(double v) {
  std::string s;
  append_double(s, v);
  return s;
}

std::optional<double> parse_double(std::string_view s) noexcept {
  double v = 0.0;
  if (s.empty()) return std::nullopt;
  const auto r = std::from_chars(s.data(), s.data() + s.size(), v);
  if (r.ec != std::errc() || r.ptr != s.data() + s.size()) return std::nullopt;
  return v;
}

std::string fmt(const char* format, double v) {
  // A printf conversion of one double: the format is the caller's literal, not user input.
#pragma GCC diagnostic push
#pragma GCC diagnostic ignored "-Wformat-nonliteral"
  char b[128];
  const int n = std::snprintf(b, sizeof b, format, v);
  if (n < 0) return {};
  if (static_cast<std::size_t>(n) < sizeof b) return std::string(b, static_cast<std::size_t>(n));
  std::string s(static_cast<std::size_t>(n), '\0');
  std::snprintf(s.data(), s.size() + 1, format, v);
#pragma GCC diagnostic pop
  return s;
}

std::string hex64(std::uint64_t v) {
  char b[17];
  std::snprintf(b, sizeof b, "%016llx", static_cast<unsigned long long>(v));
  return b;
}

}  // namespace sh
