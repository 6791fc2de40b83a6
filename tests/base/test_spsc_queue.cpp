// The SPSC queue: FIFO order, bounded capacity, and no element lost or reordered under a
// concurrent producer and consumer; the same for a compile-time and a run-time capacity.
#include "steadyhand/base/errors.hpp"
#include "steadyhand/base/spsc_queue.hpp"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <atomic>
#include <chrono>
#include <cstdint>
#include <thread>

namespace sh {
namespace {

// Pushes 0..3 into a queue of four, checks it refuses a fifth, pops them in order, then wraps.
template <class Queue>
void expect_fifo_of_four(Queue& q) {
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

TEST(SpscQueue, PopsInPushOrderAndRefusesWhenFull) {
  SpscQueue<int, 4> q;
  EXPECT_EQ(q.capacity(), 4u);
  expect_fifo_of_four(q);
}

TEST(SpscQueue, ARunTimeCapacityBehavesAsTheSameCompileTimeOne) {
  SpscQueue<int> q(4);
  EXPECT_EQ(q.capacity(), 4u);
  expect_fifo_of_four(q);
}

TEST(SpscQueue, ARunTimeCapacityThatIsNotAPowerOfTwoIsRefused) {
  // The capacities are the program's: a broken precondition, never the user's mistake.
  EXPECT_THAT([] { SpscQueue<int>(3); }, ::testing::ThrowsMessage<ProgramError>(::testing::StrEq(
                                             "SpscSlots::checked: capacity 3: must be a power of two >= 2")));
  EXPECT_THROW(SpscQueue<int>(1), ProgramError);
  EXPECT_THROW(SpscQueue<int>(0), ProgramError);
}

// Each item carries its sequence number and a payload derived from it.
struct Item {
  std::uint64_t seq = 0;
  std::uint32_t payload = 0;
  double value = 0;
};

// One producer pushes up to 100000 items (or for 3 s: the machine is shared) while this thread
// pops; returns how many arrived in order, and sets `ok` false at the first one out of order.
template <class Queue>
std::uint64_t run_concurrently(Queue& q, bool& ok, std::uint64_t& produced_out) {
  std::atomic<bool> done{false};
  std::atomic<std::uint64_t> produced{0};
  constexpr std::uint64_t kItems = 100000;
  const auto deadline = std::chrono::steady_clock::now() + std::chrono::seconds(3);
  std::thread producer([&] {
    std::uint64_t seq = 0;
    while (seq < kItems && std::chrono::steady_clock::now() < deadline) {
      const Item it{seq, static_cast<std::uint32_t>(seq * 7), static_cast<double>(seq) * 0.5};
      if (q.push(it)) ++seq;
    }
    produced = seq;
    done = true;
  });
  const auto matches = [](const Item& it, std::uint64_t seq) {
    return it.seq == seq && it.payload == static_cast<std::uint32_t>(seq * 7) &&
           it.value == static_cast<double>(seq) * 0.5;
  };
  std::uint64_t expect = 0;
  ok = true;
  Item it;
  for (;;) {
    if (q.pop(it)) {
      if (!matches(it, expect)) {
        ok = false;
        break;
      }
      ++expect;
    } else if (done.load()) {
      while (q.pop(it)) {
        ok = ok && matches(it, expect);
        ++expect;
      }
      break;
    }
  }
  producer.join();
  produced_out = produced.load();
  return expect;
}

TEST(SpscQueue, ConcurrentProducerAndConsumerLoseAndReorderNothing) {
  SpscQueue<Item, 64> q;  // small, so the producer often finds it full
  bool ok = false;
  std::uint64_t produced = 0;
  const std::uint64_t got = run_concurrently(q, ok, produced);
  EXPECT_TRUE(ok) << "out of order at " << got;
  EXPECT_EQ(got, produced);
  EXPECT_GT(got, 64u * 4);  // well past the capacity: the ring wrapped many times
}

TEST(SpscQueue, ARunTimeCapacityLosesAndReordersNothingUnderConcurrency) {
  SpscQueue<Item> q(64);
  bool ok = false;
  std::uint64_t produced = 0;
  const std::uint64_t got = run_concurrently(q, ok, produced);
  EXPECT_TRUE(ok) << "out of order at " << got;
  EXPECT_EQ(got, produced);
  EXPECT_GT(got, 64u * 4);
}

}  // namespace
}  // namespace sh
