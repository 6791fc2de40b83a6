#pragma once
/// A bounded single-producer single-consumer queue: wait-free push and pop (each a fixed number of
/// steps, no locks, no allocation after construction). Exactly one thread may push and exactly one
/// (other) thread may pop. Used for the game loop → haptic thread commands and for the haptic
/// thread → recorder tick records.
#include <array>
#include <atomic>
#include <cstddef>
#include <new>
#include <type_traits>

namespace sh {

template <class T, std::size_t Capacity>
class SpscQueue {
  static_assert(Capacity >= 2 && (Capacity & (Capacity - 1)) == 0, "Capacity must be a power of two");
  // T's copy must not throw or allocate (plain data and fixed-size Eigen types; Eigen does not
  // declare its assignments noexcept, so this cannot be a static_assert on nothrow).
  static_assert(std::is_copy_assignable_v<T> && std::is_default_constructible_v<T>);

 public:
  /// Appends `v`; false (and nothing changes) when the queue is full. Producer thread only.
  bool push(const T& v) noexcept {
    const std::size_t tail = tail_.load(std::memory_order_relaxed);
    if (tail - head_cache_ == Capacity) {
      head_cache_ = head_.load(std::memory_order_acquire);
      if (tail - head_cache_ == Capacity) return false;
    }
    slots_[tail & (Capacity - 1)] = v;
    tail_.store(tail + 1, std::memory_order_release);
    return true;
  }

  /// Removes the oldest element into `out`; false when the queue is empty. Consumer thread only.
  bool pop(T& out) noexcept {
    const std::size_t head = head_.load(std::memory_order_relaxed);
    if (head == tail_cache_) {
      tail_cache_ = tail_.load(std::memory_order_acquire);
      if (head == tail_cache_) return false;
    }
    out = slots_[head & (Capacity - 1)];
    head_.store(head + 1, std::memory_order_release);
    return true;
  }

  /// Number of queued elements; exact only when called by the producer or consumer while the
  /// other side is idle, otherwise a snapshot.
  std::size_t size() const noexcept {
    return tail_.load(std::memory_order_acquire) - head_.load(std::memory_order_acquire);
  }
  static constexpr std::size_t capacity() noexcept { return Capacity; }

 private:
  // The producer's and consumer's indices live on separate cache lines so they do not bounce.
  alignas(64) std::atomic<std::size_t> tail_{0};
  std::size_t head_cache_ = 0;  ///< producer's last view of head_
  alignas(64) std::atomic<std::size_t> head_{0};
  std::size_t tail_cache_ = 0;  ///< consumer's last view of tail_
  alignas(64) std::array<T, Capacity> slots_{};
};

}  // namespace sh
