#pragma once
/// Real-time scheduling for the haptic thread: SCHED_FIFO and mlockall when permitted, and a
/// report of what was actually obtained.
#include <pthread.h>

#include <string>

namespace sh {

/// What the haptic thread got.
struct RealtimeStatus {
  bool fifo_requested = false;
  bool fifo = false;    ///< the thread runs under SCHED_FIFO
  int priority = 0;     ///< its FIFO priority (when fifo)
  int sched_errno = 0;  ///< why FIFO was refused (EPERM: no CAP_SYS_NICE / RLIMIT_RTPRIO)
  bool lock_requested = false;
  bool memory_locked = false;  ///< mlockall(MCL_CURRENT | MCL_FUTURE) succeeded
  int lock_errno = 0;          ///< why it failed (EPERM, ENOMEM: RLIMIT_MEMLOCK)
  bool switched_off = false;   ///< STEADYHAND_REALTIME=off: neither was attempted

  /// One line, e.g. "SCHED_FIFO priority 80, memory locked" or
  /// "normal priority (EPERM), memory not locked (ENOMEM)".
  std::string describe() const;
};

/// Switches `thread` to SCHED_FIFO at `priority` (clamped to the policy's range) when
/// `want_fifo`, and locks all current and future pages of the process when `lock_memory`; neither
/// when the environment has STEADYHAND_REALTIME=off (the tsan preset: sanitizers' shadow memory). Only
/// `thread` changes policy, so threads started by others keep theirs; a thread that `thread`
/// starts later would inherit FIFO, so start other threads from elsewhere.
RealtimeStatus make_realtime(pthread_t thread, bool want_fifo, int priority, bool lock_memory);

/// "EPERM", "ENOMEM", … for an errno value ("E<number>" when unknown).
const char* errno_name(int e) noexcept;

}  // namespace sh
