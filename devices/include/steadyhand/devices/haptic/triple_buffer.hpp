#pragma once
/// A triple buffer: one writer publishes whole values, one reader always sees the latest complete
/// one. Both sides are wait-free (one atomic exchange each) and a reader can never observe a
/// value that is being written, because each of the three buffers is owned by exactly one side
/// at a time: the writer's back buffer, the reader's front buffer, and the "middle" one that the
/// two swap through. Used for the haptic thread's state snapshot for rendering.
#include <array>
#include <atomic>
#include <cstdint>

namespace sh {

template <class T>
class TripleBuffer {
 public:
  TripleBuffer() = default;
  TripleBuffer(const TripleBuffer&) = delete;
  TripleBuffer& operator=(const TripleBuffer&) = delete;

  /// The writer's buffer, to fill in place before publish(). Writer thread only. Its contents
  /// are whatever was in that buffer before (not necessarily the last published value).
  T& back() noexcept { return buf_[back_]; }

  /// Makes back() the latest value and hands the writer another buffer. Writer thread only.
  void publish() noexcept {
    const std::uint8_t old = middle_.exchange(static_cast<std::uint8_t>(back_ | kFresh), std::memory_order_acq_rel);
    back_ = old & kIndex;
  }

  /// Takes the latest published value, if there is one newer than front(). Reader thread only.
  /// Returns true when front() changed.
  bool update() noexcept {
    if (!(middle_.load(std::memory_order_relaxed) & kFresh)) return false;
    const std::uint8_t old = middle_.exchange(front_, std::memory_order_acq_rel);
    front_ = old & kIndex;
    return true;
  }

  /// The reader's current value (value-initialised T before the first update()). Reader only.
  const T& front() const noexcept { return buf_[front_]; }

 private:
  static constexpr std::uint8_t kIndex = 3;
  static constexpr std::uint8_t kFresh = 4;
  std::array<T, 3> buf_{};
  std::uint8_t back_ = 0;                            ///< writer-owned index
  alignas(64) std::atomic<std::uint8_t> middle_{1};  ///< shared index (+ kFresh when unread)
  alignas(64) std::uint8_t front_ = 2;               ///< reader-owned index
};

}  // namespace sh
