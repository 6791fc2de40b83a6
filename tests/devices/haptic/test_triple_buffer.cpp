// The triple buffer: the reader always gets the latest complete value and never a torn one.
#include "steadyhand/devices/haptic/triple_buffer.hpp"

#include <gtest/gtest.h>

#include <array>
#include <atomic>
#include <chrono>
#include <cstdint>
#include <thread>

namespace sh {
namespace {

struct Big {
  std::uint64_t tick = 0;
  std::array<std::uint64_t, 512> fill{};  // 4 KB: a copy takes long enough to be interrupted
  std::uint64_t tail = 0;
};

TEST(TripleBuffer, TheReaderSeesOnlyTheLatestPublishedValue) {
  TripleBuffer<int> b;
  EXPECT_FALSE(b.update());
  EXPECT_EQ(b.front(), 0);
  b.back() = 1;
  b.publish();
  b.back() = 2;
  b.publish();
  EXPECT_TRUE(b.update());
  EXPECT_EQ(b.front(), 2);
  EXPECT_FALSE(b.update());  // nothing newer
  EXPECT_EQ(b.front(), 2);
  b.back() = 3;
  b.publish();
  EXPECT_TRUE(b.update());
  EXPECT_EQ(b.front(), 3);
}

TEST(TripleBuffer, AConcurrentReaderNeverObservesATornOrOlderSnapshot) {
  // Bounded in time: the reader stops after 2000 fresh snapshots or 3 s, whichever comes first
  // (this machine is shared, so the threads may not run side by side for long).
  TripleBuffer<Big> b;
  std::atomic<bool> done{false};
  std::thread writer([&] {
    for (std::uint64_t t = 1; !done.load(std::memory_order_relaxed); ++t) {
      Big& x = b.back();
      x.tick = t;
      for (auto& v : x.fill) v = t;
      x.tail = t;
      b.publish();
    }
  });
  const auto deadline = std::chrono::steady_clock::now() + std::chrono::seconds(3);
  std::uint64_t last = 0, changes = 0;
  bool torn = false, backwards = false;
  while (changes < 2000 && std::chrono::steady_clock::now() < deadline) {
    if (!b.update()) continue;
    ++changes;
    const Big& x = b.front();
    for (const auto v : x.fill) torn = torn || v != x.tick;
    torn = torn || x.tail != x.tick;
    backwards = backwards || x.tick <= last;  // each fresh value is newer than the last
    last = x.tick;
    if (torn || backwards) break;
  }
  done = true;
  writer.join();
  EXPECT_FALSE(torn);
  EXPECT_FALSE(backwards);
  EXPECT_GT(changes, 10u);
}

}  // namespace
}  // namespace sh
