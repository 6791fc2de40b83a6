#pragma once
/// A lock-free single-value hand-over between one writer thread (the game loop) and one reader
/// thread (the haptic thread): a seqlock over N doubles. The writer never waits; the reader
/// retries while a write is in progress and, after a bounded number of tries, keeps the value it
/// read last. Neither side allocates, locks or throws.
#include <array>
#include <atomic>
#include <cstdint>

namespace sh {

template <int N>
class Handover {
 public:
  using Value = std::array<double, N>;

  /// Writer side (one thread only).
  void publish(const Value& v) noexcept {
    const std::uint64_t s = seq_.load(std::memory_order_relaxed);
    seq_.store(s + 1, std::memory_order_relaxed);  // odd: a write is in progress
    std::atomic_thread_fence(std::memory_order_release);
    for (int i = 0; i < N; ++i) data_[i].store(v[i], std::memory_order_relaxed);
    seq_.store(s + 2, std::memory_order_release);
  }

  /// Reader side (one thread only). Writes the latest complete value to `out` and returns true;
  /// returns false (leaving `out` alone) when nothing was published yet or every try met a write.
  bool read(Value& out) const noexcept {
    for (int attempt = 0; attempt < 64; ++attempt) {
      const std::uint64_t s0 = seq_.load(std::memory_order_acquire);
      if (s0 == 0) return false;
      if (s0 & 1U) continue;
      Value v;
      for (int i = 0; i < N; ++i) v[i] = data_[i].load(std::memory_order_relaxed);
      std::atomic_thread_fence(std::memory_order_acquire);
      if (seq_.load(std::memory_order_relaxed) == s0) {
        out = v;
        return true;
      }
    }
    return false;
  }

  /// How many values were published (for tests and diagnostics).
  std::uint64_t generation() const noexcept { return seq_.load(std::memory_order_acquire) / 2; }

 private:
  std::atomic<std::uint64_t> seq_{0};
  std::array<std::atomic<double>, N> data_{};
};

}  // namespace sh
