// The real W5D client against the W5D emulator over real UDP sockets on loopback (ephemeral
// ports): set-up, discovery, homing retries, the exchange loop, and every injected fault.
#include "devices/w5d/w5d_test_support.hpp"
#include "steadyhand/devices/w5d/w5d_device.hpp"
#include "steadyhand/devices/w5d/w5d_emulator.hpp"

#include "steadyhand/base/errors.hpp"
#include "steadyhand/constraints/so3.hpp"

#include <gtest/gtest.h>

#include <netinet/in.h>
#include <chrono>
#include <optional>
#include <thread>

namespace sh {
namespace {

W5dEmulatorConfig emulator_config(W5dEmulatorFaults f = {}) {
  W5dEmulatorConfig c;
  c.port = 0;
  c.faults = f;
  return c;
}

W5dConfig client_config(const W5dEmulator& emu) {
  W5dConfig c;
  c.address = emu.endpoint().to_string();
  c.host_port = 0;
  c.discovery_port = 0;
  c.home_timeout_ms = 50;
  c.setup_timeout_ms = 100;
  // Generous, so that scheduling noise on a loaded machine is not a fault; injected delays exceed it.
  c.tick_budget_us = 3000;
  // Generous too: the protocol has no sequence numbers, and a reply later than the horizon cannot
  // be told from the current one. The emulator shares this machine with the tests, and a loaded
  // machine was seen to stall its thread for more than the default 5 ms.
  c.late_horizon_ms = 25.0;
  return c;
}

bool all_zero(const std::array<float, 6>& f) {
  for (float v : f)
    if (v != 0.0f) return false;
  return true;
}

Wrench big_wrench() {
  Wrench w;
  w.force = Vec3(6.0, -8.0, 0.0);      // 10 N: saturated to 4 N
  w.torque = Vec3(30.0, -40.0, 90.0);  // has a component about any tool axis
  return w;
}

/// Runs `n` exchanges with `w` at 1 kHz (absolute deadlines, skipping ahead after an overrun, as
/// the haptic thread does) and checks the safety rule on every one: after a faulted sample,
/// the force sent next is zero. Returns the samples' faults.
/// With `emu`, a good sample must carry the emulator's latest DATA reply: had it taken a stale
/// reply for the current one, the emulator would have answered a newer request since.
std::vector<DeviceFault> run(W5dDevice& dev, int n, const Wrench& w, const W5dEmulator* emu = nullptr) {
  std::vector<DeviceFault> faults;
  bool prev_fault = dev.fault_message()[0] != '\0';  // the message is cleared by a good sample
  auto next = std::chrono::steady_clock::now();
  for (int i = 0; i < n; ++i) {
    next += std::chrono::milliseconds(1);
    const auto now = std::chrono::steady_clock::now();
    if (next < now) next = now;
    std::this_thread::sleep_until(next);
    const DeviceSample s = dev.exchange(w);
    if (prev_fault) {
      EXPECT_TRUE(all_zero(dev.last_sent())) << "tick " << i << ": a force was sent after a fault";
    }
    if (emu && s.fault == DeviceFault::None) {
      const w5d::DataPayload d = emu->stats().last_data;
      EXPECT_EQ(s.pose.p, Vec3(d.pos[0], d.pos[1], d.pos[2])) << "tick " << i << ": a stale reply was taken as current";
    }
    if (s.fault != DeviceFault::None) {
      EXPECT_STRNE(dev.fault_message(), "") << "tick " << i;
    }
    prev_fault = s.fault != DeviceFault::None;
    faults.push_back(s.fault);
  }
  return faults;
}

int count(const std::vector<DeviceFault>& v, DeviceFault f) {
  int k = 0;
  for (DeviceFault x : v) k += x == f;
  return k;
}

TEST(W5dClient, SetsUpTheDeviceHomedInForceControlAtTheAskedRate) {
  W5dEmulator emu(emulator_config());
  emu.start();
  std::vector<std::string> log;
  W5dConfig c = client_config(emu);
  c.servo_hz = 2000;
  c.log = [&](const std::string& l) { log.push_back(l); };
  W5dDevice dev(c);
  const W5dEmulatorStats st = emu.stats();
  EXPECT_EQ(st.state, static_cast<std::uint32_t>(w5d::State::ForceControl));
  EXPECT_EQ(st.homed, 1u);
  EXPECT_EQ(st.freq_hz, 2000u);
  EXPECT_EQ(dev.info().name, "steadyhand W5D emulator");
  EXPECT_EQ(dev.info().serial, 5001u);
  EXPECT_FALSE(log.empty());
  const DeviceCapabilities caps = dev.capabilities();
  EXPECT_STREQ(caps.name, "w5d");
  EXPECT_EQ(caps.input, InputKind::ToolPose);
  EXPECT_EQ(caps.sensed_dof, 6);
  EXPECT_EQ(caps.actuated_dof, 5);
  EXPECT_TRUE(caps.drops_axial_torque);
  EXPECT_DOUBLE_EQ(caps.max_force_N, 4.0);
}

TEST(W5dClient, DiscoversTheEmulatorByBroadcast) {
  W5dEmulatorConfig ec = emulator_config();
  ec.bind_address = "0.0.0.0";  // a socket bound to one address does not hear broadcasts
  W5dEmulator emu(ec);
  emu.start();
  W5dConfig c = client_config(emu);
  c.address.clear();
  c.broadcast_address = "127.255.255.255";
  c.device_port = emu.endpoint().port;
  const std::vector<W5dInfo> found = discover_w5d(c);
  ASSERT_EQ(found.size(), 1u);
  EXPECT_EQ(found[0].endpoint.port, emu.endpoint().port);
  EXPECT_EQ(found[0].type, "W5D");
  W5dDevice dev(c);  // discovery, then set-up, with no address given
  EXPECT_EQ(dev.info().endpoint.port, emu.endpoint().port);
  EXPECT_EQ(test::first_good(dev).fault, DeviceFault::None);
}

TEST(W5dClient, DiscoveryWithNoDeviceIsAnInputError) {
  UdpSocket silent;  // a port that nobody answers on
  silent.bind({INADDR_LOOPBACK, 0});
  W5dConfig c;
  c.broadcast_address = "127.255.255.255";
  c.device_port = silent.local().port;
  c.discovery_port = 0;
  c.host_port = 0;
  EXPECT_TRUE(discover_w5d(c).empty());
  try {
    W5dDevice dev(c);
    FAIL() << "expected InputError";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("no device answered"), std::string::npos) << e.what();
  }
}

TEST(W5dClient, ASilentAddressFailsSetUpWithTheAddressInTheMessage) {
  UdpSocket silent;
  silent.bind({INADDR_LOOPBACK, 0});
  W5dConfig c;
  c.address = silent.local().to_string();
  c.host_port = 0;
  c.setup_timeout_ms = 20;
  try {
    W5dDevice dev(c);
    FAIL() << "expected InputError";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find(c.address), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("STATUS"), std::string::npos) << e.what();
  }
}

