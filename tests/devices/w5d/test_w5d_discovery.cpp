// Strict W5D discovery (issue 14, failure 6). STATUS carries no nonce, so a reply counts only when
// it is a well-formed STATUS from a target's device port (and address, for unicast targets),
// arriving within the window after our request. Real UDP sockets on 127.0.0.x, real emulators.
#include "devices/w5d/w5d_test_support.hpp"
#include "steadyhand/devices/w5d/w5d_device.hpp"
#include "steadyhand/devices/w5d/w5d_emulator.hpp"

#include "steadyhand/base/errors.hpp"

#include <gtest/gtest.h>

#include <atomic>
#include <chrono>
#include <string>
#include <thread>

namespace sh {
namespace {

constexpr std::uint32_t kLoopback = 0x7F000001;  // 127.0.0.1

// A port that is free on `addr` now (bound, then released).
std::uint16_t free_port(std::uint32_t addr) {
  UdpSocket s;
  s.bind({addr, 0});
  return s.local().port;
}

// A hostile host: from its own socket at `from`, sends a STATUS (or junk) to `to` every 0.5 ms
// until destroyed, for 5 s at most.
class Spammer {
 public:
  Spammer(Ipv4Endpoint from, Ipv4Endpoint to, bool well_formed_status) {
    sock_.set_reuse_address(true);
    sock_.bind(from);
    std::array<std::uint8_t, w5d::kMaxPacket> tx{};
    w5d::StatusPayload st;
    st.device_type[0] = 'W';
    st.serial_no = 666;
    const std::size_t n = well_formed_status ? w5d::encode_status(st, tx) : w5d::encode_empty(w5d::Cmd::Ack, tx);
    thread_ = std::thread([this, tx, n, to] {
      const auto end = std::chrono::steady_clock::now() + std::chrono::seconds(5);
      while (!stop_.load() && std::chrono::steady_clock::now() < end) {
        (void)sock_.send_to(std::span(tx.data(), n), to);
        ++sent_;
        std::this_thread::sleep_for(std::chrono::microseconds(500));
      }
    });
  }
  ~Spammer() {
    stop_.store(true);
    thread_.join();
  }
  Spammer(const Spammer&) = delete;
  Spammer& operator=(const Spammer&) = delete;
  long sent() const { return sent_.load(); }

 private:
  UdpSocket sock_;
  std::atomic<bool> stop_{false};
  std::atomic<long> sent_{0};
  std::thread thread_;
};

W5dEmulatorConfig emulator_at(const std::string& address, std::uint16_t port) {
  W5dEmulatorConfig c;
  c.bind_address = address;
  c.port = port;
  return c;
}

W5dConfig discovering(const std::string& targets, std::uint16_t device_port, std::uint16_t discovery_port = 0) {
  W5dConfig c;
  c.broadcast_address = targets;
  c.device_port = device_port;
  c.discovery_port = discovery_port;
  c.host_port = 0;
  c.home_timeout_ms = 50;
  c.tick_budget_us = 3000;
  return c;
}

TEST(W5dDiscovery, AnUnsolicitedStatusFromAnotherPortIsNoDevice) {
  UdpSocket silent;  // the device port: nobody answers on it
  silent.bind({kLoopback, 0});
  const std::uint16_t discovery = free_port(kLoopback);
  // A well-formed STATUS, sent to the discovery port before, during and after our request.
  Spammer hostile({kLoopback, 0}, {kLoopback, discovery}, true);
  while (hostile.sent() < 10) std::this_thread::sleep_for(std::chrono::milliseconds(1));
  const W5dConfig c = discovering("127.255.255.255", silent.local().port, discovery);
  EXPECT_TRUE(discover_w5d(c).empty());
  try {
    W5dDevice dev(c);
    FAIL() << "connected to the hostile sender";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("no device answered"), std::string::npos) << e.what();
  }
}

TEST(W5dDiscovery, AUnicastTargetCountsOnlyItsOwnAddress) {
  W5dEmulator emu(emulator_at("127.0.0.2", 0));
  emu.start();
  const std::uint16_t port = emu.endpoint().port;
  const std::uint16_t discovery = free_port(kLoopback);
  // Another host on the device port, answering a question nobody asked it.
  Spammer hostile({0x7F000004, port}, {kLoopback, discovery}, true);
  const std::vector<W5dInfo> found = discover_w5d(discovering("127.0.0.2", port, discovery));
  ASSERT_EQ(found.size(), 1u);
  EXPECT_EQ(found[0].endpoint.to_string(), "127.0.0.2:" + std::to_string(port));
  EXPECT_EQ(found[0].serial, 5001u);
}

TEST(W5dDiscovery, SeveralDevicesAreListedAndAnAddressIsRequired) {
  W5dEmulator a(emulator_at("127.0.0.2", 0));
  a.start();
  const std::uint16_t port = a.endpoint().port;
  W5dEmulator b(emulator_at("127.0.0.3", port));
  b.start();
  W5dConfig c = discovering("127.0.0.2,127.0.0.3", port);
  const std::vector<W5dInfo> found = discover_w5d(c);
  ASSERT_EQ(found.size(), 2u);
  try {
    W5dDevice dev(c);
    FAIL() << "picked one of two devices without being told";
  } catch (const InputError& e) {
    const std::string m = e.what();
    EXPECT_NE(m.find("2 devices answered"), std::string::npos) << m;
    EXPECT_NE(m.find("127.0.0.2:" + std::to_string(port)), std::string::npos) << m;
    EXPECT_NE(m.find("127.0.0.3:" + std::to_string(port)), std::string::npos) << m;
    EXPECT_NE(m.find("--w5d-address"), std::string::npos) << m;
  }
  c.address = "127.0.0.3:" + std::to_string(port);
  W5dDevice dev(c);
  EXPECT_EQ(dev.info().endpoint.to_string(), c.address);
  EXPECT_EQ(test::first_good(dev).fault, DeviceFault::None);
}

TEST(W5dDiscovery, AStreamOfTrafficDoesNotHoldTheWindowOpen) {
  UdpSocket silent;
  silent.bind({kLoopback, 0});
  const std::uint16_t discovery = free_port(kLoopback);
  // Junk every 0.5 ms, for as long as discovery listens: the window must still close.
  Spammer junk({kLoopback, 0}, {kLoopback, discovery}, false);
  const auto t0 = std::chrono::steady_clock::now();
  EXPECT_TRUE(discover_w5d(discovering("127.255.255.255", silent.local().port, discovery)).empty());
  const double s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  // The window is 100 ms; 2 s leaves room for a loaded machine, and a window that every datagram
  // re-opens would never close while the junk flows.
  EXPECT_LT(s, 2.0);
}

TEST(W5dDiscovery, ABadTargetListIsAnInputError) {
  try {
    discover_w5d(discovering("127.0.0.2,", 55556));
    FAIL() << "an empty address was accepted";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("w5d discovery address ''"), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace sh
