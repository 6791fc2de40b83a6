#include "steadyhand/devices/haptic/watchdog.hpp"

#include <cstddef>

namespace sh {

const char* watchdog_reason_name(std::uint32_t bit) noexcept {
  switch (bit) {
    case kWatchdogOverrun:
      return "overrun";
    case kWatchdogMissedDeadline:
      return "missed-deadline";
    case kWatchdogDeviceFault:
      return "device-fault";
    case kWatchdogNonFinite:
      return "non-finite";
    case kWatchdogRecovery:
      return "recovery";
    default:
      return "?";
  }
}

namespace {

/// Appends to a fixed NUL-terminated buffer, truncating; no allocation (snprintf is not
/// guaranteed allocation-free).
struct Appender {
  char* buf;
  std::size_t cap;
  std::size_t n = 0;
  void str(const char* s) noexcept {
    for (; s && *s && n + 1 < cap; ++s) buf[n++] = *s;
    buf[n] = '\0';
  }
  void num(std::uint64_t v) noexcept {
    char d[24];
    int k = 0;
    do {
      d[k++] = static_cast<char>('0' + v % 10);
      v /= 10;
    } while (v);
    while (k && n + 1 < cap) buf[n++] = d[--k];
    buf[n] = '\0';
  }
};

}  // namespace

Watchdog::Watchdog(std::int64_t budget_ns, int recovery_ticks) noexcept
    : budget_ns_(budget_ns), recovery_ticks_(recovery_ticks < 0 ? 0 : recovery_ticks) {}

std::uint32_t Watchdog::check(const WatchdogInput& in) noexcept {
  std::uint32_t r = 0;
  if (in.compute_ns > budget_ns_) {
    r |= kWatchdogOverrun;
    ++s_.overruns;
  }
  if (in.missed_deadline) {
    r |= kWatchdogMissedDeadline;
    ++s_.missed_deadlines;
  }
  if (in.device_fault != DeviceFault::None) {
    r |= kWatchdogDeviceFault;
    ++s_.device_faults;
    s_.last_device_fault = in.device_fault;
  }
  if (in.non_finite) {
    r |= kWatchdogNonFinite;
    ++s_.non_finite;
  }
  // After a timing fault the wrench stays zero for a few more ticks.
  if (r & (kWatchdogOverrun | kWatchdogMissedDeadline)) {
    hold_ = recovery_ticks_;
  } else if (hold_ > 0) {
    --hold_;
    r |= kWatchdogRecovery;
  }
  s_.last_reasons = r;
  if (r == 0) return 0;
  ++s_.zeroed_ticks;
  s_.last_fault_tick = in.tick;
  if (r == kWatchdogRecovery && s_.last_fault_reasons != 0) return r;  // keep the message of the cause
  s_.last_fault_reasons = r;
  Appender a{s_.message, sizeof s_.message};
  a.str("tick ");
  a.num(in.tick);
  a.str(": wrench zeroed:");
  const char* sep = " ";
  for (std::uint32_t bit = 1; bit <= kWatchdogRecovery; bit <<= 1) {
    if (!(r & bit)) continue;
    a.str(sep);
    a.str(watchdog_reason_name(bit));
    sep = ", ";
    if (bit == kWatchdogOverrun) {
      a.str(" (compute ");
      a.num(static_cast<std::uint64_t>(in.compute_ns / 1000));
      a.str(" us > ");
      a.num(static_cast<std::uint64_t>(budget_ns_ / 1000));
      a.str(" us)");
    } else if (bit == kWatchdogDeviceFault) {
      a.str(" (");
      a.str(device_fault_name(in.device_fault));
      if (in.device_message && *in.device_message) {
        a.str(": ");
        a.str(in.device_message);
      }
      a.str(")");
    }
  }
  return r;
}

}  // namespace sh