TEST(W5dClient, BadAddressesAreInputErrors) {
  W5dConfig c;
  c.host_port = 0;
  for (const char* a : {"localhost", "1.2.3", "127.0.0.1:", "127.0.0.1:70000", "127.0.0.1:x"}) {
    c.address = a;
    EXPECT_THROW(W5dDevice{c}, InputError) << a;
  }
}

TEST(W5dClient, HomingSucceedsAfterSpuriousFailures) {
  W5dEmulatorFaults f;
  f.home_failures = 5;
  W5dEmulator emu(emulator_config(f));
  emu.start();
  W5dDevice dev(client_config(emu));
  EXPECT_EQ(emu.stats().home_requests, 6u);
  EXPECT_EQ(emu.stats().homed, 1u);
}

TEST(W5dClient, HomingSucceedsAfterSilentFailures) {
  W5dEmulatorFaults f;
  f.home_failures = 2;
  f.home_failure_silent = true;
  W5dEmulator emu(emulator_config(f));
  emu.start();
  W5dDevice dev(client_config(emu));
  EXPECT_EQ(emu.stats().home_requests, 3u);
}

TEST(W5dClient, HomingGivesUpAfterTheConfiguredAttempts) {
  W5dEmulatorFaults f;
  f.home_failures = 1000;
  W5dEmulator emu(emulator_config(f));
  emu.start();
  W5dConfig c = client_config(emu);
  c.home_attempts = 20;
  try {
    W5dDevice dev(c);
    FAIL() << "expected InputError";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("homing failed 20 times"), std::string::npos) << e.what();
  }
  EXPECT_EQ(emu.stats().home_requests, 20u);
  EXPECT_NE(emu.stats().state, static_cast<std::uint32_t>(w5d::State::ForceControl));
}

