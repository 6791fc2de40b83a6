// 3-D mouse → hand velocity: the mapping, the clear message without spacenavd, and the real
// libspnav client against a stand-in spacenavd on a Unix socket ($SPNAV_SOCKET).
#include "steadyhand/base/errors.hpp"
#include "steadyhand/devices/device_factory.hpp"
#include "steadyhand/devices/spacenav_device.hpp"

#include "devices/haptic/haptic_test_support.hpp"

#include <gtest/gtest.h>
#include <sys/socket.h>
#include <sys/stat.h>
#include <sys/un.h>
#include <unistd.h>

#include <cstdint>
#include <cstdlib>
#include <cstring>
#include <string>
#include <thread>

namespace sh {
namespace {

TEST(SpnavTwist, TranslationAndRotationCountsMapThroughTheViewFrame) {
  SpnavMapping m;
  ViewFrame v;
  v.right = Vec3(0, 1, 0);
  v.up = Vec3(0, 0, 1);
  v.forward = Vec3(-1, 0, 0);  // right × forward = up
  const HandTwist t = spnav_twist(m, v, {100, -200, 300, 10, 20, -30});
  EXPECT_LT((t.v - m.mm_s_per_count * (100.0 * v.right - 200.0 * v.up + 300.0 * v.forward)).norm(), 1e-12);
  EXPECT_LT((t.w - m.rad_s_per_count * (10.0 * v.right + 20.0 * v.up - 30.0 * v.forward)).norm(), 1e-12);
  m.dead_zone_counts = 15;
  const HandTwist d = spnav_twist(m, v, {10, 0, 0, 0, 0, 16});
  EXPECT_EQ(d.v.norm(), 0.0);
  EXPECT_LT((d.w - m.rad_s_per_count * 16.0 * v.forward).norm(), 1e-12);
}

bool system_daemon_configured() {
  struct stat st;
  return ::stat("/var/run/spnav.sock", &st) == 0 || ::stat("/etc/spnavrc", &st) == 0;
}

TEST(SpacenavDevice, WithoutSpacenavdGivesTheClearOneLineMessage) {
  if (system_daemon_configured()) GTEST_SKIP() << "a spacenavd socket or config exists here";
  const std::string missing = ::testing::TempDir() + "steadyhand_no_spnav.sock";
  ::unlink(missing.c_str());
  ::setenv("SPNAV_SOCKET", missing.c_str(), 1);
  Session s(test::haptic_config(Method::DFC6, InputKind::HandTarget));
  DeviceOptions o;
  o.session = &s;
  try {
    make_device("spacenav", o);
    FAIL() << "no error";
  } catch (const InputError& e) {
    EXPECT_STREQ(e.what(), (std::string("--device spacenav: ") + kNoSpacenavd).c_str());
  }
  ::unsetenv("SPNAV_SOCKET");
}

// A stand-in spacenavd speaking protocol v0: answer the protocol request with version 0, then
// send 8-int event packets (type, x, y, z, rx, ry, rz, period | button number).
struct FakeSpacenavd {
  std::string path = ::testing::TempDir() + "steadyhand_fake_spnav.sock";
  int listener = -1;
  int client = -1;

