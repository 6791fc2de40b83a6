#pragma once
/// A CPU and memory load to run beside the haptic thread (`bench-loop --load`): each load thread
/// spins without sleeping, alternating floating-point work (a dependent chain of sqrt, multiply
/// and add) with a pass over its own 32 MB buffer (read-modify-write of one double per 64-byte
/// cache line), which streams through the caches and the memory bus and evicts the haptic
/// thread's working set. Runs at normal priority until stopped.
#include <atomic>
#include <cstdint>
#include <memory>
#include <thread>
#include <vector>

namespace sh {

class BusyLoad {
 public:
  /// Starts `threads` load threads (≥ 1), each with its own buffer of `buffer_bytes`.
  explicit BusyLoad(int threads, std::size_t buffer_bytes = 32u << 20);
  ~BusyLoad();  ///< stops them
  BusyLoad(const BusyLoad&) = delete;
  BusyLoad& operator=(const BusyLoad&) = delete;

  void stop() noexcept;
  int threads() const noexcept { return static_cast<int>(threads_.size()); }
  /// Work done so far: buffer passes summed over the threads.
  std::uint64_t passes() const noexcept { return passes_.load(std::memory_order_relaxed); }

 private:
  std::atomic<bool> stop_{false};
  std::atomic<std::uint64_t> passes_{0};
  std::vector<std::thread> threads_;
};

/// A default for "the other cores": hardware threads − 1, at least 1.
int default_load_threads() noexcept;

}  // namespace sh
