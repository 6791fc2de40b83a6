// The SPSC queue: FIFO order, bounded capacity, and no element lost or reordered under a
// concurrent producer and consumer.
#include "steadyhand/devices/haptic/haptic_command.hpp"
#include "steadyhand/base/spsc_queue.hpp"

#include <gtest/gtest.h>

#include <atomic>
#include <chrono>
#include <cstdint>
#include <thread>

namespace sh {
namespace {

TEST(SpscQueue, PopsInPushOrderAndRefusesWhenFull) {
  SpscQueue<int, 4> q;
  int v = 0;
  EXPECT_FALSE(q.pop(v));
  for (int i = 0; i < 4; ++i) EXPECT_TRUE(q.push(i));
  EXPECT_FALSE(q.push(99));  // full: nothing queued
  EXPECT_EQ(q.size(), 4u);
  for (int i = 0; i < 4; ++i) {
    ASSERT_TRUE(q.pop(v));
    EXPECT_EQ(v, i);
  }
  EXPECT_FALSE(q.pop(v));
  // Wraps around the ring.
  for (int round = 0; round < 10; ++round) {
    EXPECT_TRUE(q.push(round));
    ASSERT_TRUE(q.pop(v));
    EXPECT_EQ(v, round);
  }
}

TEST(SpscQueue, ConcurrentProducerAndConsumerLoseAndReorderNothing) {
  // Each item carries its sequence number and a command derived from it.
  struct Item {
    std::uint64_t seq = 0;
    HapticCommand cmd;
  };
  SpscQueue<Item, 64> q;  // small, so the producer often finds it full
  std::atomic<bool> done{false};
  std::atomic<std::uint64_t> produced{0};
  // Bounded: 100000 items or 3 s, whichever comes first (the machine is shared).
  constexpr std::uint64_t kItems = 100000;
  const auto deadline = std::chrono::steady_clock::now() + std::chrono::seconds(3);
  std::thread producer([&] {
    std::uint64_t seq = 0;
    while (seq < kItems && std::chrono::steady_clock::now() < deadline) {
      Item it;
      it.seq = seq;
      it.cmd = HapticCommand::set_method(static_cast<Method>(seq % 5));
      if (q.push(it)) ++seq;
    }
    produced = seq;
    done = true;
  });
  std::uint64_t expect = 0;
  bool ok = true;
  Item it;
  for (;;) {
    if (q.pop(it)) {
      if (it.seq != expect || it.cmd.method != static_cast<Method>(expect % 5)) {
        ok = false;
        break;
      }
      ++expect;
    } else if (done.load()) {
      while (q.pop(it)) {
        ok = ok && it.seq == expect;
        ++expect;
      }
      break;
    }
  }
  producer.join();
  EXPECT_TRUE(ok) << "out of order at " << expect;
  EXPECT_EQ(expect, produced.load());
  EXPECT_GT(expect, 64u * 4);  // well past the capacity: the ring wrapped many times
}

}  // namespace
}  // namespace sh
