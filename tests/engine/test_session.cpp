// The session step: deterministic to the bit, rules of the game, metrics as defined, no allocation.
#include "steadyhand/engine/follower.hpp"
#include "steadyhand/engine/session.hpp"

#include "steadyhand/engine/pathway_spec.hpp"
#include "steadyhand/engine/rng.hpp"

#include "support/alloc_counter.hpp"
#include "support/session_config.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <vector>

namespace sh {
namespace {

SessionConfig config(int pathway, Method m, std::uint64_t seed = 1) { return test::session_config(pathway, m, seed); }

// Drives a session with the follower for n ticks, returning every tick's hash.
std::vector<std::uint64_t> hashes(const SessionConfig& c, int n, int perturb_tick = -1) {
  Session s(c);
  PathFollower f(FollowerSettings{}, 7);
  std::vector<std::uint64_t> h;
  for (int k = 0; k < n; ++k) {
    TickInput in;
    in.pose = f.next(s.pathway(), 0.001);
    if (k == perturb_tick) in.pose.p.x() += 1e-9;
    h.push_back(s.step(in).state_hash);
  }
  return h;
}

TEST(Session, SameInputsGiveBitIdenticalHashesAtEveryTick) {
  const SessionConfig c = config(2, Method::DFC6);
  const auto a = hashes(c, 3000);
  const auto b = hashes(c, 3000);
  ASSERT_EQ(a, b);
  // Every tick changes the state.
  for (std::size_t k = 1; k < a.size(); ++k) ASSERT_NE(a[k], a[k - 1]) << k;
}

TEST(Session, AHashIntervalHashesItsKeyframeTicksAndGivesAnyOtherOnDemand) {
  const SessionConfig c = config(1, Method::DFC6);
  const std::vector<std::uint64_t> every = hashes(c, 450);
  for (const std::uint32_t interval : {0u, 100u, 7u}) {
    Session s(c);
    s.set_hash_interval(interval);
    EXPECT_EQ(s.hash_interval(), interval);
    PathFollower f(FollowerSettings{}, 7);
    for (std::size_t k = 0; k < every.size(); ++k) {
      TickInput in;
      in.pose = f.next(s.pathway(), 0.001);
      const TickOutput& o = s.step(in);
      const bool due = interval > 0 && (k + 1) % interval == 0;
      ASSERT_EQ(o.state_hash, due ? every[k] : 0u) << "interval " << interval << ", tick " << k;
      ASSERT_EQ(s.state_hash(), every[k]) << "interval " << interval << ", tick " << k;
    }
  }
}

TEST(Session, AChangedInputChangesTheHashFromThatTickOn) {
  const SessionConfig c = config(1, Method::DFC6);
  const auto a = hashes(c, 1500);
  const auto b = hashes(c, 1500, 1000);
  for (int k = 0; k < 1000; ++k) ASSERT_EQ(a[k], b[k]) << k;
  for (int k = 1000; k < 1500; ++k) ASSERT_NE(a[k], b[k]) << k;
}

TEST(Session, ADifferentSeedGivesADifferentWire) {
  const auto a = hashes(config(1, Method::DFC6, 1), 10);
  const auto b = hashes(config(1, Method::DFC6, 2), 10);
  EXPECT_NE(a.back(), b.back());
}

TEST(Session, FollowerFromTheStartRunsAndCompletesAtTheFarEnd) {
  SessionConfig c = config(3, Method::DFC6);
  Session s(c);
  FollowerSettings fs;
  fs.speed_mm_s = 60.0;
  PathFollower f(fs, 3);
  TickInput in;
  while (!s.finished() && s.ticks() < 20000) {
    in.pose = f.next(s.pathway(), 0.001);
    s.step(in);
    if (s.ticks() == 5) {
      EXPECT_EQ(s.phase(), Phase::Running) << "threaded at the start end";
    }
  }
  ASSERT_EQ(s.phase(), Phase::Completed);
  // It completes roughly when the aim, moving at 60 mm/s, reaches the far end.
  const double expected = (s.pathway().length() - fs.start_arc_mm - c.rules.finish_zone_mm) / fs.speed_mm_s;
  EXPECT_NEAR(s.metrics().completion_s, expected, 0.5);
  EXPECT_GT(s.metrics().path_length_mm, 0.8 * s.pathway().length());
}

TEST(Session, ARingAwayFromTheStartKeepsWaitingAndCountsNothing) {
  Session s(config(1, Method::DFC6));
  TickInput in;
  in.pose.p = Vec3(0, 200, 0);
  for (int k = 0; k < 500; ++k) s.step(in);
  EXPECT_EQ(s.phase(), Phase::Waiting);
  EXPECT_EQ(s.metrics().traversal_ticks, 0u);
  EXPECT_EQ(s.metrics().contact_percent(), 0.0);
}

TEST(Session, ASessionThatNeverCompletesTimesOut) {
  SessionConfig c = config(1, Method::UC);
  c.rules.timeout_s = 0.3;
  Session s(c);
  TickInput in;
  for (int k = 0; k < 400 && !s.finished(); ++k) s.step(in);
  EXPECT_EQ(s.phase(), Phase::TimedOut);
  EXPECT_EQ(s.ticks(), 300u);
}

TEST(Session, MetricsAreTheAveragesOfWhatEachTickReported) {
  Session s(config(4, Method::DFC6));
  PathFollower f(FollowerSettings{}, 11);
  std::uint64_t n = 0, contact = 0;
  double sep = 0, power = 0, peak_f = 0;
  for (int k = 0; k < 4000; ++k) {
    TickInput in;
    in.pose = f.next(s.pathway(), 0.001);
    const TickOutput& o = s.step(in);
    if (o.phase != Phase::Running && !(o.phase == Phase::Completed && s.metrics().traversal_ticks > n)) continue;
    ++n;
    contact += o.contact.contact || o.off_wire;
    sep += o.off_wire ? 0.0 : o.contact.separation;
    power += o.power_mW;
    peak_f = std::max(peak_f, o.wrench.force.norm());
    EXPECT_GE(o.contact.separation, 0.0);
    if (o.contact.contact) {
      EXPECT_EQ(o.contact.separation, 0.0);
    }
  }
  const Metrics& m = s.metrics();
  ASSERT_EQ(m.traversal_ticks, n);
  EXPECT_EQ(m.contact_ticks, contact);
  EXPECT_DOUBLE_EQ(m.mean_separation_mm(), sep / static_cast<double>(n));
  EXPECT_DOUBLE_EQ(m.mean_power_mW(), power / static_cast<double>(n));
  EXPECT_DOUBLE_EQ(m.peak_force_N, peak_f);
  EXPECT_NEAR(m.energy_absorbed_mJ, -power * 0.001, 1e-9 * std::max(1.0, std::fabs(power)));
}

TEST(Session, ARingOffTheWireCountsAsContactWithZeroSeparation) {
  Session s(config(1, Method::UC));
  PathFollower f(FollowerSettings{}, 1);
  TickInput in;
  for (int k = 0; k < 200; ++k) in.pose = f.next(s.pathway(), 0.001), s.step(in);
  ASSERT_EQ(s.phase(), Phase::Running);
  const Metrics before = s.metrics();
  // Jump 30 mm sideways: far from the wire, no geometric contact, but off the wire.
  in.pose.p += Vec3(0, 0, 30);
  const TickOutput& o = s.step(in);
  EXPECT_FALSE(o.contact.contact);
  EXPECT_TRUE(o.off_wire);
  EXPECT_EQ(s.metrics().contact_ticks, before.contact_ticks + 1);
  EXPECT_EQ(s.metrics().separation_sum_mm, before.separation_sum_mm);
}

TEST(Session, TheConstraintNeverDeliversNetEnergy) {
  for (Method m : kAllMethods) {
    Session s(config(5, m));
    PathFollower f(FollowerSettings{}, 5);
    for (int k = 0; k < 5000; ++k) {
      TickInput in;
      in.pose = f.next(s.pathway(), 0.001);
      s.step(in);
    }
    if (m == Method::UC) {
      EXPECT_EQ(s.metrics().energy_absorbed_mJ, 0.0);
    } else {
      EXPECT_GT(s.metrics().energy_absorbed_mJ, 0.0) << method_name(m);
      EXPECT_LT(s.metrics().mean_power_mW(), 0.0) << method_name(m);
    }
  }
}

TEST(Session, NonFiniteInputZeroesTheWrenchAndIsCounted) {
  Session s(config(1, Method::DFC6));
  PathFollower f(FollowerSettings{}, 1);
  for (int k = 0; k < 100; ++k) {
    TickInput in;
    in.pose = f.next(s.pathway(), 0.001);
    s.step(in);
  }
  TickInput bad;
  bad.pose.p = Vec3(std::nan(""), 0, 0);
  const TickOutput& o = s.step(bad);
  EXPECT_TRUE(o.fault);
  EXPECT_EQ(o.wrench.force, Vec3::Zero());
  EXPECT_EQ(o.wrench.torque, Vec3::Zero());
  EXPECT_EQ(s.metrics().fault_ticks, 1u);
  TickInput zero_q;
  zero_q.pose.q.coeffs().setZero();
  EXPECT_TRUE(s.step(zero_q).fault);
}

// Poses beyond any device's reach (a hand-crafted recording's 1e300 mm, a 1e300 quaternion) gave
// absurd wrenches (1e299 N, -inf power): outside the workspace they are faults like NaN.
TEST(Session, APoseOutsideTheWorkspaceIsAFaultWithAZeroWrench) {
  for (const InputKind kind : {InputKind::ToolPose, InputKind::HandTarget}) {
    SessionConfig c = config(1, Method::DFC6);
    c.input = kind;
    Session s(c);
    PathFollower f(FollowerSettings{}, 1);
    Pose last;
    for (int k = 0; k < 100; ++k) {
      TickInput in;
      in.pose = last = f.next(s.pathway(), 0.001);
      s.step(in);
    }
    const auto with = [&](Vec3 p, Quat q) {
      TickInput in;
      in.pose.p = p;
      in.pose.q = q;
      return in;
    };
    const Quat q = last.q;
    const TickInput outside[] = {
        with(Vec3(1e300, -1e300, 0), q),
        with(Vec3(-1e300, 1e300, 1e300), q),
        with(Vec3(0, 0, 1.0001e4), q),
        with(last.p, Quat(1e300, 0, 0, 0)),
        with(last.p, Quat(q.coeffs() * 1.002)),
        with(last.p, Quat(q.coeffs() * 0.998)),
        with(Vec3(0, std::numeric_limits<double>::infinity(), 0), q),
    };
    std::uint64_t faults = 0;
    for (const TickInput& in : outside) {
      const TickOutput& o = s.step(in);
      EXPECT_TRUE(o.fault) << in.pose.p.transpose() << " " << in.pose.q.coeffs().transpose();
      EXPECT_EQ(o.wrench.force, Vec3::Zero());
      EXPECT_EQ(o.wrench.torque, Vec3::Zero());
      EXPECT_EQ(o.power_mW, 0.0);
      EXPECT_EQ(s.metrics().fault_ticks, ++faults);
      EXPECT_TRUE(std::isfinite(s.metrics().energy_absorbed_mJ));
      EXPECT_TRUE(std::isfinite(s.metrics().peak_force_N));
    }
    // Just inside: 10 m from the origin, a norm off by less than 1e-3.
    EXPECT_FALSE(s.step(with(Vec3(0, 0, 0.9999e4), q)).fault);
    EXPECT_FALSE(s.step(with(last.p, Quat(q.coeffs() * 1.0009))).fault);
    EXPECT_EQ(s.metrics().fault_ticks, faults);
  }
}

TEST(Session, StepAllocatesNothing) {
  Session s(config(6, Method::DFC6));
  PathFollower f(FollowerSettings{}, 1);
  std::vector<Pose> inputs;
  {
    Session probe(config(6, Method::DFC6));
    for (int k = 0; k < 2000; ++k) inputs.push_back(f.next(probe.pathway(), 0.001)), probe.step({inputs.back(), 0, {}});
  }
  for (int k = 0; k < 100; ++k) s.step({inputs[static_cast<std::size_t>(k)], 0, {}});  // warm Bullet's pools
  test::start_counting_allocations();
  for (std::size_t k = 100; k < inputs.size(); ++k) s.step({inputs[k], 0, {}});
  const test::AllocationCount n = test::stop_counting_allocations();
  EXPECT_EQ(n.operator_new, 0);
  EXPECT_EQ(n.bullet, 0);
}

}  // namespace
}  // namespace sh
