#pragma once
/// CLOCK_MONOTONIC time in integer nanoseconds, and sleeping until an absolute deadline.
#include <cstdint>

namespace sh {

/// Now on CLOCK_MONOTONIC, ns.
std::int64_t monotonic_now_ns() noexcept;

/// Sleeps until the absolute CLOCK_MONOTONIC time `deadline_ns`: clock_nanosleep(TIMER_ABSTIME)
/// until `spin_ns` before it (restarting on signals), then busy-waits the rest. The spin absorbs
/// the timer wake-up latency (tens of µs) at the cost of that much CPU per period. Returns
/// immediately when the deadline has passed. Never allocates or throws.
void sleep_until_ns(std::int64_t deadline_ns, std::int64_t spin_ns) noexcept;

}  // namespace sh