TEST(W5dClient, ADeviceWithAFaultVectorIsRefusedAtSetUp) {
  W5dEmulatorFaults f;
  f.fault_vector = 0x10;
  W5dEmulator emu(emulator_config(f));
  emu.start();
  try {
    W5dDevice dev(client_config(emu));
    FAIL() << "expected InputError";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("fault vector 0x00000010"), std::string::npos) << e.what();
  }
}

TEST(W5dClient, ThePoseTracksTheEmulatedHandleAt1kHz) {
  W5dEmulator emu(emulator_config());
  emu.start();
  W5dDevice dev(client_config(emu));
  const int n = 1500;
  int good = 0, matched = 0;
  Vec3 lo = Vec3::Constant(1e9), hi = Vec3::Constant(-1e9);
  auto next = std::chrono::steady_clock::now();
  for (int i = 0; i < n; ++i) {
    next += std::chrono::microseconds(1000);
    std::this_thread::sleep_until(next);
    const DeviceSample s = dev.exchange(Wrench{});
    if (s.fault != DeviceFault::None) continue;
    ++good;
    // The emulator records the DATA it sent before sending it: this sample's reply.
    const w5d::DataPayload d = emu.stats().last_data;
    const Vec3 p(d.pos[0], d.pos[1], d.pos[2]);
    Eigen::Matrix3d m;
    for (int r = 0; r < 3; ++r)
      for (int k = 0; k < 3; ++k) m(r, k) = d.orr[static_cast<std::size_t>(3 * r + k)];
    const double ang = s.pose.q.angularDistance(Quat(m));
    if (s.pose.p == p && ang < 1e-6) ++matched;
    lo = lo.cwiseMin(s.pose.p);
    hi = hi.cwiseMax(s.pose.p);
    // The matrix's third column is the tool's +z axis.
    EXPECT_NEAR((s.pose.q * Vec3::UnitZ() - m.col(2)).norm(), 0.0, 1e-6);
  }
  EXPECT_GE(good, n * 95 / 100) << dev.stats().timeouts << " timeouts";
  EXPECT_EQ(matched, good);
  EXPECT_GT((hi - lo).maxCoeff(), 10.0) << "the handle should move (scripted hand, 15 mm amplitude)";
  EXPECT_GT(dev.stats().status_polls, 10u);
}

TEST(W5dClient, SendsTheSaturatedWrenchWithoutTheAxialTorque) {
  W5dEmulator emu(emulator_config());
  emu.start();
  W5dDevice dev(client_config(emu));
  const DeviceCapabilities caps = dev.capabilities();
  DeviceSample prev = dev.exchange(Wrench{});
  // 250 pairs of good samples, within at most 3000 exchanges (a loaded machine makes some late).
  int checked = 0;
  for (int i = 0; i < 3000 && checked < 250; ++i) {
    const Wrench w = big_wrench();
    const DeviceSample s = dev.exchange(w);
    const W5dEmulatorStats st = emu.stats();
    if (prev.fault == DeviceFault::None && s.fault == DeviceFault::None) {
      const Wrench e = saturate(w, caps, prev.pose.q);
      const std::array<float, 6> want{static_cast<float>(e.force.x()),  static_cast<float>(e.force.y()),
                                      static_cast<float>(e.force.z()),  static_cast<float>(e.torque.x()),
                                      static_cast<float>(e.torque.y()), static_cast<float>(e.torque.z())};
      EXPECT_EQ(st.last_force, want) << "tick " << i;
      const Vec3 tq(st.last_force[3], st.last_force[4], st.last_force[5]);
      EXPECT_NEAR(tq.dot(prev.pose.q * Vec3::UnitZ()), 0.0, 1e-4);
      EXPECT_NEAR(Vec3(st.last_force[0], st.last_force[1], st.last_force[2]).norm(), 4.0, 1e-5);
      ++checked;
    }
    prev = s;
  }
  EXPECT_EQ(checked, 250);
}

TEST(W5dClient, ARollAxisMountMakesTheHandleAxisTheToolZ) {
  W5dEmulator emu(emulator_config());
  emu.start();
  W5dConfig c = client_config(emu);
  c.mount = w5d_mount_for_roll_axis("x");
  W5dDevice dev(c);
  const DeviceSample s = test::first_good(dev);
  ASSERT_EQ(s.fault, DeviceFault::None);
  const w5d::DataPayload d = emu.stats().last_data;
  const Vec3 handle_x(d.orr[0], d.orr[3], d.orr[6]);  // first column
  EXPECT_NEAR((s.pose.q * Vec3::UnitZ() - handle_x).norm(), 0.0, 1e-6);
  EXPECT_THROW(w5d_mount_for_roll_axis("w"), InputError);
}

