#include "steadyhand/devices/haptic/realtime.hpp"

#include <sys/mman.h>

#include <sched.h>
#include <algorithm>
#include <cerrno>
#include <cstdio>
#include <cstdlib>
#include <string_view>

namespace sh {

const char* errno_name(int e) noexcept {
  switch (e) {
    case 0:
      return "0";
    case EPERM:
      return "EPERM";
    case ENOMEM:
      return "ENOMEM";
    case EINVAL:
      return "EINVAL";
    case EAGAIN:
      return "EAGAIN";
    case ESRCH:
      return "ESRCH";
    case ENOTSUP:
      return "ENOTSUP";
    default:
      break;
  }
  thread_local char buf[16];
  std::snprintf(buf, sizeof buf, "E%d", e);
  return buf;
}

std::string RealtimeStatus::describe() const {
  std::string s;
  if (fifo) {
    s = "SCHED_FIFO priority " + std::to_string(priority);
  } else if (fifo_requested && switched_off) {
    s = "normal priority (STEADYHAND_REALTIME=off)";
  } else if (fifo_requested) {
    s = std::string("normal priority (") + errno_name(sched_errno) + ")";
  } else {
    s = "normal priority (not requested)";
  }
  if (memory_locked)
    s += ", memory locked";
  else if (lock_requested && switched_off)
    s += ", memory not locked (STEADYHAND_REALTIME=off)";
  else if (lock_requested)
    s += std::string(", memory not locked (") + errno_name(lock_errno) + ")";
  else
    s += ", memory not locked (not requested)";
  return s;
}

RealtimeStatus make_realtime(pthread_t thread, bool want_fifo, int priority, bool lock_memory) {
  RealtimeStatus r;
  r.fifo_requested = want_fifo;
  r.lock_requested = lock_memory;
  // Under ThreadSanitizer neither can be had: its shadow memory cannot be locked, and a FIFO
  // thread that spins starves the runtime's own threads. The tsan preset switches both off.
  const char* env = std::getenv("STEADYHAND_REALTIME");
  r.switched_off = env != nullptr && std::string_view(env) == "off";
  if (r.switched_off) return r;
  if (want_fifo) {
    sched_param sp{};
    sp.sched_priority = std::clamp(priority, sched_get_priority_min(SCHED_FIFO), sched_get_priority_max(SCHED_FIFO));
    // pthread_setschedparam returns the error number rather than setting errno.
    const int e = pthread_setschedparam(thread, SCHED_FIFO, &sp);
    r.fifo = e == 0;
    r.sched_errno = e;
    if (r.fifo) r.priority = sp.sched_priority;
  }
  if (lock_memory) {
    r.memory_locked = mlockall(MCL_CURRENT | MCL_FUTURE) == 0;
    if (!r.memory_locked) r.lock_errno = errno;
  }
  return r;
}

}  // namespace sh
