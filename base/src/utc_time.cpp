#include "steadyhand/base/utc_time.hpp"

namespace sh {

std::string utc_iso8601(std::time_t t) {
  std::tm tm{};
  gmtime_r(&t, &tm);
  char text[32];
  const std::size_t n = std::strftime(text, sizeof text, "%Y-%m-%dT%H:%M:%SZ", &tm);
  return std::string(text, n);
}

std::string utc_now_iso8601() { return utc_iso8601(std::time(nullptr)); }

}  // namespace sh