/// After the faults are cleared the client is back in step: a loaded machine may still make a
/// reply miss its budget (a Timeout), and re-enabling force control flags up to `reenabling`
/// samples NotReady, but no other fault is flagged and most samples are good.
void expect_back_in_step(W5dDevice& dev, const W5dEmulator& emu, int reenabling = 0) {
  const std::vector<DeviceFault> after = run(dev, 100, big_wrench(), &emu);
  EXPECT_LE(count(after, DeviceFault::NotReady), reenabling);
  EXPECT_EQ(count(after, DeviceFault::None) + count(after, DeviceFault::Timeout) + count(after, DeviceFault::NotReady),
            100);
  EXPECT_GE(count(after, DeviceFault::None), 80);
  // A good sample clears the fault message.
  if (after.back() == DeviceFault::None) {
    EXPECT_STREQ(dev.fault_message(), "");
  }
}

// Each fault kind at a steady rate. `injected` is the emulator's counter of that fault.
struct SteadyFault {
  const char* name;
  W5dEmulatorFaults faults;
  DeviceFault expected;
  std::uint64_t W5dEmulatorStats::*injected;
  int ticks;
  int every;  ///< the fault's period in data requests
};

void PrintTo(const SteadyFault& f, std::ostream* os) { *os << f.name; }

/// Faults injected at a steady rate: each injected fault is flagged, and the next force is zero
/// (checked in run()); the client is back to good samples once they stop. A faulty reply that
/// arrives after the tick's budget (a loaded machine) is flagged as a Timeout instead, and drained
/// as stale at the next tick: it is counted as flagged, never as taken.
class W5dClientSurvives : public ::testing::TestWithParam<SteadyFault> {};

TEST_P(W5dClientSurvives, FlagsEachFaultZeroesTheForceAndRecovers) {
  const SteadyFault& c = GetParam();
  W5dEmulator emu(emulator_config());
  emu.start();
  W5dConfig cc = client_config(emu);
  // A dropped reply keeps its request pending until the horizon writes it off, every sample
  // flagged meanwhile: the default horizon keeps that stretch short.
  if (c.expected == DeviceFault::Timeout) cc.late_horizon_ms = W5dConfig{}.late_horizon_ms;
  W5dDevice dev(cc);
  run(dev, 20, big_wrench());
  const std::uint64_t before = emu.stats().*c.injected;
  emu.set_faults(c.faults);
  const std::vector<DeviceFault> during = run(dev, c.ticks, big_wrench(), &emu);
  const int injected = static_cast<int>(emu.stats().*c.injected - before);
  const int flagged = count(during, c.expected);
  const int timeouts = count(during, DeviceFault::Timeout);
  // The emulator injected at its rate (a tick that sent no request shifts the phase: one period
  // of slack).
  EXPECT_GE(injected, c.ticks / c.every - 1);
  if (c.expected == DeviceFault::Timeout) {
    EXPECT_GE(flagged, injected) << dev.fault_message();
  } else {
    EXPECT_GE(flagged + timeouts, injected) << dev.fault_message();
    EXPECT_GE(flagged, injected / 2) << timeouts << " timeouts; " << dev.fault_message();
  }
  EXPECT_GT(count(during, DeviceFault::None), c.ticks / 2);
  emu.set_faults({});
  expect_back_in_step(dev, emu);
}

INSTANTIATE_TEST_SUITE_P(
    W5dClient, W5dClientSurvives,
    ::testing::Values(
        SteadyFault{"DroppedReplies", {.drop_every = 40}, DeviceFault::Timeout, &W5dEmulatorStats::dropped, 400, 40},
        // 2 % at random: about 10 in 500; the floor asked is 3.
        SteadyFault{"RandomlyDroppedReplies",
                    {.drop_probability = 0.02},
                    DeviceFault::Timeout,
                    &W5dEmulatorStats::dropped,
                    500,
                    125},
        SteadyFault{"Nacks", {.nack_every = 25}, DeviceFault::Nack, &W5dEmulatorStats::nacked, 400, 25},
        SteadyFault{"WrongSizeReplies",
                    {.wrong_size_every = 30},
                    DeviceFault::BadPacket,
                    &W5dEmulatorStats::malformed,
                    300,
                    30},
        SteadyFault{"WrongCommandReplies",
                    {.wrong_cmd_every = 30},
                    DeviceFault::BadPacket,
                    &W5dEmulatorStats::malformed,
                    300,
                    30}),
    [](const ::testing::TestParamInfo<SteadyFault>& i) { return std::string(i.param.name); });

