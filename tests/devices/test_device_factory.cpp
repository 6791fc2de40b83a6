// Devices by name: the follower devices, and a one-line error listing the known names.
#include "steadyhand/base/errors.hpp"
#include "steadyhand/devices/device_factory.hpp"
#include "steadyhand/devices/follower_device.hpp"
#include "steadyhand/devices/haptic/realtime.hpp"
#include "steadyhand/devices/w5d/w5d_emulator.hpp"

#include "devices/haptic/haptic_test_support.hpp"

#include <gtest/gtest.h>

#include <string>

namespace sh {
namespace {

TEST(DeviceFactory, AnUnknownNameListsTheKnownOnes) {
  try {
    find_device("joystick");
    FAIL() << "no error";
  } catch (const InputError& e) {
    const std::string m = e.what();
    EXPECT_EQ(m.find("--device 'joystick': unknown device (expected one of follower, handle-follower"), 0u) << m;
    EXPECT_EQ(m.find('\n'), std::string::npos);
  }
}

TEST(DeviceFactory, TheFollowerNeedsASession) { EXPECT_THROW(make_device("follower", DeviceOptions{}), ProgramError); }

TEST(DeviceFactory, BuildsEveryDeviceWithItsDeclaredInputKind) {
  Session s(test::haptic_config());
  DeviceOptions o;
  o.session = &s;
  // The W5D is built against the emulator on an ephemeral loopback port.
  W5dEmulatorConfig ec;
  ec.bind_address = "127.0.0.1";
  ec.port = 0;
  W5dEmulator emu(ec);
  emu.start();
  o.w5d.address = emu.endpoint().to_string();
  o.w5d.host_port = 0;
  for (const DeviceEntry& e : device_registry()) {
    std::unique_ptr<Device> d;
    try {
      d = make_device(e.name, o);
    } catch (const InputError& ex) {
      // Hardware this machine may lack: a one-line error naming the device instead.
      const std::string name = e.name;
      ASSERT_TRUE(name == "gamepad" || name == "spacenav") << name << ": " << ex.what();
      EXPECT_NE(std::string(ex.what()).find(name + ": "), std::string::npos) << ex.what();
      EXPECT_EQ(std::string(ex.what()).find('\n'), std::string::npos);
      continue;
    }
    ASSERT_TRUE(d);
    EXPECT_STREQ(d->capabilities().name, e.name);
    EXPECT_EQ(d->capabilities().input, e.input);
  }
  EXPECT_EQ(find_device("handle-follower").input, InputKind::HandTarget);
}

TEST(FollowerDevice, FollowsTheSessionsMovingWireLikeThePathFollower) {
  Session s(test::haptic_config());
  FollowerDevice d(s, FollowerSettings{}, 5);
  PathFollower ref(FollowerSettings{}, 5);
  Session s2(test::haptic_config());
  for (int k = 0; k < 200; ++k) {
    const DeviceSample a = d.exchange(Wrench{});
    const Pose b = ref.next(s2.pathway(), 0.001);
    ASSERT_EQ(a.fault, DeviceFault::None);
    ASSERT_EQ(a.pose.p, b.p) << k;
    TickInput in;
    in.pose = a.pose;
    s.step(in);
    in.pose = b;
    s2.step(in);
  }
  EXPECT_LT(s.last().closest.distance, 5.0);  // near the wire
}

TEST(Realtime, DescribesWhatWasObtained) {
  RealtimeStatus r;
  r.fifo_requested = true;
  r.fifo = true;
  r.priority = 80;
  r.lock_requested = true;
  r.memory_locked = true;
  EXPECT_EQ(r.describe(), "SCHED_FIFO priority 80, memory locked");
  r.fifo = false;
  r.sched_errno = EPERM;
  r.memory_locked = false;
  r.lock_errno = ENOMEM;
  EXPECT_EQ(r.describe(), "normal priority (EPERM), memory not locked (ENOMEM)");
}

}  // namespace
}  // namespace sh
