#pragma once
/// A TickSink that pushes the records into a lock-free SPSC queue for another thread (the
/// recorder, a test) to drain. Full queue: the record is dropped and counted, never waited for.
#include "steadyhand/base/spsc_queue.hpp"
#include "steadyhand/devices/haptic/haptic_tick_record.hpp"

#include <atomic>
#include <cstdint>

namespace sh {

class RecordQueueSink final : public TickSink {
 public:
  /// 2^14 records: 16 s of ticks at 1 kHz.
  static constexpr std::size_t kCapacity = 1u << 14;

  void on_tick(const HapticTickRecord& r) noexcept override {
    if (!queue_.push(r)) dropped_.fetch_add(1, std::memory_order_relaxed);
  }
  /// Consumer side: the oldest record; false when none is queued.
  bool pop(HapticTickRecord& out) noexcept { return queue_.pop(out); }
  /// Records dropped because the queue was full.
  std::uint64_t dropped() const noexcept { return dropped_.load(std::memory_order_relaxed); }

 private:
  SpscQueue<HapticTickRecord, kCapacity> queue_;
  std::atomic<std::uint64_t> dropped_{0};
};

}  // namespace sh
