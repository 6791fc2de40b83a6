// The lock-free hand-over between the game loop and the haptic thread.
#include "steadyhand/devices/haptic/handover.hpp"

#include <gtest/gtest.h>

#include <atomic>
#include <chrono>
#include <cstdint>
#include <thread>

namespace sh {
namespace {

TEST(Handover, ReadsNothingBeforeTheFirstPublish) {
  Handover<3> h;
  Handover<3>::Value v{7, 7, 7};
  EXPECT_FALSE(h.read(v));
  EXPECT_EQ(v[0], 7);
  EXPECT_EQ(h.generation(), 0u);
}

TEST(Handover, ReadsTheLatestPublishedValue) {
  Handover<3> h;
  h.publish({1, 2, 3});
  h.publish({4, 5, 6});
  Handover<3>::Value v{};
  ASSERT_TRUE(h.read(v));
  EXPECT_EQ(v, (Handover<3>::Value{4, 5, 6}));
  EXPECT_EQ(h.generation(), 2u);
}

TEST(Handover, IsLockFree) {
  EXPECT_TRUE(std::atomic<double>::is_always_lock_free);
  EXPECT_TRUE(std::atomic<std::uint64_t>::is_always_lock_free);
}

// A writer publishes values whose components are all tied to one counter; the reader checks
// every value it gets is whole (never a mix of two writes) and never goes back in time.
TEST(Handover, NeverTearsUnderATwoThreadStress) {
  constexpr int N = 9;
  Handover<N> h;
  std::atomic<bool> done{false};
  std::thread writer([&] {
    Handover<N>::Value v;
    const auto until = std::chrono::steady_clock::now() + std::chrono::milliseconds(300);
    std::uint64_t g = 0;
    while (std::chrono::steady_clock::now() < until) {
      for (int k = 0; k < 1024; ++k) {
        ++g;
        for (int i = 0; i < N; ++i) v[i] = static_cast<double>(g) * 16.0 + i;
        h.publish(v);
      }
    }
    done.store(true);
  });
  std::uint64_t reads = 0, torn = 0, backwards = 0;
  double last = -1;
  while (!done.load()) {
    Handover<N>::Value v;
    if (!h.read(v)) continue;
    ++reads;
    for (int i = 1; i < N; ++i)
      if (v[i] != v[0] + i) ++torn;
    if (v[0] < last) ++backwards;
    last = v[0];
  }
  writer.join();
  EXPECT_GT(reads, 1000u);
  EXPECT_EQ(torn, 0u);
  EXPECT_EQ(backwards, 0u);
  EXPECT_GT(h.generation(), 1000u);
}

}  // namespace
}  // namespace sh
