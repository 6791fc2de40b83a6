// Mouse and keyboard → hand target, driven by synthetic SDL events; the MouseDevice through the
// haptic thread moves the simulated handle.
#include "steadyhand/base/errors.hpp"
#include "steadyhand/devices/device_factory.hpp"
#include "steadyhand/devices/haptic/haptic_thread.hpp"
#include "steadyhand/devices/mouse_device.hpp"

#include "devices/haptic/haptic_test_support.hpp"
#include "support/alloc_counter.hpp"

#include <SDL.h>
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <chrono>
#include <cmath>
#include <thread>

namespace sh {
namespace {

SDL_Event motion(int dx, int dy, Uint32 state = 0) {
  SDL_Event e{};
  e.type = SDL_MOUSEMOTION;
  e.motion.xrel = dx;
  e.motion.yrel = dy;
  e.motion.state = state;
  return e;
}
SDL_Event wheel(int y, bool flipped = false) {
  SDL_Event e{};
  e.type = SDL_MOUSEWHEEL;
  e.wheel.y = y;
  e.wheel.direction = flipped ? SDL_MOUSEWHEEL_FLIPPED : SDL_MOUSEWHEEL_NORMAL;
  return e;
}
SDL_Event key(SDL_Keycode k, bool down = true) {
  SDL_Event e{};
  e.type = down ? SDL_KEYDOWN : SDL_KEYUP;
  e.key.keysym.sym = k;
  return e;
}
SDL_Event button(Uint8 b, bool down) {
  SDL_Event e{};
  e.type = down ? SDL_MOUSEBUTTONDOWN : SDL_MOUSEBUTTONUP;
  e.button.button = b;
  return e;
}

// A view that is not the default, so that a mapping through world axes by mistake shows.
ViewFrame tilted_view() {
  ViewFrame v;
  const Quat r = Quat(Eigen::AngleAxisd(0.4, Vec3(0.3, 1, -0.2).normalized()));
  v.right = r * Vec3::UnitX();
  v.up = r * Vec3::UnitZ();
  v.forward = r * Vec3::UnitY();
  return v;
}

Pose start_pose(const ViewFrame& v) {
  Pose h;
  h.p = Vec3(10, -5, 3);
  h.q = Quat::FromTwoVectors(Vec3::UnitZ(), v.forward);  // ring axis into the screen
  return h;
}

struct MouseFixture : ::testing::Test {
  MouseMapping m;
  ViewFrame v = tilted_view();
  Pose home = start_pose(v);
  MouseMapper mapper{m, v, home};
  Pose apply(const Pose& h, const SDL_Event& e) { return mapper.apply(h, to_input_event(e)); }
};

TEST_F(MouseFixture, HundredPixelsRightAtATenthMmPerPixelMovesTenMmAlongViewRight) {
  const Pose o = apply(home, motion(100, 0));
  EXPECT_LT((o.p - (home.p + 10.0 * v.right)).norm(), 1e-12);
  EXPECT_LT(o.q.angularDistance(home.q), 1e-15);
}

TEST_F(MouseFixture, MouseUpTheScreenMovesAlongViewUp) {
  const Pose o = apply(home, motion(0, -50));  // SDL: −y is up the screen
  EXPECT_LT((o.p - (home.p + 5.0 * v.up)).norm(), 1e-12);
}

TEST_F(MouseFixture, ShiftTurnsVerticalMotionIntoDepth) {
  apply(home, key(SDLK_LSHIFT, true));
  const Pose o = apply(home, motion(20, -30));
  EXPECT_LT((o.p - (home.p + 2.0 * v.right + 3.0 * v.forward)).norm(), 1e-12);
  apply(home, key(SDLK_LSHIFT, false));
  const Pose o2 = apply(home, motion(0, -30));
  EXPECT_LT((o2.p - (home.p + 3.0 * v.up)).norm(), 1e-12);
}

TEST_F(MouseFixture, WheelMovesInDepthAndAFlippedWheelIsUnflipped) {
  const Pose o = apply(home, wheel(3));
  EXPECT_LT((o.p - (home.p + 3 * m.wheel_mm * v.forward)).norm(), 1e-12);
  const Pose f = apply(home, wheel(-3, true));  // flipped: −3 reported means 3 notches away
  EXPECT_LT((f.p - o.p).norm(), 1e-12);
}

TEST_F(MouseFixture, RightDragTiltsTheRingAxisAboutTheDocumentedAxisByTheDocumentedAngle) {
  Vec3 t1, t2;
  tilt_axes(home.q, v, &t1, &t2);
  const Vec3 a0 = home.q * Vec3::UnitZ();
  // Horizontal drag: rotation about t1 by −k·dx; the far end of the axis moves right.
  const Pose h = apply(home, motion(40, 0, SDL_BUTTON_RMASK));
  const double th = 40 * m.rad_per_px;
  const Vec3 ah = h.q * Vec3::UnitZ();
  EXPECT_NEAR(std::acos(std::clamp(ah.dot(a0), -1.0, 1.0)), th, 1e-12);
  EXPECT_LT((ah - (std::cos(th) * a0 + std::sin(th) * t2)).norm(), 1e-12);
  EXPECT_GT(ah.dot(v.right), 0.1);
  EXPECT_LT(h.q.angularDistance(Quat(Eigen::AngleAxisd(-th, t1)) * home.q), 1e-12);
  EXPECT_EQ(h.p, home.p);  // tilting does not translate
  // Vertical drag up: rotation about t2 by +k·|dy|; the far end moves up.
  const Pose u = apply(home, motion(0, -30, SDL_BUTTON_RMASK));
  const double tu = 30 * m.rad_per_px;
  const Vec3 au = u.q * Vec3::UnitZ();
  EXPECT_LT((au - (std::cos(tu) * a0 + std::sin(tu) * t1)).norm(), 1e-12);
  EXPECT_GT(au.dot(v.up), 0.1);
}

TEST_F(MouseFixture, ArrowsNudgePageKeysStepInDepthAndRRecentres) {
  Pose h = home;
  h = apply(h, key(SDLK_RIGHT));
  h = apply(h, key(SDLK_RIGHT));
  h = apply(h, key(SDLK_UP));
  h = apply(h, key(SDLK_PAGEUP));
  EXPECT_LT((h.p - (home.p + 2 * m.nudge_mm * v.right + m.nudge_mm * v.up + m.depth_step_mm * v.forward)).norm(),
            1e-12);
  h = apply(h, key(SDLK_LEFT));
  h = apply(h, key(SDLK_DOWN));
  h = apply(h, key(SDLK_PAGEDOWN));
  EXPECT_LT((h.p - (home.p + m.nudge_mm * v.right)).norm(), 1e-12);
  h = apply(h, key(SDLK_RIGHT, false));  // releases do nothing
  EXPECT_LT((h.p - (home.p + m.nudge_mm * v.right)).norm(), 1e-12);
  h = apply(h, motion(0, 0, SDL_BUTTON_RMASK));
  h = apply(h, motion(33, 12, SDL_BUTTON_RMASK));
  h = apply(h, key(SDLK_r));
  EXPECT_EQ(h.p, home.p);
  EXPECT_EQ(h.q.coeffs(), home.q.coeffs());
}

TEST_F(MouseFixture, LeftButtonIsThePrimaryButton) {
  apply(home, button(SDL_BUTTON_LEFT, true));
  EXPECT_EQ(mapper.buttons(), 1u);
  apply(home, button(SDL_BUTTON_LEFT, false));
  EXPECT_EQ(mapper.buttons(), 0u);
}

TEST(MouseMapping, RejectsANonPositiveScaleNamingIt) {
  MouseMapping m;
  m.rad_per_px = 0;
  EXPECT_THAT([&] { validate(m); }, ::testing::ThrowsMessage<InputError>(::testing::HasSubstr("rad_per_px")));
}

TEST(MouseDevice, ExchangeReturnsWhatFeedLastProduced) {
  const ViewFrame v;
  const Pose home = start_pose(v);
  MouseDevice d(MouseMapping{}, v, home);
  EXPECT_STREQ(d.capabilities().name, "mouse");
  EXPECT_EQ(d.capabilities().input, InputKind::HandTarget);
  EXPECT_EQ(d.capabilities().actuated_dof, 0);
  DeviceSample s = d.exchange(Wrench{});
  EXPECT_EQ(s.pose.p, home.p);  // home before any event
  d.feed(motion(100, 0));
  d.feed(button(SDL_BUTTON_LEFT, true));
  d.feed(motion(0, -20, SDL_BUTTON_RMASK | SDL_BUTTON_LMASK));
  s = d.exchange(Wrench{});
  EXPECT_EQ(s.pose.p, d.hand().p);
  EXPECT_EQ(s.pose.q.coeffs(), d.hand().q.coeffs());
  EXPECT_LT((s.pose.p - (home.p + 10.0 * v.right)).norm(), 1e-12);
  EXPECT_GT(s.pose.q.angularDistance(home.q), 0.05);
  EXPECT_EQ(s.buttons, 1u);
  EXPECT_EQ(s.fault, DeviceFault::None);
  SDL_Event ignored{};
  ignored.type = SDL_WINDOWEVENT;
  const std::uint64_t before = d.published();
  d.feed(ignored);
  EXPECT_EQ(d.published(), before);
}

TEST(MouseDevice, TheFactoryStartsItThreadedAtTheStartOfThePathway) {
  Session s(test::haptic_config(Method::DFC6, InputKind::HandTarget));
  DeviceOptions o;
  o.session = &s;
  auto d = make_device("mouse", o);
  EXPECT_EQ(find_device("mouse").input, InputKind::HandTarget);
  const DeviceSample h = d->exchange(Wrench{});
  const ClosestPoint cp = s.pathway().closest_point(h.pose.p);
  EXPECT_LT(cp.distance, 1e-6);
  EXPECT_GT(std::abs((h.pose.q * Vec3::UnitZ()).dot(cp.tangent)), 0.999);
  EXPECT_THROW(make_device("mouse", DeviceOptions{}), ProgramError);
}

// The game loop (this thread) feeds the mouse while the haptic thread steps the session at 1 kHz:
// the simulated handle, and so the session's tool, follows the hand along the wire.
TEST(MouseDevice, TheSessionsToolFollowsTheFedHandThroughTheHapticThread) {
  SessionConfig c = test::haptic_config(Method::DFC6, InputKind::HandTarget);
  c.pathway.walk.speed_mm_s = 0.0;  // a still wire: the motion is the hand's alone
  auto session = std::make_unique<Session>(c);
  const Pose home = pathway_home(*session, 15.0);
  const Vec3 tangent = home.q * Vec3::UnitZ();
  // Screen right along the wire's tangent at the start, so moving right slides along the wire.
  ViewFrame v;
  v.right = tangent;
  v.up = tangent.unitOrthogonal();
  v.forward = v.up.cross(v.right);
  MouseDevice d(MouseMapping{}, v, home);
  HapticSettings hs;
  hs.fifo = false;
  hs.lock_memory = false;
  hs.spin_ns = 50'000;
  HapticThread h(std::move(session), d, hs);
  h.start();
  std::this_thread::sleep_for(std::chrono::milliseconds(100));
  test::start_counting_allocations();
  for (int i = 0; i < 50; ++i) {  // 50 frames of 2 px: 10 mm in 0.5 s, 20 mm/s
    d.feed(motion(2, 0));
    std::this_thread::sleep_for(std::chrono::milliseconds(10));
  }
  const test::AllocationCount n = test::stop_counting_allocations();
  std::this_thread::sleep_for(std::chrono::milliseconds(700));  // let the handle settle
  h.stop();
  const Session& s = h.session();
  ASSERT_GT(s.ticks(), 800u);
  const Vec3 moved = s.handle().tool.p - home.p;
  EXPECT_NEAR(moved.dot(tangent), 10.0, 1.5) << moved.transpose();
  EXPECT_LT((moved - moved.dot(tangent) * tangent).norm(), 3.0) << moved.transpose();
  EXPECT_EQ(s.last().tool.p, s.handle().tool.p);
  EXPECT_FALSE(s.last().fault);
  EXPECT_EQ(n.operator_new, 0);  // feeding and the 1 kHz loop allocate nothing
  EXPECT_EQ(n.bullet, 0);
}

}  // namespace
}  // namespace sh