  FakeSpacenavd() {
    ::unlink(path.c_str());
    listener = ::socket(AF_UNIX, SOCK_STREAM, 0);
    sockaddr_un a{};
    a.sun_family = AF_UNIX;
    std::strncpy(a.sun_path, path.c_str(), sizeof a.sun_path - 1);
    if (::bind(listener, reinterpret_cast<sockaddr*>(&a), sizeof a) != 0 || ::listen(listener, 1) != 0) {
      ::close(listener);
      listener = -1;
    }
  }
  ~FakeSpacenavd() {
    if (client >= 0) ::close(client);
    if (listener >= 0) ::close(listener);
    ::unlink(path.c_str());
  }
  // Accepts the client and answers its protocol request (run beside the client's spnav_open).
  void serve_handshake() {
    client = ::accept(listener, nullptr, nullptr);
    std::int32_t req = 0;
    if (client >= 0 && ::read(client, &req, sizeof req) == sizeof req) {
      const std::int32_t resp = req & ~0xff;  // same tag, protocol version 0
      (void)!::write(client, &resp, sizeof resp);
    }
  }
  void send(std::int32_t type, std::array<std::int32_t, 7> d) {
    std::int32_t pkt[8] = {type, d[0], d[1], d[2], d[3], d[4], d[5], d[6]};
    ASSERT_EQ(::write(client, pkt, sizeof pkt), static_cast<ssize_t>(sizeof pkt));
  }
};

TEST(SpacenavDevice, MotionFromSpacenavdMovesTheHandAtTheMappedVelocity) {
  FakeSpacenavd daemon;
  ASSERT_GE(daemon.listener, 0);
  ::setenv("SPNAV_SOCKET", daemon.path.c_str(), 1);
  std::thread server([&] { daemon.serve_handshake(); });
  const SpnavMapping m;
  const ViewFrame v;
  Pose home;
  home.p = Vec3(5, 6, 7);
  home.q = Quat::FromTwoVectors(Vec3::UnitZ(), v.forward);
  SpacenavDevice d(m, v, home);
  server.join();
  ::unsetenv("SPNAV_SOCKET");
  ASSERT_GE(daemon.client, 0);
  EXPECT_STREQ(d.capabilities().name, "spacenav");
  EXPECT_EQ(d.capabilities().input, InputKind::HandTarget);
  EXPECT_THROW(SpacenavDevice(m, v, home), ProgramError);  // one at a time

  daemon.send(0 /*UEV_MOTION*/, {200, 0, -100, 0, 0, 0, 16});
  usleep(20'000);
  d.update(0.1);  // drains the report, then integrates it for 0.1 s
  const std::array<int, 6> expect_motion{200, 0, -100, 0, 0, 0};
  EXPECT_EQ(d.motion(), expect_motion);
  DeviceSample s = d.exchange(Wrench{});
  EXPECT_EQ(s.fault, DeviceFault::None);
  EXPECT_LT((s.pose.p - (home.p + 0.1 * m.mm_s_per_count * (200.0 * v.right - 100.0 * v.forward))).norm(), 1e-9);
  // The deflection holds until the next report: rotation only now.
  daemon.send(0, {0, 0, 0, 0, 0, 300, 16});
  usleep(20'000);
  d.update(0.1);
  s = d.exchange(Wrench{});
  const Vec3 axis = s.pose.q * Vec3::UnitZ();
  EXPECT_NEAR(axis.dot(v.forward), 1.0, 1e-12);  // rz about forward spins the ring about its own axis
  EXPECT_NEAR(s.pose.q.angularDistance(home.q), 0.1 * m.rad_s_per_count * 300.0, 1e-9);
  // Button 0 re-centres; button 1 is the primary button.
  daemon.send(1 /*UEV_PRESS*/, {0, 0, 0, 0, 0, 0, 0});
  daemon.send(1, {1, 0, 0, 0, 0, 0, 0});
  daemon.send(0, {0, 0, 0, 0, 0, 0, 16});
  usleep(20'000);
  d.update(0.1);
  s = d.exchange(Wrench{});
  EXPECT_EQ(s.pose.p, home.p);
  EXPECT_EQ(s.buttons, 1u);
  // The daemon goes away: a disconnection fault, in words.
  ::close(daemon.client);
  daemon.client = -1;
  usleep(20'000);
  d.update(0.1);
  EXPECT_EQ(d.exchange(Wrench{}).fault, DeviceFault::Disconnected);
  EXPECT_NE(std::string(d.fault_message()).find("spacenavd"), std::string::npos);
}

}  // namespace
}  // namespace sh
