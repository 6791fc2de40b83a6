// Sessions on one shared wire: tick for tick the sessions alone, one walk for all of them.
#include "steadyhand/engine/shared_wire.hpp"

#include "steadyhand/base/errors.hpp"
#include "steadyhand/engine/follower.hpp"
#include "steadyhand/engine/pathway_spec.hpp"
#include "steadyhand/engine/session.hpp"

#include "support/alloc_counter.hpp"
#include "support/session_config.hpp"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <array>
#include <memory>
#include <vector>

namespace sh {
namespace {

SessionConfig config(int pathway, Method m, std::uint64_t seed = 3) { return test::session_config(pathway, m, seed); }

constexpr std::array<Method, 3> kMethods = {Method::UC, Method::FC6, Method::DFC6};

TEST(SharedWire, SessionsOnItGiveEveryOutputAndHashOfTheSessionsAlone) {
  for (const int pathway : {1, 4}) {
    // Three methods on one wire, each driven by its own follower (different tools, so that each
    // session asks the wire for samples in other places), against the same three alone.
    const SessionConfig first = config(pathway, kMethods[0]);
    SharedWire wire(first);
    std::vector<std::unique_ptr<Session>> shared, alone;
    std::vector<PathFollower> fs, fa;
    for (std::size_t i = 0; i < kMethods.size(); ++i) {
      const SessionConfig c = config(pathway, kMethods[i]);
      shared.push_back(std::make_unique<Session>(c, wire));
      alone.push_back(std::make_unique<Session>(c));
      FollowerSettings f;
      f.speed_mm_s = 15.0 + 10.0 * static_cast<double>(i);
      fs.emplace_back(f, 11 + i);
      fa.emplace_back(f, 11 + i);
    }
    for (int k = 0; k < 3000; ++k) {
      std::array<TickInput, kMethods.size()> in_s{}, in_a{};
      for (std::size_t i = 0; i < kMethods.size(); ++i) {
        in_s[i].pose = fs[i].next(shared[i]->pathway(), 0.001);
        in_a[i].pose = fa[i].next(alone[i]->pathway(), 0.001);
      }
      wire.step(0.001);
      for (std::size_t i = 0; i < kMethods.size(); ++i) {
        const TickOutput& s = shared[i]->step(in_s[i]);
        const TickOutput& a = alone[i]->step(in_a[i]);
        ASSERT_EQ(s.state_hash, a.state_hash) << "pathway " << pathway << " method " << i << " tick " << k;
        ASSERT_EQ(s.wrench.force, a.wrench.force);
        ASSERT_EQ(s.contact.separation, a.contact.separation);
        ASSERT_EQ(s.closest.segment, a.closest.segment);
        ASSERT_EQ(s.phase, a.phase);
      }
      // The whole wire's sums, asked of the shared wire, are the lone wire's too.
      if (k % 97 == 0) {
        ASSERT_EQ(wire.pathway().length(), alone[0]->pathway().length()) << k;
      }
    }
    EXPECT_EQ(wire.ticks(), 3000u);
    for (const auto& s : shared) EXPECT_TRUE(s->shares_wire());
    for (const auto& s : alone) EXPECT_FALSE(s->shares_wire());
  }
}

TEST(SharedWire, ASessionOnItStepsWithoutAllocating) {
  const SessionConfig c = config(1, Method::DFC6);
  SharedWire wire(c);
  Session s(c, wire);
  PathFollower f(FollowerSettings{}, 5);
  for (int k = 0; k < 10; ++k) {
    TickInput in;
    in.pose = f.next(s.pathway(), 0.001);
    wire.step(0.001);
    s.step(in);
  }
  TickInput in;
  in.pose = f.next(s.pathway(), 0.001);
  test::start_counting_allocations();
  wire.step(0.001);
  s.step(in);
  const test::AllocationCount n = test::stop_counting_allocations();
  EXPECT_EQ(n.operator_new, 0);
  EXPECT_EQ(n.bullet, 0);
}

TEST(SharedWire, RefusesASessionOfAnotherPathwayOrSeed) {
  const SessionConfig c = config(1, Method::DFC6, 3);
  SharedWire wire(c);
  EXPECT_THAT([&] { Session s(config(2, Method::DFC6, 3), wire); },
              testing::ThrowsMessage<ProgramError>(testing::HasSubstr("is not the shared wire's ('S-curve')")));
  EXPECT_THAT([&] { Session s(config(1, Method::DFC6, 4), wire); },
              testing::ThrowsMessage<ProgramError>(testing::HasSubstr("seed 4 is not the shared wire's")));
  SessionConfig other_walk = c;
  other_walk.pathway.walk.speed_mm_s = 40.0;
  EXPECT_THROW(Session s(other_walk, wire), ProgramError);
  // Another method on the same wire is what it is for.
  EXPECT_NO_THROW(Session s(config(1, Method::UC, 3), wire));
}

TEST(SharedWire, RefusesASessionOnceTheWireHasWalked) {
  const SessionConfig c = config(1, Method::DFC6);
  SharedWire wire(c);
  wire.step(0.001);
  EXPECT_THAT([&] { Session s(c, wire); },
              testing::ThrowsMessage<ProgramError>(testing::HasSubstr("before its first tick (it has walked 1)")));
}

}  // namespace
}  // namespace sh
