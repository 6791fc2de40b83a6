#pragma once
/// A bounded single-producer single-consumer ring buffer: the hand-over from the 1 kHz thread to
/// a background thread. try_push and try_pop are lock-free, wait-free and allocation-free; the
/// storage is allocated once, at construction.
#include <atomic>
#include <cstddef>
#include <memory>
#include <new>
#include <stdexcept>

namespace sh {

template <class T>
class SpscRing {
 public:
  /// `capacity` must be a power of two ≥ 2; throws std::invalid_argument otherwise.
  explicit SpscRing(std::size_t capacity) : cap_(capacity), mask_(capacity - 1), buf_(new T[capacity]) {
    if (capacity < 2 || (capacity & (capacity - 1)) != 0)
      throw std::invalid_argument("SpscRing: the capacity must be a power of two >= 2");
  }

  /// Producer side: copies v in; false (and nothing changes) when the ring is full.
  bool try_push(const T& v) noexcept {
    const std::size_t h = head_.load(std::memory_order_relaxed);
    if (h - tail_cache_ == cap_) {
      tail_cache_ = tail_.load(std::memory_order_acquire);
      if (h - tail_cache_ == cap_) return false;
    }
    buf_[h & mask_] = v;
    head_.store(h + 1, std::memory_order_release);
    return true;
  }

  /// Consumer side: moves the oldest element out; false when empty.
  bool try_pop(T& out) noexcept {
    const std::size_t t = tail_.load(std::memory_order_relaxed);
    if (t == head_.load(std::memory_order_acquire)) return false;
    out = buf_[t & mask_];
    tail_.store(t + 1, std::memory_order_release);
    return true;
  }

  std::size_t capacity() const noexcept { return cap_; }

 private:
  // Producer and consumer indices on separate cache lines, so the two threads don't share one.
  static constexpr std::size_t kLine = 64;
  const std::size_t cap_;
  const std::size_t mask_;
  std::unique_ptr<T[]> buf_;
  alignas(kLine) std::atomic<std::size_t> head_{0};
  std::size_t tail_cache_ = 0;  // producer's last view of tail_
  alignas(kLine) std::atomic<std::size_t> tail_{0};
};

}  // namespace sh
