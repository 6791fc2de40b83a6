// Gamepad → hand velocity: the response curve, the mapping, integration, and the real SDL
// game-controller path through an SDL virtual controller (no physical gamepad here).
#include "steadyhand/base/errors.hpp"
#include "steadyhand/devices/gamepad_device.hpp"

#include <SDL.h>
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <cmath>
#include <stdexcept>
#include <string>

namespace sh {
namespace {

Pose home_into_screen(const ViewFrame& v) {
  Pose h;
  h.p = Vec3(1, 2, 3);
  h.q = Quat::FromTwoVectors(Vec3::UnitZ(), v.forward);
  return h;
}

TEST(GamepadShape, IsZeroInsideTheDeadZoneAndFollowsTheCurveOutside) {
  GamepadMapping m;  // dead zone 0.15, exponent 2
  EXPECT_EQ(gamepad_shape(m, 0.0), 0.0);
  EXPECT_EQ(gamepad_shape(m, 0.15), 0.0);
  EXPECT_EQ(gamepad_shape(m, -0.1), 0.0);
  EXPECT_DOUBLE_EQ(gamepad_shape(m, 1.0), 1.0);
  EXPECT_DOUBLE_EQ(gamepad_shape(m, -1.0), -1.0);
  const double a = 0.575;  // halfway between the dead zone and full deflection
  EXPECT_DOUBLE_EQ(gamepad_shape(m, a), 0.25);
  EXPECT_DOUBLE_EQ(gamepad_shape(m, -a), -0.25);
  EXPECT_DOUBLE_EQ(gamepad_shape(m, 3.0), 1.0);  // clamped
  EXPECT_EQ(gamepad_shape(m, std::nan("")), 0.0);
  EXPECT_NEAR(gamepad_shape(m, 0.15 + 1e-9), 0.0, 1e-15);  // continuous at the edge
}

TEST(GamepadAxis, ScalesSdlRawValuesToUnit) {
  EXPECT_DOUBLE_EQ(gamepad_axis(32767), 1.0);
  EXPECT_DOUBLE_EQ(gamepad_axis(-32768), -1.0);
  EXPECT_DOUBLE_EQ(gamepad_axis(0), 0.0);
}

TEST(GamepadTwist, SticksAndTriggersMapToTheDocumentedVelocities) {
  const GamepadMapping m;
  const ViewFrame v;
  const Quat q = home_into_screen(v).q;
  GamepadAxes a;
  a.lx = 1.0;
  a.ly = -1.0;  // stick up
  HandTwist t = gamepad_twist(m, v, q, a);
  EXPECT_LT((t.v - m.max_speed_mm_s * (v.right + v.up)).norm(), 1e-12);
  EXPECT_LT(t.w.norm(), 1e-15);
  a = {};
  a.rt = 1.0;
  a.lt = 0.575;
  t = gamepad_twist(m, v, q, a);
  EXPECT_LT((t.v - m.max_depth_speed_mm_s * 0.75 * v.forward).norm(), 1e-12);
  a = {};
  a.lx = 0.1;  // inside the dead zone: still
  a.ry = -0.12;
  a.lt = 0.14;
  t = gamepad_twist(m, v, q, a);
  EXPECT_EQ(t.v.norm() + t.w.norm(), 0.0);
}

TEST(GamepadTwist, RightStickTiltsLikeTheMouseRightDrag) {
  const GamepadMapping m;
  const ViewFrame v;
  const Quat q = home_into_screen(v).q;
  Vec3 t1, t2;
  tilt_axes(q, v, &t1, &t2);
  GamepadAxes a;
  a.rx = 1.0;
  HandTwist t = gamepad_twist(m, v, q, a);
  EXPECT_LT((t.w + m.max_tilt_rate_rad_s * t1).norm(), 1e-12);
  a = {};
  a.ry = -1.0;  // up
  t = gamepad_twist(m, v, q, a);
  EXPECT_LT((t.w - m.max_tilt_rate_rad_s * t2).norm(), 1e-12);
  EXPECT_LT(t.v.norm(), 1e-15);
}

TEST(GamepadMapping, RejectsOutOfRangeSettingsNamingThem) {
  GamepadMapping m;
  m.dead_zone = 0.95;
  EXPECT_THAT([&] { validate(m); }, ::testing::ThrowsMessage<InputError>(::testing::HasSubstr("dead_zone")));
}

// SDL's virtual joystick, typed as a game controller, stands in for a physical pad.
struct VirtualPad : ::testing::Test {
  int index = -1;
  void SetUp() override {
    ASSERT_EQ(SDL_InitSubSystem(SDL_INIT_GAMECONTROLLER), 0) << SDL_GetError();
    index = SDL_JoystickAttachVirtual(SDL_JOYSTICK_TYPE_GAMECONTROLLER, SDL_CONTROLLER_AXIS_MAX,
                                      SDL_CONTROLLER_BUTTON_MAX, 0);
    ASSERT_GE(index, 0) << SDL_GetError();
  }
  void TearDown() override {
    if (index >= 0) SDL_JoystickDetachVirtual(index);
    SDL_QuitSubSystem(SDL_INIT_GAMECONTROLLER);
  }
  // The virtual joystick's state lives on its opened SDL_Joystick.
  void set(GamepadDevice& d, SDL_GameControllerAxis axis, Sint16 value) {
    SDL_Joystick* j = SDL_JoystickFromInstanceID(SDL_JoystickGetDeviceInstanceID(index));
    ASSERT_NE(j, nullptr);
    (void)d;
    ASSERT_EQ(SDL_JoystickSetVirtualAxis(j, axis, value), 0) << SDL_GetError();
  }
  void press(SDL_GameControllerButton b, bool down) {
    SDL_Joystick* j = SDL_JoystickFromInstanceID(SDL_JoystickGetDeviceInstanceID(index));
    ASSERT_EQ(SDL_JoystickSetVirtualButton(j, b, down ? 1 : 0), 0) << SDL_GetError();
  }
};

TEST_F(VirtualPad, TheLeftStickMovesTheHandAtTheMappedSpeedThroughSdl) {
  const ViewFrame v;
  const Pose home = home_into_screen(v);
  GamepadMapping m;
  GamepadDevice d(m, v, home);
  EXPECT_FALSE(d.controller_name().empty());
  EXPECT_STREQ(d.capabilities().name, "gamepad");
  set(d, SDL_CONTROLLER_AXIS_TRIGGERLEFT, -32768);  // a released trigger
  set(d, SDL_CONTROLLER_AXIS_TRIGGERRIGHT, -32768);
  set(d, SDL_CONTROLLER_AXIS_LEFTX, 32767);
  for (int i = 0; i < 10; ++i) d.update(0.02);  // 0.2 s at full right
  const DeviceSample s = d.exchange(Wrench{});
  EXPECT_EQ(s.fault, DeviceFault::None);
  EXPECT_LT((s.pose.p - (home.p + 0.2 * m.max_speed_mm_s * v.right)).norm(), 1e-9) << s.pose.p.transpose();
  // Right trigger: into the screen.
  set(d, SDL_CONTROLLER_AXIS_LEFTX, 0);
  set(d, SDL_CONTROLLER_AXIS_TRIGGERRIGHT, 32767);
  d.update(0.1);
  EXPECT_LT(
      (d.hand().p - (home.p + 0.2 * m.max_speed_mm_s * v.right + 0.1 * m.max_depth_speed_mm_s * v.forward)).norm(),
      1e-9);
  // Y re-centres on the press; A is the primary button.
  press(SDL_CONTROLLER_BUTTON_Y, true);
  press(SDL_CONTROLLER_BUTTON_A, true);
  d.update(0.1);
  EXPECT_EQ(d.exchange(Wrench{}).pose.p, home.p);
  EXPECT_EQ(d.exchange(Wrench{}).buttons, 1u);
}

TEST(GamepadDevice, WithNoControllerSaysSoInOneLine) {
  if (SDL_InitSubSystem(SDL_INIT_GAMECONTROLLER) == 0) {
    const int n = SDL_NumJoysticks();
    SDL_QuitSubSystem(SDL_INIT_GAMECONTROLLER);
    if (n > 0) GTEST_SKIP() << "a joystick is connected";
  }
  try {
    GamepadDevice d(GamepadMapping{}, ViewFrame{}, Pose{});
    FAIL() << "no error";
  } catch (const InputError& e) {
    const std::string m = e.what();
    EXPECT_EQ(m.find("no game controller connected"), 0u) << m;
    EXPECT_EQ(m.find('\n'), std::string::npos);
  }
}

}  // namespace
}  // namespace sh
