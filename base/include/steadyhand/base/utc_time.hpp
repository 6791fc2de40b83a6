#pragma once
/// Wall-clock times as UTC text, for recordings and manifests ("2026-12-16T17:02:13Z").
#include <ctime>
#include <string>

namespace sh {

/// `t` (seconds since the epoch) as "YYYY-MM-DDTHH:MM:SSZ" (ISO 8601, UTC, whole seconds).
std::string utc_iso8601(std::time_t t);
/// The current wall-clock time as utc_iso8601.
std::string utc_now_iso8601();

}  // namespace sh
