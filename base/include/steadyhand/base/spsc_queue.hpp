#pragma once
/// A bounded single-producer single-consumer queue: wait-free push and pop (each a fixed number of
/// steps, no locks, no allocation after construction). Exactly one thread may push and exactly one
/// (other) thread may pop. Used for the game loop → haptic thread commands and the session (the
/// haptic thread, or a headless producer) → replay writer tick records.
///
/// The capacity is a power of two ≥ 2, fixed either at compile time (`SpscQueue<T, 64>`: the slots
/// live inside the object) or at construction (`SpscQueue<T>` with `SpscQueue<T>(capacity)`: the
/// slots are allocated once, by the constructor).
#include "steadyhand/base/errors.hpp"

#include <array>
#include <atomic>
#include <cstddef>
#include <memory>
#include <new>
#include <string>
#include <type_traits>

namespace sh {

/// The Capacity of an SpscQueue whose capacity is given to its constructor.
inline constexpr std::size_t kRuntimeCapacity = 0;

namespace detail {

/// The slots of a compile-time capacity: inline, no allocation at all.
template <class T, std::size_t Capacity>
struct SpscSlots {
  static_assert(Capacity >= 2 && (Capacity & (Capacity - 1)) == 0, "Capacity must be a power of two");
  static constexpr std::size_t capacity() noexcept { return Capacity; }
  static constexpr std::size_t mask() noexcept { return Capacity - 1; }
  T* data() noexcept { return slots.data(); }
  std::array<T, Capacity> slots{};
};

/// The slots of a run-time capacity: one allocation, at construction.
template <class T>
struct SpscSlots<T, kRuntimeCapacity> {
  explicit SpscSlots(std::size_t capacity) : cap(checked(capacity)), slots(new T[capacity]()) {}
  std::size_t capacity() const noexcept { return cap; }
  std::size_t mask() const noexcept { return cap - 1; }
  T* data() noexcept { return slots.get(); }

  static std::size_t checked(std::size_t capacity) {
    SH_DEMAND(capacity >= 2 && (capacity & (capacity - 1)) == 0,
              "capacity " + std::to_string(capacity) + ": must be a power of two >= 2");
    return capacity;
  }
  std::size_t cap;
  std::unique_ptr<T[]> slots;
};

}  // namespace detail

template <class T, std::size_t Capacity = kRuntimeCapacity>
class SpscQueue {
  // T's copy must not throw or allocate (plain data and fixed-size Eigen types; Eigen does not
  // declare its assignments noexcept, so this cannot be a static_assert on nothrow).
  static_assert(std::is_copy_assignable_v<T> && std::is_default_constructible_v<T>);

 public:
  /// A queue of the compile-time Capacity.
  SpscQueue() noexcept requires(Capacity != kRuntimeCapacity) = default;
  /// A queue of `capacity` elements (a power of two ≥ 2; ProgramError otherwise), allocated here.
  explicit SpscQueue(std::size_t capacity) requires(Capacity == kRuntimeCapacity) : slots_(capacity) {}

  /// Appends `v`; false (and nothing changes) when the queue is full. Producer thread only.
  bool push(const T& v) noexcept {
    const std::size_t tail = tail_.load(std::memory_order_relaxed);
    if (tail - head_cache_ == capacity()) {
      head_cache_ = head_.load(std::memory_order_acquire);
      if (tail - head_cache_ == capacity()) return false;
    }
    slots_.data()[tail & slots_.mask()] = v;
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
    out = slots_.data()[head & slots_.mask()];
    head_.store(head + 1, std::memory_order_release);
    return true;
  }

  /// Number of queued elements; exact only when called by the producer or consumer while the
  /// other side is idle, otherwise a snapshot.
  std::size_t size() const noexcept {
    return tail_.load(std::memory_order_acquire) - head_.load(std::memory_order_acquire);
  }
  std::size_t capacity() const noexcept { return slots_.capacity(); }

 private:
  // The producer's and consumer's indices live on separate cache lines so they do not bounce;
  // the slots (or, for a run-time capacity, the size and pointer both sides read) on a third.
  alignas(64) std::atomic<std::size_t> tail_{0};
  std::size_t head_cache_ = 0;  ///< producer's last view of head_
  alignas(64) std::atomic<std::size_t> head_{0};
  std::size_t tail_cache_ = 0;  ///< consumer's last view of tail_
  alignas(64) detail::SpscSlots<T, Capacity> slots_;
};

}  // namespace sh