TEST(W5dClient, LateRepliesAreNeverTakenForTheCurrentOne) {
  W5dEmulator emu(emulator_config());
  emu.start();
  W5dConfig c = client_config(emu);
  c.tick_budget_us = 1000;
  W5dDevice dev(c);
  run(dev, 20, big_wrench());
  W5dEmulatorFaults f;
  f.late_every = 50;
  // Three budgets: requests queue up, as on a stalled device.
  f.late_us = 3000;
  emu.set_faults(f);
  const std::vector<DeviceFault> during = run(dev, 300, big_wrench(), &emu);
  EXPECT_GE(count(during, DeviceFault::Timeout), 5);
  EXPECT_GT(dev.stats().resyncs + dev.stats().stale_drained, 0u);
  // The counts below leave room for scheduling noise on a loaded machine (a late wake-up of this
  // thread also makes replies look late); that no late reply is ever taken is checked in run().
  EXPECT_GT(count(during, DeviceFault::None), 100);
  emu.set_faults({});
  const std::vector<DeviceFault> after = run(dev, 100, big_wrench(), &emu);
  EXPECT_GE(count(after, DeviceFault::None), 80);  // back in step
}

TEST(W5dClient, AFaultVectorFlagsTheSamplesUntilItClearsThenForceControlResumes) {
  W5dEmulator emu(emulator_config());
  emu.start();
  W5dDevice dev(client_config(emu));
  run(dev, 20, big_wrench());
  W5dEmulatorFaults f;
  f.fault_vector = 0x2;
  emu.set_faults(f);
  const std::vector<DeviceFault> during = run(dev, 50, big_wrench());
  // Every sample is flagged (below), most as the fault vector: the first may be the NACK of a
  // DATA_FC that the faulted device refused, and a loaded machine may delay a reply past its budget.
  EXPECT_GE(count(during, DeviceFault::FaultVector), 25);
  EXPECT_NE(std::string(dev.fault_message()).find("0x00000002"), std::string::npos) << dev.fault_message();
  EXPECT_EQ(count(during, DeviceFault::None), 0);
  emu.set_faults({});
  // Re-enabling flags the samples that send ENABLE (retried if its ACK is late) and the one that
  // sees force control back.
  expect_back_in_step(dev, emu, 5);
  EXPECT_EQ(emu.stats().state, static_cast<std::uint32_t>(w5d::State::ForceControl));
}

TEST(W5dClient, AVanishedDeviceIsReportedAsDisconnectedOrTimeout) {
  std::optional<W5dEmulator> emu(std::in_place, emulator_config());
  emu->start();
  W5dDevice dev(client_config(*emu));
  EXPECT_EQ(test::first_good(dev).fault, DeviceFault::None);
  emu.reset();  // its socket closes: loopback answers with ICMP port unreachable
  const std::vector<DeviceFault> v = run(dev, 5, big_wrench());
  for (DeviceFault x : v) EXPECT_TRUE(x == DeviceFault::Disconnected || x == DeviceFault::Timeout);
  EXPECT_GE(count(v, DeviceFault::Disconnected), 1);
}

TEST(W5dClient, StopSendsZeroForceAndDisables) {
  W5dEmulator emu(emulator_config());
  emu.start();
  W5dDevice dev(client_config(emu));
  run(dev, 20, big_wrench());
  // A force held (a loaded machine may have faulted the last ticks, which zeroes the next force).
  for (int i = 0; i < 500 && all_zero(emu.stats().last_force); ++i) run(dev, 1, big_wrench());
  EXPECT_FALSE(all_zero(emu.stats().last_force));
  dev.stop();
  const W5dEmulatorStats st = emu.stats();
  EXPECT_TRUE(all_zero(st.last_force));
  EXPECT_EQ(st.state, static_cast<std::uint32_t>(w5d::State::Disabled));
  EXPECT_EQ(dev.exchange(big_wrench()).fault, DeviceFault::NotReady);
  dev.stop();  // idempotent
}

}  // namespace
}  // namespace sh
